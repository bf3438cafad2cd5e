#!/usr/bin/env python3
"""Benchmark of the recorder: CPU load and drops while recording the stack's topic set at 1 kHz.

    source scripts/env.sh && python benchmarks/bench_recorder.py [--seconds 10]

The simulator node runs in real time (1 kHz /clock, /joint_states, /odom; tool poses and
wrenches at 100 Hz), and this process publishes the controller's topics (/joint_effort_command,
/cmd_vel, /storage_functions, /hierarchy_state) at 1 kHz. The recorder's CPU time comes from
/proc/<pid>/task/*/stat, split into its Python thread and the DDS threads (receive, events);
the message rate in the window from the bag's log times; drops from the recorder's own count
(publisher sequence gaps, message-lost events). The same load then runs against
``dds_receive_floor.py``, a process subscribed to the same topics that records nothing: once never
taking (the middleware's receive path alone), once taking and dropping every message (+ rclpy's
take). Prints one table.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ros_graph import NodeProcess, TestGraph, entry_script, isolate_dds


def cpu_seconds(pid: int) -> tuple[float, float]:
    """CPU time [s] of the process's main (Python) thread and of all its other threads."""
    main = other = 0.0
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            fields = (task / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue  # the thread ended
        t = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        if task.name == str(pid):
            main += t
        else:
            other += t
    return main, other


def messages_between(bag_dir: Path, start_ns: int, end_ns: int) -> int:
    """Messages of the bag under ``bag_dir`` received (log time) between the two times [ns]."""
    from mcap.reader import make_reader

    (path,) = bag_dir.glob("*/*.mcap")
    with open(path, "rb") as fh:
        return sum(1 for _ in make_reader(fh).iter_messages(starting_at=start_ns, ending_before=end_ns))


def _publishers(graph):
    import interface_samples as samples
    from geometry_msgs.msg import TwistStamped
    from sensor_msgs.msg import JointState
    from wbc_msgs.msg import HierarchyState, StorageFunctions

    node = graph.node
    return {
        "/joint_effort_command": (node.create_publisher(JointState, "/joint_effort_command", 100),
                                  JointState(name=[f"j{i}" for i in range(17)], effort=[0.0] * 17)),
        "/cmd_vel": (node.create_publisher(TwistStamped, "/cmd_vel", 100), TwistStamped()),
        "/storage_functions": (node.create_publisher(StorageFunctions, "/storage_functions", 100),
                               samples.storage_functions()),
        "/hierarchy_state": (node.create_publisher(HierarchyState, "/hierarchy_state", 100),
                             samples.hierarchy_state()),
    }


def run_load(graph, pubs, logs: Path, subscriber: NodeProcess, node_name: str, subscribed, seconds: float) -> dict:
    """The simulator in real time plus the controller topics at 1 kHz from this process, with
    ``subscriber`` (a started process, node ``node_name``) listening; ``subscribed()`` says when it
    has every topic. Returns the subscriber's CPU [s] (main thread, other threads), the window's wall
    time [s] and its start and end [ns, wall clock]; both processes are stopped, also on errors."""
    sim = None
    try:
        graph.wait_for_node(node_name, 30.0, subscriber)
        sim = NodeProcess(entry_script("justin_sim", "sim_node"),
                          ["--ros-args", "-p", "mode:=realtime", "-p", "publish_rate:=1000.0"],
                          log_path=logs / "sim.log")
        graph.wait_for_node("/justin_sim", 30.0, sim)
        graph.spin_until(subscribed, 30.0, f"{subscriber.script.name} to subscribe")
        graph.spin_for(1.0)
        c0, t0, w0 = cpu_seconds(subscriber.proc.pid), time.monotonic(), time.time_ns()
        sent, next_t = 0, time.monotonic()
        while time.monotonic() - t0 < seconds:
            for pub, msg in pubs.values():
                pub.publish(msg)
            sent += 1
            next_t += 0.001
            graph.executor.spin_once(timeout_sec=max(0.0, next_t - time.monotonic()))
        wall, w1 = time.monotonic() - t0, time.time_ns()
        cpu_main, cpu_other = (b - a for a, b in zip(c0, cpu_seconds(subscriber.proc.pid)))
        graph.spin_for(1.0)
    finally:
        subscriber.stop()
        if sim is not None:
            sim.stop()
    return {"main": cpu_main, "other": cpu_other, "wall": wall, "sent": sent, "w0": w0, "w1": w1}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=10.0, help="recording window [s]")
    args = parser.parse_args()
    isolate_dds()
    from wbc_controller.recorder_node import DEFAULT_TOPICS

    graph = TestGraph("bench_recorder")
    pubs = _publishers(graph)
    floors = {}
    with tempfile.TemporaryDirectory() as tmp:
        logs = Path(tmp)
        rec = NodeProcess(entry_script("wbc_controller", "recorder"),
                          ["--ros-args", "-p", f"output_dir:={tmp}", "-p", "run:=bench"], log_path=logs / "rec.log")
        run = run_load(graph, pubs, logs, rec, "/recorder",
                       lambda: all(p.get_subscription_count() for p, _ in pubs.values()), args.seconds)
        out = rec.output()
        in_window = messages_between(Path(tmp), run["w0"], run["w1"])
        for mode in ("never", "discard"):
            floor = NodeProcess(Path(__file__).resolve().parent / "dds_receive_floor.py", [mode],
                                log_path=logs / f"floor_{mode}.log")
            floors[mode] = run_load(graph, pubs, logs, floor, "/dds_receive_floor",
                                    lambda f=floor: f.output().count("subscribed /") == len(DEFAULT_TOPICS), args.seconds)
            taken = re.search(r"^taken (\d+)", floor.output(), flags=re.M)
            floors[mode]["taken"] = int(taken.group(1)) if taken else None
    graph.close()
    cpu_main, cpu_dds, wall, sent = run["main"], run["other"], run["wall"], run["sent"]
    rows = re.findall(r"^(/\S+)\s+(\S+)\s+(\d+)\s+(\d+)", out, flags=re.M)
    total = sum(int(r[2]) for r in rows)
    dropped = sum(int(r[3]) for r in rows)
    print(f"\nrecorder, {len(rows)} topics, {args.seconds:.0f} s window ({time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores)")
    print(f"{'metric':<44} {'value':>12}")
    print(f"{'messages recorded (whole run)':<44} {total:>12}")
    print(f"{'messages dropped (gaps or lost events)':<44} {dropped:>12}")
    print(f"{'controller-topic rate published [Hz]':<44} {sent / wall:>12.0f}")
    unaccounted = sum(sent - int(count) - int(drop) for topic, _, count, drop in rows if topic in pubs)
    print(f"{'controller-topic messages lost, uncounted':<44} {unaccounted:>12}")
    print(f"{'messages/s recorded in the window':<44} {in_window / wall:>12.0f}")
    print(f"{'recorder CPU [% of one core]':<44} {100 * (cpu_main + cpu_dds) / wall:>12.1f}")
    print(f"{'  Python thread (take, write, loop)':<44} {100 * cpu_main / wall:>12.1f}")
    print(f"{'  DDS threads (receive, events)':<44} {100 * cpu_dds / wall:>12.1f}")
    print(f"{'recorder CPU per message [us]':<44} {1e6 * (cpu_main + cpu_dds) / max(in_window, 1):>12.1f}")
    print("same load, a process that records nothing (dds_receive_floor.py):")
    never, discard = floors["never"], floors["discard"]
    print(f"{'  never taken: CPU [% of one core]':<44} {100 * (never['main'] + never['other']) / never['wall']:>12.1f}")
    print(f"{'  taken and dropped: CPU [% of one core]':<44} {100 * (discard['main'] + discard['other']) / discard['wall']:>12.1f}")
    print(f"{'  taken and dropped: messages (whole run)':<44} {discard['taken'] or 0:>12}")
    print(f"  {'topic':<32} {'type':<36} {'recorded':>8} {'dropped':>7} {'published':>9}")
    for topic, msgtype, count, drop in rows:
        print(f"  {topic:<32} {msgtype:<36} {count:>8} {drop:>7} {sent if topic in pubs else '':>9}")


if __name__ == "__main__":
    main()
