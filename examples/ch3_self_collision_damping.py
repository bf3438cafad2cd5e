"""Reproduce the self-collision damping experiment (Sec. 3.1.5, Fig. 3.5, 3.6, Table 3.1) in the simulator.

Only the left arm is active, in gravity compensation plus the self-collision avoidance (3.24) with
Table 3.1's F_max = 25 N, d0 = 0.15 m and xi = 0, 0.7, 1.0, 1.3; the torso and the right arm are
"locked" (gravity compensation + stiff joint PD to the start pose), the base is held at rest.  The
left forearm is thrown onto the right arm with the same injected kinetic energy in every run.

Choices (the thesis leaves them open):
* throw: the left arm starts at rest at Q_LEFT (all its collision pairs farther than d0) and gets the
  joint velocity q_dot0 = J^+ v_dir (minimum-norm, TCP position Jacobian) scaled to a kinetic energy
  1/2 q_dot0^T M_ll q_dot0 = E_THROW, written into MuJoCo's qvel: the same q, q_dot in every run, so
  the injected energy is identical and the runs coincide until the first pair enters its field.
* the user follows through with a light constant push F_USER (world frame, on the left hand, along
  the throw direction) from the moment the left hand enters the "left hand - right hand" field on
  (the same instant in every run, as the runs coincide until then).  It gives the repulsion an equilibrium inside the field,
  F_sca(d*) = F_USER (d* ~ 0.108 m for a single pair), so the undamped system can oscillate (Sec. 3.1.3: "the links
  will oscillate back and forth") instead of simply bouncing off and flying away.
* locked joints: the controller's reflected masses (3.20) come from a model with every joint but
  the left arm locked (``ch3_common.locked_robot_model``), as on the robot in the thesis; the
  torques the fields put on the locked joints are dropped (the lock absorbs them).
* MuJoCo does not collide robot volumes, so distances are the controller's (Pinocchio/coal swept
  spheres, the same 27 volumes) -- what the thesis plots anyway.
* penetration depth into the potential of a pair: d0 - d_min [m] (and the potential V(d_min) [J]);
  returning velocity: the largest separating rate d_dot > 0 after the deepest point [m/s];
  oscillation: the number of local minima of the pair distance inside the field with a 2 mm
  hysteresis ("oscillates" = more than one).
* "left hand" = palm capsule + finger sphere, "right wrist" = the wrist sphere; a pair distance is
  the minimum over the volumes.

Run: ``python examples/ch3_self_collision_damping.py`` -> examples/output/fig3_5_self_collision.png,
examples/output/fig3_6_self_collision_setup.png and a summary table.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin
from ch3_common import DT, OUT, SimIndex, count_minima, hold_torques, locked_robot_model, robot_model, setup_matplotlib, sim_y
from justin_sim import SimConfig, Simulator
from wbc_controller.tasks import SelfCollisionAvoidance, repulsive_potential

F_MAX, D0 = 25.0, 0.15  # Table 3.1
XIS = (0.0, 0.7, 1.0, 1.3)  # Table 3.1
E_THROW = 0.7  # injected kinetic energy of the left arm [J]
F_USER = 2.0  # the user's follow-through push on the left hand [N]
HYSTERESIS = 0.002  # [m] for counting distance minima
LEFT = tuple(f"left_arm_{i}" for i in range(1, 8))
RIGHT = tuple(f"right_arm_{i}" for i in range(1, 8))
# start pose (found by IK: left TCP at (0.50, 0.40, 1.00) m, right TCP in front of the chest at
# (0.50, -0.05, 0.90) m; every left-arm pair > d0)
Q_LEFT = (0.599, -0.864, -1.259, -1.707, -0.638, -1.373, 0.15)
Q_RIGHT = (-0.515, -1.494, 0.858, -1.6, 0.625, -0.876, -0.17)
Q_TORSO = {"torso_1": 0.0, "torso_2": 0.2, "torso_3": 0.4}  # home
HAND_L = ("col_left_palm", "col_left_fingers")
MAIN = "left hand - right hand"
CRITICAL = {"left hand - right hand": ("col_right_palm", "col_right_fingers"), "left hand - right wrist": ("col_right_wrist",)}


@dataclass
class Run:
    """Time series of one run (t [s]); distances [m] of the critical pairs, all pairs' minimum."""

    xi: float
    t: np.ndarray
    d: dict[str, np.ndarray]  # critical pair -> distance [m]
    d_all: np.ndarray  # min distance over all active pairs [m]
    n_active: np.ndarray  # pairs inside d0
    kinetic: np.ndarray  # 1/2 q_dot^T M_ll q_dot of the left arm [J]
    e_throw: float  # kinetic energy injected at t = 0 [J]
    pairs_seen: set  # (volume, volume) names of the pairs that entered their field
    tcp: np.ndarray  # (N, 3) left TCP path [m] (world)

    def metrics(self, name: str) -> dict:
        """Penetration d0 - d_min [m], V(d_min) [J], returning velocity [m/s], minima in the field."""
        d = self.d[name]
        k = int(np.argmin(d))
        dd = np.gradient(d, DT)
        inside = d < D0
        first = int(np.argmax(inside)) if inside.any() else len(d)
        V, _, _ = repulsive_potential(np.array([d[k]]), D0, F_MAX)
        return {
            "penetration": max(D0 - float(d[k]), 0.0),
            "potential": float(V[0]),
            "return_velocity": float(dd[k:].max()) if k < len(d) - 1 else 0.0,
            "minima": count_minima(np.where(inside, d, D0)[first:], HYSTERESIS),
            "t_min": float(self.t[k]),
            "ke_entry": float(self.kinetic[first]) if first < len(d) else float("nan"),
        }


