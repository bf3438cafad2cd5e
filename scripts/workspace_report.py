#!/usr/bin/env python3
"""Report what the built workspace holds: the stack's packages, the wbc_msgs interfaces, the
toolchain versions, and a live check that a wbc_msgs message crosses DDS between two nodes."""

from __future__ import annotations

import importlib
import importlib.metadata as md
import os
import sys
import time

STACK = ("wbc_msgs", "wbc_controller", "justin_sim", "task_planner")


def packages() -> list[tuple[str, str]]:
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    rows = []
    for name in STACK:
        try:
            rows.append((name, get_package_prefix(name)))
        except PackageNotFoundError:
            rows.append((name, "MISSING (run scripts/setup.sh)"))
    return rows


def interfaces() -> list[str]:
    from ament_index_python.resources import get_resource

    content, _ = get_resource("rosidl_interfaces", "wbc_msgs")
    return sorted(
        line.rsplit(".", 1)[0]
        for line in content.splitlines()
        if line.endswith((".msg", ".srv", ".action")) and "/" in line
    )


def versions() -> list[tuple[str, str]]:
    names = ("ros-jazzy-rclpy", "pin", "coal", "mujoco", "numpy", "mcap", "rosbags", "colcon-core")
    rows = []
    for name in names:
        try:
            rows.append((name, md.version(name)))
        except md.PackageNotFoundError:
            rows.append((name, "system" if name.startswith("ros-") else "not installed"))
    return rows


def dds_check(timeout: float = 10.0) -> str:
    """Publish a StorageFunctions message from one node and receive it on another."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from wbc_msgs.msg import LevelStorage, StorageFunctions

    ctx = Context()
    rclpy.init(context=ctx)
    try:
        talker = rclpy.create_node("wbc_report_talker", context=ctx)
        listener = rclpy.create_node("wbc_report_listener", context=ctx)
        got: list[StorageFunctions] = []
        listener.create_subscription(StorageFunctions, "/wbc_report/check", got.append, 10)
        pub = talker.create_publisher(StorageFunctions, "/wbc_report/check", 10)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(talker)
        executor.add_node(listener)
        sent = StorageFunctions(hierarchy="check", levels=[LevelStorage(name="l1", storage=1.25)])
        start = time.monotonic()
        while not got and time.monotonic() - start < timeout:
            if pub.get_subscription_count():
                pub.publish(sent)
            executor.spin_once(timeout_sec=0.05)
        if not got:
            return f"FAILED: no message within {timeout:.0f} s"
        ok = got[0] == sent
        return f"{'ok' if ok else 'CORRUPTED'} ({(time.monotonic() - start) * 1e3:.0f} ms incl. discovery)"
    finally:
        rclpy.try_shutdown(context=ctx)


def main() -> int:
    print("Whole-body impedance control stack: workspace report\n")
    print(f"{'package':<16} install prefix")
    rows = packages()
    for name, prefix in rows:
        print(f"{name:<16} {prefix}")
    print("\nwbc_msgs interfaces:")
    for name in interfaces():
        print(f"  wbc_msgs/{name}")
    print("\nlibraries:")
    for name, version in versions():
        print(f"  {name:<18} {version}")
    for lib in ("wbc_controller", "justin_sim", "task_planner"):
        importlib.import_module(lib)
    print(f"\nRMW: {os.environ.get('RMW_IMPLEMENTATION', 'default')}, "
          f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}, python {sys.version.split()[0]} "
          f"({os.path.realpath(sys._base_executable)})")  # the interpreter setup.sh made .venv from
    result = dds_check()
    print(f"DDS check (wbc_msgs/StorageFunctions between two nodes): {result}")
    missing = any(prefix.startswith("MISSING") for _, prefix in rows)
    return 1 if missing or not result.startswith("ok") else 0


if __name__ == "__main__":
    sys.exit(main())
