"""Damping design by double diagonalization (Sec. 3.1.3, (3.21)-(3.23); Albu-Schaeffer et al. 2003).

For the linearized task dynamics Lambda dd(x) + D d(x_dot) + K dx = 0 (3.21) with a symmetric
positive definite inertia Lambda and a symmetric positive semi-definite stiffness K, find Q with
Lambda = Q^T Q and K = Q^T K0 Q (K0 diagonal: the squared modal eigenfrequencies w_i^2 [1/s^2]).
The damping matrix

    D = Q^T diag(2 xi_i w_i) Q                                            (3.23)

decouples the modes, each with damping ratio xi_i.  Every task of the library designs its damping
with this module.
"""

from __future__ import annotations

import eigenpy
import numpy as np

from .model.errors import ConfigError


def check_damping_ratio(xi: float, key: str = "damping_ratio") -> float:
    """Validate a damping ratio xi >= 0 [-] (construct time, not in the loop)."""
    if isinstance(xi, bool) or not isinstance(xi, (int, float)) or not np.isfinite(xi) or xi < 0.0:
        raise ConfigError(key, f"damping ratio must be a finite number >= 0, got {xi!r}")
    return float(xi)


def damping_matrix(Lambda: np.ndarray, K: np.ndarray, xi: float | np.ndarray) -> np.ndarray:
    """D(Lambda, K, xi) by double diagonalization (3.23).

    Args:
        Lambda: (m, m) symmetric positive definite inertia [kg, kg m^2, ...].
        K: (m, m) symmetric positive semi-definite stiffness [N/m, Nm/rad, ...].
        xi: damping ratio [-], scalar or (m,) per mode (modes in ascending eigenfrequency).

    Returns:
        (m, m) symmetric positive semi-definite damping matrix [Ns/m, Nms/rad, ...].
    """
    Lambda = np.atleast_2d(Lambda)
    K = np.atleast_2d(K)
    m = Lambda.shape[0]
    if m == 1:
        return np.array([[2.0 * float(np.mean(xi)) * np.sqrt(max(Lambda[0, 0] * K[0, 0], 0.0))]])
    Lambda = 0.5 * (Lambda + Lambda.T)
    try:
        L = np.linalg.cholesky(Lambda)  # Lambda = L L^T
    except np.linalg.LinAlgError:  # semi-definite (singular task): regularize
        L = np.linalg.cholesky(Lambda + 1e-12 * max(np.trace(Lambda), 1e-12) * np.eye(m))
    Linv = np.linalg.inv(L)
    A = Linv @ (0.5 * (K + K.T)) @ Linv.T  # = V diag(w^2) V^T
    w2, V = np.linalg.eigh(A)
    w = np.sqrt(np.clip(w2, 0.0, None))
    B = L @ V  # Q^T = L V: Lambda = B B^T, K = B diag(w^2) B^T
    return (B * (2.0 * np.asarray(xi) * w)) @ B.T


_EYE: dict[int, np.ndarray] = {}


def _eye(m: int) -> np.ndarray:
    e = _EYE.get(m)
    if e is None:
        e = np.eye(m)
        e.setflags(write=False)
        _EYE[m] = e
    return e


def damping_matrix_from_mobility(A: np.ndarray, K: np.ndarray, xi: float | np.ndarray) -> np.ndarray:
    """D(Lambda, K, xi) of (3.23) given the *mobility* A = Lambda^-1 = J M^-1 J^T.

    Lambda = A^-1 by Cholesky; the generalized symmetric eigenproblem K v = w^2 Lambda v
    (Eigen's GeneralizedSelfAdjointEigenSolver, V^T Lambda V = I) gives B = Lambda V with
    Lambda = B B^T and K = B diag(w^2) B^T (i.e. Q = B^T), so D = B diag(2 xi w) B^T.
    Near singular J, A is regularized by 1e-9 of its mean diagonal (damped inverse), which keeps
    D finite.  A, K: symmetric (m, m) arrays (only their lower triangles are read).
    """
    m = A.shape[0]
    if m == 1:
        a = float(A[0, 0])
        return np.array([[2.0 * float(np.mean(xi)) * np.sqrt(max(K[0, 0], 0.0) / a)]]) if a > 0.0 else np.zeros((1, 1))
    eye = _eye(m)
    eps = 1e-9 * max(A.trace() / m, 1e-12)
    Lam = eigenpy.LLT(A + eps * eye).solve(eye)
    es = eigenpy.GeneralizedSelfAdjointEigenSolver(K, Lam)
    B = Lam @ es.eigenvectors()
    return (B * (2.0 * np.asarray(xi) * np.sqrt(np.maximum(es.eigenvalues(), 0.0)))) @ B.T


def scalar_damping(mass: np.ndarray | float, stiffness: np.ndarray | float, xi: float) -> np.ndarray:
    """Elementwise 1-DOF case of (3.23): d = 2 xi sqrt(m k) [Ns/m] (vectorized over pairs/joints)."""
    return 2.0 * xi * np.sqrt(np.clip(np.asarray(mass) * np.asarray(stiffness), 0.0, None))


def pair_damping(m_i: np.ndarray, m_j: np.ndarray, k: np.ndarray, xi: float) -> np.ndarray:
    """Closed form of (3.23) for a contact point pair (3.21)-(3.22), vectorized over pairs.

    With M_(i,j) = diag(m_i, m_j) (3.13) and K_(i,j) = k [[1, -1], [-1, 1]] (3.22) the only
    non-zero mode is the relative motion with the reduced mass mu = m_i m_j / (m_i + m_j), and the
    double diagonalization gives D_(i,j) = c [[1, -1], [-1, 1]] with c = 2 xi sqrt(k mu).
    ``m_i = inf`` (a point that cannot move) is allowed.

    Returns:
        (k,) coefficients c [Ns/m] of the relative-velocity damping.
    """
    inv_mu = 1.0 / np.asarray(m_i, dtype=float) + 1.0 / np.asarray(m_j, dtype=float)
    return mobility_damping(inv_mu, k, xi)


def mobility_damping(w: np.ndarray, k: np.ndarray, xi: float) -> np.ndarray:
    """1-DOF (3.23) from the mobility w = 1/m = J M^-1 J^T: d = 2 xi sqrt(k / w), 0 where w = 0
    (nothing can move along the task direction, nothing to damp).  Vectorized."""
    w = np.asarray(w, dtype=float)
    q = np.divide(np.asarray(k, dtype=float), w, out=np.zeros(np.shape(w)), where=w > 0.0)
    return 2.0 * xi * np.sqrt(np.maximum(q, 0.0))
