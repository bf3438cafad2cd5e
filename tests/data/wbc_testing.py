"""Shared helpers of the wbc_controller model/task tests (imported via sys.path from tests/data)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parent
ROOT = DATA.parent.parent
MINI_YAML = DATA / "mini_robot.yaml"
JUSTIN_YAML = ROOT / "config" / "robots" / "justin.yaml"
JUSTIN_XML = ROOT / "ros_ws" / "src" / "justin_sim" / "justin_sim" / "models" / "justin.xml"


def fd_jacobian(f, y: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central finite differences of f: R^n -> R^m on the (Euclidean) coordinates y."""
    f0 = np.atleast_1d(f(y))
    J = np.zeros((f0.size, y.size))
    for k in range(y.size):
        e = np.zeros(y.size)
        e[k] = h
        J[:, k] = (np.atleast_1d(f(y + e)) - np.atleast_1d(f(y - e))) / (2 * h)
    return J


def fd_gradient(f, y: np.ndarray, h: float = 1e-6) -> np.ndarray:
    return fd_jacobian(lambda z: np.array([f(z)]), y, h)[0]
