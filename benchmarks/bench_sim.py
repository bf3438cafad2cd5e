"""Real-time factor of the Justin simulator at 1 kHz (full household scene).

Rows:
- physics alone: ``mujoco.mj_step`` on the scene model;
- Simulator.step: physics + base velocity loop + ICR steering + contact wrenches;
- step + state: the above plus ``Simulator.state()`` every step (what a 1 kHz node publishes).

Usage: ``python benchmarks/bench_sim.py [--seconds 2.0] [--scene scene]``
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np
from justin_sim import SimConfig, Simulator, scene_xml


def rtf(sim_seconds: float, wall: float) -> float:
    return sim_seconds / wall if wall > 0 else float("inf")


def bench_physics(scene: str, steps: int) -> float:
    m = mujoco.MjModel.from_xml_path(str(scene_xml(scene)))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return time.perf_counter() - t0


def bench_simulator(scene: str, steps: int, with_state: bool) -> float:
    sim = Simulator(SimConfig(scene=scene))
    tau = np.zeros(17)
    t0 = time.perf_counter()
    for k in range(steps):
        if k % 10 == 0:
            sim.set_base_twist((0.1, 0.0, 0.1))
        sim.set_joint_torques(tau if k % 2 else sim.safe_torques())
        sim.step()
        if with_state:
            sim.state()
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seconds", type=float, default=2.0, help="simulated seconds per row [s]"
    )
    parser.add_argument("--scene", default="scene")
    args = parser.parse_args()
    dt = 0.001
    steps = round(args.seconds / dt)
    rows = [
        ("physics alone (mj_step)", bench_physics(args.scene, steps)),
        (
            "Simulator.step (commands + steering + wrenches)",
            bench_simulator(args.scene, steps, False),
        ),
        (
            "Simulator.step + state() every step",
            bench_simulator(args.scene, steps, True),
        ),
    ]
    print(f"scene={args.scene!r}, timestep={dt * 1e3:.1f} ms, {steps} steps per row")
    print(f"{'what':<50} {'us/step':>10} {'RTF':>8}")
    for name, wall in rows:
        print(
            f"{name:<50} {wall / steps * 1e6:>10.1f} {rtf(args.seconds, wall):>7.1f}x"
        )
    physics_rtf = rtf(args.seconds, rows[0][1])
    print(
        f"target: physics RTF >= 5x -> {'met' if physics_rtf >= 5 else 'NOT met'} ({physics_rtf:.1f}x)"
    )


if __name__ == "__main__":
    main()
