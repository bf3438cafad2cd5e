"""Null-space projectors of Sec. 4.1-4.2 and App. B as dense reference functions.

Conventions: ``J`` is a task Jacobian (m, n) of full row rank, ``M`` the joint inertia
(n, n) [kg m^2], ``K`` a joint stiffness (n, n) [Nm/rad]. A projector ``N`` (n, n) maps a
lower-level torque [Nm] to the projected torque ``tau_p = N @ tau`` [Nm], eq. (4.3)/(4.8).

These functions are written for clarity and for tests; the per-cycle hierarchy
(:mod:`.hierarchy`) uses the equivalent Cholesky/recursive forms.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .pseudoinverse import weighted_pinv


def null_space_projector(J: np.ndarray, W: np.ndarray | None = None) -> np.ndarray:
    """N = I - J^T (J^{W+})^T, eqs. (4.4), (4.53), (B.4); ``W = None`` is W = I (4.21).

    W = M gives the dynamically consistent projector of Khatib (4.29), W = K the
    stiffness-consistent projector (4.51). Any invertible W (also non-symmetric, (4.33)).
    """
    J = np.atleast_2d(np.asarray(J, dtype=float))
    return np.eye(J.shape[1]) - J.T @ weighted_pinv(J, W).T


def range_null_bases(J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows X (m, n) spanning the range and Y (n-m, n) spanning the null space of J (4.31)-(4.32).

    From a full SVD J = U S V^T, V = [X^T, Y^T]; X Y^T = 0.
    """
    J = np.atleast_2d(np.asarray(J, dtype=float))
    m = J.shape[0]
    _, _, Vt = np.linalg.svd(J)
    return Vt[:m], Vt[m:]


def dynamically_consistent_weight(J: np.ndarray, M: np.ndarray, B_X: np.ndarray, B_Y: np.ndarray) -> np.ndarray:
    """General dynamically consistent weighting W = X^T X B_X + B_Y Y^T Y M, eq. (4.33).

    ``B_X``, ``B_Y`` (n, n) with rank(B_X) >= m (4.34), rank(B_Y) >= n - m (4.35).
    Khatib (4.29): B_X = M, B_Y = I; Park (4.30): B_X = J^T J, B_Y = M.
    """
    X, Y = range_null_bases(J)
    return X.T @ X @ B_X + B_Y @ Y.T @ Y @ M


def null_space_projector_from_null_basis(J: np.ndarray, W: np.ndarray) -> np.ndarray:
    """N = W^T Y^T (Y W^T Y^T)^-1 Y, eq. (B.8): uses only the null space Y of J.

    Needs no W^-1, so with (4.33) the rank condition on B_X can be dropped (App. B.2).
    """
    _, Y = range_null_bases(J)
    WtYt = W.T @ Y.T  # (n, n-m)
    return WtYt @ np.linalg.solve(Y @ WtYt, Y)


def acceleration_projector(J: np.ndarray, M: np.ndarray, W: np.ndarray | None = None) -> np.ndarray:
    """Acceleration-based projector N = M (I - J^{W+} J) M^-1, eq. (4.38).

    Dynamically consistent for every invertible W (App. B.3); with W = I it is not
    statically consistent (N J^T != 0). With W = M it equals Khatib's projector.
    """
    J = np.atleast_2d(np.asarray(J, dtype=float))
    n = J.shape[1]
    Ns = np.eye(n) - weighted_pinv(J, W) @ J
    return M @ Ns @ np.linalg.inv(M)


def successive_projectors(jacobians: Sequence[np.ndarray], W: np.ndarray | None = None) -> list[np.ndarray]:
    """Successive projectors N_1 = I, N_i = N_{i-1} (I - J_{i-1}^T (J_{i-1}^{W+})^T), eqs. (4.4)-(4.6).

    Returns one (n, n) projector per level. Not idempotent for i > 2 and consistent only
    with the level directly above (Sec. 4.3.3).
    """
    n = np.atleast_2d(jacobians[0]).shape[1]
    out = [np.eye(n)]
    for J in jacobians[:-1]:
        out.append(out[-1] @ null_space_projector(J, W))
    return out


def augmented_projectors(jacobians: Sequence[np.ndarray], W: np.ndarray | None = None) -> list[np.ndarray]:
    """Augmented projectors by the recursion (4.11)-(4.13), equal to (4.9) with (4.10).

    J_hat_{i-1} = J_{i-1} N_{i-1}^T (4.12), N_i = N_{i-1} (I - J_hat^T (J_hat^{W+})^T) (4.13).
    W = None: statically consistent (4.21); W = M: dynamically consistent (4.29);
    W = K: stiffness-consistent (4.51). Returns one (n, n) projector per level.
    """
    n = np.atleast_2d(jacobians[0]).shape[1]
    out = [np.eye(n)]
    for J in jacobians[:-1]:
        N = out[-1]
        J_hat = np.atleast_2d(J) @ N.T
        out.append(N @ null_space_projector(J_hat, W))
    return out


def augmented_projector_direct(jacobians: Sequence[np.ndarray], W: np.ndarray | None = None) -> np.ndarray:
    """N_r = I - J_aug^T (J_aug^{W+})^T with the stacked J_aug of all given Jacobians, (4.9)-(4.10)."""
    return null_space_projector(np.vstack([np.atleast_2d(J) for J in jacobians]), W)


def augmented_acceleration_projectors(jacobians: Sequence[np.ndarray], M: np.ndarray, W: np.ndarray | None = None) -> list[np.ndarray]:
    """Recursive acceleration-based projectors, eqs. (4.39)-(4.42).

    N^s_1 = I, J_hat = J_{i-1} N^s_{i-1} (4.40), N^s_i = N^s_{i-1} (I - J_hat^{W+} J_hat) (4.41),
    N_i = M N^s_i M^-1 (4.42).
    """
    n = np.atleast_2d(jacobians[0]).shape[1]
    Minv = np.linalg.inv(M)
    Ns = np.eye(n)
    out = [np.eye(n)]
    for J in jacobians[:-1]:
        J_hat = np.atleast_2d(J) @ Ns
        Ns = Ns @ (np.eye(n) - weighted_pinv(J_hat, W) @ J_hat)
        out.append(M @ Ns @ Minv)
    return out
