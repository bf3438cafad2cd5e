#!/usr/bin/env python3
"""Benchmark of the whole-body controller: one cycle by component (library, no ROS; also the same
states replayed back to back and with a sleep between cycles), and the closed loop of the simulator
and controller nodes as two processes in lockstep (rate, latency, and the cycle time the node itself
reports in /diagnostics, with config/controller.yaml); then the simulator in real time at 0.25x:
the latency of the lean and of the reporting cycles (every 10th, storages and task reports).

    source scripts/env.sh && python benchmarks/bench_controller.py [--cycles 500] [--seconds 5]

Prints one table.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))


def _stats(us: list[float]) -> str:
    a = np.array(us)
    return f"{np.percentile(a, 50):>10.0f} {np.percentile(a, 99):>10.0f}"


def _controller(hierarchy: str, formulation: str):
    from wbc_controller.hierarchy_spec import load_hierarchy
    from wbc_controller.whole_body import ControllerConfig, WholeBodyController

    return WholeBodyController(ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml",
                                                formulation=formulation), load_hierarchy(ROOT / hierarchy))


def _step_target(ctl) -> None:
    """The step response's target: the right TCP 0.1 m forward."""
    import pinocchio as pin

    task = ctl.cartesian_tasks()["right_tcp"]
    task.set_target(pin.SE3(task.target.rotation, task.target.translation + np.array([0.1, 0.0, 0.0])))


def library_cycle(hierarchy: str, formulation: str, cycles: int) -> list[tuple[str, list[float]]]:
    """Time the parts of WholeBodyController.compute on states of a simulated step response."""
    from justin_sim import SimConfig, Simulator

    ctl = _controller(hierarchy, formulation)
    sim = Simulator(SimConfig(scene="empty"))
    parts: dict[str, list[float]] = {"robot state (M, g, M^-1, kinematics)": [], "tasks + hierarchy": [],
                                     "admittance + limits": [], "whole cycle": [],
                                     "whole cycle with storages and reports (every 10th)": [],
                                     "reporting cycle up to its command (as the node sends it)": [],
                                     "reporting cycle, its report after the command": []}
    states = []
    for k in range(cycles + 50):
        if k == 50:
            _step_target(ctl)
        s = sim.state(include_tools=False)
        y, y_dot = ctl.generalized(dict(zip(s.joint_names, s.position)), dict(zip(s.joint_names, s.velocity)),
                                   tuple(s.base_pose), tuple(s.base_twist))
        states.append((y, y_dot, s.time))
        t0 = time.perf_counter()
        state = ctl.robot.state(y, y_dot)
        t1 = time.perf_counter()
        # (C is computed on first read, by the admittance: it counts in "admittance + limits")
        if formulation == "projector_stack":  # stateless: safe to evaluate twice (multi_level keeps J history)
            ctl._evaluate(ctl._active, state, 0.001)
        t2 = time.perf_counter()
        report = k % 10 == 0  # as the node: storages, task reports, TCP poses only when it publishes
        out = ctl.command(y, y_dot, s.time, 0.001, report=report)
        t_cmd = time.perf_counter()
        if report:  # = compute(report=True), in the node's two steps: the report once the command is out
            ctl.cycle_report()
        t3 = time.perf_counter()
        sim.set_joint_torques(out.torques)
        sim.set_base_twist(out.base_twist)
        sim.step()
        if k >= 50:
            whole = (t3 - t2) * 1e6
            if report:
                parts["whole cycle with storages and reports (every 10th)"].append(whole)
                parts["reporting cycle up to its command (as the node sends it)"].append((t_cmd - t2) * 1e6)
                parts["reporting cycle, its report after the command"].append((t3 - t_cmd) * 1e6)
                continue
            parts["robot state (M, g, M^-1, kinematics)"].append((t1 - t0) * 1e6)
            if formulation == "projector_stack":
                parts["tasks + hierarchy"].append((t2 - t1) * 1e6)
                parts["admittance + limits"].append(max(0.0, whole - (t2 - t0) * 1e6))
            parts["whole cycle"].append(whole)
    rows = [(name, us) for name, us in parts.items() if us]
    if formulation == "projector_stack":
        for gap in (0.0, 0.003):
            rows.append((f"whole cycle, same states replayed, {gap * 1e3:.0f} ms sleep between cycles",
                         _replay(_controller(hierarchy, formulation), states, gap)))
    return rows


