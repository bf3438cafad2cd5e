"""Activation matrices and smooth transitions for unilateral constraints (Sec. 4.4).

The statically consistent projector in SVD form is N = I - V A V^T (4.59)-(4.61); the
classical activation a_i in {0, 1} of (4.62) switches discontinuously, the desired
activation a_des = 1 - N_des(theta) (4.65) with the cubic N_des of (4.68) does not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import HierarchyError

#: Maximum slope of the cubic (4.68) with the constraints of Table 4.4, times its interval.
CUBIC_PEAK_SLOPE = 1.5


def svd_activation(J: np.ndarray, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """Classical activation from a reduced SVD of J (m, n), eqs. (4.54), (4.61), (4.62).

    Returns V (n, m) with the first m right-singular vectors (footnote 7: a reduced SVD
    suffices) and a (m,) with a_i = 1 if sigma_i >= eps else 0 (the discontinuous cut-off).
    """
    _, s, Vt = np.linalg.svd(np.atleast_2d(J), full_matrices=False)
    return Vt.T, (s >= eps).astype(float)


def projector_from_activation(V: np.ndarray, a: np.ndarray) -> np.ndarray:
    """N = I - V A V^T with A = diag(a), eqs. (4.60), (4.71); V (n, k) orthonormal columns."""
    V = np.asarray(V, dtype=float)
    return np.eye(V.shape[0]) - (V * np.asarray(a, dtype=float)) @ V.T


def projector_1xn(j: np.ndarray, a: float) -> np.ndarray:
    """Fast path for a 1 x n constraint, N = I - J_1xn^T a J_1xn, eqs. (4.70)-(4.72).

    ``j`` (n,) or (1, n) need not be normalized; only multiplications, no decomposition.
    """
    j = np.asarray(j, dtype=float).reshape(-1)
    nrm2 = float(j @ j)
    if nrm2 == 0.0:
        return np.eye(j.size)
    return np.eye(j.size) - (a / nrm2) * np.outer(j, j)


@dataclass(frozen=True)
class CubicTransition:
    """The cubic N_des(theta) of (4.68) on [theta1, theta2] with the constraints of Table 4.4.

    N_des = 0 below theta1 (constraint fully active, direction locked), 1 above theta2
    (unconstrained), zero slope at both ends and the peak slope N'_max at the midpoint.
    Set ``theta1 > theta2`` for a constraint that activates with growing theta.
    ``theta`` is in the unit of the activation variable (e.g. [m] for a distance).
    """

    theta1: float
    theta2: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.theta1) and np.isfinite(self.theta2)) or self.theta1 == self.theta2:
            raise HierarchyError(f"CubicTransition needs finite theta1 != theta2, got {self.theta1}, {self.theta2}")

    @classmethod
    def from_max_slope(cls, theta1: float, max_slope: float, increasing: bool = True) -> CubicTransition:
        """Interval from N'_max: |theta2 - theta1| = 1.5 / N'_max (Table 4.4, Sec. 4.4.2).

        ``max_slope`` N'_max [1/unit of theta] > 0; e.g. N'_max = 18.8 1/m gives 0.08 m
        (Table 4.5, experiment #1).
        """
        if not max_slope > 0.0:
            raise HierarchyError(f"max_slope must be > 0, got {max_slope}")
        width = CUBIC_PEAK_SLOPE / max_slope
        return cls(theta1, theta1 + width if increasing else theta1 - width)

    @property
    def max_slope(self) -> float:
        """N'_max = 1.5 / |theta2 - theta1| [1/unit of theta]."""
        return CUBIC_PEAK_SLOPE / abs(self.theta2 - self.theta1)

    def projector_value(self, theta: float | np.ndarray) -> np.ndarray | float:
        """N_des(theta) in [0, 1], eq. (4.68)."""
        s = np.clip(
            (np.asarray(theta, dtype=float) - self.theta1) / (self.theta2 - self.theta1),
            0.0,
            1.0,
        )
        return s * s * (3.0 - 2.0 * s)

    def slope(self, theta: float | np.ndarray) -> np.ndarray | float:
        """dN_des/dtheta [1/unit of theta]; continuous, zero at both ends (C^1)."""
        d = self.theta2 - self.theta1
        s = np.clip((np.asarray(theta, dtype=float) - self.theta1) / d, 0.0, 1.0)
        return 6.0 * s * (1.0 - s) / d

    def activation(self, theta: float | np.ndarray) -> np.ndarray | float:
        """Desired activation a_des = 1 - N_des(theta), eq. (4.65)."""
        return 1.0 - self.projector_value(theta)


def max_slope_from_torque_rate(torque_rate_max: float, theta_rate_max: float, torque_max: float) -> float:
    """N'_max = tau_dot_max^p / |theta_dot tau_2|, eq. (4.69).

    ``torque_rate_max`` [Nm/s] (e.g. from the torque-loop bandwidth), worst-case
    ``theta_rate_max`` [unit/s] and lower-level torque ``torque_max`` [Nm].
    """
    if torque_rate_max <= 0.0 or theta_rate_max <= 0.0 or torque_max <= 0.0:
        raise HierarchyError("torque_rate_max, theta_rate_max and torque_max must be > 0")
    return torque_rate_max / (theta_rate_max * torque_max)


def smooth_activation(theta: np.ndarray, transition: CubicTransition) -> np.ndarray:
    """Vector of desired activations a_des(theta_k) (4.65), one per constraint."""
    return np.asarray(transition.activation(theta), dtype=float)


def self_collision_projector(J_i: np.ndarray, J_j: np.ndarray, a: float) -> np.ndarray:
    """Null space of one contact-point pair (i, j), eqs. (4.73)-(4.75).

    ``J_i``, ``J_j`` (n,) are the two collision-space Jacobian rows of the pair (3.24); the
    first two columns of V_(i,j) span them (4.75), both get the activation a_des(d_ij) (4.74).
    """
    Jp = np.vstack([np.reshape(J_i, -1), np.reshape(J_j, -1)])
    _, s, Vt = np.linalg.svd(Jp, full_matrices=False)
    keep = s > 1e-12 * max(float(s[0]), 1e-300)
    V = Vt[keep].T
    return projector_from_activation(V, np.full(V.shape[1], float(a)))


def self_collision_hierarchy(
    tau_up: np.ndarray,
    N_up: np.ndarray,
    tau_sca: np.ndarray,
    pair_projectors: list[np.ndarray],
    tau_down: np.ndarray,
) -> np.ndarray:
    """tau = tau_up + N_up (tau_sca + prod_i N_(i,h(i)) tau_down), eq. (4.76) [Nm]."""
    t = np.asarray(tau_down, dtype=float)
    for N in reversed(pair_projectors):  # the first pair is applied last (outermost)
        t = N @ t
    return tau_up + N_up @ (tau_sca + t)
