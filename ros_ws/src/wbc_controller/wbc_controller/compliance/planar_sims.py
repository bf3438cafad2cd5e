"""The Sec. 5.2.5 simulations #1-#3 on the planar 4-DOF arm of Fig. 4.1 (Tables 5.4, 5.5).

Hierarchy (Table 5.4): level 1 TCP position (x, y) [m], level 2 TCP orientation sum(q) [rad],
level 3 joint q_1 [rad]; quadratic potentials (5.9). The initial configuration solves the initial
values of Table 5.4 with :meth:`PlanarArm.ik_4dof` (angles from the vertical axis, elbow branch -1:
q0 = (0.400, -0.509, -1.658, 0.397) rad), q_dot(0) = 0, and all goals step at t = 0.

Integration: ``mode="continuous"`` evaluates the controller inside every RK4 stage (the
continuous-time closed loop of the proof); ``mode="zoh"`` computes the torque once per step
``dt`` and holds it over the step (as a 1 kHz controller would), integrating the plant with RK4.

Simulation #3 (model error): the controller's model has link masses (0.9, 0.9, 1.1, 1.1) kg and
every point mass 5 cm closer to the TCP (at 0.30 m of each 0.5 m link). Whether its gravity
compensation uses the wrong model is not stated; ``gravity_model`` selects ``"controller"`` (wrong
model everywhere) or ``"true"`` (exact g(q), wrong inertia only).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..planar import PlanarArm, four_dof_arm
from .errors import InvalidParameter
from .multi_level import LevelInput, MultiLevelComplianceController, MultiLevelOutput, decompose
from .planar_dynamics import coriolis_matrix, tcp_jacobian_dot

#: Table 5.4: (initial, goal) of (x [m], y [m]), sum(q) [rad], q_1 [rad].
TABLE_5_4 = {
    "initial": (np.array([0.84, 0.96]), -1.37, 0.40),
    "goal": (np.array([0.90, 0.80]), -1.57, 0.35),
}


@dataclass(frozen=True)
class Gains525:
    """One column of Table 5.5: K1, D1 (2,) [N/m, Ns/m]; K2, D2 [Nm/rad, Nms/rad]; K3, D3 [Nm/rad, Nms/rad]."""

    K1: tuple[float, float]
    D1: tuple[float, float]
    K2: float
    D2: float
    K3: float
    D3: float


#: Table 5.5 per simulation number.
TABLE_5_5 = {
    1: Gains525((1000.0, 1000.0), (40.0, 40.0), 800.0, 5.0, 2400.0, 15.0),
    2: Gains525((500.0, 500.0), (30.0, 30.0), 600.0, 1.5, 600.0, 1.5),
    3: Gains525((500.0, 500.0), (30.0, 30.0), 600.0, 1.5, 600.0, 1.5),
}


def wrong_model() -> PlanarArm:
    """Controller model of simulation #3: masses -10 %/-10 %/+10 %/+10 %, masses 5 cm closer to the TCP."""
    return PlanarArm(masses=(0.9, 0.9, 1.1, 1.1), com_fraction=(0.25 + 0.05) / 0.5)


def initial_configuration(arm: PlanarArm | None = None) -> np.ndarray:
    """q0 (4,) [rad] solving Table 5.4's initial values (elbow branch -1)."""
    arm = four_dof_arm() if arm is None else arm
    (xy, phi, q1) = TABLE_5_4["initial"]
    return arm.ik_4dof(xy[0], xy[1], phi, q1, elbow=-1)


def task_errors(arm: PlanarArm, q: np.ndarray) -> tuple[np.ndarray, float, float]:
    """(x_tilde_1 (2,) [m], x_tilde_2 [rad], x_tilde_3 [rad]) w.r.t. the goals of Table 5.4."""
    xy, phi, q1 = TABLE_5_4["goal"]
    pose = arm.tcp_pose(q)
    return pose[:2] - xy, float(pose[2] - phi), float(q[0] - q1)