def _pair_index(robot, a: str, b: str) -> int:
    ga, gb = robot.geom_names.index(a), robot.geom_names.index(b)
    for k, (i, j) in enumerate(robot.pair_geoms.tolist()):
        if {i, j} == {ga, gb}:
            return k
    raise KeyError(f"no active collision pair ({a}, {b})")


def setup():
    """Simulator at the start pose, the full and the locked controller models, the throw velocity."""
    sim = Simulator(SimConfig(scene="robot"))
    start = dict(Q_TORSO) | dict(zip(LEFT, Q_LEFT)) | dict(zip(RIGHT, Q_RIGHT))
    sim.set_configuration(start | {"torso_4": -(Q_TORSO["torso_2"] + Q_TORSO["torso_3"])})
    locked = locked_robot_model(dict(Q_TORSO) | dict(zip(RIGHT, Q_RIGHT)))
    st = locked.state(np.array(Q_LEFT))
    J = st.frame_jacobian("left_tcp")[:3]  # (3, 7)
    p_l = st.frame_pose("left_tcp").translation
    p_r = st.frame_pose("right_tcp").translation
    v_dir = (p_r - p_l) / np.linalg.norm(p_r - p_l)
    qd = np.linalg.pinv(J) @ v_dir
    qd *= np.sqrt(2.0 * E_THROW / (qd @ st.M @ qd))
    return sim, robot_model(), locked, qd, v_dir


def run(xi: float, T: float = 3.0, push: float = F_USER) -> Run:
    """One throw with damping ratio ``xi`` for ``T`` [s]."""
    sim, robot, locked, qd0, v_dir = setup()
    for name, v in zip(LEFT, qd0):
        sim.data.qvel[sim.model.jnt_dofadr[sim.model.joint(name).id]] = v
    mujoco.mj_forward(sim.model, sim.data)
    sca = SelfCollisionAvoidance(locked, d0=D0, f_max=F_MAX, damping_ratio=xi)
    crit = {n: [_pair_index(locked, a, b) for a in HAND_L for b in other] for n, other in CRITICAL.items()}
    index = SimIndex(sim.state(include_tools=False))
    L = robot.joint_indices("left_arm")
    held = np.setdiff1d(np.arange(3, robot.nv), L)
    y_hold = sim_y(sim.state(include_tools=False), index)[0]
    M0 = robot.state(y_hold).M
    kp = np.where(np.isin(held, robot.joint_indices("torso")), 3000.0, 800.0)
    kd = 2.0 * 0.7 * np.sqrt(kp * np.diag(M0)[held])
    pushing = False
    rec = {k: [] for k in ("t", "all", "n", "ke", "tcp", *crit)}
    seen: set = set()
    e_throw = None
    for k in range(round(T / DT)):
        s = sim.state(include_tools=False)
        y, y_dot = sim_y(s, index)
        st = robot.state(y, y_dot)
        st_l = locked.state(y[L], y_dot[L])
        ev = sca.evaluate(st_l)
        seen.update(sca.pair_names(sca.last_pair_index))
        tau = np.zeros(robot.nv)
        tau[L] = st.g[L] + ev.tau
        tau[held] = hold_torques(st.g[held], y[held], y_dot[held], y_hold[held], kp, kd)
        sim.set_joint_torques(tau[3:])
        sim.step()
        ke = 0.5 * y_dot[L] @ st_l.M @ y_dot[L]
        if e_throw is None:
            e_throw = ke
        gd = st_l.geom_data
        rec["t"].append(k * DT)
        rec["all"].append(ev.error_norm if ev.dim else np.inf)
        rec["n"].append(ev.dim)
        rec["ke"].append(ke)
        rec["tcp"].append(st_l.frame_pose("left_tcp").translation)
        for name, ks in crit.items():
            rec[name].append(min(pin.computeDistance(locked.geom_model, gd, p).min_distance for p in ks))
        if push > 0.0 and not pushing and rec[MAIN][-1] < D0:  # follow-through from the field entry on
            sim.apply_external_wrench("left_hand", push * v_dir)
            pushing = True
    a = {k: np.array(v) for k, v in rec.items()}
    return Run(xi, a["t"], {n: a[n] for n in crit}, a["all"], a["n"], a["ke"], float(e_throw), seen, a["tcp"])


