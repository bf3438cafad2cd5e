"""Whole-body impedance on a kinematically controlled base through an admittance (thesis Sec. 5.1).

The velocity-controlled base realizes r_dot ~= r_dot_des (Fig. 5.1); the admittance (5.1)

    M_adm r_ddot_des + D_adm r_dot_des = tau_r_vir + tau_r_ext

turns the base part of the whole-body impedance torque into a base velocity command. The overall
dynamics (5.6) then has the non-symmetric inertia [[M_adm, 0], [M_qr, M_qq]]; the compensation (5.14)

    tau_comp = (0, M_qr r_ddot + C_qr r_dot + g_q),   r_ddot from (5.15),

restores the rigid-body form (5.16)-(5.20) with M_bar = diag(M_adm, M_qq), for which the storage
(5.21) V = 1/2 y_dot^T M_bar y_dot + V_imp has the rate (5.22) V_dot = y_dot^T tau_ext - y_dot^T D_bar y_dot.

Coordinates: y = (r, q) with the n_r = 3 planar base coordinates r = (x [m], y [m], yaw [rad]) first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameter
from .storage import AdmittanceControlOutput, AdmittanceStep, readonly

N_BASE = 3


def _positive3(key: str, values) -> tuple[float, float, float]:
    a = np.asarray(values, dtype=float).reshape(-1)
    if a.shape != (N_BASE,):
        raise InvalidParameter(key, f"expected {N_BASE} values (x, y, yaw), got {a.size}")
    if not (np.all(np.isfinite(a)) and np.all(a > 0)):
        raise InvalidParameter(key, f"all values must be finite and > 0, got {a.tolist()}")
    return tuple(float(x) for x in a)


@dataclass(frozen=True)
class AdmittanceParams:
    """Diagonal admittance (5.2), (5.3), validated at construction.

    Attributes:
        mass: (m_1, m_2, m_3) [kg, kg, kg m^2] virtual base mass and yaw inertia.
        damping: (d_1, d_2, d_3) [kg/s, kg/s, kg m^2/s] virtual damping.
    """

    mass: tuple[float, float, float]
    damping: tuple[float, float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _positive3("admittance.mass", self.mass))
        object.__setattr__(self, "damping", _positive3("admittance.damping", self.damping))

    @classmethod
    def from_gain(cls, mass, gain) -> AdmittanceParams:
        """Parameterize by inertia and static gain K_i = 1/d_i [m/(N s) | rad/(N m s)] (5.5)."""
        return cls(mass=mass, damping=tuple(1.0 / np.asarray(_positive3("admittance.gain", gain))))

    @property
    def M_adm(self) -> np.ndarray:
        """diag(m_i) (3, 3) (5.2)."""
        return np.diag(self.mass)

    @property
    def D_adm(self) -> np.ndarray:
        """diag(d_i) (3, 3) (5.3)."""
        return np.diag(self.damping)

    @property
    def gain(self) -> np.ndarray:
        """K_i = 1/d_i (5.5): steady-state velocity per unit virtual force."""
        return 1.0 / np.asarray(self.damping)

    @property
    def time_constant(self) -> np.ndarray:
        """T_i = m_i/d_i [s] of the low-pass filter (5.4), (5.5)."""
        return np.asarray(self.mass) / np.asarray(self.damping)

    def max_velocity(self, max_force) -> np.ndarray:
        """Steady-state |r_dot_i| = K_i |tau_i| reached at the maximum virtual force [m/s, rad/s] (5.4)."""
        return self.gain * np.abs(np.asarray(max_force, dtype=float))


#: Table 5.2 (experiments on Rollin' Justin).
TABLE_5_2_ADMITTANCE = AdmittanceParams(mass=(7.5, 7.5, 2.5), damping=(24.0, 24.0, 8.0))
#: The critical parameterization of Sec. 5.1.4 (unstable without compensation on the robot).
CRITICAL_ADMITTANCE = AdmittanceParams(mass=(3.0, 3.0, 1.0), damping=(21.0, 21.0, 7.0))


class BaseAdmittance:
    """Simulated base dynamics (5.1); its state r_dot_des is the base velocity command."""

    def __init__(self, params: AdmittanceParams, r_dot_des=None) -> None:
        self.params = params
        self._m = np.asarray(params.mass)
        self._d = np.asarray(params.damping)
        self._md = tuple((float(m), float(d)) for m, d in zip(params.mass, params.damping))  # for the float step
        self._v = np.zeros(N_BASE)
        self._decay_dt, self._decay = None, None
        self.reset(r_dot_des)

    def reset(self, r_dot_des=None) -> None:
        """Set r_dot_des (3,) [m/s, m/s, rad/s] (default zero)."""
        self._v = np.zeros(N_BASE) if r_dot_des is None else np.array(r_dot_des, dtype=float).reshape(N_BASE)

    @property
    def velocity(self) -> np.ndarray:
        """r_dot_des (3,), read-only view."""
        v = self._v.view()
        v.setflags(False)
        return v

    def acceleration(self, tau_r_vir, tau_r_ext=None) -> np.ndarray:
        """r_ddot = M_adm^-1 (tau_r_vir + tau_r_ext - D_adm r_dot_des), eq. (5.15)."""
        return np.array(self._acceleration(_force(tau_r_vir, tau_r_ext), self._v.tolist()))

    def step(self, tau_r_vir, dt: float, tau_r_ext=None) -> AdmittanceStep:
        """Advance (5.1) by ``dt`` [s] with the force held over the step (exact first-order solution).

        r_dot(t+dt) = e^{-dt/T} r_dot(t) + (1 - e^{-dt/T}) K f, T = m/d, K = 1/d (5.4), (5.5).
        """
        if not dt > 0:
            raise InvalidParameter("dt", f"must be > 0, got {dt}")
        a = self._advance(_force(tau_r_vir, tau_r_ext), dt)
        return AdmittanceStep(base_velocity_command=readonly(self._v), r_ddot=readonly(a))

    def _advance(self, f: list[float], dt: float) -> list[float]:
        """The exact step of ``step`` for the force ``f`` (3 floats: float arithmetic, no 3-vector numpy
        calls in the control cycle); returns r_ddot (5.15) at the r_dot_des before the step."""
        if dt != self._decay_dt:  # e^{-dt/T}, once per period
            self._decay_dt, self._decay = dt, np.exp(-dt * self._d / self._m).tolist()
        v = self._v.tolist()
        a = self._acceleration(f, v)
        self._v = np.array([e * vi + (1.0 - e) * fi / d for e, fi, vi, (_, d) in zip(self._decay, f, v, self._md)])
        return a

    def _acceleration(self, f: list[float], v: list[float]) -> list[float]:
        """(5.15) on floats: r_ddot_i = (f_i - d_i v_i) / m_i for the force ``f`` at r_dot_des = ``v``."""
        return [(fi - d * vi) / m for fi, vi, (m, d) in zip(f, v, self._md)]


def _force(tau_r_vir, tau_r_ext=None) -> list[float]:
    """tau_r_vir + tau_r_ext (3 floats; no external wrench: None) -- the right-hand side of (5.1)."""
    f = np.asarray(tau_r_vir, dtype=float).reshape(N_BASE).tolist()
    if tau_r_ext is not None:
        f = [a + b for a, b in zip(f, np.asarray(tau_r_ext, dtype=float).reshape(N_BASE).tolist())]
    return f


def impedance_torque(J: np.ndarray, x_err: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, float]:
    """tau_imp = -J^T K x_tilde (5.10) (n,) [N | Nm] and V_imp = 1/2 x_tilde^T K x_tilde (5.9) [J]."""
    x = np.asarray(x_err, dtype=float).reshape(-1)
    Kx = np.asarray(K, dtype=float) @ x
    return -np.asarray(J, dtype=float).T @ Kx, 0.5 * float(x @ Kx)


def compensation_torque(
    M: np.ndarray, C: np.ndarray, g: np.ndarray, y_dot: np.ndarray, r_ddot: np.ndarray, n_r: int = N_BASE
) -> np.ndarray:
    """Upper-body part of tau_comp (5.14): M_qr r_ddot + C_qr r_dot + g_q, (n_q,) [Nm].

    ``M``, ``C`` (n, n) and ``g`` (n,) of the whole robot in y = (r, q); ``r_ddot`` from (5.15).
    """
    r_dot = np.asarray(y_dot, dtype=float)[:n_r]
    return M[n_r:, :n_r] @ r_ddot + C[n_r:, :n_r] @ r_dot + g[n_r:]


def admittance_storage(M_adm: np.ndarray, M_qq: np.ndarray, y_dot: np.ndarray, V_imp: float, n_r: int = N_BASE) -> tuple[float, float]:
    """Storage (5.21): returns (kinetic 1/2 y_dot^T M_bar y_dot, total V) [J], M_bar = diag(M_adm, M_qq) (5.17)."""
    yd = np.asarray(y_dot, dtype=float)
    r, q = yd[:n_r], yd[n_r:]
    kin = 0.5 * (r @ M_adm @ r + q @ M_qq @ q)
    return float(kin), float(kin + V_imp)


def admittance_storage_rate(
    D_adm: np.ndarray, D_qq: np.ndarray, y_dot: np.ndarray, tau_ext: np.ndarray | None = None, n_r: int = N_BASE
) -> float:
    """V_dot = y_dot^T tau_rq,ext - y_dot^T D_bar y_dot, eq. (5.22) [W], D_bar = diag(D_adm, D_qq) (5.19)."""
    yd = np.asarray(y_dot, dtype=float)
    r, q = yd[:n_r], yd[n_r:]
    rate = -(r @ D_adm @ r + q @ D_qq @ q)
    if tau_ext is not None:
        rate += yd @ np.asarray(tau_ext, dtype=float)
    return float(rate)


class AdmittanceImpedanceController:
    """Whole-body impedance (5.12) or (5.13) on an admittance-controlled base, one call per cycle.

    Args:
        params: the admittance (5.1)-(5.3).
        compensate: add the coupling compensation M_qr r_ddot + C_qr r_dot of (5.14) (True = (5.13)).
        gravity_compensation: add g_q. (5.14) contains g_q; the uncompensated law (5.12) of the
            thesis has none, but a real upper body always compensates gravity, so the Justin
            experiments keep it on in both cases and switch only the coupling terms.
    """

    def __init__(self, params: AdmittanceParams, compensate: bool = True, gravity_compensation: bool = True) -> None:
        self.params = params
        self.compensate = bool(compensate)
        self.gravity_compensation = bool(gravity_compensation)
        self.admittance = BaseAdmittance(params)
        self._M_adm, self._D_adm = params.M_adm, params.D_adm

    def update(
        self,
        M: np.ndarray,
        C: np.ndarray,
        g: np.ndarray,
        y_dot: np.ndarray,
        tau_imp: np.ndarray,
        V_imp: float,
        D_qq: np.ndarray,
        dt: float,
        tau_r_ext=None,
        storage: bool = True,
        C_r_dot: np.ndarray | None = None,
    ) -> AdmittanceControlOutput:
        """Compute the upper-body torques, then advance the admittance by ``dt`` [s].

        ``M``, ``C`` (n, n), ``g`` (n,) in y = (r, q); ``y_dot`` (n,) measured; ``tau_imp`` (n,) from
        (5.10) (e.g. :func:`impedance_torque`, summed over tasks); ``D_qq`` (n_q, n_q) upper-body
        damping (5.11); ``tau_r_ext`` measured base wrench (zero if the base has no sensor).
        ``storage=False`` skips (5.21), (5.22): storage, kinetic and storage_rate are NaN then.
        ``C_r_dot`` (n,): C (r_dot, 0) when the caller has it without C (e.g.
        ``RobotState.coriolis_product``, two RNEA passes instead of the (n, n) matrix); its q rows are
        the C_qr r_dot of (5.14), and ``C`` is then not read (may be None).
        """
        n_r = N_BASE
        if not dt > 0:
            raise InvalidParameter("dt", f"must be > 0, got {dt}")
        y_dot = np.asarray(y_dot, dtype=float)
        tau_imp = np.asarray(tau_imp, dtype=float)
        tau_r_vir = readonly(tau_imp[:n_r])  # (5.12): base part of the impedance
        adm = self.admittance
        r_dot, q_dot = y_dot[:n_r], y_dot[n_r:]
        r_ddot = np.array(adm._advance(_force(tau_r_vir, tau_r_ext), dt))  # (5.15), then (5.1) advanced by dt
        comp = None
        if self.compensate:
            coupling = C[n_r:, :n_r] @ r_dot if C_r_dot is None else np.asarray(C_r_dot, dtype=float)[n_r:]
            comp = M[n_r:, :n_r] @ r_ddot + coupling  # (5.14) without g_q
        if self.gravity_compensation:
            g_q = np.asarray(g, dtype=float)[n_r:]
            comp = g_q.copy() if comp is None else comp + g_q
        if comp is None:
            comp = np.zeros(y_dot.size - n_r)
        tau_q = tau_imp[n_r:] - D_qq @ q_dot + comp  # (5.11)-(5.13)
        if storage:
            kin = 0.5 * (r_dot @ self._M_adm @ r_dot + q_dot @ M[n_r:, n_r:] @ q_dot)  # (5.21)
            rate = -(r_dot @ self._D_adm @ r_dot + q_dot @ D_qq @ q_dot)  # (5.22), tau_ext = 0
        else:
            kin = rate = math.nan
        for a in (r_ddot, comp, tau_q):
            a.setflags(False)
        out = _new(AdmittanceControlOutput)  # = AdmittanceControlOutput(...), without the frozen setattr
        out.__dict__.update(tau_r_vir=tau_r_vir, tau_q=tau_q, tau_comp=comp, r_ddot=r_ddot, storage=float(kin + V_imp),
                            kinetic=float(kin), potential=float(V_imp), storage_rate=float(rate),
                            base_velocity_command=readonly(adm._v))
        return out


_new = object.__new__
