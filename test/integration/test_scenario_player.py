# SPDX-License-Identifier: Apache-2.0
"""scenario_player waits for the nodes it is told to wait for before it starts playing."""

from __future__ import annotations

import sys
import time

import rclpy
from rosprobe import Probe
from tipover_msgs.msg import ValveCommand

from tipover_monitor.nodes._common import command_qos

PY = sys.executable


def test_player_starts_only_when_the_named_nodes_listen(launch_process):
    """A first subscriber (the probe) does not start the profile while the named plant is
    missing; its subscription does, and the first command is the profile's start."""
    topic = 'player_test/valve_cmd'
    p = Probe('early_listener')
    late = None
    try:
        p.record(topic, ValveCommand, 'command')
        launch_process([PY, '-m', 'tipover_monitor.nodes.scenario_player', '--ros-args',
                        '-p', 'scenario:=pick_and_place', '-p', f'topic:={topic}',
                        '-p', 'wait_for_nodes:=[late_plant]'], name='player')
        # the player is up (it publishes nothing yet): its publisher is visible to the probe
        up = p.wait_for(lambda: p.node.count_publishers(topic) > 0, 30.0)
        assert up, 'scenario_player did not come up within 30 s'
        p.spin_for(2.0)
        assert not p.msgs[topic], 'played before the named node subscribed'
        late = rclpy.create_node('late_plant')
        late.create_subscription(ValveCommand, topic, lambda m: None, command_qos())
        p.ex.add_node(late)
        t0 = time.monotonic()
        ok = p.wait_for(lambda: len(p.msgs[topic]) >= 5, 15.0)
        assert ok, 'player did not start within 15 s of the named node subscribing'
        first = p.msgs[topic][0]
        assert first[0] >= t0
        assert (first[1].boom, first[1].stick) == (0.0, 0.0)   # pick_and_place starts at rest
    finally:
        if late is not None:
            p.ex.remove_node(late)
            late.destroy_node()
        p.close()
