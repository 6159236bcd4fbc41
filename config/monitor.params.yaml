# SPDX-License-Identifier: Apache-2.0
# Parameters of the tipover_monitor nodes (ros2 launch tipover_monitor monitor.launch.py).
# Node names match the launch file; '/**' applies to every node.
/**:
  ros__parameters:
    use_sim_time: false

simulator:
  ros__parameters:
    use_sim_time: false

predictor:
  ros__parameters:
    use_sim_time: false

warning:
  ros__parameters:
    use_sim_time: false

scenario_player:
  ros__parameters:
    use_sim_time: false

limiter:
  ros__parameters:
    use_sim_time: false