def _plot(runs: list[Run]) -> None:
    plt = setup_matplotlib()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, name in enumerate(CRITICAL):
        for r in runs:
            d = r.d[name]
            axes[0, col].plot(r.t, np.gradient(d, DT), label=f"xi = {r.xi}")
            axes[1, col].plot(r.t, d, label=f"xi = {r.xi}")
        axes[1, col].axhline(D0, color="k", ls=":", lw=1, label="d0 = 0.15 m")
        axes[0, col].set_title(name)
        axes[0, col].set_ylabel("distance rate d_dot [m/s]")
        axes[1, col].set_ylabel("distance d [m]")
        axes[1, col].set_xlabel("Time [s]")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
    axes[1, 0].legend(fontsize=8)
    fig.suptitle(f"Fig. 3.5: self-collision avoidance, F_max = {F_MAX:.0f} N, d0 = {D0} m, throw {E_THROW} J + {F_USER:.0f} N push")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_5_self_collision.png", dpi=110)
    plt.close(fig)


def _plot_setup(runs: list[Run]) -> None:
    """Fig. 3.6 stand-in: the start pose (shoulder-elbow-wrist-TCP of both arms) and the left TCP paths."""
    plt = setup_matplotlib()
    locked = locked_robot_model(dict(Q_TORSO) | dict(zip(RIGHT, Q_RIGHT)))
    st = locked.state(np.array(Q_LEFT))
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for ax, (i, j, xl, yl) in zip(axes, ((1, 0, "y [m]", "x [m] (top view)"), (1, 2, "y [m]", "z [m] (front view)"))):
        for side in ("left", "right"):
            frames = [f"{side}_arm_2", f"{side}_arm_4", f"{side}_arm_6", f"{side}_tcp"]
            P = np.array([st.frame_pose(f).translation for f in frames])
            ax.plot(P[:, i], P[:, j], "o-", color="0.4" if side == "right" else "0.7", lw=3, label=f"{side} arm at start")
        for r in runs:
            ax.plot(r.tcp[:, i], r.tcp[:, j], lw=1, label=f"left TCP path, xi = {r.xi}")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.invert_xaxis()
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    axes[1].legend(fontsize=7)
    fig.suptitle("Fig. 3.6: start pose (shoulder-elbow-wrist-TCP) and the thrown left hand's path")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_6_self_collision_setup.png", dpi=110)
    plt.close(fig)


def summary(runs: list[Run]) -> list[dict]:
    rows = []
    for r in runs:
        for name in CRITICAL:
            rows.append({"xi": r.xi, "pair": name, "e_throw": r.e_throw, **r.metrics(name), "d_all_min": float(r.d_all.min())})
    return rows


def main(T: float = 3.0) -> list[dict]:
    OUT.mkdir(parents=True, exist_ok=True)
    runs = [run(xi, T) for xi in XIS]
    _plot(runs)
    _plot_setup(runs)
    rows = summary(runs)
    print(f"{'xi':>4s} {'pair':24s} {'E_throw [J]':>11s} {'d0-d_min [m]':>12s} {'V(d_min) [J]':>12s} "
          f"{'return v [m/s]':>14s} {'minima':>6s} {'min d all [m]':>13s} {'KE entry [J]':>12s}")
    for w in rows:
        print(f"{w['xi']:4.1f} {w['pair']:24s} {w['e_throw']:11.4f} {w['penetration']:12.4f} {w['potential']:12.4f} "
              f"{w['return_velocity']:14.4f} {w['minima']:6d} {w['d_all_min']:13.4f} {w['ke_entry']:12.4f}")
    for r in runs:
        print(f"xi = {r.xi}: {len(r.pairs_seen)} distinct pairs entered their field, at most {int(r.n_active.max())} at once")
    print("pairs:", sorted(set().union(*(r.pairs_seen for r in runs))))
    return rows


if __name__ == "__main__":
    main()
