"""The Sec. 7.3 window wiping in process (no ROS): the pressing force at 1 kHz, and what shapes it.

The planner's phase trajectories (``config/tasks/window.yaml``: approach, contact, execute), the
controller with the node's parameters (``config/controller.yaml``), the default hierarchy switched to
the window's over 0.5 s, and the MuJoCo scene with the wiper in the right hand. Each phase starts when
the previous one's reference has stopped plus a settle time (the planner node waits for the storage
to converge instead). Torques are computed once per 1 ms step and held over it.

The variants change one thing each, to see what the force band owes to it: the base's motion (an
infinite dead band before the admittance), the coupling compensation (5.14), the platform singularity
shaping (Sec. 3.2), and the posture twice as stiff (20 Nm/rad, window.yaml has 10): its null-space
reaction on the base then exceeds the base's dead band and the base creeps toward the pane while the
arm wipes. Table 7.1's claim: within 10 % of the +10 N limit once in contact.

Run: ``python examples/ch7_window_in_process.py`` -> a table (about 1 min per variant).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import yaml
from justin_sim import SimConfig, Simulator
from task_planner import RobotInfo, load_task, plan_phase, relaxed_hierarchy
from wbc_controller.hierarchy_spec import load_hierarchy, spec_from_mapping
from wbc_controller.trajectory import CartesianTrajectory, TrajectoryPoint
from wbc_controller.whole_body import ControllerConfig, WholeBodyController

ROOT = Path(__file__).resolve().parents[1]
ROBOT = ROOT / "config" / "robots" / "justin.yaml"
APPROACH_SETTLE = 1.5  # [s] after the approach's reference stopped
VARIANTS = {  # name -> (ControllerConfig overrides, factor on window.yaml's posture stiffness)
    "as configured": ({}, 1.0),
    "base never moving": ({"base_force_threshold": (1e9, 1e9)}, 1.0),
    "no coupling compensation": ({"coupling_compensation": False}, 1.0),
    "no platform shaping": ({"platform_singularity": False}, 1.0),
    "posture 20 Nm/rad": ({}, 2.0),
}


@dataclass
class Run:
    """The execute phase: time from its start [s], pressing force [N] (the pane's reaction along -x_tool),
    base pose (x [m], y [m], yaw [rad]) per sample."""

    t: np.ndarray
    force: np.ndarray
    base: np.ndarray

    def summary(self) -> dict[str, float]:
        f = self.force
        c = f > 1.0
        band = (f > 9.0) & (f < 11.0)
        return {"in contact [%]": 100 * c.mean(), "within 9-11 N [%]": 100 * band[c].mean(),
                "min [N]": f[c].min(), "max [N]": f[c].max(), "p5 [N]": np.percentile(f[c], 5),
                "p95 [N]": np.percentile(f[c], 95), "base travel [mm]": 1000 * self.base_travel()}

    def base_travel(self) -> float:
        """Largest distance of the base from where the execute phase began [m]."""
        return float(np.linalg.norm(self.base[:, :2] - self.base[0, :2], axis=1).max())


def controller_config(**overrides) -> ControllerConfig:
    """The node's controller parameters (config/controller.yaml), with ``overrides``."""
    p = yaml.safe_load((ROOT / "config" / "controller.yaml").read_text())["wbc_controller"]["ros__parameters"]
    return replace(ControllerConfig.from_parameters(p, lambda path: ROOT / path), **overrides)


def send_plan(ctl: WholeBodyController, plan, t0: float) -> None:
    """A planned phase's trajectories to the controller, starting at ``t0`` [s] (as the planner node
    sends them over /cartesian_trajectory)."""
    for name, tr in plan.trajectories.items():
        ctl.set_trajectory(name, CartesianTrajectory([
            TrajectoryPoint(t0 + float(tk), np.array(p), np.array(q), np.array(v))
            for tk, p, q, v in zip(tr.times, tr.positions, tr.quaternions, tr.velocities)]))


def run(config: ControllerConfig, contact_settle: float = 1.5, execute_time: float | None = None,
        posture_factor: float = 1.0) -> Run:
    """Approach, contact and ``execute_time`` [s] of the execute phase (None: all of it), with the posture's
    stiffness scaled by ``posture_factor`` (the planner's ``relaxed_hierarchy``)."""
    task = load_task(ROOT / "config" / "tasks" / "window.yaml", RobotInfo.from_yaml(ROBOT))
    hierarchy = task.hierarchy if posture_factor == 1.0 else spec_from_mapping(
        relaxed_hierarchy(task.hierarchy_mapping, "posture", posture_factor))
    sim = Simulator(SimConfig(scene="scene"))
    sim.attach_tool("wiper", "right")
    ctl = WholeBodyController(config, load_hierarchy(ROOT / "config" / "hierarchies" / "justin_default.yaml"))
    t, force, base = [], [], []

    def step(n: int, record: bool = False) -> None:
        for _ in range(n):
            s = sim.state(include_tools=False)
            y, y_dot = ctl.generalized(dict(zip(s.joint_names, s.position)), dict(zip(s.joint_names, s.velocity)),
                                       tuple(s.base_pose), tuple(s.base_twist))
            out = ctl.compute(y, y_dot, s.time, 1e-3, report=False)
            sim.set_joint_torques(out.torques)
            sim.set_base_twist(out.base_twist)
            sim.step()
            if record:
                t.append(s.time)
                force.append(-sim.tool_wrench("right").force[0])
                base.append(s.base_pose)

    step(1000)
    ctl.set_hierarchy(hierarchy, sim.state(include_tools=False).time, 0.5)
    step(1000)
    for phase, settle in (("approach", APPROACH_SETTLE), ("contact", contact_settle), ("execute", 0.0)):
        plan = plan_phase(task, phase, {"wiper": sim.tool_pose("right").matrix()})
        send_plan(ctl, plan, sim.state(include_tools=False).time)
        duration = plan.duration if phase != "execute" or execute_time is None else execute_time
        step(round((duration + settle) * 1000), record=phase == "execute")
    return Run(np.array(t) - t[0], np.array(force), np.array(base, dtype=float))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--contact-settle", type=float, nargs="+", default=[0.2, 1.5],
                        help="settle times after the contact phase [s]")
    args = parser.parse_args()
    rows = []
    for name, (overrides, posture) in VARIANTS.items():
        for settle in args.contact_settle:
            r = run(controller_config(**overrides), settle, posture_factor=posture)
            rows.append((name, settle, r.summary()))
            print(f"{name}, contact settle {settle:.1f} s: done", flush=True)
    keys = list(rows[0][2])
    print(f"\n{'variant':28s} {'settle [s]':>10s} " + " ".join(f"{k:>17s}" for k in keys))
    for name, settle, s in rows:
        print(f"{name:28s} {settle:10.1f} " + " ".join(f"{s[k]:17.2f}" for k in keys))


if __name__ == "__main__":
    main()
