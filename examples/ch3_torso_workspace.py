"""Reproduce the torso workspace experiment (Sec. 3.3.5, Fig. 3.17) in the simulator.

The upper body is in gravity compensation; a scripted "human" pushes the torso center point around
the X-Z plane, well beyond the admissible workspace.  The torso workspace task (3.53) repels the
torso from the kinematic (Table A.1) and dynamic ((3.48), Table A.2) boundaries with the thesis'
parameters: xi = 0.3, F_t,load = 470 N at alpha = 90 deg, torque limits +-140 Nm, maximum potential
stiffness 1000 N/m (F_max = k_max d0 / 2 = 50 N for the cubic field (3.8)), d0 = 0.1 m.

Choices (the thesis leaves them open):
* the human: a hand moving along ``HUMAN_PATH`` (X-Z points of the torso plane, cosine-blended,
  ``SEGMENT`` s per leg) pulls the torso center point with a spring-damper (K_H, D_H), saturated at
  F_H_MAX = 40 N (a push the 50 N field can stop; a person pushing harder would win).  The force
  acts exactly at the torso center point (``torso_center`` site; applied to the chest body with the
  moment that shifts it there), so it loads only q_t2, q_t3 and not the passive joint.
* torso_1 and both arms are held by gravity compensation + joint PD (the experiment moves the torso
  in the X-Z plane); torso_2 and torso_3 get gravity compensation + the task torque only.
* the thesis' "additional singularity avoidance" of the outstretched torso is the kinematic arc 5
  (q_t3 >= 0) here, repelled like every other boundary.
* with this robot's l_t3 = 0.28 m the torque of joint 3 never reaches 140 Nm under the specified load
  (F_load l_t3 = 132 Nm): Table A.2's circles do not exist, the dynamic boundaries are the two
  torque-2 lines x = -+tau_2,lim / F_load = -+0.298 m.
* "admissible": every boundary's signed distance (``TorsoWorkspace.boundary_distances``) >= 0.

Run: ``python examples/ch3_torso_workspace.py`` -> examples/output/fig3_17_torso_workspace.png and a
summary table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from ch3_common import DT, OUT, SimIndex, hold_torques, robot_model, setup_matplotlib, sim_y
from justin_sim import SimConfig, Simulator
from wbc_controller.tasks import TorsoWorkspace, repulsive_potential

DEG = math.pi / 180.0
XI, F_LOAD, ALPHA, TAU_LIM, K_MAX, D0 = 0.3, 470.0, 90 * DEG, 140.0, 1000.0, 0.1  # Sec. 3.3.5
F_MAX = K_MAX * D0 / 2.0  # k(d) = 2 F_max (d0 - d) / d0^2 is largest (k_max) at d = 0
K_H, D_H, F_H_MAX = 400.0, 40.0, 40.0  # the human's hand [N/m], [Ns/m], [N]
SEGMENT = 5.0  # [s] per leg of the human path
#: torso-plane X-Z points [m] the human's hand moves through (start: the home pose's center point)
HUMAN_PATH = (
    (0.214, 0.505),
    (0.45, 0.40),  # forward: beyond the torque-2 line x = 0.298 m
    (0.10, 0.65),  # up: beyond the reach l_t2 + l_t3 = 0.56 m (outstretched)
    (-0.35, 0.45),  # backward: beyond x = -0.298 m
    (-0.05, 0.22),  # down: deep crouch (q_t3 -> 135 deg)
    (0.40, 0.20),  # forward-down
    (0.214, 0.505),
)


def human_target(t: float) -> np.ndarray:
    """Hand position [m] (torso plane X, Z) at ``t`` [s]: cosine blend between the path points."""
    k = min(int(t // SEGMENT), len(HUMAN_PATH) - 2)
    u = min(max((t - k * SEGMENT) / SEGMENT, 0.0), 1.0)
    s = 0.5 - 0.5 * math.cos(math.pi * u)
    a, b = np.array(HUMAN_PATH[k]), np.array(HUMAN_PATH[k + 1])
    return a + s * (b - a)


@dataclass
class Run:
    t: np.ndarray
    p: np.ndarray  # (N, 2) torso center point (X, Z) in the torso plane [m]
    target: np.ndarray  # (N, 2) the human's hand [m]
    f_human: np.ndarray  # (N, 2) human force [N]
    d_min: np.ndarray  # (N,) smallest signed boundary distance [m] (>= 0: admissible)
    n_active: np.ndarray  # (N,) boundaries inside d0
    f_rep: np.ndarray  # (N,) sum of the repulsive forces of the active boundaries [N]
    f_damp: np.ndarray  # (N,) sum of their damping forces [N]
    tau: np.ndarray  # (N, 2) commanded motor torques of torso_2, torso_3 [Nm]
    nearest: list  # (N,) name of the nearest boundary

    def metrics(self) -> dict:
        return {
            "min_boundary_distance": float(self.d_min.min()),
            "max_abs_tau2": float(np.abs(self.tau[:, 0]).max()),
            "max_abs_tau3": float(np.abs(self.tau[:, 1]).max()),
            "tau_excess": float(max(np.abs(self.tau).max() - TAU_LIM, 0.0)),
            "max_f_rep": float(self.f_rep.max()),
            "max_f_human": float(np.hypot(*self.f_human.T).max()),
            "active_time": float((self.n_active > 0).sum() * DT),
            "boundaries_touched": sorted({n for n, d in zip(self.nearest, self.d_min) if d < D0}),
        }


def make_task(robot) -> TorsoWorkspace:
    return TorsoWorkspace(robot, d0=D0, f_max=F_MAX, damping_ratio=XI, load_force=F_LOAD, load_angle=ALPHA,
                          tau2_limits=(-TAU_LIM, TAU_LIM), tau3_limits=(-TAU_LIM, TAU_LIM))


def run(T: float | None = None, t0: float = 0.0) -> Run:
    """The experiment over [t0, t0 + T] of the human's script (T None: the whole path)."""
    T = SEGMENT * (len(HUMAN_PATH) - 1) - t0 if T is None else T
    sim = Simulator(SimConfig(scene="robot"))
    robot = robot_model()
    task = make_task(robot)
    index = SimIndex(sim.state(include_tools=False))
    i2, i3 = task.i2, task.i3
    held = np.setdiff1d(np.arange(3, robot.nv), [i2, i3])
    y_hold = sim_y(sim.state(include_tools=False), index)[0]
    M0 = robot.state(y_hold).M
    kp = np.full(held.size, 600.0)
    kd = 2.0 * 0.7 * np.sqrt(kp * np.diag(M0)[held])
    chest = sim.model.body("chest").id
    site = sim.model.site("torso_center").id
    rec = {k: [] for k in ("t", "p", "h", "f", "d", "n", "fr", "fd", "tau", "near")}
    for k in range(round(T / DT)):
        t = t0 + k * DT
        s = sim.state(include_tools=False)
        y, y_dot = sim_y(s, index)
        st = robot.state(y, y_dot)
        ev = task.evaluate(st)
        tau = st.g + ev.tau
        tau[held] = hold_torques(st.g[held], y[held], y_dot[held], y_hold[held], kp, kd)
        sim.set_joint_torques(tau[3:])
        q2, q3 = y[i2], y[i3]
        p, Jt = task.center_point(q2, q3)
        p_dot = Jt @ y_dot[[i2, i3]]
        h = human_target(t)
        f = K_H * (h - p) - D_H * p_dot
        nf = np.linalg.norm(f)
        if nf > F_H_MAX:
            f *= F_H_MAX / nf
        # torso plane (X, Z) = world (x, z) for torso_1 = 0 and the base at rest; apply at the center point
        f3 = np.array([f[0], 0.0, f[1]])
        lever = sim.data.site_xpos[site] - sim.data.xipos[chest]
        sim.apply_external_wrench("chest", f3, np.cross(lever, f3))
        sim.step()
        dists = task.boundary_distances(q2, q3)
        name, dmin, _ = min(dists, key=lambda r: r[1])
        _, F_rep, _ = repulsive_potential(np.asarray(ev.x), D0, F_MAX)
        for key, val in zip(rec, (t, p, h, f, dmin, ev.dim, F_rep.sum(), (ev.F - F_rep).sum(), tau[[i2, i3]], name)):
            rec[key].append(val)
    a = {k: np.array(v) for k, v in rec.items() if k != "near"}
    return Run(a["t"], a["p"], a["h"], a["f"], a["d"], a["n"], a["fr"], a["fd"], a["tau"], rec["near"])


