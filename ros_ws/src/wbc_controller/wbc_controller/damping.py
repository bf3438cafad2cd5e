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

import math

import eigenpy
import numpy as np

from .model.errors import ConfigError
from .readonly_arrays import identity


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
    eye = identity(m)
    eps = 1e-9 * max(A.trace() / m, 1e-12)
    Lam = eigenpy.LLT(A + eps * eye).solve(eye)
    es = eigenpy.GeneralizedSelfAdjointEigenSolver(K, Lam)
    B = Lam @ es.eigenvectors()
    return (B * (2.0 * np.asarray(xi) * np.sqrt(np.maximum(es.eigenvalues(), 0.0)))) @ B.T


class DiagonalStiffnessDamping:
    """(3.23) for a constant diagonal stiffness K = diag(k), k_i > 0, given the mobility A = J M^-1 J^T.

    With K^(1/2) = diag(s), s_i = sqrt(k_i), the generalized eigenproblem K v = w^2 Lambda v
    (Lambda = A^-1) becomes the ordinary symmetric eigenproblem of
    P = K^(1/2) A K^(1/2) = U diag(mu) U^T (similar to Lambda^-1 K, so mu_i = w_i^2).  Then
    Q^T = B = K^(1/2) U diag(mu)^(-1/2) satisfies B B^T = K^(1/2) P^-1 K^(1/2) = Lambda and
    B diag(mu) B^T = K, and

        D = B diag(2 xi_i w_i) B^T = K^(1/2) U diag(2 xi_i / sqrt(mu_i)) U^T K^(1/2)      (3.23)

    -- for one scalar xi simply D = 2 xi K^(1/2) P^(-1/2) K^(1/2).  This is the double
    diagonalization itself (Q is unique up to signs and rotations within repeated modes, which D
    does not depend on), not an approximation: one
    symmetric eigendecomposition of an (m, m) matrix per cycle instead of a Cholesky inverse of A
    plus a generalized eigenproblem.  The regularization of ``damping_matrix_from_mobility``
    (A + eps I, eps = 1e-9 mean diag(A)) is kept exactly: K^(1/2) (A + eps I) K^(1/2) = P + eps K.
    The per-task constants (s, s s^T) are computed once at construction.

    Args:
        k: (m,) stiffnesses > 0 [N/m, Nm/rad, ...] (zero entries: use ``damping_matrix_from_mobility``).
        xi: damping ratio [-], scalar or (m,) per mode (modes in ascending eigenfrequency w).
    """

    def __init__(self, k, xi: float | np.ndarray) -> None:
        k = np.array(k, dtype=float).reshape(-1)
        if k.size == 0 or not np.all(k > 0.0) or not np.all(np.isfinite(k)):
            raise ConfigError("stiffness", f"diagonal stiffness must be finite and > 0, got {k!r}")
        self.m = k.size
        self.k = k
        self.s = np.sqrt(k)
        self.ss = np.outer(self.s, self.s)
        xi_a = np.asarray(xi, dtype=float)
        self.scalar_xi = xi_a.ndim == 0
        self.xi = float(xi_a) if self.scalar_xi else xi_a
        self._two_xi_ss = 2.0 * float(xi_a) * self.ss if self.scalar_xi else None
        self._eye = np.eye(self.m)

    def __call__(self, A: np.ndarray) -> np.ndarray:
        """(m, m) damping matrix D for the mobility A (symmetric, (m, m))."""
        m = self.m
        if m == 1:
            a = float(A[0, 0])
            return np.array([[2.0 * float(np.mean(self.xi)) * math.sqrt(self.k[0] / a)]]) if a > 0.0 else np.zeros((1, 1))
        eps = 1e-9 * max(sum(A.diagonal().tolist()) / m, 1e-12)  # python floats: cheaper than trace()
        P = (A + eps * self._eye) * self.ss
        es = eigenpy.SelfAdjointEigenSolver(P)
        mu = es.eigenvalues()  # = w^2, ascending like the generalized solver
        if not mu[0] > 0.0:  # rounding beat the regularization: the general form clamps w^2 >= 0
            return damping_matrix_from_mobility(A, np.diag(self.k), self.xi)
        if self.scalar_xi:
            return es.operatorInverseSqrt() * self._two_xi_ss
        G = self.s[:, None] * es.eigenvectors()
        return (G * (2.0 * self.xi / np.sqrt(mu))).dot(G.T)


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
