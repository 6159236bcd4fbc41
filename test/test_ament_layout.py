# SPDX-License-Identifier: Apache-2.0
"""colcon builds both packages (the repo root and msg_defs/) into the ament layout."""

import ast
import os
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
PACKAGE = 'tipover_monitor'
CONSOLE_SCRIPTS = [
    'simulator',
    'predictor',
    'warning',
    'scenario_player',
    'limiter',
    'bag_record',
    'bag_replay',
    'bag_analyze',
    'validation_report',
]


def _colcon() -> str:
    exe = Path(sys.prefix, 'bin', 'colcon')
    if exe.exists():
        return str(exe)
    found = shutil.which('colcon')
    if found is None:
        pytest.skip('colcon not installed (scripts/bootstrap.sh installs it)')
    return found


@pytest.fixture(scope='module')
def colcon_install(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """colcon build --merge-install of both packages into a temporary install base."""
    base = tmp_path_factory.mktemp('colcon')
    build, install, log = base / 'build', base / 'install', base / 'log'
    env = dict(os.environ)
    env['AMENT_PREFIX_PATH'] = sys.prefix
    env['PATH'] = os.pathsep.join([str(Path(sys.prefix, 'bin')), env.get('PATH', '')])
    env.pop('COLCON_PREFIX_PATH', None)
    cmd = [
        _colcon(),
        '--log-base',
        str(log),
        'build',
        '--merge-install',
        '--paths',
        '.',
        'msg_defs',
        '--build-base',
        str(build),
        '--install-base',
        str(install),
        '--event-handlers',
        'console_cohesion+',
        'status-',
        '--cmake-args',
        f'-DPython3_EXECUTABLE={sys.executable}',
        '-DBUILD_TESTING=OFF',
    ]
    proc = subprocess.run(
        cmd, cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=600, check=False
    )
    if proc.returncode != 0:
        pytest.fail(
            f'colcon build failed ({proc.returncode}):\n'
            f'{proc.stdout[-6000:]}\n{proc.stderr[-3000:]}'
        )
    return install


def test_packages_in_resource_index(colcon_install: Path) -> None:
    index = colcon_install / 'share' / 'ament_index' / 'resource_index' / 'packages'
    assert (index / PACKAGE).is_file()
    assert (index / 'tipover_msgs').is_file()


@pytest.mark.parametrize('script', CONSOLE_SCRIPTS)
def test_console_script_in_lib(colcon_install: Path, script: str) -> None:
    path = colcon_install / 'lib' / PACKAGE / script
    assert path.is_file(), f'missing {path}'
    assert os.access(path, os.X_OK), f'not executable: {path}'


def test_share_files(colcon_install: Path) -> None:
    share = colcon_install / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    launch = share / 'launch' / 'monitor.launch.py'
    assert launch.is_file()
    ast.parse(launch.read_text(), filename=str(launch))
    for src in sorted((REPO_ROOT / 'config').glob('*.yaml')):
        assert (share / 'config' / src.name).is_file(), src.name
    for src in sorted((REPO_ROOT / 'config' / 'scenarios').glob('*.yaml')):
        assert (share / 'config' / 'scenarios' / src.name).is_file(), src.name
    assert (share / 'config' / 'monitor.params.yaml').is_file()


def test_interfaces_installed(colcon_install: Path) -> None:
    share = colcon_install / 'share' / 'tipover_msgs'
    for name in [
        'ValveCommand',
        'HydraulicState',
        'WhatIf',
        'StabilityPrediction',
        'TipOverRisk',
        'CommandLimits',
    ]:
        assert (share / 'msg' / f'{name}.msg').is_file(), name
        assert (share / 'msg' / f'{name}.idl').is_file(), name
    site = colcon_install / 'lib' / f'python{sys.version_info[0]}.{sys.version_info[1]}'
    assert list(site.glob('site-packages/tipover_msgs/msg/_stability_prediction.py'))


def test_launch_file_parses() -> None:
    src = REPO_ROOT / 'launch' / 'monitor.launch.py'
    tree = ast.parse(src.read_text(), filename=str(src))
    names = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert 'generate_launch_description' in names
    text = src.read_text()
    for executable in ['simulator', 'predictor', 'warning', 'scenario_player', 'limiter']:
        assert f"'{executable}'" in text
    assert 'params_file' in text


def test_package_xml_valid() -> None:
    from catkin_pkg.package import parse_package

    for path, name, build_type in [
        (REPO_ROOT / 'package.xml', PACKAGE, 'ament_python'),
        (REPO_ROOT / 'msg_defs' / 'package.xml', 'tipover_msgs', 'ament_cmake'),
    ]:
        pkg = parse_package(path)  # validates strictly
        assert pkg.name == name
        assert pkg.package_format == 3
        assert pkg.get_build_type() == build_type
