#!/usr/bin/env python3
"""A process that subscribes to the recorder's topics and records nothing: what receiving them costs
without the recorder's own work (bench_recorder.py runs it under the same load as the recorder).

    dds_receive_floor.py never|discard

``never``: raw subscriptions of depth 1 that are never taken -- only the middleware's receive path
(Fast DDS threads: transport, history) runs. ``discard``: the recorder's QoS (depth 1000) and every
20 ms each queue is emptied with the same rclpy take the recorder uses, and the bytes are dropped.
SIGINT/SIGTERM end it; ``discard`` then prints ``taken <count>``.
"""

from __future__ import annotations

import signal
import sys
import threading

import rclpy
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from wbc_controller.recorder_node import DEFAULT_TOPICS, _type_class


def main() -> None:
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    if mode not in ("never", "discard"):
        raise SystemExit("usage: dds_receive_floor.py never|discard")
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _s, _f: stop.set())
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = Node("dds_receive_floor")
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1 if mode == "never" else 1000,
                     reliability=ReliabilityPolicy.RELIABLE)
    subs: dict[str, object] = {}
    taken = polls = 0
    while not stop.wait(0.02):
        polls += 1
        if len(subs) < len(DEFAULT_TOPICS) and polls % 10 == 1:  # new publishers, every 0.2 s as the recorder
            for topic, types in node.get_topic_names_and_types():
                if topic in DEFAULT_TOPICS and topic not in subs and len(types) == 1:
                    subs[topic] = node.create_subscription(_type_class(types[0]), topic, lambda _m: None, qos, raw=True)
                    print(f"subscribed {topic}", flush=True)
        if mode == "discard":
            for sub in subs.values():
                with sub.handle:
                    while sub.handle.take_message(sub.msg_type, True) is not None:
                        taken += 1
    if mode == "discard":
        print(f"taken {taken}", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
