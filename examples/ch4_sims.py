"""Scenario code of the Chapter 4 simulations, shared by the example scripts and the tests.

* :func:`run_sim1` -- Sec. 4.3.1 simulation #1 (Fig. 4.1/4.2, Tables 4.1/4.2).
* :func:`run_sim2` -- Sec. 4.3.1 simulation #2 with parallel springs (Fig. 4.3-4.5).
* :func:`run_sim3` -- Sec. 4.4.3 singularity avoidance as a unilateral constraint (Fig. 4.11-4.14).

Integration: the controller runs at 1/dt (default 1 kHz); its torque is held constant
over each step (zero-order hold) while the plant is integrated with one RK4 step. Settling
times therefore include up to one sample of delay.

Choices the thesis leaves open are listed in each function's docstring.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

try:  # the colcon overlay (scripts/env.sh) provides wbc_controller; fall back to the source tree
    import wbc_controller  # noqa: F401
except ImportError:  # pragma: no cover
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros_ws/src/wbc_controller"))

from wbc_controller.hierarchy import (
    CubicTransition,
    HierarchyLevel,
    TaskHierarchy,
    projector_1xn,
    svd_activation,
)
from wbc_controller.planar import PlanarArm, four_dof_arm, manipulability, three_dof_arm

# Five implementations of Fig. 4.2 (legend) plus "no projection".
SIM1_METHODS: dict[str, str | None] = {
    "Successive, statically cons., W=I": "successive_static",
    "Successive, dynamically cons., W=M": "successive_dynamic",
    "Augmented, statically cons., W=I": "augmented_static",
    "Augmented, dynamically cons., W=M": "augmented_dynamic",
    "Augmented, dynamically cons., W=I": "augmented_acceleration",
    "No null space projection": None,
}

# Table 5.4 (the only initial/goal values the thesis gives for this model).
SIM1_TCP_INIT = (0.84, 0.96, -1.37)
SIM1_Q1_INIT = 0.40
SIM1_GOAL = (0.90, 0.80, -1.57)
# Level-4 goal: not given in Sec. 4.3.1. Chosen so that ||q(0) - q_des|| = 0.85 rad (Fig. 4.2
# starts near 0.8-1.0) and the offset has large components outside the null space of
# levels 1-3, i.e. it conflicts with them (DESIGN.md Sec. 7).
SIM1_Q4_OFFSET = np.array([0.35, 0.45, 0.45, -0.45])


@dataclass
class SimResult:
    t: np.ndarray
    errors: np.ndarray  # (steps, levels) signed task errors; last level may be a norm
    q: np.ndarray
    tau: np.ndarray
    extra: dict


def rk4_step(arm: PlanarArm, q, dq, tau, dt, extra_torque=None):
    """One RK4 step of M ddq + C dq + g = tau (+ extra_torque(q, dq)) with tau held."""

    def f(qq, vv):
        t = tau if extra_torque is None else tau + extra_torque(qq, vv)
        return vv, arm.forward_dynamics(qq, vv, t)

    k1q, k1v = f(q, dq)
    k2q, k2v = f(q + 0.5 * dt * k1q, dq + 0.5 * dt * k1v)
    k3q, k3v = f(q + 0.5 * dt * k2q, dq + 0.5 * dt * k2v)
    k4q, k4v = f(q + dt * k3q, dq + dt * k3v)
    return (
        q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q),
        dq + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v),
    )


def sim1_initial_state(arm: PlanarArm | None = None):
    arm = arm or four_dof_arm()
    q0 = arm.ik_4dof(*SIM1_TCP_INIT, SIM1_Q1_INIT)
    return arm, q0, q0 + SIM1_Q4_OFFSET


def run_sim1(projector: str | None, t_end: float = 1.5, dt: float = 1e-3) -> SimResult:
    """Simulation #1, Sec. 4.3.1: 4 levels (Table 4.1) with the gains of Table 4.2.

    Level 1: TCP x (800 N/m, 60 Ns/m); level 2: TCP y (800 N/m, 60 Ns/m); level 3: TCP
    orientation (150 Nm/rad, 4 Nms/rad); level 4: joint impedance (100 Nm/rad, 4 Nms/rad).
    Gravity is compensated outside the hierarchy: tau = g(q) + sum_i N_i tau_i.
    Initial TCP pose and levels 1-3 goals from Table 5.4; level-4 goal q(0) + SIM1_Q4_OFFSET.
    ``projector``: a projector type name or None for the plain sum.
    errors[:, :3] = x - x_des [m], y - y_des [m], phi - phi_des [rad]; errors[:, 3] = ||q - q_des||.
    """
    arm, q, q_des = sim1_initial_state()
    dq = np.zeros(4)
    goal = np.array(SIM1_GOAL)
    K = np.array([800.0, 800.0, 150.0])
    D = np.array([60.0, 60.0, 4.0])
    hierarchy = None if projector is None else TaskHierarchy(projector)
    steps = round(t_end / dt) + 1
    t = np.arange(steps) * dt
    errors = np.empty((steps, 4))
    qs = np.empty((steps, 4))
    taus = np.empty((steps, 4))
    for k in range(steps):
        pose = arm.tcp_pose(q)
        J = arm.tcp_jacobian(q)  # rows: x, y, phi
        e = pose - goal
        errors[k, :3] = e
        errors[k, 3] = np.linalg.norm(q - q_des)
        qs[k] = q
        v = J @ dq
        levels = [HierarchyLevel(J[i : i + 1], J[i] * (-K[i] * e[i] - D[i] * v[i])) for i in range(3)]
        levels.append(HierarchyLevel(np.eye(4), -100.0 * (q - q_des) - 4.0 * dq))
        Mq, _, g = arm.dynamics_terms(q, dq)
        tau_h = sum(lv.tau for lv in levels) if hierarchy is None else hierarchy.evaluate(levels, M=Mq).tau
        tau = g + tau_h
        taus[k] = tau
        q, dq = rk4_step(arm, q, dq, tau, dt)
    return SimResult(t, errors, qs, taus, {})


def settling_time(t: np.ndarray, err: np.ndarray, band: float) -> float:
    """Last time [s] at which |err| exceeds ``band`` (0 if never)."""
    out = np.nonzero(np.abs(err) > band)[0]
    return 0.0 if out.size == 0 else float(t[min(out[-1] + 1, t.size - 1)])


# ---------------------------------------------------------------------------------------
SIM2_METHODS: dict[str, str] = {
    "Statically cons., W=I": "augmented_static",
    "Dynamically cons., W=M": "augmented_dynamic",
    "Dynamically cons. (acc.), W=I": "augmented_acceleration",
    "Stiffness-consistent, W=K(q0)": "augmented_stiffness",
}
SIM2_SPRING_STIFFNESS = np.array([80.0, 60.0, 40.0, 20.0])  # [Nm/rad], not given in the thesis
SIM2_JOINT_DAMPING = 15.0  # [Nms/rad], Fig. 4.3
SIM2_Q1_OFFSET = -0.2  # [rad] repulsion goal for joint 1 (not given in the thesis)


def run_sim2(projector: str, t_end: float = 3.0, dt: float = 1e-3) -> SimResult:
    """Simulation #2, Sec. 4.3.1: parallel springs keep the TCP, level 2 repels link 1.

    Springs k(q, q0) = -g(q0) + K_s (q - q0) (pre-adjusted to counterbalance gravity at q0,
    (4.43)-(4.46)), K_s = diag(SIM2_SPRING_STIFFNESS), joint damping 15 Nms/rad (Fig. 4.3).
    q0 = the initial configuration of simulation #1 (TCP at its desired position). No active
    level-1 control (tau_1 = 0) and no gravity compensation by the controller.
    Level 2 (from t = 0.5 s): joint-1 impedance towards q1(0) + SIM2_Q1_OFFSET with
    200 Nm/rad, 10 Nms/rad and an integrator of 10 Nm/(rad s) (Table 4.2).
    tau = N_2 tau_2 with N_2 from the TCP-position Jacobian (2 x 4); W = K uses K(q0) = K_s.
    errors[:, 0:2] = TCP x, y error [m]; errors[:, 2] = q1 - q1_ref [rad] (ref = q1(0) before 0.5 s).
    """
    arm, q0, _ = sim1_initial_state()
    Ks = np.diag(SIM2_SPRING_STIFFNESS)
    g0 = arm.gravity_torque(q0)

    def spring_and_damping(qq, vv):
        return -(-g0 + Ks @ (qq - q0)) - SIM2_JOINT_DAMPING * vv

    q, dq = q0.copy(), np.zeros(4)
    x0 = arm.tcp_pose(q0)[:2]
    hierarchy = TaskHierarchy(projector)
    steps = round(t_end / dt) + 1
    t = np.arange(steps) * dt
    errors = np.empty((steps, 3))
    qs = np.empty((steps, 4))
    taus = np.empty((steps, 4))
    integ = 0.0
    for k in range(steps):
        J1 = arm.tcp_jacobian(q)[:2]
        errors[k, :2] = arm.tcp_pose(q)[:2] - x0
        active = t[k] >= 0.5
        q1_ref = q0[0] + (SIM2_Q1_OFFSET if active else 0.0)
        errors[k, 2] = q[0] - q1_ref
        qs[k] = q
        tau2 = np.zeros(4)
        if active:
            integ += (q[0] - q1_ref) * dt
            tau2[0] = -200.0 * (q[0] - q1_ref) - 10.0 * dq[0] - 10.0 * integ
        levels = [HierarchyLevel(J1, np.zeros(4)), HierarchyLevel(np.eye(4)[:1], tau2)]
        tau = hierarchy.evaluate(levels, M=arm.mass_matrix(q), K=Ks).tau
        taus[k] = tau
        q, dq = rk4_step(arm, q, dq, tau, dt, spring_and_damping)
    return SimResult(t, errors, qs, taus, {})


# ---------------------------------------------------------------------------------------
SIM3_M0 = 0.23  # manipulability threshold m_0 (Sec. 4.4.3)
SIM3_NMAX = 30.0  # N'_max (Sec. 4.4.3) -> theta1 = 0.23 - 1.5/30 = 0.18
SIM3_K_MSA = 50.0  # k_msa of (3.56) (not given)
SIM3_D_MSA = 8.0  # damping along the constraint direction [Nms/rad] (not given)
SIM3_K_CART = 300.0  # Cartesian stiffness [N/m] (not given)
SIM3_D_CART = 30.0  # Cartesian damping [Ns/m] (not given)
SIM3_FRICTION = 1.0  # viscous joint friction [Nms/rad] (not given)
SIM3_Q_INIT = np.array([0.6, -1.2, -0.9])  # [rad] (not given)
SIM3_GOAL = np.array([1.45, 0.62])  # [m] goal TCP just outside the reach (1.5 m): conflicts with level 1 (not given)
SIM3_T_TRAJ = 2.5  # [s] duration of the Cartesian reference trajectory (not given)


def manipulability_gradient(arm: PlanarArm, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """d m_kin / dq (n,) of the TCP-position Jacobian by central differences."""
    g = np.empty(arm.n)
    for i in range(arm.n):
        dq = np.zeros(arm.n)
        dq[i] = h
        g[i] = (manipulability(arm.tcp_jacobian(q + dq)[:2]) - manipulability(arm.tcp_jacobian(q - dq)[:2])) / (2 * h)
    return g


def run_sim3(smooth: bool, t_end: float = 6.0, dt: float = 1e-3, n_max: float = SIM3_NMAX) -> SimResult:
    """Sec. 4.4.3: singularity avoidance (level 1, unilateral) over a Cartesian impedance (level 2).

    Level 1: V_msa = k_msa (m_kin - m_0)^2 for m_kin <= m_0 (3.56), tau_1 = -dV/dq^T - D dq
    along the normalized constraint direction j = grad m_kin / ||grad m_kin|| (3.57); the
    damping is faded in with a_des in both variants, so only the projector differs.
    Level 2: TCP-position impedance to a cubic reference from the initial TCP to SIM3_GOAL.
    smooth=True: N = I - a_des j^T j (4.72), a_des = 1 - N_des(m_kin) with the cubic (4.68),
    theta2 = m_0 = 0.23 and N'_max = 30 -> theta1 = 0.18 (full activation).
    smooth=False: classical SVD cut-off (4.62) of the constraint Jacobian, which exists only
    while the constraint is active (m_kin < m_0).
    extra: theta (m_kin), a (activation), tau2, tau2p, N_dot_tau2 (rate part of (4.67)).
    """
    arm = three_dof_arm()
    q, dq = SIM3_Q_INIT.copy(), np.zeros(3)
    x_start = arm.tcp_pose(q)[:2]
    transition = CubicTransition.from_max_slope(SIM3_M0, n_max, increasing=False)
    transition = CubicTransition(theta1=transition.theta2, theta2=SIM3_M0)  # full activation at 0.18
    steps = round(t_end / dt) + 1
    t = np.arange(steps) * dt
    rec = {k: np.empty((steps, 3)) for k in ("tau", "tau1", "tau2", "tau2p")}
    rec.update({k: np.empty(steps) for k in ("theta", "a", "err", "tau2_j", "tau2p_j")})
    for k in range(steps):
        s = min(t[k] / SIM3_T_TRAJ, 1.0)
        x_ref = x_start + (SIM3_GOAL - x_start) * (s * s * (3 - 2 * s))
        J = arm.tcp_jacobian(q)[:2]
        m = manipulability(J)
        grad = manipulability_gradient(arm, q)
        j = grad / np.linalg.norm(grad)
        a_smooth = float(transition.activation(m))
        tau1 = np.zeros(3)
        if m <= SIM3_M0:
            # damping faded in with the activation so that level 1 itself has no jump
            tau1 = -2.0 * SIM3_K_MSA * (m - SIM3_M0) * grad - a_smooth * SIM3_D_MSA * j * (j @ dq)
        x = arm.tcp_pose(q)[:2]
        tau2 = J.T @ (-SIM3_K_CART * (x - x_ref) - SIM3_D_CART * (J @ dq))
        if smooth:
            a = a_smooth
            N = projector_1xn(j, a)
        else:
            J_active = grad[None, :] if m < SIM3_M0 else np.zeros((1, 3))
            V, acts = svd_activation(J_active, eps=1e-9)
            a = float(acts[0])
            N = np.eye(3) - (V * acts) @ V.T  # (4.60) with the cut-off (4.62)
        tau2p = N @ tau2
        tau = tau1 + tau2p
        rec["tau"][k], rec["tau1"][k], rec["tau2"][k], rec["tau2p"][k] = (
            tau,
            tau1,
            tau2,
            tau2p,
        )
        rec["theta"][k], rec["a"][k], rec["err"][k] = m, a, np.linalg.norm(x - x_ref)
        rec["tau2_j"][k], rec["tau2p_j"][k] = j @ tau2, j @ tau2p
        q, dq = rk4_step(arm, q, dq, tau, dt, lambda qq, vv: -SIM3_FRICTION * vv)
    # activation part of (4.67): ||a_dot j j^T tau2|| and its bound N'_max |theta_dot| ||tau2|| (4.69)
    a_dot = np.abs(np.diff(rec["a"], prepend=rec["a"][0])) / dt
    theta_dot = np.abs(np.diff(rec["theta"], prepend=rec["theta"][0])) / dt
    rec["ndot_tau2"] = a_dot * np.abs(rec["tau2_j"])
    rec["rate_bound"] = transition.max_slope * theta_dot * np.linalg.norm(rec["tau2"], axis=1)
    rec["q_final"] = q
    return SimResult(t, rec["err"][:, None], None, rec["tau"], rec | {"transition": transition})
