"""Coriolis matrix and Jacobian derivatives of :class:`wbc_controller.planar.PlanarArm`.

The planar model of Fig. 4.1 (``wbc_controller.planar``) gives M, C(q, dq) dq and g, but the
multi-level controller (5.57) needs the matrix C with M_dot = C + C^T (2.7) and dJ/dt. For point
masses (no rotational inertia) C = sum_k m_k J_ck^T J_ck_dot satisfies both C dq = (Coriolis
vector) and M_dot = C + C^T. d/dt de(phi)/dphi = -e(phi) phi_dot with e = (-sin, cos).
"""

from __future__ import annotations

import numpy as np

from ..planar import PlanarArm


def _e(phi: np.ndarray) -> np.ndarray:
    return np.array([-np.sin(phi), np.cos(phi)])


def _cum_rev(cols: np.ndarray) -> np.ndarray:
    """Joint j moves links j..k: column j is the sum of columns j..end."""
    return np.cumsum(cols[..., ::-1], axis=-1)[..., ::-1]


def com_jacobian_dots(arm: PlanarArm, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """dJ_ck/dt of all point masses (n, 2, n) [m/s per rad]."""
    phi = np.cumsum(q)
    dphi = np.cumsum(dq)
    cols = arm._lever[:, None, :] * (-_e(phi) * dphi)[None, :, :]  # (k, 2, l)
    return _cum_rev(cols)


def coriolis_matrix(arm: PlanarArm, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """C(q, dq) (n, n) [kg m^2/s] with C dq = arm.coriolis(q, dq) and M_dot = C + C^T."""
    if arm.joint_inertias is not None:
        return np.zeros((arm.n, arm.n))
    m = np.asarray(arm.masses, dtype=float)
    Jc = arm.com_jacobian_stack(q)
    Jcd = com_jacobian_dots(arm, q, dq)
    return np.einsum("k,kai,kaj->ij", m, Jc, Jcd)


def tcp_jacobian_dot(arm: PlanarArm, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """dJ/dt (3, n) of the TCP pose (x, y, phi) of :meth:`PlanarArm.tcp_jacobian`."""
    phi = np.cumsum(q)
    dphi = np.cumsum(dq)
    L = np.asarray(arm.lengths, dtype=float)
    Jd = np.zeros((3, arm.n))
    Jd[:2] = _cum_rev(L * (-_e(phi) * dphi))
    return Jd
