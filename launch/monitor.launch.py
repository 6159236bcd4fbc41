# SPDX-License-Identifier: Apache-2.0
"""Start the tip-over monitor: simulator, predictor, warning (+ scenario player, limiter).

ros2 launch tipover_monitor monitor.launch.py [params_file:=...] [scenario:=true]
    [limiter:=true] [use_sim_time:=false]

Set ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (the nodes also force it) and a ROS_DOMAIN_ID of
your own before launching.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

PACKAGE = 'tipover_monitor'


def generate_launch_description() -> LaunchDescription:
    default_params = os.path.join(
        get_package_share_directory(PACKAGE), 'config', 'monitor.params.yaml'
    )
    params_file = LaunchConfiguration('params_file')
    use_sim_time = ParameterValue(LaunchConfiguration('use_sim_time'), value_type=bool)
    common = [params_file, {'use_sim_time': use_sim_time}]

    def node(executable: str, condition: IfCondition | None = None) -> Node:
        return Node(
            package=PACKAGE,
            executable=executable,
            name=executable,
            parameters=common,
            output='screen',
            emulate_tty=True,
            condition=condition,
        )

    return LaunchDescription(
        [
            DeclareLaunchArgument(
                'params_file',
                default_value=default_params,
                description='YAML parameter file for all tipover_monitor nodes',
            ),
            DeclareLaunchArgument('use_sim_time', default_value='false', description='Use /clock'),
            DeclareLaunchArgument(
                'scenario', default_value='false', description='Start the scenario player'
            ),
            DeclareLaunchArgument(
                'limiter', default_value='false', description='Start the example limiter'
            ),
            SetEnvironmentVariable('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST'),
            node('simulator'),
            node('predictor'),
            node('warning'),
            node('scenario_player', IfCondition(LaunchConfiguration('scenario'))),
            node('limiter', IfCondition(LaunchConfiguration('limiter'))),
        ]
    )
