"""Per-task evaluation time and the whole Chapter 3 task set on the Justin model.

Run:  source scripts/env.sh && python benchmarks/bench_tasks.py [--cycles 2000]

One "cycle" = RobotState (M, C, g, M^-1, Jacobians: computed once) + every task's evaluate(), along
a slow 1 kHz trajectory about the pose.  Self-collision covers every active pair of the collision
model (all pairs minus excluded pairs; the temporal broad phase skips only pairs provably > d0);
the mean number of pairs inside d0 and of narrow-phase distance calls per cycle is printed too.
Per-component times are taken with perf_counter around each call; min and median over many
cycles are the numbers to compare (the machine is shared: medians follow the load).
Target: whole set < 0.3 ms median (thesis: 0.3-0.4 ms for its 302-pair self-collision alone).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "ros_ws" / "src" / "wbc_controller"))

from wbc_controller.model import RobotModel  # noqa: E402
from wbc_controller.tasks import (  # noqa: E402
    CartesianImpedance,
    EndStops,
    JointImpedance,
    Manipulability,
    PlatformSingularityAvoidance,
    SelfCollisionAvoidance,
    TorsoWorkspace,
)


def build(robot: RobotModel):
    left = CartesianImpedance(robot, "left_tcp", (400, 400, 800), (30, 30, 60), 0.7, force_limits=20.0)
    inf = math.inf
    right = CartesianImpedance(  # window wiper of Table 7.1: x in [-inf, 10] N
        robot, "right_tcp", (100, 500, 1000), (500, 10, 10), 0.7, force_limits=[[-inf, 10], [-inf, inf], [-inf, inf]]
    )
    tasks = {
        "cartesian_left": left,
        "cartesian_right": right,
        "joint_impedance": JointImpedance(robot, "upper_body", 20.0, 0.7),
        "end_stops": EndStops(robot, None, 100.0, 0.15, 0.7),
        "manipulability_left": Manipulability(robot, "left_tcp", "left_arm", 0.05, 100.0),
        "manipulability_right": Manipulability(robot, "right_tcp", "right_arm", 0.05, 100.0),
        "self_collision": SelfCollisionAvoidance(robot, 0.15, 25.0, 1.0),
        "torso_workspace": TorsoWorkspace(robot, 0.1, 50.0, 0.3, 470.0, math.pi / 2),
    }
    return tasks


def configuration(robot: RobotModel, close: bool) -> np.ndarray:
    y = robot.neutral()
    y[robot.joint_index("torso_2")] = 0.3
    y[robot.joint_index("torso_3")] = 0.6
    if close:  # hands in front of the chest, several pairs inside d0
        for side, s in (("left", 1.0), ("right", -1.0)):
            y[robot.joint_index(f"{side}_arm_2")] = 0.9 * s
            y[robot.joint_index(f"{side}_arm_4")] = 1.6 * s
            y[robot.joint_index(f"{side}_arm_1")] = 0.6 * s
    return y


def set_targets(tasks: dict, robot: RobotModel, y: np.ndarray) -> None:
    """The Cartesian tasks' targets: 0.1 rad about x and (2, 1, 0) cm off their poses at y."""
    st = robot.state(y)
    for t in tasks.values():
        if isinstance(t, CartesianImpedance):
            t.set_target(pin.SE3(st.frame_pose(t.frame_id)) * pin.SE3(pin.exp3(np.array([0.1, 0, 0])), np.array([0.02, 0.01, 0.0])))


def motion_phase(robot: RobotModel) -> np.ndarray:
    return np.random.default_rng(0).uniform(0, 2 * np.pi, robot.nv)


def slow_motion(y: np.ndarray, phase: np.ndarray, c: int) -> tuple[np.ndarray, np.ndarray]:
    """(y, y_dot) of cycle c: 0.05 rad amplitude at 0.5 Hz about y, as sampled at 1 kHz."""
    w = 2 * np.pi * 0.5
    return y + 0.05 * np.sin(w * c * 1e-3 + phase), 0.05 * w * np.cos(w * c * 1e-3 + phase)


