"""The linear three-DOF mobile system of Fig. 5.2 / Table 5.1 and its closed-loop stability (Fig. 5.3).

Model (Fig. 5.2): a base at r (kinematically controlled through the admittance (5.1)) carrying two
prismatic joints q_1, q_2 along the same axis; point masses m_2 at r + q_1 and m_3 at r + q_1 + q_2;
the TCP x = r + q_1 + q_2 is pulled to x_des = 0 by a spring K. The base mass m_1 is not felt: the
velocity controller realizes the admittance. Upper-body inertia

    M_qq = [[m_2 + m_3, m_3], [m_3, m_3]],  M_qr = [m_2 + m_3, m_3]^T,  C = 0 (prismatic joints).

Closed loop (5.6) with (5.12) (``compensate=False``) or (5.13) without gravity (horizontal motion):

    [[m_adm, 0], [(1 - c) M_qr, M_qq]] y_ddot + diag(d_adm, D_qq) y_dot + K 1 1^T y = 0,  c in {0, 1}.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameter


@dataclass(frozen=True)
class LinearMobileSystem:
    """Table 5.1: m_1, m_2, m_3 = 1 kg, K = 1 N/m, D_qq = diag(1, 1) kg/s."""

    m2: float = 1.0
    m3: float = 1.0
    K: float = 1.0
    d_qq: tuple[float, float] = (1.0, 1.0)

    def matrices(self, m_adm: float, d_adm: float, compensate: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M (3, 3) non-symmetric without compensation, D (3, 3), K (3, 3)) of the closed loop in y = (r, q_1, q_2)."""
        if not (m_adm > 0 and d_adm > 0):
            raise InvalidParameter("m_adm, d_adm", f"must be > 0, got {m_adm}, {d_adm}")
        m2, m3 = self.m2, self.m3
        M = np.zeros((3, 3))
        M[0, 0] = m_adm
        M[1:, 1:] = [[m2 + m3, m3], [m3, m3]]
        if not compensate:
            M[1:, 0] = [m2 + m3, m3]  # M_qr r_ddot acts on the upper body, (5.6)
        D = np.diag([d_adm, *self.d_qq])
        Kf = self.K * np.ones((3, 3))  # J = (1, 1, 1), (5.10)
        return M, D, Kf

    def closed_loop_matrix(self, m_adm: float, d_adm: float, compensate: bool) -> np.ndarray:
        """State matrix A (6, 6) of (y, y_dot)."""
        M, D, Kf = self.matrices(m_adm, d_adm, compensate)
        Minv = np.linalg.inv(M)
        return np.block([[np.zeros((3, 3)), np.eye(3)], [-Minv @ Kf, -Minv @ D]])

    def max_real_eigenvalue(self, m_adm: float, d_adm: float, compensate: bool) -> float:
        """Largest real part of the closed-loop eigenvalues [1/s].

        Two eigenvalues are always 0: the null space of the rank-1 spring (redundancy, marginal
        directions that do not affect x); stability therefore means max Re <= 0 (up to round-off).
        """
        return float(np.max(np.linalg.eigvals(self.closed_loop_matrix(m_adm, d_adm, compensate)).real))

    def stability_map(self, m_grid, d_grid, compensate: bool) -> np.ndarray:
        """max Re(lambda) on the grid, shape (len(d_grid), len(m_grid))."""
        return np.array([[self.max_real_eigenvalue(m, d, compensate) for m in m_grid] for d in d_grid])
