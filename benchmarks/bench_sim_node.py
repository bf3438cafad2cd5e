#!/usr/bin/env python3
"""Benchmark of the justin_sim node over DDS: real-time factor while publishing state at 1 kHz
(sim time), and the lockstep rate with a responder in another process.

    source scripts/env.sh && python benchmarks/bench_sim_node.py [--seconds 5]

Prints one table. Each row starts the node from its entry script as a separate process.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ros_graph import NodeProcess, TestGraph, entry_script, isolate_dds


def stamp_s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def run_free(graph: TestGraph, logdir: Path, seconds: float, rtf: float) -> dict:
    """Realtime mode at a target real-time factor (0 = as fast as possible), publishing every step."""
    from sensor_msgs.msg import JointState

    got: list[float] = []
    sub = graph.node.create_subscription(JointState, "/joint_states", lambda m: got.append(stamp_s(m.header.stamp)), 100)
    args = ["--ros-args", "-p", "mode:=realtime", "-p", "publish_rate:=1000.0", "-p", f"real_time_factor:={rtf}"]
    with NodeProcess(entry_script("justin_sim", "sim_node"), args, log_path=logdir / f"free_{rtf}.log") as proc:
        graph.wait_for_node("/justin_sim", timeout=30.0, process=proc)
        graph.spin_until(lambda: len(got) > 10, 20.0, "state")
        n0, t0, w0 = len(got), got[-1], time.monotonic()
        graph.spin_for(seconds)
        n1, t1, w1 = len(got), got[-1], time.monotonic()
    graph.node.destroy_subscription(sub)
    wall = w1 - w0
    return {"rtf": (t1 - t0) / wall, "rate": (n1 - n0) / wall, "loss": 1 - (n1 - n0) / max(1, round((t1 - t0) * 1000))}


def run_lockstep(graph: TestGraph, logdir: Path, seconds: float) -> dict:
    """Lockstep with a responder that answers each state with a (zero) effort command."""
    from sensor_msgs.msg import JointState

    pub = graph.node.create_publisher(JointState, "/joint_effort_command", 10)
    got: list[float] = []

    def answer(msg) -> None:
        got.append(stamp_s(msg.header.stamp))
        cmd = JointState(name=["left_arm_1"], effort=[0.0])
        cmd.header.stamp = msg.header.stamp
        pub.publish(cmd)

    sub = graph.node.create_subscription(JointState, "/joint_states", answer, 10)
    args = ["--ros-args", "-p", "mode:=lockstep", "-p", "aux_decimation:=1000"]
    with NodeProcess(entry_script("justin_sim", "sim_node"), args, log_path=logdir / "lockstep.log") as proc:
        graph.wait_for_node("/justin_sim", timeout=30.0, process=proc)
        graph.spin_until(lambda: len(got) > 10, 20.0, "state")
        n0, t0, w0 = len(got), got[-1], time.monotonic()
        graph.spin_for(seconds)
        n1, t1, w1 = len(got), got[-1], time.monotonic()
    graph.node.destroy_subscription(sub)
    graph.node.destroy_publisher(pub)
    wall = w1 - w0
    return {"rtf": (t1 - t0) / wall, "rate": (n1 - n0) / wall, "loss": 0.0}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=5.0, help="measurement window per row [s]")
    args = parser.parse_args()
    isolate_dds()
    graph = TestGraph("bench_sim_node")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        logdir = Path(tmp)
        rows.append(("realtime, unpaced, state every step", run_free(graph, logdir, args.seconds, 0.0)))
        rows.append(("realtime, paced at 1.0x, state every step", run_free(graph, logdir, args.seconds, 1.0)))
        rows.append(("lockstep with a responder process", run_lockstep(graph, logdir, args.seconds)))
    graph.close()
    print(f"\njustin_sim node, full scene, 1 kHz physics ({args.seconds:.0f} s per row)")
    print(f"{'configuration':<44} {'real-time factor':>16} {'states/s received':>18} {'lost':>6}")
    for name, r in rows:
        print(f"{name:<44} {r['rtf']:>15.2f}x {r['rate']:>18.0f} {r['loss'] * 100:>5.1f}%")


if __name__ == "__main__":
    main()
