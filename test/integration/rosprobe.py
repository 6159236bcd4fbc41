# SPDX-License-Identifier: Apache-2.0
"""Test-side ROS 2 helper: one node that records topics; spun from the test thread."""

from __future__ import annotations

from collections.abc import Callable
import time
from typing import Any

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from tipover_monitor.nodes._common import command_qos, latched_qos, sensor_qos


class Probe:
    def __init__(self, name: str = 'test_probe') -> None:
        if not rclpy.ok():
            rclpy.init()
        self.node: Node = rclpy.create_node(name)
        self.ex = SingleThreadedExecutor()
        self.ex.add_node(self.node)
        self.msgs: dict[str, list[tuple[float, Any]]] = {}
        self.pubs: dict[str, Any] = {}

    def record(self, topic: str, msg_type: Any, qos: str = 'sensor', depth: int = 1000) -> None:
        """Record ``topic`` with the node-side QoS ``qos`` but a deep reader history: the
        probe is spun from the test thread, which a loaded 2-core machine can hold up for
        longer than a depth-5 sensor queue lasts at 200 Hz; counts then measure the
        publisher, not the probe."""
        from rclpy.qos import QoSProfile

        base = {'sensor': sensor_qos(), 'latched': latched_qos(), 'command': command_qos()}[qos]
        q = QoSProfile(history=base.history, depth=max(depth, base.depth),
                       reliability=base.reliability, durability=base.durability)
        self.msgs[topic] = []
        self.node.create_subscription(
            msg_type, topic, lambda m, t=topic: self.msgs[t].append((time.monotonic(), m)), q)

    def publisher(self, topic: str, msg_type: Any) -> Any:
        self.pubs[topic] = self.node.create_publisher(msg_type, topic, command_qos())
        return self.pubs[topic]

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def wait_for(self, pred: Callable[[], bool], timeout: float) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if pred():
                return True
            self.ex.spin_once(timeout_sec=0.05)
        return pred()

    def close(self) -> None:
        self.ex.remove_node(self.node)
        self.node.destroy_node()
        rclpy.try_shutdown()
