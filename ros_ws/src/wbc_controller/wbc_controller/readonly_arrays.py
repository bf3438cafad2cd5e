"""Shared read-only constant arrays for the per-cycle paths (one allocation per size, ever)."""

from __future__ import annotations

import numpy as np

_IDENTITY: dict[int, np.ndarray] = {}
_ONES: dict[int, np.ndarray] = {}


def identity(n: int) -> np.ndarray:
    """A cached read-only identity (n, n)."""
    eye = _IDENTITY.get(n)
    if eye is None:
        eye = _IDENTITY[n] = np.eye(n)
        eye.setflags(write=False)
    return eye


def ones(m: int) -> np.ndarray:
    """A cached read-only (m,) array of ones (e.g. the activation of fully active rows)."""
    one = _ONES.get(m)
    if one is None:
        one = _ONES[m] = np.ones(m)
        one.setflags(write=False)
    return one
