"""Task abstraction and result type shared by the Chapter 3 task library.

A task maps the per-cycle :class:`~wbc_controller.model.RobotState` to a frozen
:class:`TaskEvaluation`: coordinates x(y), Jacobian J = dx/dy (w.r.t. y_dot), potential V(x),
task force F = -(dV/dx)^T - D x_dot and torque tau = J^T F (3.1, 3.2).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..damping import damping_matrix_from_mobility
from ..model.errors import ConfigError
from ..model.state import RobotState
from ..readonly_arrays import ones as ones_readonly


@dataclass(frozen=True)
class TaskEvaluation:
    """One task at one control cycle.

    Attributes:
        name: task name.
        x: (m,) task coordinates (or error coordinates where x is not a vector space; see the task).
        J: (m, n) Jacobian w.r.t. y_dot of the reduced model (n = robot.nv).
        x_dot: (m,) rate of x: J y_dot (minus the target's motion where a task tracks a moving target).
        F: (m,) task force including damping, -(dV/dx)^T - D x_dot (possibly saturated, see task).
        tau: (n,) = J^T F [N, Nm].
        potential: V [J].
        error_norm: task-specific error measure (documented per task).
        K: (m, m) task stiffness (for stiffness-consistent projectors).
        D: (m, m) task damping.
        activation: (m,) in [0, 1] for unilateral tasks, None for bilateral tasks.
    """

    name: str
    x: np.ndarray
    J: np.ndarray
    x_dot: np.ndarray
    F: np.ndarray
    tau: np.ndarray
    potential: float
    error_norm: float
    K: np.ndarray
    D: np.ndarray
    activation: np.ndarray | None = None

    @property
    def dim(self) -> int:
        return int(self.x.shape[0])


_new = object.__new__


def new_evaluation(name, x, J, x_dot, F, tau, potential, error_norm, K, D, activation) -> TaskEvaluation:
    """``TaskEvaluation(...)`` (same fields, same positional order) without the per-field
    ``object.__setattr__`` calls of the frozen dataclass ``__init__`` (~1.5 us less per task and
    cycle).  The caller passes read-only arrays and Python floats for potential/error_norm."""
    ev = _new(TaskEvaluation)
    d = ev.__dict__
    d["name"] = name
    d["x"] = x
    d["J"] = J
    d["x_dot"] = x_dot
    d["F"] = F
    d["tau"] = tau
    d["potential"] = potential
    d["error_norm"] = error_norm
    d["K"] = K
    d["D"] = D
    d["activation"] = activation
    return ev


class Task(ABC):
    """Potential-field task (Ch. 3). Parameters are validated in ``__init__``, never in ``evaluate``."""

    name: str

    @abstractmethod
    def evaluate(self, state: RobotState) -> TaskEvaluation:
        """Evaluate the task at ``state`` (kinematics/dynamics shared, computed once per cycle)."""


def make_evaluation(
    name: str,
    x: np.ndarray,
    J: np.ndarray,
    state: RobotState,
    grad: np.ndarray,
    potential: float,
    K: np.ndarray,
    D: np.ndarray,
    error_norm: float,
    activation: np.ndarray | None = None,
) -> TaskEvaluation:
    """Assemble F = -grad - D x_dot and tau = J^T F; arrays become read-only."""
    x_dot = J.dot(state.y_dot)
    F = -grad - D.dot(x_dot)
    tau = F.dot(J)  # J^T F
    arrays = [x, J, x_dot, F, tau, K, D] + ([activation] if activation is not None else [])
    for a in arrays:
        a.setflags(False)
    return new_evaluation(name, x, J, x_dot, F, tau, float(potential), float(error_norm), K, D, activation)


def task_damping(state: RobotState, J: np.ndarray, K: np.ndarray, xi: float) -> np.ndarray:
    """D from the reflected inertia Lambda = (J M^-1 J^T)^-1 and K by double diagonalization (3.23)."""
    if J.shape[0] == 0:
        return np.zeros((0, 0))
    return damping_matrix_from_mobility(J @ state.M_inv @ J.T, K, xi)


# ------------------------------------------------------------------ repulsive potential (3.8)-(3.10)


def repulsive_potential(d: np.ndarray, d0: float, f_max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Potential (3.8), force (3.10) and local stiffness (3.22) of the cubic repulsive field.

    V(d) = F_max / (3 d0^2) (d0 - d)^3, F(d) = -dV/dd = F_max / d0^2 (d - d0)^2,
    k(d) = d^2V/dd^2 = 2 F_max (d0 - d) / d0^2 for d <= d0; all zero for d > d0.
    F(0) = F_max, F(d0) = 0, dF/dd(d0) = 0 (C^2 potential).

    Args:
        d: distances [m] (negative = penetration; the field continues).
        d0: activation distance [m]; f_max: force at d = 0 [N].

    Returns:
        (V [J], F [N], k [N/m]) arrays of the shape of ``d``.
    """
    s = np.maximum(d0 - np.asarray(d, dtype=float), 0.0)
    c = f_max / (d0 * d0)
    cs = c * s
    F = cs * s
    return F * s / 3.0, F, 2.0 * cs


def empty_rows_evaluation(name: str, n: int) -> TaskEvaluation:
    """A constant, read-only evaluation with no rows (a distance task with no pair inside d0)."""
    z = [np.zeros(0), np.zeros((0, n)), np.zeros(n), np.zeros((0, 0))]
    for a in z:
        a.setflags(False)
    return TaskEvaluation(name, z[0], z[1], z[0], z[0], z[2], 0.0, float("inf"), z[3], z[3], ones_readonly(0))


def distance_rows_evaluation(name: str, x: np.ndarray, J: np.ndarray, w: np.ndarray, y_dot: np.ndarray,
                             d0: float, c: float, two_xi: float) -> TaskEvaluation:
    """Rows of distances x < d0 (read-only, (k,)) with d_dot = J y_dot (read-only J (k, n)) and
    w = 1/m the inverse reflected mass of each row (3.20), in the cubic field (3.8), (3.10) with
    c = F_max / d0^2: F = F_sca(d) - c_i d_dot, c_i = 2 xi sqrt(k m) (closed form of (3.23) for the
    local stiffness (3.22)), tau = J^T F (3.24); a row whose points cannot move along it gets no
    damping.  Shared by the self-collision and the platform collision avoidance."""
    k = x.size
    sgap = d0 - x
    cs = c * sgap
    F_sca = cs * sgap
    k_loc = 2.0 * cs
    # a row whose points cannot move along it (w = 0): nothing to damp
    cd = two_xi * (np.sqrt(k_loc / w) if min(w.tolist()) > 0.0
                   else np.sqrt(np.divide(k_loc, w, out=np.zeros(k), where=w > 0.0)))
    x_dot = J.dot(y_dot)
    F = F_sca - cd * x_dot
    tau = F.dot(J)
    (K, D), act = diag_pair_readonly(k_loc, cd), ones_readonly(k)
    for a in (x_dot, F, tau):
        a.setflags(False)
    return new_evaluation(name, x, J, x_dot, F, tau, float(F_sca.dot(sgap)) / 3.0,  # sum of (3.8)
                          min(x.tolist()), K, D, act)  # error_norm: the closest distance [m]


def diag_matrix(values) -> np.ndarray:
    """(m, m) diagonal matrix of ``values`` (a list or (m,) array); cheaper than np.diag for small m."""
    m = len(values)
    D = np.zeros((m, m))
    D.ravel()[:: m + 1] = values
    return D


def diag_pair_readonly(a, b) -> tuple[np.ndarray, np.ndarray]:
    """Read-only diagonal matrices diag(a), diag(b) of equal size m in one allocation (K and D of
    tasks with one-dimensional rows)."""
    m = len(a)
    KD = np.zeros((2, m, m))
    KD.reshape(2, -1)[:, :: m + 1] = (a, b)
    KD.setflags(False)
    return KD[0], KD[1]


def row_mobility(J: np.ndarray, M_inv: np.ndarray) -> np.ndarray:
    """(m,) J_i M^-1 J_i^T of every row of J (the inverse reflected masses, (3.20))."""
    return (J.dot(M_inv) * J).sum(axis=1)


def check_positive(value: float, key: str, allow_zero: bool = False, allow_inf: bool = False) -> float:
    """Validate a positive scalar parameter at construction time."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
        raise ConfigError(key, f"expected a number, got {value!r}")
    v = float(value)
    if np.isnan(v) or (np.isinf(v) and not allow_inf) or v < 0.0 or (v == 0.0 and not allow_zero):
        raise ConfigError(key, f"expected a {'non-negative' if allow_zero else 'positive'} number, got {value!r}")
    return v


def as_vector(value, m: int, key: str, allow_inf: bool = False) -> np.ndarray:
    """Broadcast a scalar or a length-m sequence to a float (m,) array."""
    a = np.array(value, dtype=float).reshape(-1)
    if a.size == 1:
        a = np.full(m, a[0])
    if a.shape != (m,):
        raise ConfigError(key, f"expected a scalar or {m} values, got {value!r}")
    if np.any(np.isnan(a)) or (not allow_inf and not np.all(np.isfinite(a))):
        raise ConfigError(key, f"non-finite values in {value!r}")
    return a