def _boundary_curves(task: TorsoWorkspace):
    """Points of the kinematic and dynamic boundaries in the X-Z plane (for the plot)."""
    out = []
    for arc in task.arcs:
        lo, hi = arc.angle_range
        a = np.linspace(lo, hi, 100)
        pts = np.stack([arc.center[0] + arc.radius * np.sin(a), arc.center[1] + arc.radius * np.cos(a)], axis=1)
        out.append((arc.name, pts, "kin" if arc.name.startswith("kin") else "dyn"))
    for line in task.lines:
        n = np.array(line.normal)
        base = n * line.offset
        tdir = np.array([-n[1], n[0]])
        out.append((line.name, base + np.outer(np.linspace(-1.0, 1.0, 2), tdir), "dyn"))
    return out


def _plot(r: Run) -> None:
    plt = setup_matplotlib()
    task = make_task(robot_model())
    fig = plt.figure(figsize=(13, 7))
    ax = fig.add_subplot(1, 2, 1)
    # admissible region: sample the joint space
    q2, q3 = np.meshgrid(np.linspace(-90, 90, 181) * DEG, np.linspace(0, 135, 136) * DEG)
    ok = (q2 + q3 >= 0) & (q2 + q3 <= 135 * DEG)
    P = np.stack([0.28 * np.sin(q2) + 0.28 * np.sin(q2 + q3), 0.28 * np.cos(q2) + 0.28 * np.cos(q2 + q3)], axis=-1)
    adm = ok & np.array(
        [[min(d for _, d, _ in task.boundary_distances(a, b)) >= 0 for a, b in zip(ra, rb)] for ra, rb in zip(q2, q3)]
    )
    ax.plot(P[ok][:, 0], P[ok][:, 1], ".", color="0.9", ms=2, label="kinematic workspace")
    ax.plot(P[adm][:, 0], P[adm][:, 1], ".", color="#f3e39b", ms=2, label="admissible (kin. + dyn.)")
    for _name, pts, kind in _boundary_curves(task):
        ax.plot(pts[:, 0], pts[:, 1], "-" if kind == "kin" else "--", color="k" if kind == "kin" else "C3", lw=1)
    ax.plot(r.target[:, 0], r.target[:, 1], ":", color="C0", label="human's hand")
    ax.plot(r.p[:, 0], r.p[:, 1], color="C2", lw=1.5, label="torso center point")
    for i in range(len(HUMAN_PATH) - 1):
        k = min(round(i * SEGMENT / DT), len(r.t) - 1)
        ax.annotate(str(i), r.p[k], xytext=(4, 4), textcoords="offset points", fontsize=9)
    ax.set_xlim(-0.65, 0.65)
    ax.set_ylim(-0.1, 0.75)
    ax.set_aspect("equal")
    ax.set_xlabel("X [m] (torso plane)")
    ax.set_ylabel("Z [m]")
    ax.legend(fontsize=7, loc="lower left", markerscale=4)
    ax.set_title("path; black: kinematic arcs (Table A.1), red dashed: tau_2 limits (3.48)")
    ax.grid(True, alpha=0.3)
    axes = [fig.add_subplot(4, 2, 2 * i + 2) for i in range(4)]
    axes[0].plot(r.t, r.f_rep, label="repulsive")
    axes[0].plot(r.t, r.f_damp, label="damping")
    axes[0].set_ylabel("force [N]")
    axes[0].legend(fontsize=7)
    axes[1].plot(r.t, r.n_active, "k")
    axes[1].set_ylabel("active bound.")
    axes[2].plot(r.t, r.d_min * 100, "C2")
    axes[2].axhline(0.0, color="k", lw=1)
    axes[2].set_ylabel("min dist. [cm]")
    for i, lab in enumerate(("tau_t2", "tau_t3")):
        axes[3].plot(r.t, r.tau[:, i], label=lab)
    for s in (-1, 1):
        axes[3].axhline(s * TAU_LIM, color="C3", ls="--", lw=1)
    axes[3].set_ylabel("torque [Nm]")
    axes[3].legend(fontsize=7)
    axes[3].set_xlabel("Time [s]")
    for a in axes:
        a.grid(True, alpha=0.3)
        for i in range(len(HUMAN_PATH) - 1):
            a.axvline(i * SEGMENT, color="0.7", lw=0.5)
    fig.suptitle(f"Fig. 3.17: torso pushed around by a human (<= {F_H_MAX:.0f} N); xi = {XI}, F_load = {F_LOAD:.0f} N, "
                 f"alpha = 90 deg, +-{TAU_LIM:.0f} Nm, k_max = {K_MAX:.0f} N/m, d0 = {D0} m")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_17_torso_workspace.png", dpi=100)
    plt.close(fig)


def main() -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    r = run()
    _plot(r)
    m = r.metrics()
    print(f"min signed boundary distance {100 * m['min_boundary_distance']:.2f} cm (>= 0: never left the admissible workspace)")
    print(f"max |tau_t2| {m['max_abs_tau2']:.1f} Nm, max |tau_t3| {m['max_abs_tau3']:.1f} Nm (limits +-{TAU_LIM:.0f}); "
          f"excess {m['tau_excess']:.1f} Nm (thesis: tau_3 exceeds by ~6 Nm)")
    print(f"max repulsive force {m['max_f_rep']:.1f} N, max human force {m['max_f_human']:.1f} N, "
          f"repulsion active {m['active_time']:.1f} s")
    print("boundaries approached (< d0):", m["boundaries_touched"])
    return m


if __name__ == "__main__":
    main()