def _replay(ctl, states, gap: float) -> list[float]:
    """compute() on recorded states, nothing else run in between but a sleep of ``gap`` [s]: on this
    VM a cycle after a 3 ms gap cost 1.4-2.7x one that follows the previous at once (2026-12-21)."""
    us = []
    for k, (y, y_dot, t) in enumerate(states):
        if k == 50:
            _step_target(ctl)
        t0 = time.perf_counter()
        ctl.compute(y, y_dot, t, 0.001, report=False)
        t1 = time.perf_counter()
        if k >= 50:
            us.append((t1 - t0) * 1e6)
        if gap:
            time.sleep(gap)
    return us


def _stamp(msg) -> float:
    """A message's header stamp [s]: the key that pairs a command with the state it answers."""
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


@contextlib.contextmanager
def _sim_and_controller(graph, *sim_parameters: str):
    """The controller node (config/controller.yaml) and the sim node (empty scene, ``sim_parameters``
    as ``name:=value``) as processes, up on ``graph``; both stopped on leaving."""
    from ros_graph import NodeProcess, entry_script

    with tempfile.TemporaryDirectory() as tmp:
        ctl = NodeProcess(entry_script("wbc_controller", "controller_node"),
                          ["--ros-args", "--params-file", str(ROOT / "config" / "controller.yaml")],
                          log_path=Path(tmp) / "ctl.log")
        sim_args = ["--ros-args", "-p", "scene:=empty"]
        for p in sim_parameters:
            sim_args += ["-p", p]
        sim = NodeProcess(entry_script("justin_sim", "sim_node"), sim_args, log_path=Path(tmp) / "sim.log")
        try:
            graph.wait_for_node("/wbc_controller", 40.0, ctl)
            graph.wait_for_node("/justin_sim", 40.0, sim)
            yield
        finally:
            sim.stop()
            ctl.stop()


def closed_loop(seconds: float) -> dict[str, float]:
    """Sim (lockstep) + controller as two processes: steps per second, state-to-command latency,
    and the controller's cycle as the node measures it (its /diagnostics, last 1000 cycles).

    The rate is measured first with nothing else subscribed to the loop's topics: from the sim
    time the simulator reports in its /diagnostics (4 Hz) against the wall time of their arrival.
    An observer of /joint_states and /joint_effort_command (needed for the latency) costs the loop
    ~10-15 % of its steps: every message it receives is one more UDP send for the node that
    publishes it. The second window measures the latency with the observer, and its rate too."""
    from diagnostic_msgs.msg import DiagnosticArray
    from justin_sim import SimConfig
    from ros_graph import TestGraph, isolate_dds  # rclpy: only for this part
    from sensor_msgs.msg import JointState

    isolate_dds()
    graph = TestGraph("bench_controller")
    state_t: dict[float, float] = {}
    latency: list[float] = []
    diag: dict[str, str] = {}
    sim_times: list[tuple[float, float]] = []  # (wall [s] of arrival, sim_time [s]) of the sim's diagnostics

    def on_state(msg):
        state_t.setdefault(_stamp(msg), time.monotonic())

    def on_cmd(msg):
        t = _stamp(msg)
        if t in state_t:
            latency.append((time.monotonic() - state_t[t]) * 1e3)

    def on_diag(msg):
        for st in msg.status:
            if st.name == "wbc_controller":
                diag.update({kv.key: kv.value for kv in st.values})
            elif st.name == "justin_sim":
                sim_time = next((float(kv.value) for kv in st.values if kv.key == "sim_time"), None)
                if sim_time is not None:
                    sim_times.append((time.monotonic(), sim_time))

    dt = SimConfig().timestep  # the simulator node's default step [s]

    def steps_per_second(window: float) -> float:
        """Simulated steps per wall second over ``window`` [s], from the sim's diagnostics."""
        k0 = len(sim_times)
        graph.spin_until(lambda: len(sim_times) > k0, 5.0, "the simulator's diagnostics")
        (w0, s0), k1 = sim_times[-1], len(sim_times)
        graph.spin_for(window)
        graph.spin_until(lambda: len(sim_times) > k1, 5.0, "the simulator's diagnostics")
        w1, s1 = sim_times[-1]
        return (s1 - s0) / dt / (w1 - w0)

    graph.node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    with _sim_and_controller(graph, "mode:=lockstep"):
        graph.spin_until(lambda: len(sim_times) > 1 and sim_times[-1][1] > 0.2, 60.0, "the loop to run")
        rate = steps_per_second(seconds)
        graph.node.create_subscription(JointState, "/joint_states", on_state, 100)
        graph.node.create_subscription(JointState, "/joint_effort_command", on_cmd, 100)
        graph.spin_until(lambda: len(latency) > 100, 60.0, "the observer to receive the loop")
        n_lat = len(latency)
        rate_observed = steps_per_second(seconds)
        diag.clear()
        graph.spin_until(lambda: "cycle_time_p99_ms" in diag, 5.0, "the controller's diagnostics")
    graph.close()
    lat = np.array(latency[n_lat:])
    return {"rate": rate, "rate_observed": rate_observed, "p50": float(np.percentile(lat, 50)),
            "p99": float(np.percentile(lat, 99)), "cycle_p50": 1e3 * float(diag["cycle_time_median_ms"]),
            "cycle_p99": 1e3 * float(diag["cycle_time_p99_ms"])}