def levels_525(arm: PlanarArm, q: np.ndarray, dq: np.ndarray, gains: Gains525) -> list[LevelInput]:
    """The three LevelInput of Table 5.4 evaluated with the model ``arm``."""
    e1, e2, e3 = task_errors(arm, q)
    J = arm.tcp_jacobian(q)
    Jd = tcp_jacobian_dot(arm, q, dq)
    J3 = np.zeros((1, 4))
    J3[0, 0] = 1.0
    return [
        LevelInput.quadratic(J[:2], e1, np.diag(gains.K1), np.diag(gains.D1), Jd[:2], name="tcp_xy"),
        LevelInput.quadratic(J[2:], [e2], [[gains.K2]], [[gains.D2]], Jd[2:], name="tcp_phi"),
        LevelInput.quadratic(J3, [e3], [[gains.K3]], [[gains.D3]], np.zeros((1, 4)), name="q1"),
    ]


class PlanarCompliance:
    """Controller (5.58) on a planar model: ``control(q, dq)`` -> :class:`MultiLevelOutput`."""

    def __init__(
        self,
        model: PlanarArm,
        gains: Gains525,
        coriolis_compensation: bool = True,
        gravity_model: PlanarArm | None = None,
    ) -> None:
        self.model = model
        self.gains = gains
        self.gravity_model = model if gravity_model is None else gravity_model
        self.ctrl = MultiLevelComplianceController(coriolis_compensation, gravity_compensation=False)

    def control(self, q: np.ndarray, dq: np.ndarray) -> MultiLevelOutput:
        """(5.58) without gravity at (q [rad], dq [rad/s]) with the controller's model."""
        M, _, _ = self.model.dynamics_terms(q, dq)
        C = coriolis_matrix(self.model, q, dq)
        out = self.ctrl.compute(M, C, np.zeros(4), dq, levels_525(self.model, q, dq, self.gains))
        return out

    def torque(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """Commanded joint torques (4,) [Nm]: (5.58) plus g(q) of ``gravity_model``."""
        return self.control(q, dq).tau + self.gravity_model.gravity_torque(q)


@dataclass(frozen=True)
class SimResult:
    """Time series of a Sec. 5.2.5 run (k samples).

    t (k,) [s]; q, dq (k, 4); errors (k, 4) = (x~, y~ [m], phi~ [rad], q1~ [rad]);
    S (k, 3) storages (5.64) [J] and S_dot (k, 3) (5.65) [W] evaluated with the controller's model;
    tau_p (k, 3, 4) level torques [Nm]; tau_mu (k, 4) [Nm];
    accel_coupling (k, 3, 3): [i, j] = norm of the task acceleration J_i M_true^-1 tau_p_j that level j's
    torque induces on level i (true plant inertia; zero for j > i if the hierarchy is dynamically consistent);
    v_coupling (k, 3, 3): the same in hierarchical coordinates, |(Lambda^-1 Z tau_p_j)_i| (controller model).
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    errors: np.ndarray
    S: np.ndarray
    S_dot: np.ndarray
    tau_p: np.ndarray
    tau_mu: np.ndarray
    accel_coupling: np.ndarray
    v_coupling: np.ndarray


def _diagnostics(plant: PlanarArm, ctrl: PlanarCompliance, q, dq):
    out = ctrl.control(q, dq)
    e1, e2, e3 = task_errors(plant, q)
    M_true = plant.mass_matrix(q)
    J = plant.tcp_jacobian(q)
    Js = [J[:2], J[2:], np.array([[1.0, 0, 0, 0]])]
    acc = np.array([[np.linalg.norm(Ji @ np.linalg.solve(M_true, tp)) for tp in out.tau_p] for Ji in Js])
    dec = decompose(ctrl.model.mass_matrix(q), [lv.J for lv in levels_525(ctrl.model, q, dq, ctrl.gains)])
    vc = np.zeros((3, 3))
    for j, tp in enumerate(out.tau_p):
        w = dec.J_bar_inv.T @ tp  # J_bar^-T tau
        for i, (s, L) in enumerate(zip(dec.slices, dec.Lambda_blocks)):
            vc[i, j] = np.linalg.norm(np.linalg.solve(L, w[s]))
    return out, np.array([*e1, e2, e3]), acc, vc


def simulate(
    sim: int,
    T: float = 2.0,
    dt: float = 1e-3,
    mode: str = "continuous",
    gravity_model: str = "controller",
    coriolis_compensation: bool = True,
    record_every: int = 1,
    diagnostics: bool = False,
) -> SimResult:
    """Run simulation ``sim`` in {1, 2, 3} of Sec. 5.2.5 for ``T`` [s] with step ``dt`` [s] (RK4).

    ``diagnostics`` also records the inter-level couplings (costs one more controller evaluation
    per recorded sample; NaN otherwise).
    """
    if sim not in TABLE_5_5:
        raise InvalidParameter("sim", f"unknown simulation {sim!r}; valid: {sorted(TABLE_5_5)}")
    if mode not in ("continuous", "zoh"):
        raise InvalidParameter("mode", f"unknown mode {mode!r}; valid: ['continuous', 'zoh']")
    if gravity_model not in ("controller", "true"):
        raise InvalidParameter("gravity_model", f"unknown {gravity_model!r}; valid: ['controller', 'true']")
    plant = four_dof_arm()
    model = wrong_model() if sim == 3 else plant
    ctrl = PlanarCompliance(model, TABLE_5_5[sim], coriolis_compensation, gravity_model=plant if gravity_model == "true" else model)
    q = initial_configuration(plant)
    dq = np.zeros(4)

    def f(q, dq, tau=None):
        tau = ctrl.torque(q, dq) if tau is None else tau
        return dq, plant.forward_dynamics(q, dq, tau)

    n_steps = round(T / dt)
    rec: dict[str, list] = {k: [] for k in ("t", "q", "dq", "e", "S", "Sd", "tp", "tm", "acc", "vc")}
    nan33 = np.full((3, 3), np.nan)
    for k in range(n_steps + 1):
        record = k % record_every == 0
        if record and diagnostics:
            out, e, acc, vc = _diagnostics(plant, ctrl, q, dq)
        else:
            out = ctrl.control(q, dq)
            e, acc, vc = np.array([*np.concatenate(task_errors(plant, q)[:1]), *task_errors(plant, q)[1:]]), nan33, nan33
        if record:
            vals = (k * dt, q, dq, e, out.storage_values, out.storage_rates, np.array(out.tau_p), out.tau_mu, acc, vc)
            for key, val in zip(rec, vals):
                rec[key].append(np.array(val))
        if k == n_steps:
            break
        tau0 = out.tau + ctrl.gravity_model.gravity_torque(q)  # torque at the start of the step
        held = None if mode == "continuous" else tau0
        k1 = f(q, dq, tau0)
        k2 = f(q + 0.5 * dt * k1[0], dq + 0.5 * dt * k1[1], held)
        k3 = f(q + 0.5 * dt * k2[0], dq + 0.5 * dt * k2[1], held)
        k4 = f(q + dt * k3[0], dq + dt * k3[1], held)
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        dq = dq + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    a = {k: np.array(v) for k, v in rec.items()}
    return SimResult(a["t"], a["q"], a["dq"], a["e"], a["S"], a["Sd"], a["tp"], a["tm"], a["acc"], a["vc"])


def settling_time(t: np.ndarray, err: np.ndarray, fraction: float = 0.02) -> float:
    """First time after which |err| stays below ``fraction`` of max |err| [s] (nan if never)."""
    a = np.abs(np.asarray(err))
    thr = fraction * a.max()
    above = np.flatnonzero(a > thr)
    if above.size == 0:
        return float(t[0])
    if above[-1] == a.size - 1:
        return float("nan")
    return float(t[above[-1] + 1])


def storage_settling(t: np.ndarray, S: np.ndarray, rel: float) -> float:
    """First time after which S stays below ``rel`` * S(0) [s] (nan if never)."""
    above = np.flatnonzero(rel * S[0] < S)
    if above.size == 0:
        return float(t[0])
    if above[-1] == S.size - 1:
        return float("nan")
    return float(t[above[-1] + 1])


__all__: Sequence[str] = (
    "TABLE_5_4",
    "TABLE_5_5",
    "Gains525",
    "PlanarCompliance",
    "SimResult",
    "initial_configuration",
    "levels_525",
    "settling_time",
    "simulate",
    "storage_settling",
    "task_errors",
    "wrong_model",
)
