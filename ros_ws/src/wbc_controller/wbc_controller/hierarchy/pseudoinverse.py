"""Generalized inverses used by the null-space projectors (Sec. 4.2, 4.4.1).

All functions take full-row-rank matrices ``A`` of shape (m, n), m <= n.
"""

from __future__ import annotations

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