def real_time_latency(seconds: float, real_time_factor: float = 0.25) -> dict[str, tuple[float, float]]:
    """Sim in real time (paced at ``real_time_factor``: a state every 1 ms / factor of wall time, so
    that the controller answers every one) + controller: the state-to-command latency of the lean
    cycles and of the reporting ones (their stamps come back on /hierarchy_state), (median, p99) [ms].
    Unlike lockstep, the simulator does not wait: what a reporting cycle costs before its command is
    what its command is late by."""
    from ros_graph import TestGraph, isolate_dds
    from sensor_msgs.msg import JointState
    from wbc_msgs.msg import HierarchyState

    isolate_dds()
    graph = TestGraph("bench_controller_rt")
    state_t: dict[float, float] = {}
    latency: list[tuple[float, float]] = []  # (stamp, ms)
    reporting: set[float] = set()

    def on_cmd(msg):
        t = _stamp(msg)
        if t in state_t:
            latency.append((t, (time.monotonic() - state_t[t]) * 1e3))

    with _sim_and_controller(graph, "mode:=realtime", f"real_time_factor:={real_time_factor}"):
        graph.node.create_subscription(JointState, "/joint_states",
                                       lambda m: state_t.setdefault(_stamp(m), time.monotonic()), 100)
        graph.node.create_subscription(JointState, "/joint_effort_command", on_cmd, 100)
        graph.node.create_subscription(HierarchyState, "/hierarchy_state", lambda m: reporting.add(_stamp(m)), 100)
        graph.spin_until(lambda: len(latency) > 200, 60.0, "the observer to receive the loop")
        n0 = len(latency)
        graph.spin_for(seconds)
    graph.close()
    measured = latency[n0:]
    out = {}
    for name, sel in (("lean", [ms for t, ms in measured if t not in reporting]),
                      ("reporting", [ms for t, ms in measured if t in reporting])):
        out[name] = (float(np.percentile(sel, 50)), float(np.percentile(sel, 99)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--cycles", type=int, default=500)
    parser.add_argument("--seconds", type=float, default=5.0)
    args = parser.parse_args()
    rows = [
        ("Fig. 6.3 hierarchy, projector_stack", "config/hierarchies/justin_default.yaml", "projector_stack"),
        ("3-level hierarchy, multi_level", "config/hierarchies/justin_multi_level.yaml", "multi_level"),
    ]
    print(f"\nwhole-body controller, one cycle [us] ({time.strftime('%Y-%m-%d')}, 2 cores)")
    print(f"{'configuration / component':<75} {'median':>10} {'p99':>10}")
    for title, hierarchy, formulation in rows:
        for name, us in library_cycle(hierarchy, formulation, args.cycles):
            print(f"{title + ': ' + name:<75} {_stats(us)}")
    loop = closed_loop(args.seconds)
    print(f"{'closed loop, sim + controller nodes in lockstep: steps/s':<75} {loop['rate']:>10.0f}")
    print(f"{'the same, observed (state and commands subscribed, for the latency): steps/s':<75} "
          f"{loop['rate_observed']:>10.0f}")
    print(f"{'state-to-command latency [ms] (median, p99)':<75} {loop['p50']:>10.2f} {loop['p99']:>10.2f}")
    print(f"{'Fig. 6.3 cycle in the node, lockstep, last 1000 cycles [us] (median, p99)':<75} "
          f"{loop['cycle_p50']:>10.0f} {loop['cycle_p99']:>10.0f}")
    rt = real_time_latency(args.seconds)
    for name, (p50, p99) in rt.items():
        label = f"real-time sim at 0.25x, latency of the {name} cycles [ms] (median, p99)"
        print(f"{label:<75} {p50:>10.2f} {p99:>10.2f}")


if __name__ == "__main__":
    main()
