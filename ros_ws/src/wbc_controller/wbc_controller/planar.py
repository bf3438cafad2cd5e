"""Planar serial arms for the Chapter 4 simulations (Fig. 4.1, Fig. 4.3, Fig. 4.11).

Ambiguity resolutions (documented in DESIGN.md Sec. 7 and here):

* Angles: the absolute angle of link k is phi_k = q_1 + ... + q_k, measured from the
  vertical axis +y, counter-clockwise positive, so link k points along
  e(phi) = (-sin phi, cos phi). With this convention the initial/goal values of Table 5.4
  (TCP at (0.84, 0.96) m, sum q = -1.37 rad, q_1 = 0.40 rad) are reachable; measured
  from +x they are not. The TCP orientation is phi_n = sum(q) [rad].
* Masses: Fig. 4.1/4.3 -- each link a bar of length 0.5 m with a 1 kg point mass at its
  middle, g = 9.81 m/s^2 along -y. M(q), C(q, dq) dq and g(q) follow from the point-mass
  Jacobians (no rotational inertia).
* Elbow branch for inverse kinematics: ``elbow=-1`` (default) selects the solution with a
  negative relative angle q_3. For Table 5.4's initial pose it gives
  q = (0.400, -0.509, -1.658, 0.397) rad, the branch with the smaller joint angles
  (``elbow=+1`` gives (0.400, -2.167, 1.658, -1.261) rad, a folded zig-zag).
* The 3-DOF model of Sec. 4.4.3 ("masses are decoupled", viscous friction) is modeled with
  a constant diagonal joint inertia and no gravity (a horizontal plane); see
  :func:`three_dof_arm`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


def _e(phi: np.ndarray) -> np.ndarray:
    """Unit link directions (2, k) for absolute angles phi measured from +y, CCW."""
    return np.array([-np.sin(phi), np.cos(phi)])


def _de(phi: np.ndarray) -> np.ndarray:
    """d e / d phi (2, k)."""
    return np.array([-np.cos(phi), -np.sin(phi)])


@dataclass(frozen=True)
class PlanarArm:
    """n-link planar arm with point masses.

    ``lengths`` [m] and ``masses`` [kg] per link; ``com_fraction`` places each mass along its
    link (0.5 = middle); ``gravity`` [m/s^2] along -y; ``joint_inertias`` [kg m^2]: if
    given, M = diag(joint_inertias) constant and C = 0 (decoupled masses, Sec. 4.4.3).
    """

    lengths: tuple[float, ...] = (0.5, 0.5, 0.5, 0.5)
    masses: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0)
    com_fraction: float = 0.5
    gravity: float = 9.81
    joint_inertias: tuple[float, ...] | None = None

    @property
    def n(self) -> int:
        return len(self.lengths)

    # -- kinematics ----------------------------------------------------------------
    def absolute_angles(self, q: np.ndarray) -> np.ndarray:
        return np.cumsum(q)

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """Base, joints 2..n and TCP positions (n + 1, 2) [m]."""
        seg = (_e(self.absolute_angles(q)) * np.asarray(self.lengths)).T
        return np.vstack([np.zeros(2), np.cumsum(seg, axis=0)])

    def tcp_pose(self, q: np.ndarray) -> np.ndarray:
        """(x [m], y [m], phi [rad]) of the TCP; phi = sum(q) from the vertical axis."""
        p = self.joint_positions(q)[-1]
        return np.array([p[0], p[1], float(np.sum(q))])

    def tcp_jacobian(self, q: np.ndarray) -> np.ndarray:
        """(3, n) Jacobian of (x, y, phi) of the TCP."""
        return self._point_jacobian(q, self.n - 1, 1.0)

    def _point_jacobian(self, q: np.ndarray, k: int, frac: float) -> np.ndarray:
        """(3, n) Jacobian of the point at fraction ``frac`` of link k (0-based) and its angle."""
        phi = self.absolute_angles(q)
        L = np.array(self.lengths[: k + 1], dtype=float)
        L[k] *= frac
        cols = _de(phi[: k + 1]) * L  # (2, k+1): contribution of each link
        Jp = np.zeros((2, self.n))
        Jp[:, : k + 1] = np.cumsum(cols[:, ::-1], axis=1)[:, ::-1]  # joint j moves links j..k
        Jphi = np.zeros((1, self.n))
        Jphi[0, : k + 1] = 1.0
        return np.vstack([Jp, Jphi])

    @cached_property
    def _lever(self) -> np.ndarray:
        return self._lever_matrix()

    def _lever_matrix(self) -> np.ndarray:
        """A[k, l] = length of link l up to mass k (l < k: L_l, l = k: frac L_k, l > k: 0)."""
        L = np.asarray(self.lengths, dtype=float)
        A = np.tril(np.broadcast_to(L, (self.n, self.n)), -1).copy()
        A[np.diag_indices(self.n)] = self.com_fraction * L
        return A

    def com_jacobian_stack(self, q: np.ndarray) -> np.ndarray:
        """Translational Jacobians of all point masses, (n, 2, n): [k] is mass k's (2, n)."""
        phi = self.absolute_angles(q)
        C = self._lever[:, None, :] * _de(phi)[None, :, :]  # (k, 2, l)
        return np.cumsum(C[:, :, ::-1], axis=2)[:, :, ::-1]  # joint j moves links j..k

    def com_jacobians(self, q: np.ndarray) -> list[np.ndarray]:
        """Translational Jacobians (2, n) of the point masses."""
        return list(self.com_jacobian_stack(q))

    # -- dynamics ------------------------------------------------------------------
    def dynamics_terms(self, q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M(q) (n, n) [kg m^2], C(q, dq) dq (n,) [Nm], g(q) (n,) [Nm]) in one pass.

        M = sum_k m_k J_ck^T J_ck; C dq = sum_k m_k J_ck^T J_dot_ck dq with
        J_dot_ck dq = -sum_l A_kl phi_dot_l^2 e(phi_l); g = sum_k m_k g J_ck,y^T (-y gravity).
        """
        if self.joint_inertias is not None:
            z = np.zeros(self.n)
            return np.diag(np.asarray(self.joint_inertias, dtype=float)), z, z
        m = np.asarray(self.masses, dtype=float)
        Jc = self.com_jacobian_stack(q)  # (k, 2, n)
        Jall = Jc.reshape(2 * self.n, self.n)
        m2 = np.repeat(m, 2)
        Mq = Jall.T @ (m2[:, None] * Jall)
        phi = self.absolute_angles(q)
        dphi2 = np.cumsum(dq) ** 2
        bias = -(self._lever * dphi2) @ _e(phi).T  # (k, 2)
        c = Jall.T @ (m2 * bias.reshape(-1))
        g = self.gravity * (m @ Jc[:, 1, :])
        return Mq, c, g

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (n, n) [kg m^2]."""
        return self.dynamics_terms(q, np.zeros(self.n))[0]

    def coriolis(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """C(q, dq) dq (n,) [Nm]."""
        return self.dynamics_terms(q, dq)[1]

    def gravity_torque(self, q: np.ndarray) -> np.ndarray:
        """g(q) (n,) [Nm] (gravity along -y)."""
        return self.dynamics_terms(q, np.zeros(self.n))[2]

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """ddq = M^-1 (tau - C dq - g) [rad/s^2]."""
        Mq, c, g = self.dynamics_terms(q, dq)
        return np.linalg.solve(Mq, tau - c - g)

    # -- inverse kinematics --------------------------------------------------------
    def ik_4dof(self, x: float, y: float, phi: float, q1: float, elbow: int = -1) -> np.ndarray:
        """Joint angles of a 4-link arm with TCP (x, y, phi) and given q1 [rad] (analytic)."""
        if self.n != 4:
            raise ValueError("ik_4dof needs a 4-link arm")
        L1, L2, L3, L4 = self.lengths
        p1 = L1 * _e(np.array([q1]))[:, 0]
        w = np.array([x, y]) - L4 * _e(np.array([phi]))[:, 0]
        d = w - p1
        r2 = float(d @ d)
        c3 = (r2 - L2**2 - L3**2) / (2.0 * L2 * L3)
        if abs(c3) > 1.0:
            raise ValueError(f"TCP ({x}, {y}, {phi}) with q1 = {q1} is out of reach")
        q3 = elbow * np.arccos(c3)
        # absolute angle of link 2: direction of d (from +y) minus the inner triangle angle
        ang_d = np.arctan2(-d[0], d[1])
        phi2 = ang_d - np.arctan2(L3 * np.sin(q3), L2 + L3 * np.cos(q3))
        q2 = phi2 - q1
        q4 = phi - (phi2 + q3)
        return np.array([q1, q2, q3, q4])


def four_dof_arm(gravity: float = 9.81) -> PlanarArm:
    """The 4-DOF model of Fig. 4.1 / Fig. 4.3: 0.5 m links, 1 kg point masses at the middle."""
    return PlanarArm(gravity=gravity)


def three_dof_arm() -> PlanarArm:
    """The 3-DOF model of Fig. 4.11 (Sec. 4.4.3); the thesis gives no numbers.

    Chosen: links 0.5 m, decoupled joint inertias 0.5 kg m^2 each, no gravity (horizontal).
    """
    return PlanarArm(
        lengths=(0.5, 0.5, 0.5),
        masses=(1.0, 1.0, 1.0),
        gravity=0.0,
        joint_inertias=(0.5, 0.5, 0.5),
    )


def manipulability(J: np.ndarray) -> float:
    """Kinematic manipulability m_kin = sqrt(det(J J^T)), eq. (3.55)."""
    return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))