def run(robot: RobotModel, y: np.ndarray, cycles: int) -> tuple[dict[str, np.ndarray], dict[str, int]]:
    tasks = build(robot)
    set_targets(tasks, robot, y)
    sap = PlatformSingularityAvoidance.from_robot(robot, d0=0.2, f_max=2.0)
    inf = math.inf
    ff = CartesianImpedance(  # the right task on a moving target with the tracking feed-forward (Sec. 2.2.1)
        robot, "right_tcp", (100, 500, 1000), (500, 10, 10), 0.7, force_limits=[[-inf, 10], [-inf, inf], [-inf, inf]],
        feedforward=True)
    ff.set_target(tasks["cartesian_right"].target, [0.0, 0.2, 0.0, 0.0, 0.0, 0.1], [0.0, 0.4, 0.0, 0.0, 0.0, 0.0])
    extra = "cartesian_right + feedforward (not in the set)"
    times: dict[str, list[float]] = {k: [] for k in ["state", *tasks, "platform_singularity", "whole_set", extra]}
    dims: dict[str, int] = {}
    pairs: list[tuple[int, int]] = []  # per cycle: pairs inside d0, pairs the narrow phase evaluated
    phase = motion_phase(robot)
    for c in range(cycles + 50):
        yc, yd = slow_motion(y, phase, c)
        t0 = time.perf_counter()
        st = robot.state(yc, yd)
        t1 = time.perf_counter()
        rec = {"state": t1 - t0}
        tau = np.zeros(robot.nv)
        evs = []
        for name, task in tasks.items():
            a = time.perf_counter()
            ev = task.evaluate(st)
            rec[name] = time.perf_counter() - a
            tau += ev.tau
            evs.append(ev)
        a = time.perf_counter()
        sap.compute(0.2, 0.1, 0.5)
        rec["platform_singularity"] = time.perf_counter() - a
        rec["whole_set"] = time.perf_counter() - t0
        a = time.perf_counter()
        ff.evaluate(st)
        rec[extra] = time.perf_counter() - a
        for name, ev in zip(tasks, evs):  # bookkeeping outside the timed cycle
            dims[name] = ev.dim
        if c >= 50:
            for k, v in rec.items():
                times[k].append(v)
            cd = st.collision_distances(tasks["self_collision"].d0)
            pairs.append((cd.distance.size, cd.n_checked))
    dims["_pairs"] = np.mean(pairs, axis=0)
    return {k: np.array(v) * 1e6 for k, v in times.items()}, dims


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--robot", default=str(ROOT / "config" / "robots" / "justin.yaml"))
    args = ap.parse_args()
    robot = RobotModel.from_yaml(args.robot)
    print(
        f"robot {robot.config.name}: n = {robot.nv}, {robot.geom_model.ngeoms} volumes, "
        f"{len(robot.geom_model.collisionPairs)} collision pairs, {args.cycles} cycles"
    )
    for label, close in (("neutral pose", False), ("hands close together", True)):
        t, dims = run(robot, configuration(robot, close), args.cycles)
        print(f"\n{label}")
        print(f"{'component':<48}{'rows':>6}{'min [us]':>10}{'median [us]':>14}{'p90 [us]':>12}{'p99 [us]':>12}")
        for k, v in t.items():
            rows = str(dims.get(k, "")) if k in dims else ""
            print(f"{k:<48}{rows:>6}{np.min(v):>10.1f}{np.median(v):>14.1f}{np.percentile(v, 90):>12.1f}{np.percentile(v, 99):>12.1f}")
        inside, checked = dims["_pairs"]
        print(f"self-collision: {inside:.1f} pairs inside d0, {checked:.1f} narrow-phase distance calls per cycle (mean)")
        whole = np.median(t["whole_set"])
        print(f"whole Chapter 3 set: median {whole / 1000:.3f} ms ({'meets' if whole < 300 else 'misses'} the 0.3 ms target)")


if __name__ == "__main__":
    main()
