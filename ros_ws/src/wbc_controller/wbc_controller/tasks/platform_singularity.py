"""Singularity avoidance for nonholonomic wheeled platforms with variable footprint (Sec. 3.2).

Body-frame platform velocity (x_dot, y_dot) [m/s] and yaw rate theta_dot [rad/s]:

    v = sqrt(x_dot^2 + y_dot^2)                                           (3.26)
    gamma = arctan2(sgn(theta_dot) x_dot, -sgn(theta_dot) y_dot)          (3.27)
    p_icr = v / |theta_dot| (cos gamma, sin gamma)  [m, body frame]       (3.25)
    p_icr_dot = J_sap (gamma_dot, theta_ddot) + dp/dv v_dot,  det J_sap = v^2 / theta_dot^3   (3.28), (3.29)

Repulsion of the ICR from the nearest wheel (3.30)-(3.36): F_sap from the cubic field (3.8) of
d_sap = |p_icr - p_wheel|, eta = (p_icr - p_wheel) / d_sap,
(gamma_dot, theta_ddot)_sap = J_sap^-1 eta F_sap * 1 m/(Ns) (3.32) and the translational
accelerations keeping v constant (x_ddot, y_ddot)_sap = gamma_dot_sap (-y_dot, x_dot) (3.36).
Leg admittance of the nearest wheel (3.37)-(3.40):
m_w lambda_ddot + d_w lambda_dot + c1 (lambda - lambda_0)^3 = F_w, F_w = -eta^T l F_sap.
The loop back to the nominal trajectory (Fig. 3.10) adds PD feedback on the base error once the
ICR has left the potential field.  Output: base and leg acceleration commands (not a torque
task: the platform is kinematically controlled, Sec. 2.3, 5.1.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from .base import check_positive

_new = object.__new__


@dataclass(frozen=True)
class Icr:
    """Instantaneous center of rotation (body frame).

    Attributes:
        p: (2,) p_icr [m] (+-inf components for pure translation; 0 for pure rotation).
        radius: r_icr = v / |theta_dot| [m] (inf for theta_dot = 0).
        gamma: direction [rad] (3.27).
        v: translational speed [m/s] (3.26).
    """

    p: np.ndarray
    radius: float
    gamma: float
    v: float


def icr(x_dot: float, y_dot: float, theta_dot: float) -> Icr:
    """ICR of a platform moving with body-frame velocity (x_dot, y_dot) [m/s], yaw rate [rad/s] (3.25)-(3.27)."""
    v = math.hypot(x_dot, y_dot)
    sgn = math.copysign(1.0, theta_dot) if theta_dot != 0.0 else 0.0
    gamma = math.atan2(sgn * x_dot, -sgn * y_dot)
    if theta_dot == 0.0:
        if v == 0.0:
            return Icr(np.zeros(2), 0.0, gamma, 0.0)
        # pure translation: the ICR lies at infinity, perpendicular to the motion (theta_dot -> 0+)
        g = math.atan2(x_dot, -y_dot)
        return Icr(
            np.array(
                [
                    math.copysign(math.inf, math.cos(g)) if abs(math.cos(g)) > 1e-15 else 0.0,
                    math.copysign(math.inf, math.sin(g)) if abs(math.sin(g)) > 1e-15 else 0.0,
                ]
            ),
            math.inf,
            g,
            v,
        )
    r = v / abs(theta_dot)
    c = _new(Icr)  # = Icr(p, r, gamma, v) without the frozen dataclass' per-field __setattr__
    c.__dict__.update(p=np.array([r * math.cos(gamma), r * math.sin(gamma)]), radius=r, gamma=gamma, v=v)
    return c


def j_sap(v: float, gamma: float, theta_dot: float) -> np.ndarray:
    """(2, 2) J_sap = [dp_icr/dgamma, dp_icr/dtheta_dot] (3.28); det = v^2 / theta_dot^3 (3.29)."""
    s = math.copysign(1.0, theta_dot)
    a = abs(theta_dot)
    cg, sg = math.cos(gamma), math.sin(gamma)
    return np.array(
        [
            [-v * sg / a, -s * v * cg / theta_dot**2],
            [v * cg / a, -s * v * sg / theta_dot**2],
        ]
    )


def dp_icr_dv(gamma: float, theta_dot: float) -> np.ndarray:
    """(2,) dp_icr / dv = (cos gamma, sin gamma) / |theta_dot| (second part of (3.28))."""
    return np.array([math.cos(gamma), math.sin(gamma)]) / abs(theta_dot)


def gamma_rate(x_dot: float, y_dot: float, x_ddot: float, y_ddot: float) -> float:
    """gamma_dot = (x_dot y_ddot - y_dot x_ddot) / (x_dot^2 + y_dot^2) (3.33)."""
    return (x_dot * y_ddot - y_dot * x_ddot) / (x_dot * x_dot + y_dot * y_dot)


@dataclass(frozen=True)
class PlatformCommand:
    """Output of one cycle of the platform singularity avoidance.

    Attributes:
        acc_sap: (3,) (x_ddot, y_ddot, theta_ddot)_sap in the body frame [m/s^2, rad/s^2] (3.32), (3.36).
        leg_acc: (n_wheels,) lambda_ddot_sap [m/s^2] (3.40).
        icr: the ICR of this cycle.
        d_sap: distance ICR - nearest wheel [m] (3.30) (inf if undefined).
        nearest_wheel: index of the nearest wheel (-1 if none).
        force: F_sap [N] (3.8)-(3.10) field; active: F_sap > 0.
        potential: V_sap [J].
    """

    acc_sap: np.ndarray
    leg_acc: np.ndarray
    icr: Icr
    d_sap: float
    nearest_wheel: int
    force: float
    potential: float
    active: bool


class PlatformSingularityAvoidance:
    """Repel the ICR from the steering axes (3.30)-(3.36) and the wheels from the ICR (3.37)-(3.40).

    Args:
        wheel_positions: (w, 2) nominal wheel contact points in the body frame [m] (lambda = lambda_0).
        leg_directions: (w, 2) unit leg directions l (3.39) (zeros = fixed leg).
        d0: field extension [m]; f_max: F_sap at d_sap = 0 [N] (converted by 1 m/(Ns)).
        leg_mass, leg_damping, leg_c1: m_w [kg], d_w [Ns/m], c1 [N/m^3] of (3.37)-(3.38).
        loop_bandwidth: omega [rad/s] of the loop back to the nominal trajectory (Fig. 3.10):
            double closed-loop pole at -omega, i.e. k_d = 2 omega, k_p = omega^2.
    """

    def __init__(
        self,
        wheel_positions,
        leg_directions=None,
        d0: float = 0.2,
        f_max: float = 2.0,
        leg_mass: float = 10.0,
        leg_damping: float = 100.0,
        leg_c1: float = 1.0e5,
        loop_bandwidth: float = 2.0,
    ) -> None:
        P = np.array(wheel_positions, dtype=float)
        if P.ndim != 2 or P.shape[1] != 2 or P.shape[0] == 0 or not np.all(np.isfinite(P)):
            raise ConfigError("platform.wheels", f"expected (w, 2) finite wheel positions, got {wheel_positions!r}")
        L = np.zeros_like(P) if leg_directions is None else np.array(leg_directions, dtype=float)
        if L.shape != P.shape:
            raise ConfigError("platform.leg_directions", f"expected shape {P.shape}, got {L.shape}")
        for a in (P, L):  # constant (read-only properties): the per-cycle lists below cannot go stale
            a.setflags(False)
        self._P, self._L = P, L
        self._wheels = list(zip(P.tolist(), L.tolist()))  # ((x0, y0), (lx, ly)) per wheel
        self.d0 = check_positive(d0, "platform.d0")
        self.f_max = check_positive(f_max, "platform.f_max")
        self.m_w = check_positive(leg_mass, "platform.leg_mass")
        self.d_w = check_positive(leg_damping, "platform.leg_damping", allow_zero=True)
        self.c1 = check_positive(leg_c1, "platform.leg_c1", allow_zero=True)
        w = check_positive(loop_bandwidth, "platform.loop_bandwidth")
        self.kp, self.kd = w * w, 2.0 * w
        self.leg_deflection = np.zeros(P.shape[0])  # lambda_sap - lambda_0 [m]
        self.leg_rate = np.zeros(P.shape[0])  # lambda_dot_sap [m/s]
        self.was_active = False

    @classmethod
    def from_robot(cls, robot: RobotModel, **kwargs) -> PlatformSingularityAvoidance:
        """Wheel positions and leg directions from the robot YAML ``platform`` section."""
        pc = robot.config.platform
        if pc is None:
            raise ConfigError("robot.platform", "the robot YAML has no 'platform' section")
        return cls([w.position for w in pc.wheels], [w.leg_direction for w in pc.wheels], **kwargs)

    @property
    def wheel_positions(self) -> np.ndarray:
        """(w, 2) nominal wheel contact points p_0 [m] (read-only)."""
        return self._P

    @property
    def leg_directions(self) -> np.ndarray:
        """(w, 2) unit leg directions l (read-only)."""
        return self._L

    def wheel_points(self) -> np.ndarray:
        """(w, 2) current wheel contact points p_wheel = p_0 + (lambda - lambda_0) l [m]."""
        return self.wheel_positions + self.leg_deflection[:, None] * self.leg_directions

    def compute(self, x_dot: float, y_dot: float, theta_dot: float) -> PlatformCommand:
        """Singularity-avoidance accelerations for the body-frame velocity (3.25)-(3.40).

        Scalar arithmetic on Python floats (a handful of wheels): the same formulas as
        ``wheel_points``, ``j_sap`` and ``_leg_acc_free``, without per-cycle small-array overhead.
        """
        c = icr(x_dot, y_dot, theta_dot)
        lams = self.leg_deflection.tolist()
        if theta_dot == 0.0 or c.v == 0.0:  # pure translation (ICR at infinity) / rotation (center)
            return PlatformCommand(np.zeros(3), self._leg_acc_free(lams), c, math.inf, -1, 0.0, 0.0, False)
        px, py = c.p.tolist()
        k, d, wx, wy = -1, math.inf, 0.0, 0.0
        for i, (lam, ((x0, y0), (lx, ly))) in enumerate(zip(lams, self._wheels)):  # nearest wheel (3.30)
            x, y = x0 + lam * lx, y0 + lam * ly  # p_wheel = p_0 + (lambda - lambda_0) l
            di = math.hypot(px - x, py - y)
            if di < d:
                k, d, wx, wy = i, di, x, y
        s = self.d0 - d
        if s <= 0.0 or d == 0.0:
            return PlatformCommand(np.zeros(3), self._leg_acc_free(lams), c, d, k, 0.0, 0.0, False)
        F = self.f_max / (self.d0 * self.d0) * s * s  # (3.10)
        V = F * s / 3.0  # (3.8)
        ex, ey = (px - wx) / d, (py - wy) / d  # eta (3.31)
        # J_sap (3.28), as in j_sap()
        v, sg, at = c.v, math.copysign(1.0, theta_dot), abs(theta_dot)
        cg, sn = math.cos(c.gamma), math.sin(c.gamma)
        a, b = -v * sn / at, -sg * v * cg / theta_dot**2
        cc, dd = v * cg / at, -sg * v * sn / theta_dot**2
        det = a * dd - b * cc  # = v^2 / theta_dot^3 (3.29), != 0 here
        fx, fy = ex * F * 1.0, ey * F * 1.0  # 1 m/(Ns)
        g_dot = (dd * fx - b * fy) / det  # J_sap^-1 eta F (3.32)
        th_dd = (-cc * fx + a * fy) / det
        acc = np.array([-g_dot * y_dot, g_dot * x_dot, th_dd])  # (3.36)
        lx, ly = self._wheels[k][1]
        leg = self._leg_acc_free(lams)
        leg[k] += -(ex * lx + ey * ly) * F / self.m_w  # F_w of the nearest wheel (3.39), (3.40)
        cmd = _new(PlatformCommand)  # = PlatformCommand(acc, leg, c, d, k, F, V, True), cheaper
        cmd.__dict__.update(acc_sap=acc, leg_acc=leg, icr=c, d_sap=d, nearest_wheel=k, force=F, potential=V, active=True)
        return cmd

    def _leg_acc_free(self, lams: list[float]) -> np.ndarray:
        """lambda_ddot_sap = (F_w - d_w lambda_dot - c1 (lambda - lambda_0)^3) / m_w (3.40) for
        F_w = 0, given the deflections ``lams`` (= leg_deflection as a list)."""
        d_w, c1, m_w = self.d_w, self.c1, self.m_w
        return np.array([(-d_w * r - c1 * lam**3) / m_w for r, lam in zip(self.leg_rate.tolist(), lams)])

    def step_legs(self, leg_acc: np.ndarray, dt: float) -> None:
        """Integrate the leg admittance (3.37) over ``dt`` [s] (semi-implicit Euler)."""
        self.leg_rate = self.leg_rate + dt * np.asarray(leg_acc)
        self.leg_deflection = self.leg_deflection + dt * self.leg_rate

    def base_acceleration(
        self,
        r: np.ndarray,
        r_dot: np.ndarray,
        r_ref: np.ndarray,
        r_dot_ref: np.ndarray,
        r_ddot_ref: np.ndarray,
    ) -> tuple[np.ndarray, PlatformCommand]:
        """World-frame base acceleration command (Fig. 3.10) for r = (x, y, yaw).

        r_ddot = r_ddot_ref + R(yaw) r_ddot_sap + (k_p e + k_d e_dot, only outside the field),
        with e = r_ref - r.  Returns (r_ddot (3,), the PlatformCommand).
        """
        r, r_dot = np.asarray(r, float), np.asarray(r_dot, float)
        th = r[2]
        c, s = math.cos(th), math.sin(th)
        vb = np.array([c * r_dot[0] + s * r_dot[1], -s * r_dot[0] + c * r_dot[1]])  # body velocity
        cmd = self.compute(vb[0], vb[1], r_dot[2])
        a_sap = np.array([c * cmd.acc_sap[0] - s * cmd.acc_sap[1], s * cmd.acc_sap[0] + c * cmd.acc_sap[1], cmd.acc_sap[2]])
        acc = np.asarray(r_ddot_ref, float) + a_sap
        if not cmd.active:
            e = np.asarray(r_ref, float) - r
            e[2] = (e[2] + math.pi) % (2.0 * math.pi) - math.pi
            acc = acc + self.kp * e + self.kd * (np.asarray(r_dot_ref, float) - r_dot)
        self.was_active = cmd.active
        return acc, cmd
