"""Shared read-only constant arrays for the per-cycle paths (one allocation per size, ever).

The package marks arrays read-only with ``a.setflags(False)`` (the positional form of
``write=False``): numpy parses the keyword at about the cost of the call itself, and the control
cycle makes ~50 such calls.
"""

from __future__ import annotations

import numpy as np

_IDENTITY: dict[int, np.ndarray] = {}
_ONES: dict[int, np.ndarray] = {}


def identity(n: int) -> np.ndarray:
    """A cached read-only identity (n, n)."""
    eye = _IDENTITY.get(n)
    if eye is None:
        eye = _IDENTITY[n] = np.eye(n)
        eye.setflags(False)
    return eye


def ones(m: int) -> np.ndarray:
    """A cached read-only (m,) array of ones (e.g. the activation of fully active rows)."""
    one = _ONES.get(m)
    if one is None:
        one = _ONES[m] = np.ones(m)
        one.setflags(False)
    return one
