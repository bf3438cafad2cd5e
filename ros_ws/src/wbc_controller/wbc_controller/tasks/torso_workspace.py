"""Torso workspace of a tendon-coupled torso (Sec. 3.3, (3.41)-(3.53), App. A).

Torso center point in the torso's X-Z plane (3.42), u(a) = (sin a, cos a):

    p_t = l_t2 u(q_t2) + l_t3 u(q_t2 + q_t3),   J_t = dp_t / d(q_t2, q_t3)     (3.43)

Boundaries (all circles/lines in the X-Z plane, angles about their centers measured like u):

* kinematic (Table 3.2 mapped by (3.42); Table A.1): the six joint constraints
  q_t2 >= -90 deg, q_t3 <= 135 deg, q_t2 + q_t3 <= 135 deg, q_t2 <= 90 deg, q_t3 >= 0,
  q_t2 + q_t3 >= 0 are the arcs 1..6;
* dynamic, torque of joint 2 (3.48): straight lines -x sin(a) - z cos(a) = tau_t2,lim / F_load;
* dynamic, torque of joint 3 (3.49)-(3.52), Table A.2: circles of radius l_t2 about
  l_t3 u(alpha +- arccos(-tau_t3,lim / (F_load l_t3))) (semicircles with q_t3 >= 0).

Each boundary b gives a signed distance d_b [m] of p_t (positive on the admissible side, the side
decided exactly in joint space) with gradient n_b; the repulsive field (3.8) with (d0, F_max) acts
on d_b < d0 (the thesis experiment's "maximum stiffness 1000 N/m, d0 = 0.1 m" is
F_max = k_max d0 / 2 = 50 N).  Rows: active boundaries only, x = d_b, J_b = n_b^T J_t (columns of
q_t2, q_t3 in y), F = F_rep(d_b) - D d_b_dot with per-boundary damping 2 xi sqrt(m_b k_b) from the
reflected mass in the constraint direction and the potential's stiffness (3.53).  Gravity
compensation (the + g(q) of (3.53)) is not part of the task.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..damping import check_damping_ratio
from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from ..model.state import RobotState
from ..readonly_arrays import ones as ones_readonly
from .base import Task, TaskEvaluation, check_positive, diag_pair_readonly, new_evaluation

DEG = math.pi / 180.0


def _u(a: float) -> np.ndarray:
    return np.array([math.sin(a), math.cos(a)])


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Arc:
    """Boundary arc: center (x, z) [m], radius [m], angular range [rad] about the center (u convention).

    ``side(q2, phi)`` > 0 on the admissible side (phi = q_t2 + q_t3), evaluated in joint space.
    """

    name: str
    center: tuple[float, float]
    radius: float
    angle_range: tuple[float, float]
    kind: str  # "inside" | "outside" | "joint" (side from joint constraint)
    # joint-space constraint value (>= 0 admissible):
    # side_q2 q2 + side_q3 q3 + side_phi wrap(phi - phi_ref) + side_offset  [rad]
    side_q2: float = 0.0
    side_q3: float = 0.0
    side_phi: float = 0.0
    phi_ref: float = 0.0
    side_offset: float = 0.0

    def side(self, q2: float, q3: float) -> float:
        return self.side_q2 * q2 + self.side_q3 * q3 + self.side_phi * _wrap(q2 + q3 - self.phi_ref) + self.side_offset

    def distance(self, px: float, pz: float) -> tuple[float, float, float]:
        """Unsigned distance [m] of (px, pz) to the arc and its gradient (unit vector, x and z)."""
        cx, cz = self.center
        rx, rz = px - cx, pz - cz
        rho = math.hypot(rx, rz)
        lo, hi = self.angle_range
        if rho > 1e-12 and (math.atan2(rx, rz) - lo) % (2.0 * math.pi) <= (hi - lo):
            s = 1.0 if rho >= self.radius else -1.0
            return abs(rho - self.radius), s * rx / rho, s * rz / rho
        best = (math.inf, 0.0, 0.0)
        for a in (lo, hi):  # nearest end point of the arc
            ex, ez = px - (cx + self.radius * math.sin(a)), pz - (cz + self.radius * math.cos(a))
            dist = math.hypot(ex, ez)
            if dist < best[0]:
                best = (dist, ex / max(dist, 1e-12), ez / max(dist, 1e-12))
        return best


@dataclass(frozen=True)
class Line:
    """Boundary line n^T p = offset with unit normal n; admissible side n^T p <= offset."""

    name: str
    normal: tuple[float, float]
    offset: float


def kinematic_arcs(l2: float, l3: float) -> list[Arc]:
    """The six arcs of Table A.1 (Fig. 3.15b) for link lengths l_t2, l_t3 [m]."""
    r2 = math.sqrt(l2 * l2 + l3 * l3 - math.sqrt(2.0) * l2 * l3)
    beta = math.atan2(l3 * math.sin(135 * DEG), l2 + l3 * math.cos(135 * DEG))  # angle of p at q_t2 = 0
    c3 = l3 * _u(135 * DEG)
    return [
        # arc 1: q_t2 = -90 deg, phi in [0, 45] deg                     side: q2 + 90 deg >= 0
        Arc("kin_1_q2_min", (-l2, 0.0), l3, (0.0, 45 * DEG), "joint", side_q2=1.0, side_offset=90 * DEG),
        # arc 2: q_t3 = 135 deg, q_t2 in [-90, 0] deg                    side: 135 deg - q3 >= 0
        Arc("kin_2_q3_max", (0.0, 0.0), r2, (-90 * DEG + beta, beta), "joint", side_q3=-1.0, side_offset=135 * DEG),
        # arc 3: q_t2 + q_t3 = 135 deg, q_t2 in [0, 90] deg              side: 135 deg - phi >= 0
        Arc("kin_3_phi_max", (float(c3[0]), float(c3[1])), l2, (0.0, 90 * DEG), "joint", side_phi=-1.0, phi_ref=135 * DEG),
        # arc 4: q_t2 = 90 deg, phi in [90, 135] deg                     side: 90 deg - q2 >= 0
        Arc("kin_4_q2_max", (l2, 0.0), l3, (90 * DEG, 135 * DEG), "joint", side_q2=-1.0, side_offset=90 * DEG),
        # arc 5: q_t3 = 0, q_t2 in [0, 90] deg                           side: q3 >= 0
        Arc("kin_5_q3_min", (0.0, 0.0), l2 + l3, (0.0, 90 * DEG), "joint", side_q3=1.0),
        # arc 6: q_t2 + q_t3 = 0, q_t2 in [-90, 0] deg                   side: phi >= 0
        Arc("kin_6_phi_min", (0.0, l3), l2, (-90 * DEG, 0.0), "joint", side_phi=1.0),
    ]


def torque3_arcs(l2: float, l3: float, f_load: float, alpha: float, tau3_min: float, tau3_max: float) -> list[Arc]:
    """Dynamic boundaries of torso joint 3 (3.49)-(3.52), Table A.2 (empty where |arg| > 1).

    Center l_t3 u(phi_b), phi_b = alpha +- arccos(-tau / (F_load l_t3)), radius l_t2; the arc is the
    half with q_t3 = phi_b - q_t2 >= 0 and |q_t2| <= 90 deg.  ``kind`` follows Table A.2:
    tau_min/+ inside, tau_min/- outside, tau_max/+ outside, tau_max/- inside.
    """
    arcs = []
    for lim_name, tau, kinds in (("min", tau3_min, ("inside", "outside")), ("max", tau3_max, ("outside", "inside"))):
        c = -tau / (f_load * l3)
        if not -1.0 <= c <= 1.0:
            continue
        a = math.acos(c)
        for sgn, kind in zip((1.0, -1.0), kinds):
            phi_b = _wrap(alpha + sgn * a)
            if not 0.0 <= phi_b <= 135 * DEG:
                continue  # the circle does not meet the kinematic workspace
            lo, hi = max(-90 * DEG, phi_b - 135 * DEG), min(90 * DEG, phi_b)
            center = l3 * _u(phi_b)
            # joint-space side with delta = wrap(phi - alpha): tau_max band |delta| <= a,
            # tau_min outside |delta| >= a (a union, see TorsoWorkspace.boundary_distances)
            arcs.append(
                Arc(
                    f"tau3_{lim_name}_{'+' if sgn > 0 else '-'}",
                    (float(center[0]), float(center[1])),
                    l2,
                    (lo, hi),
                    kind,
                    side_phi=-sgn if lim_name == "max" else sgn,
                    phi_ref=alpha,
                    side_offset=a if lim_name == "max" else -a,
                )
            )
    return arcs


def torque2_lines(f_load: float, alpha: float, tau2_min: float, tau2_max: float) -> list[Line]:
    """Dynamic boundaries of torso joint 2 (3.48): tau_t2 / F_load = -x sin(alpha) - z cos(alpha)."""
    n = (-math.sin(alpha), -math.cos(alpha))
    return [
        Line("tau2_max", n, tau2_max / f_load),  # n^T p <= tau_max / F
        Line("tau2_min", (-n[0], -n[1]), -tau2_min / f_load),  # n^T p >= tau_min / F
    ]


class TorsoWorkspace(Task):
    """Repulsion of the torso center point from the kinematic and dynamic workspace boundaries.

    Args:
        d0: activation distance [m] (experiment: 0.1 m); f_max: force at d = 0 [N].
        load_force: F_t,load [N] (3.44); load_angle: alpha [rad] (90 deg = vertical load).
        tau2_limits, tau3_limits: (min, max) [Nm] of torso joints 2 and 3 (3.46), (3.47);
            None disables the dynamic constraints of that joint.
        kinematic: include the kinematic arcs (Table A.1).
    """

    def __init__(
        self,
        robot: RobotModel,
        d0: float = 0.1,
        f_max: float = 50.0,
        damping_ratio: float = 0.3,
        load_force: float = 470.0,
        load_angle: float = 90 * DEG,
        tau2_limits=(-140.0, 140.0),
        tau3_limits=(-140.0, 140.0),
        kinematic: bool = True,
        name: str = "torso_workspace",
    ) -> None:
        self.name = name
        if robot.config.torso is None:
            raise ConfigError("robot.torso", "the robot YAML has no 'torso' section")
        self.robot = robot
        tc = robot.config.torso
        self.i2 = robot.joint_index(tc.joints[0], key="robot.torso.joints[0]")
        self.i3 = robot.joint_index(tc.joints[1], key="robot.torso.joints[1]")
        self.l2, self.l3 = tc.lengths
        self.d0 = check_positive(d0, f"{name}.d0")
        self.f_max = check_positive(f_max, f"{name}.f_max")
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        self.kinematic = bool(kinematic)
        self.tau2_limits = None if tau2_limits is None else _interval(tau2_limits, f"{name}.tau2_limits")
        self.tau3_limits = None if tau3_limits is None else _interval(tau3_limits, f"{name}.tau3_limits")
        self.set_load(load_force, load_angle)
        n = robot.nv
        z = [np.zeros(0), np.zeros((0, n)), np.zeros(n), np.zeros((0, 0))]
        for a in z:
            a.setflags(False)
        self._empty = TaskEvaluation(name, z[0], z[1], z[0], z[0], z[2], 0.0, float("inf"), z[3], z[3], z[0])
        self.active_boundaries: tuple[str, ...] = ()

    def set_load(self, load_force: float, load_angle: float) -> None:
        """Update the load F_t (3.44) [N], alpha [rad] and recompute the dynamic boundaries."""
        self.f_load = check_positive(load_force, f"{self.name}.load_force")
        self.alpha = float(load_angle)
        arcs = kinematic_arcs(self.l2, self.l3) if self.kinematic else []
        self.tau3_arcs = torque3_arcs(self.l2, self.l3, self.f_load, self.alpha, *self.tau3_limits) if self.tau3_limits else []
        self.arcs = arcs + self.tau3_arcs
        self.lines = torque2_lines(self.f_load, self.alpha, *self.tau2_limits) if self.tau2_limits else []
        self._arc_data, self._arc_src, self._line_src = self._flatten_arcs(), self.arcs, self.lines

    def _flatten_arcs(self) -> list[tuple]:
        """Per arc the constants of ``Arc.distance`` / ``Arc.side`` as one flat tuple (per-cycle
        loop without attribute lookups or method calls; same arithmetic, same results); also the
        positions of the tau3_min arcs in that list and the lines as (name, nx, nz, offset)."""
        out = []
        for a in self.arcs:
            (cx, cz), r, (lo, hi) = a.center, a.radius, a.angle_range
            ends = tuple((cx + r * math.sin(e), cz + r * math.cos(e)) for e in (lo, hi))
            out.append((a.name, cx, cz, r, lo, hi - lo, ends, a.side_q2, a.side_q3, a.side_phi, a.phi_ref, a.side_offset))
        self._min_arcs = [k for k, a in enumerate(self.arcs) if a.name.startswith("tau3_min")]
        self._line_data = [(ln.name, *ln.normal, ln.offset) for ln in self.lines]
        return out

    def center_point(self, q2: float, q3: float) -> tuple[np.ndarray, np.ndarray]:
        """p_t (3.42) [m] and J_t (3.43) (2, 2)."""
        phi = q2 + q3
        p = self.l2 * _u(q2) + self.l3 * _u(phi)
        Jt = np.array(
            [
                [self.l2 * math.cos(q2) + self.l3 * math.cos(phi), self.l3 * math.cos(phi)],
                [-self.l2 * math.sin(q2) - self.l3 * math.sin(phi), -self.l3 * math.sin(phi)],
            ]
        )
        return p, Jt

    def joint_torques(self, q2: float, q3: float) -> np.ndarray:
        """tau_t = -J_t^T F_t for the configured load (3.45) [Nm]."""
        _, Jt = self.center_point(q2, q3)
        F = self.f_load * np.array([math.cos(self.alpha), -math.sin(self.alpha)])
        return -Jt.T @ F

    def boundary_distances(self, q2: float, q3: float) -> list[tuple[str, float, tuple[float, float]]]:
        """Signed distance [m] (> 0 admissible) and its gradient w.r.t. p_t of every boundary."""
        phi = q2 + q3
        px = self.l2 * math.sin(q2) + self.l3 * math.sin(phi)  # (3.42)
        pz = self.l2 * math.cos(q2) + self.l3 * math.cos(phi)
        out = []
        arcs, lines = self.arcs, self.lines
        if (self._arc_src is not arcs or self._line_src is not lines
                or len(self._arc_data) != len(arcs) or len(self._line_data) != len(lines)):
            self._arc_data, self._arc_src, self._line_src = self._flatten_arcs(), arcs, lines  # boundaries changed: refresh
        pi, two_pi, hypot = math.pi, 2.0 * math.pi, math.hypot
        for name, cx, cz, r, lo, span, ends, sq2, sq3, sphi, phi_ref, soff in self._arc_data:
            # Arc.distance, inlined
            rx, rz = px - cx, pz - cz
            rho = hypot(rx, rz)
            if rho > 1e-12 and (math.atan2(rx, rz) - lo) % two_pi <= span:
                sg = 1.0 if rho >= r else -1.0
                dist, gx, gz = abs(rho - r), sg * rx / rho, sg * rz / rho
            else:  # nearest end point of the arc
                dist, gx, gz = math.inf, 0.0, 0.0
                for ecx, ecz in ends:
                    ex, ez = px - ecx, pz - ecz
                    de = hypot(ex, ez)
                    if de < dist:
                        dist, gx, gz = de, ex / max(de, 1e-12), ez / max(de, 1e-12)
            # Arc.side, inlined (with _wrap)
            if sq2 * q2 + sq3 * q3 + sphi * ((phi - phi_ref + pi) % two_pi - pi) + soff >= 0.0:
                out.append((name, dist, (gx, gz)))
            else:
                out.append((name, -dist, (-gx, -gz)))
        if self.tau3_arcs and self.tau3_limits is not None:
            # tau_min is a union constraint (|phi - alpha| >= a): its arcs count as violated only if
            # tau_3 < tau_min, and then only the nearer arc repels.
            tau3 = -self.f_load * self.l3 * math.cos(phi - self.alpha)  # (3.45), second row
            mins = self._min_arcs
            for k in mins:
                name, d, g = out[k]
                out[k] = (name, abs(d), g if d >= 0 else (-g[0], -g[1]))
            if tau3 < self.tau3_limits[0] and mins:
                k = min(mins, key=lambda i: out[i][1])
                name, d, g = out[k]
                out[k] = (name, -d, (-g[0], -g[1]))
        for name, nx, nz, offset in self._line_data:
            out.append((name, offset - (nx * px + nz * pz), (-nx, -nz)))
        return out

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        y = state.y
        i2, i3 = self.i2, self.i3
        q2, q3 = y.item(i2), y.item(i3)
        d0 = self.d0
        rows = [r for r in self.boundary_distances(q2, q3) if r[1] < d0]
        self.active_boundaries = tuple(r[0] for r in rows)
        m, n = len(rows), self.robot.nv
        if m == 0:
            return self._empty
        # J_t (3.43), the (q_t2, q_t3) block of M^-1 and y_dot: scalars (J has two columns only)
        l2, l3 = self.l2, self.l3
        phi = q2 + q3
        cp, sp = math.cos(phi), math.sin(phi)
        j00, j01 = l2 * math.cos(q2) + l3 * cp, l3 * cp
        j10, j11 = -l2 * math.sin(q2) - l3 * sp, -l3 * sp
        Mi = state.M_inv
        a, b, c = Mi.item(i2, i2), Mi.item(i2, i3) + Mi.item(i3, i2), Mi.item(i3, i3)
        yd2, yd3 = state.y_dot.item(i2), state.y_dot.item(i3)
        cf = self.f_max / (d0 * d0)
        two_xi = 2.0 * self.xi
        xs, J2, J3, xds, Fs, ks, cs = [], [], [], [], [], [], []
        V = t2 = t3 = 0.0
        for _, d, (gx, gz) in rows:
            u, w = gx * j00 + gz * j10, gx * j01 + gz * j11  # J_b = n_b^T J_t
            s_ = d0 - d  # > 0: active
            F_rep = cf * s_ * s_  # (3.10)
            k = 2.0 * cf * s_  # local stiffness (3.22)
            V += F_rep * s_ / 3.0  # (3.8)
            mob = u * u * a + u * w * b + w * w * c  # J_b M^-1 J_b^T = 1 / m_b (3.20)
            damp = two_xi * math.sqrt(k / mob) if mob > 0.0 else 0.0  # (3.23), 1-D
            xd = u * yd2 + w * yd3
            F = F_rep - damp * xd  # (3.53) without gravity
            t2 += u * F
            t3 += w * F
            xs.append(d)
            J2.append(u)
            J3.append(w)
            xds.append(xd)
            Fs.append(F)
            ks.append(k)
            cs.append(damp)
        x = np.array(xs)
        J = np.zeros((m, n))
        J[:, i2] = J2
        J[:, i3] = J3
        tau = np.zeros(n)
        tau[i2], tau[i3] = t2, t3
        x_dot, F = np.array(xds), np.array(Fs)
        (K, D), act = diag_pair_readonly(ks, cs), ones_readonly(m)
        for arr in (x, J, x_dot, F, tau):
            arr.setflags(False)
        return new_evaluation(self.name, x, J, x_dot, F, tau, V, min(xs), K, D, act)


def _interval(v, key: str) -> tuple[float, float]:
    a = np.array(v, dtype=float).reshape(-1)
    if a.shape != (2,) or not np.all(np.isfinite(a)) or a[0] >= a[1]:
        raise ConfigError(key, f"expected finite (min, max) with min < max, got {v!r}")
    return float(a[0]), float(a[1])
