"""Reproduce the Sec. 5.1.4 experiments on the Justin model in the MuJoCo simulator (no ROS).

Closed loop at 1 kHz through the library: ``RobotModel.state`` (Pinocchio, y = (r, q)) ->
right-TCP Cartesian impedance (Table 5.2) -> :class:`AdmittanceImpedanceController` (5.12)/(5.13) ->
upper-body torques to ``Simulator.set_joint_torques`` and the admittance velocity r_dot_des (5.1) to
``Simulator.set_base_twist`` (converted from world to base frame). Torques are computed once per
1 ms step and held over it (zero-order hold).

Scenarios (Table 5.2 unless stated):
* ``trajectory``: the TCP goal moves 0.3 m forward (2 s), rests (3 s), moves back (2 s); Fig. 5.5-5.7;
* ``push``: 40 N pull on the right hand along -x for 1 s, then release; Fig. 5.8;
* ``critical``: M_adm = diag(3, 3, 1), D_adm = diag(21, 21, 7), a 15 N touch for 0.2 s; Fig. 5.9/5.10.

Choices (not in the thesis): only forward/backward base motion as in the experiments (the admittance
output in y and yaw is zeroed); V_imp = TCP spring (K_tra, K_rot isotropic) + a weak joint spring
5 Nm/rad on the upper body (instead of the thesis' null-space tasks; it keeps (5.10) a gradient);
D_qq = J_q^T D_x J_q + 2 I [Nms/rad] with D_x by double diagonalization (xi = 0.7) of the
upper-body Cartesian inertia; gravity compensation g_q in both cases (the switch is the coupling
term M_qr r_ddot + C_qr r_dot); the base reference acceleration limit is raised to 50 m/s^2 so that
r_dot ~ r_dot_des (Sec. 5.1.1). A run stops when |tau_torso_2| exceeds 230 Nm (the thesis' maximum
pitch torque) or, after the excitation, the storage exceeds 50x its peak during the excitation.

Run: ``python examples/ch5_justin_admittance.py`` -> examples/output/fig5_5_6_justin_trajectory.png,
fig5_8_justin_push.png, fig5_9_10_justin_critical.png and a table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from justin_sim import SimConfig, Simulator
from justin_sim.simulator import TORQUE_JOINT_NAMES
from wbc_controller.compliance import (
    CRITICAL_ADMITTANCE,
    TABLE_5_2_ADMITTANCE,
    AdmittanceImpedanceController,
    AdmittanceParams,
    impedance_torque,
)
from wbc_controller.compliance.robot_levels import orientation_gradient
from wbc_controller.damping import damping_matrix
from wbc_controller.model import RobotModel

OUT = Path(__file__).resolve().parent / "output"
CONFIG = Path(__file__).resolve().parents[1] / "config" / "robots" / "justin.yaml"
K_TRA, K_ROT, XI = 1000.0, 100.0, 0.7  # Table 5.2
K_JOINT, D_JOINT = 5.0, 2.0
TORSO2_LIMIT = 230.0  # [Nm], Sec. 5.1.4
DT = 1e-3
#: end of the commanded motion / push [s]; the storage peak before it scales the energy stop criterion
EXCITATION_END = {"trajectory": 7.5, "push": 1.5, "critical": 0.4}


@dataclass
class Run:
    """Time series of one run; ``stopped`` names the safety condition that ended it (or '')."""

    t: np.ndarray
    tcp_x: np.ndarray  # TCP x [m] (world)
    tcp_x_des: np.ndarray
    base_x: np.ndarray  # r_1 [m]
    kinetic: np.ndarray  # 1/2 y_dot^T M_bar y_dot [J]
    potential: np.ndarray  # V_imp [J]
    storage: np.ndarray  # V (5.21) [J]
    q_t2: np.ndarray  # torso_2 [rad]
    tau_t2: np.ndarray  # commanded torso_2 torque [Nm]
    tau_comp_t2: np.ndarray  # compensation in torso_2 [Nm]
    stopped: str
    clipped: int  # torque elements clipped by the simulator


def _goal_offset(t: float, scenario: str) -> float:
    """TCP goal offset along x [m]: 0.3 m forward-rest-backward (cosine ramps) for ``trajectory``."""
    if scenario != "trajectory":
        return 0.0

    def ramp(s):
        return 0.5 - 0.5 * np.cos(np.pi * np.clip(s, 0.0, 1.0))

    return 0.3 * (ramp((t - 0.5) / 2.0) - ramp((t - 5.5) / 2.0))


def _push(t: float, scenario: str) -> float:
    if scenario == "push":
        return -40.0 if 0.5 <= t < 1.5 else 0.0
    if scenario == "critical":
        return -15.0 if 0.2 <= t < 0.4 else 0.0
    return 0.0


def run(scenario: str, compensate: bool, T: float, params: AdmittanceParams | None = None) -> Run:
    """Closed-loop run of ``scenario`` for ``T`` [s]."""
    if params is None:
        params = CRITICAL_ADMITTANCE if scenario == "critical" else TABLE_5_2_ADMITTANCE
    robot = RobotModel.from_yaml(CONFIG)
    sim = Simulator(SimConfig(scene="robot", max_linear_accel=50.0, max_angular_accel=50.0))
    names = list(sim.state().joint_names)
    idx = np.array([names.index(n) for n in TORQUE_JOINT_NAMES])
    ctrl = AdmittanceImpedanceController(params, compensate=compensate)
    fid = robot.frame_id("right_tcp")
    K = np.diag([K_TRA] * 3 + [K_ROT] * 3)
    i_t2 = TORQUE_JOINT_NAMES.index("torso_2")
    rec = {k: [] for k in ("t", "x", "xd", "bx", "kin", "pot", "V", "q2", "tau2", "comp2")}
    y0 = None
    stopped, peak = "", 0.0
    n_steps = round(T / DT)
    for k in range(n_steps):
        t = k * DT
        s = sim.state(include_tools=False)
        yaw = s.base_pose[2]
        c, sn = np.cos(yaw), np.sin(yaw)
        tw = s.base_twist
        r_dot = np.array([c * tw[0] - sn * tw[1], sn * tw[0] + c * tw[1], tw[2]])
        y = np.concatenate([s.base_pose, s.position[idx]])
        y_dot = np.concatenate([r_dot, s.velocity[idx]])
        st = robot.state(y, y_dot)
        if y0 is None:
            y0 = y.copy()
            p0 = st.frame_pose(fid).translation.copy()
            R0 = st.frame_pose(fid).rotation.copy()
        pose = st.frame_pose(fid)
        J = st.frame_jacobian(fid)  # (6, 20)
        p_des = p0 + np.array([_goal_offset(t, scenario), 0.0, 0.0])
        tau_t, V_t = impedance_torque(J[:3], pose.translation - p_des, K[:3, :3])  # (5.9), (5.10)
        g_rot, V_r = orientation_gradient(pose.rotation, R0, K_ROT)
        e_q = y[3:] - y0[3:]
        tau_imp = tau_t - J[3:].T @ g_rot
        tau_imp[3:] -= K_JOINT * e_q
        V_imp = V_t + V_r + 0.5 * K_JOINT * e_q @ e_q
        Jq = J[:, 3:]
        Mqq = st.M[3:, 3:]
        Lam_x = np.linalg.inv(Jq @ np.linalg.solve(Mqq, Jq.T))
        D_qq = Jq.T @ damping_matrix(Lam_x, K, XI) @ Jq + D_JOINT * np.eye(17)
        out = ctrl.update(st.M, st.C, st.g, y_dot, tau_imp, V_imp, D_qq, DT)
        v_cmd = np.array(out.base_velocity_command)
        v_cmd[1:] = 0.0  # forward/backward only (Sec. 5.1.4, footnote 2)
        ctrl.admittance.reset(v_cmd)
        sim.set_base_twist([c * v_cmd[0] + sn * v_cmd[1], -sn * v_cmd[0] + c * v_cmd[1], v_cmd[2]])
        sim.set_joint_torques(out.tau_q)
        f = _push(t, scenario)
        if f != 0.0:
            sim.apply_external_wrench("right_hand", [f, 0.0, 0.0])
        else:
            sim.clear_external_wrenches()
        sim.step()
        for key, val in zip(
            rec,
            (t, pose.translation[0], p_des[0], y[0], out.kinetic, out.potential, out.storage, y[4], out.tau_q[i_t2], out.tau_comp[i_t2]),
        ):
            rec[key].append(float(val))
        if t < EXCITATION_END[scenario]:
            peak = max(peak, out.storage)
        if abs(out.tau_q[i_t2]) > TORSO2_LIMIT:
            stopped = f"|tau_torso_2| > {TORSO2_LIMIT:.0f} Nm at t = {t:.3f} s"
            break
        if t >= EXCITATION_END[scenario] and out.storage > 50.0 * peak:
            stopped = f"storage > 50x its excitation peak at t = {t:.3f} s"
            break
    a = {k: np.array(v) for k, v in rec.items()}
    return Run(
        a["t"], a["x"], a["xd"], a["bx"], a["kin"], a["pot"], a["V"], a["q2"], a["tau2"], a["comp2"], stopped, sim.stats.torques_clipped
    )


def _plot(runs: dict[str, Run], fname: str, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for label, r in runs.items():
        axes[0, 0].plot(r.t, r.tcp_x, label=label)
        axes[1, 0].plot(r.t, r.base_x, label=label)
        axes[2, 0].plot(r.t, r.q_t2, label=label)
        axes[0, 1].plot(r.t, r.kinetic, label=label)
        axes[1, 1].plot(r.t, r.storage, label=label)
        axes[2, 1].plot(r.t, r.tau_t2, label=label)
        axes[2, 1].plot(r.t, r.tau_comp_t2, ":", label=f"{label}: tau_comp")
    first = next(iter(runs.values()))
    axes[0, 0].plot(first.t, first.tcp_x_des, "k--", label="reference")
    for ax, lab in zip(
        axes.flat,
        ("TCP x [m]", "kinetic 1/2 y'M_bar y' [J]", "base r_1 [m]", "storage V (5.21) [J]", "torso_2 [rad]", "torso_2 torque [Nm]"),
    ):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    axes[2, 1].legend(fontsize=6)
    for ax in axes[-1]:
        ax.set_xlabel("Time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(OUT / fname, dpi=110)
    plt.close(fig)


def main() -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    table = {}
    for scenario, T, fname, title in (
        ("trajectory", 12.0, "fig5_5_6_justin_trajectory.png", "Fig. 5.5/5.6/5.7: 0.3 m forward-rest-backward, Table 5.2"),
        ("push", 8.0, "fig5_8_justin_push.png", "Fig. 5.8: 40 N pull on the right hand (0.5-1.5 s), Table 5.2"),
        ("critical", 10.0, "fig5_9_10_justin_critical.png", "Fig. 5.9/5.10: M_adm = diag(3,3,1), D_adm = diag(21,21,7), 15 N touch"),
    ):
        runs = {f"compensation {'ON' if c else 'OFF'}": run(scenario, c, T) for c in (True, False)}
        _plot(runs, fname, title)
        table[scenario] = runs
    head = f"{'scenario':11s} {'comp.':5s} {'t_end [s]':>9s} {'max V [J]':>10s} {'V(end) [J]':>11s} {'max|tau_t2|':>11s}"
    print(head + f" {'max|x~| last 1 s':>16s} {'clipped':>7s}  stop")
    for scenario, runs in table.items():
        for label, r in runs.items():
            late = r.t > (r.t[-1] - 1.0)
            print(
                f"{scenario:11s} {label.split()[-1]:5s} {r.t[-1]:9.3f} {r.storage.max():10.3f} {r.storage[-1]:11.4f} "
                f"{np.abs(r.tau_t2).max():11.1f} {np.abs(r.tcp_x - r.tcp_x_des)[late].max():16.4f} {r.clipped:7d}  {r.stopped or '-'}"
            )
    return table


if __name__ == "__main__":
    main()
