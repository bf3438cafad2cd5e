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
