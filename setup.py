# SPDX-License-Identifier: Apache-2.0
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'tipover_monitor'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=[PACKAGE, f'{PACKAGE}.*']),
    # the operator display's page (HTML/CSS/JS), served from the installed package
    package_data={f'{PACKAGE}.display': ['static/*.html', 'static/*.css', 'static/*.js']},
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/launch', sorted(glob('launch/*.launch.py'))),
        (f'share/{PACKAGE}/config', sorted(glob('config/*.yaml'))),
        (f'share/{PACKAGE}/config/scenarios', sorted(glob('config/scenarios/*.yaml'))),
        (f'share/{PACKAGE}/config/foxglove', sorted(glob('config/foxglove/*.json'))),
        (f'share/{PACKAGE}/config/dds', sorted(glob('config/dds/*.xml'))),
        (f'share/{PACKAGE}/config/sros2', sorted(glob('config/sros2/*.xml'))),
        (f'share/{PACKAGE}/config/sros2/schemas', sorted(glob('config/sros2/schemas/*'))),
        *[(f'share/{PACKAGE}/{d}', sorted(glob(f'{d}/*.xml')))
          for d in sorted(glob('config/sros2/enclaves/*'))],
        (f'share/{PACKAGE}/config/sensors', sorted(glob('config/sensors/*.yaml'))),
        (f'share/{PACKAGE}/config/plants', sorted(glob('config/plants/*.yaml'))),
        (f'share/{PACKAGE}/config/campaigns', sorted(glob('config/campaigns/*.yaml'))),
    ],
    # Dependencies come from package.xml (rosdep) or requirements/*.txt (pip); the ROS ones
    # are not pip-installable under their ROS names.
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='tipover_monitor engineering',
    maintainer_email='engineering@tipover-monitor.example.com',
    description='Predictive tip-over monitor for hydraulic mobile manipulators (ROS 2).',
    license='Apache-2.0',
    python_requires='>=3.11',
    entry_points={
        'console_scripts': [
            'simulator = tipover_monitor.nodes.simulator:main',
            'predictor = tipover_monitor.nodes.predictor:main',
            'warning = tipover_monitor.nodes.warning:main',
            'scenario_player = tipover_monitor.nodes.scenario_player:main',
            'limiter = tipover_monitor.nodes.limiter:main',
            'display = tipover_monitor.nodes.display:main',
            'markers = tipover_monitor.nodes.markers:main',
            'bag_record = tipover_monitor.bag.record:main',
            'bag_replay = tipover_monitor.bag.replay:main',
            'bag_analyze = tipover_monitor.bag.analyze:main',
            'validation_report = tipover_monitor.report.validation:main',
            'estimation_report = tipover_monitor.report.estimation:main',
            'tipover_campaign = tipover_monitor.campaign.cli:main',
        ],
    },
)
