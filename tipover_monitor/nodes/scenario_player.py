# SPDX-License-Identifier: Apache-2.0
"""scenario_player: the operator stand-in. Plays a scenario's valve profile at ``rate`` Hz on
``topic`` (``valve_cmd``, or ``operator/valve_cmd`` in front of the limiter), then zeros for
``tail`` s and exits (``exit_when_done``). Time starts with the first published command, once
the topic has a subscriber and every node named in ``wait_for_nodes`` subscribes to it: DDS
discovers each subscriber on its own, so a player that starts on the first match (say, the
predictor) can play the first seconds to a plant that has not matched yet."""

from __future__ import annotations

from tipover_monitor.nodes._common import ConfigError, command_qos, declare, run_node


def make_node():
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from tipover_msgs.msg import ValveCommand

    from tipover_monitor.model.scenario import ScenarioError, load_scenario

    class ScenarioPlayer(Node):
        def __init__(self) -> None:
            super().__init__('scenario_player')
            name = declare(self, 'scenario', 'pick_and_place', 'Scenario name or YAML path',
                           read_only=True)
            self.rate = declare(self, 'rate', 50.0, 'Command rate (Hz)', lo=1.0, hi=500.0,
                                read_only=True)
            topic = declare(self, 'topic', 'valve_cmd', 'Output topic', read_only=True)
            self.tail = declare(self, 'tail', 1.0, 'Zero commands after the profile (s)',
                                lo=0.0, hi=60.0)
            self.start_delay = declare(self, 'start_delay', 0.0, 'Wait before playing (s)',
                                       lo=0.0, hi=60.0)
            self.exit_when_done = declare(self, 'exit_when_done', True, 'Exit after the tail')
            self.frame = declare(self, 'base_frame', 'base_link', 'Frame id of commands')
            self.wait_for = [n for n in (declare(
                self, 'wait_for_nodes', Parameter.Type.STRING_ARRAY,
                'Start only once these nodes (names, without namespace) subscribe to the '
                'topic (default: any one subscriber)', read_only=True) or []) if n]
            try:
                self.scenario = load_scenario(name)
            except ScenarioError as exc:
                raise ConfigError(str(exc)) from exc
            self.pub = self.create_publisher(ValveCommand, topic, command_qos())
            self.t0 = None
            self.created = self.get_clock().now().nanoseconds * 1e-9
            self.done = False
            self.create_timer(1.0 / self.rate, self.tick)
            self.get_logger().info(f'playing {self.scenario.name} ({self.scenario.duration} s) '
                                   f'on {self.pub.topic_name}')

        def missing_subscribers(self) -> list[str]:
            """What the start waits for: the named nodes not yet subscribed, or 'a
            subscriber' while there is none."""
            if self.pub.get_subscription_count() == 0:
                return ['a subscriber'] + self.wait_for
            if not self.wait_for:
                return []
            subs = {i.node_name for i in
                    self.get_subscriptions_info_by_topic(self.pub.topic_name)}
            return [n for n in self.wait_for if n not in subs]

        def tick(self) -> None:
            now = self.get_clock().now().nanoseconds * 1e-9
            if now - self.created < self.start_delay:
                return
            if self.t0 is None:
                # start the profile only once someone listens: commands published before
                # discovery completes would be lost and the plant would play a shorter task
                missing = self.missing_subscribers()
                if missing:
                    if now - self.created > 10.0 and not self.done:
                        self.get_logger().warning(
                            f'{self.pub.topic_name}: still waiting after 10 s for '
                            f'{", ".join(missing)}', throttle_duration_sec=10.0)
                    return
                self.t0 = now
            t = now - self.t0
            if t > self.scenario.duration + self.tail:
                if not self.done:
                    self.done = True
                    self.get_logger().info(f'scenario {self.scenario.name} done')
                    if self.exit_when_done:
                        raise SystemExit(0)
                return
            u = self.scenario.profile.at(t) if t <= self.scenario.duration else (0.0, 0.0)
            m = ValveCommand()
            m.header.stamp = self.get_clock().now().to_msg()
            m.header.frame_id = self.frame
            m.boom, m.stick, m.swing = float(u[0]), float(u[1]), 0.0
            self.pub.publish(m)

    return ScenarioPlayer()


def main(args: list[str] | None = None) -> int:
    try:
        return run_node(make_node, args)
    except SystemExit as exc:
        return int(exc.code or 0)


if __name__ == '__main__':
    raise SystemExit(main())
