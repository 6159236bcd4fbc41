# SPDX-License-Identifier: Apache-2.0
# Parameters of the tipover_monitor nodes (ros2 launch tipover_monitor monitor.launch.py).
# Node names match the launch file; '/**' applies to every node, '/**/NAME' to the node NAME
# in any namespace (launch file argument namespace:=...). Every parameter is declared
# with a descriptor (description, range; read_only for structural ones) in the node.
/**:
  ros__parameters:
    use_sim_time: false

/**/simulator:
  ros__parameters:
    rate: 100.0              # Hz publish rate
    dt: 0.001                # s internal model step
    scenario: ''             # take initial pose/payload/friction from a scenario
    initial_boom: 0.9        # rad q4
    initial_stick: -2.4      # rad q5
    payload: 5000.0          # kg true payload
    friction: nominal
    command_timeout: 0.25    # s, older valve command -> zero
    publish_clock: false
    odom_frame: odom
    base_frame: base_link

/**/predictor:
  ros__parameters:
    rate: 25.0               # Hz (>= 20 Hz with margin)
    horizon: 3.0             # s
    dt: 0.003                # s rollout step (4 ms and more: > 1 % error on the scenarios)
    payload_prior: 3000.0    # kg estimator seed
    input_timeout: 0.2       # s -> STATUS_STALE_INPUT
    limit_search:
      act_latency: 0.1       # s from a cycle stamp until its limits act (hold = 1/rate + this)
    stop_rollout: true

/**/warning:
  ros__parameters:
    rate: 20.0               # Hz fixed publish rate (plus one per prediction)
    stale_timeout: 0.3       # s
    caution_margin: 0.38
    warning_margin: 0.25
    danger_time: 1.0         # s
    hold_time: 0.5           # s
    warning_persist: 0.2     # s, a WARNING from the margin alone waits this (dips at stops)
    fail_safe_limit: 0.2

/**/scenario_player:
  ros__parameters:
    scenario: pick_and_place
    rate: 50.0
    topic: valve_cmd
    wait_for_nodes: [simulator, predictor]   # start once both have matched the topic

/**/limiter:
  ros__parameters:
    limits_timeout: 0.5
    fail_safe_limit: 0.2
