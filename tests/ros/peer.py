"""A publisher or a subscriber of keepaway_msgs/AgentState, run as its own process by the tests.

talker: publishes AgentState on TOPIC every 50 ms (cycle = 0, 1, ...) until killed.
listener: prints one JSON line per message received on TOPIC and exits after COUNT of them.
"""
import json
import sys

import rclpy
from keepaway_msgs.msg import AgentState


def talker(node, topic):
    pub = node.create_publisher(AgentState, topic, 10)
    count = [0]

    def tick():
        msg = AgentState(agent="keeper_2", episode=7, cycle=count[0], num_keepers=3,
                         num_takers=2, region_size_m=20.0, state=[float(count[0]), 13.5],
                         must_decide=count[0] % 2 == 0, reward=count[0] * 3)
        msg.stamp.sec, msg.stamp.nanosec = divmod(count[0] * 100_000_000, 1_000_000_000)
        pub.publish(msg)
        count[0] += 1

    node.create_timer(0.05, tick)
    rclpy.spin(node)


def listener(node, topic, wanted):
    got = []

    def on_state(msg):
        got.append(msg)
        print(json.dumps({"agent": msg.agent, "episode": msg.episode, "cycle": msg.cycle,
                          "state": list(msg.state), "must_decide": msg.must_decide,
                          "reward": msg.reward, "nanosec": msg.stamp.nanosec}), flush=True)

    node.create_subscription(AgentState, topic, on_state, 10)
    while rclpy.ok() and len(got) < wanted:
        rclpy.spin_once(node, timeout_sec=0.1)


def main(role, topic, count="5"):
    rclpy.init()
    node = rclpy.create_node(f"keepaway_test_{role}")
    try:
        if role == "talker":
            talker(node, topic)
        else:
            listener(node, topic, int(count))
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
