#!/usr/bin/env python3
"""A small topic tool for the pip-installed ROS 2, which has no `ros2` command line.

    python scripts/topic.py list [--window 2]                        topics, types, publishers, rates
    python scripts/topic.py echo /storage_functions [--count 1]      messages as YAML
    python scripts/topic.py pub /cmd_vel geometry_msgs/msg/TwistStamped "{twist: {linear: {x: 0.1}}}" \\
                                [--rate 10] [--count 1]

On a full ROS 2 Jazzy install use `ros2 topic list -t`, `ros2 topic echo`, `ros2 topic pub`.
"""

from __future__ import annotations

import argparse
import array
import importlib
import sys
import time

import numpy as np
import yaml


class TopicToolError(ValueError):
    """A bad type name, field or value; the message names it and the valid choices."""


def message_class(type_name: str):
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3:
        raise TopicToolError(f"{type_name!r} is not a type name like 'geometry_msgs/msg/Twist'")
    try:
        return getattr(importlib.import_module(f"{parts[0]}.{parts[1]}"), parts[2])
    except (ImportError, AttributeError):
        raise TopicToolError(f"unknown message type {type_name!r}") from None


def to_plain(msg):
    """A message as plain Python data (dicts, lists, numbers, strings) for YAML."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: to_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)):
        return [to_plain(v) for v in msg]
    if isinstance(msg, (array.array, np.ndarray)):
        return [v.item() if hasattr(v, "item") else v for v in msg]
    if isinstance(msg, bytes):
        return list(msg)
    return msg


def _element_class(field_type: str):
    inner = field_type.split("<", 1)[1].rsplit(">", 1)[0].split(",")[0] if "<" in field_type else field_type
    inner = inner.split("[")[0]
    return message_class(inner) if "/" in inner else None


def from_plain(cls, data, path: str = ""):
    """Build a message of class ``cls`` from plain data; unknown fields are errors."""
    msg = cls()
    if data is None:
        return msg
    if not isinstance(data, dict):
        raise TopicToolError(f"{path or cls.__name__}: expected a mapping of fields, got {data!r}")
    fields = msg.get_fields_and_field_types()
    for key, value in data.items():
        where = f"{path}.{key}" if path else key
        if key not in fields:
            raise TopicToolError(f"{where}: no such field; valid: {sorted(fields)}")
        current = getattr(msg, key)
        try:
            if hasattr(current, "get_fields_and_field_types"):
                setattr(msg, key, from_plain(type(current), value, where))
            elif isinstance(value, list) and (sub := _element_class(fields[key])) is not None:
                setattr(msg, key, [from_plain(sub, v, f"{where}[{i}]") for i, v in enumerate(value)])
            elif isinstance(current, float) and isinstance(value, int):
                setattr(msg, key, float(value))
            else:
                setattr(msg, key, value)
        except (TypeError, AssertionError, ValueError) as err:
            if isinstance(err, TopicToolError):
                raise
            raise TopicToolError(f"{where}: {value!r} does not fit {fields[key]}") from None
    return msg


def _node():
    import rclpy

    rclpy.init()
    return rclpy.create_node(f"topic_tool_{int(time.time() * 1e3) % 100000}")


def _spin(node, seconds: float) -> None:
    import rclpy

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=min(0.05, max(0.0, end - time.monotonic())))


def _discover(node, settle: float) -> list[tuple[str, list[str]]]:
    """Topics seen once discovery has settled: no new topic for ``settle`` seconds (at most 3x that).

    A fixed wait misses participants on a loaded machine; DDS discovery has no "done" event.
    """
    start = last_change = time.monotonic()
    seen: list[tuple[str, list[str]]] = []
    while time.monotonic() - last_change < settle and time.monotonic() - start < 3.0 * settle:
        _spin(node, 0.1)
        now = [(n, t) for n, t in node.get_topic_names_and_types() if not n.startswith("/rosout")]
        if len(now) > len(seen):
            seen, last_change = now, time.monotonic()
    return seen


def _rate(stamps: list[float]) -> float:
    """Mean rate over the arrivals seen, like `ros2 topic hz`: matching may take part of the window."""
    return (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 and stamps[-1] > stamps[0] else 0.0


def cmd_list(args) -> int:
    node = _node()
    topics = _discover(node, args.discovery)
    stamps: dict[str, list[float]] = {n: [] for n, _ in topics}
    subs = []
    for name, types in topics:
        try:
            cls = message_class(types[0])
        except TopicToolError:
            continue
        subs.append(node.create_subscription(cls, name, lambda _m, n=name: stamps[n].append(time.monotonic()),
                                             10, raw=True))
    _spin(node, args.window)
    print(f"{'topic':<36} {'type':<40} {'pubs':>4} {'rate [Hz]':>10}")
    for name, types in sorted(topics):
        print(f"{name:<36} {types[0]:<40} {node.count_publishers(name):>4} {_rate(stamps[name]):>10.1f}")
    return 0


def cmd_echo(args) -> int:
    node = _node()
    end = time.monotonic() + args.timeout
    types = None
    while not types and time.monotonic() < end:  # like `ros2 topic echo`: wait for the topic to appear
        _spin(node, 0.1)
        types = dict(node.get_topic_names_and_types()).get(args.topic)
    if not types:
        print(f"topic {args.topic} has no publisher (yet); known: "
              f"{sorted(n for n, _ in node.get_topic_names_and_types())}", file=sys.stderr)
        return 1
    got = []
    node.create_subscription(message_class(types[0]), args.topic, got.append, 10)
    shown = 0
    while (args.count == 0 or shown < args.count) and time.monotonic() < end:
        _spin(node, 0.05)
        while got and (args.count == 0 or shown < args.count):
            print(yaml.safe_dump(to_plain(got.pop(0)), sort_keys=False, allow_unicode=True).rstrip())
            print("---", flush=True)
            shown += 1
    return 0 if shown else 1


def cmd_pub(args) -> int:
    cls = message_class(args.type)
    msg = from_plain(cls, yaml.safe_load(args.values) if args.values else None)
    node = _node()
    pub = node.create_publisher(cls, args.topic, 10)
    end = time.monotonic() + args.wait
    while pub.get_subscription_count() == 0 and time.monotonic() < end:
        _spin(node, 0.05)  # give subscribers a moment to match
    for k in range(args.count):
        pub.publish(msg)
        if k + 1 < args.count:
            _spin(node, 1.0 / args.rate)
    _spin(node, 0.2)
    print(f"published {args.count} x {args.type} on {args.topic}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="topic.py", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_list = sub.add_parser("list", help="topics with types, publisher counts and rates")
    p_list.add_argument("--window", type=float, default=2.0, help="rate measurement window [s]")
    p_list.add_argument("--discovery", type=float, default=3.5,
                        help="discovery ends when no new topic appeared for this long [s]; Fast DDS "
                             "re-announces participants every 3 s, so 3.5 s sees all of them")
    p_echo = sub.add_parser("echo", help="print messages as YAML")
    p_echo.add_argument("topic")
    p_echo.add_argument("--count", type=int, default=0, help="stop after N messages (0: until --timeout)")
    p_echo.add_argument("--timeout", type=float, default=3600.0,
                        help="give up after this long, also while waiting for the topic to appear [s]")
    p_pub = sub.add_parser("pub", help="publish a message given as YAML")
    p_pub.add_argument("topic")
    p_pub.add_argument("type", help="e.g. geometry_msgs/msg/TwistStamped")
    p_pub.add_argument("values", nargs="?", default="", help="YAML mapping of fields, e.g. \"{data: 1.0}\"")
    p_pub.add_argument("--rate", type=float, default=10.0, help="[Hz] with --count > 1")
    p_pub.add_argument("--count", type=int, default=1)
    p_pub.add_argument("--wait", type=float, default=2.0, help="wait this long for a subscriber first [s]")
    args = parser.parse_args(argv)
    try:
        return {"list": cmd_list, "echo": cmd_echo, "pub": cmd_pub}[args.command](args)
    except (TopicToolError, yaml.YAMLError) as err:
        print(f"topic.py: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
