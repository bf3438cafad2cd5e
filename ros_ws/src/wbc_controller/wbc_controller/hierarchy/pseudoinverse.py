"""Generalized inverses used by the null-space projectors (Sec. 4.2, 4.4.1), and the quadratic form
of a symmetric matrix's pseudo-inverse (the task-space kinetic energies of the storages).

The inverses take full-row-rank matrices ``A`` of shape (m, n), m <= n.
"""

from __future__ import annotations

import eigenpy
import numpy as np


def weighted_pinv(A: np.ndarray, W: np.ndarray | None = None) -> np.ndarray:
    """Weighted right inverse A^{W+} = W^-1 A^T (A W^-1 A^T)^-1, eq. (4.15).

    ``W`` (n, n) must be invertible (it need not be symmetric, cf. (4.33)); ``W = None``
    means ``W = I`` and gives the Moore-Penrose pseudoinverse (4.22). Returns (n, m).
    """
    A = np.asarray(A, dtype=float)
    if W is None:
        return A.T @ np.linalg.inv(A @ A.T)
    WinvAT = np.linalg.solve(W, A.T)  # (n, m) = W^-1 A^T
    return WinvAT @ np.linalg.inv(A @ WinvAT)


def damped_pinv(A: np.ndarray, damping: float) -> np.ndarray:
    """Damped least-squares inverse A^dagger = A^T (A A^T + lambda I)^-1, eq. (4.56).

    ``damping`` is lambda [unit of A squared], >= 0. Not a right inverse for lambda > 0.
    """
    A = np.asarray(A, dtype=float)
    if damping < 0.0:
        raise ValueError(f"damping must be >= 0, got {damping}")
    return A.T @ np.linalg.inv(A @ A.T + damping * np.eye(A.shape[0]))


def pinv_quadratic_form(A: np.ndarray, x: np.ndarray, rcond: float = 1e-8) -> float:
    """x^T A^+ x for a symmetric (m, m) ``A``, with A^+ as numpy's ``pinv(A, rcond)`` cuts it
    (eigenvalues of magnitude <= rcond times the largest count as 0), by one symmetric eigen-
    decomposition instead of an SVD and without forming A^+ (2-3x faster for m = 6-40).
    E.g. 2 T = x_dot^T Lambda x_dot with Lambda = (J M^-1 J^T)^+, a level's kinetic energy."""
    es = eigenpy.SelfAdjointEigenSolver(A)
    w = es.eigenvalues()
    c = es.eigenvectors().T.dot(x)  # x in the eigenbasis
    keep = np.abs(w) > rcond * np.abs(w).max()
    return float((c[keep] ** 2 / w[keep]).sum())


def rows_kinetic_form(J: np.ndarray, M: np.ndarray, M_inv: np.ndarray, v: np.ndarray, rcond: float = 1e-8) -> float:
    """(J v)^T (J M^-1 J^T)^+ (J v) = 2 T, twice the task-space kinetic energy of the rows J (m, n)
    at the velocity v (n,), Lambda = (J M^-1 J^T)^+ (3.20); the cut of ``pinv_quadratic_form``.

    For m < n that is ``pinv_quadratic_form`` of the (m, m) mobility. For m >= n (a level with
    more rows than coordinates) one (n, n) problem replaces the (m, m) one: with M = L L^T and
    G = J L^-T, J M^-1 J^T = G G^T, J v = G u (u = L^T v), and (G u)^T (G G^T)^+ (G u) = |V_k^T u|^2
    with V_k the eigenvectors of G^T G kept by the cut (its nonzero eigenvalues are those of G G^T).
    The pencil (J^T J, M) has those eigenvalues and the eigenvectors W = L^-T V (W^T M W = I), so
    V^T u = W^T M v. ``M_inv`` is read only for m < n.
    """
    m, n = J.shape
    if m < n:
        return pinv_quadratic_form(J.dot(M_inv).dot(J.T), J.dot(v), rcond)
    es = eigenpy.GeneralizedSelfAdjointEigenSolver(J.T.dot(J), M)
    w = es.eigenvalues()
    c = es.eigenvectors().T.dot(M.dot(v))
    keep = np.abs(w) > rcond * np.abs(w).max()
    return float((c[keep] ** 2).sum())
