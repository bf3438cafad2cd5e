"""Joint impedance: V = 1/2 (q - q_des)^T K (q - q_des) on a set of generalized coordinates.

x = y[idx] - y_des [rad | m], J = selection rows (m, n), F = -K x - D x_dot, D by double
diagonalization of (J M^-1 J^T)^-1 and K (3.23).  Used on the lowest level of the hierarchies
(Ch. 4, 6) to resolve the remaining redundancy.

Per cycle nothing is multiplied by the selection J: J M^-1 J^T is the (idx, idx) block of M^-1,
x_dot = y_dot[idx] and tau = J^T F scatters F into the rows idx (all exact).  With K = diag(k),
k > 0 the double diagonalization takes the form of ``DiagonalStiffnessDamping`` (one symmetric
(m, m) eigendecomposition); zero stiffnesses use the general ``damping_matrix_from_mobility``.
"""

from __future__ import annotations

import math

import numpy as np

from ..damping import DiagonalStiffnessDamping, check_damping_ratio, damping_matrix_from_mobility
from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from ..model.state import RobotState
from .base import Task, TaskEvaluation, as_vector, new_evaluation


class JointImpedance(Task):
    """Spring-damper on the joints ``joints`` (group name, list of names, or ``"all"``).

    Args:
        stiffness: scalar or (m,) [Nm/rad, N/m].
        damping_ratio: xi [-].
        target: (m,) desired joint values (default: zeros clipped into the limits).
    """

    def __init__(
        self,
        robot: RobotModel,
        joints="all",
        stiffness=50.0,
        damping_ratio: float = 0.7,
        target=None,
        name: str = "joint_impedance",
    ) -> None:
        self.name = name
        self.robot = robot
        self.idx = robot.joint_indices(joints, key=f"{name}.joints")
        m = self.idx.size
        if m == 0:
            raise ConfigError(f"{name}.joints", "no joints selected")
        k = as_vector(stiffness, m, f"{name}.stiffness")
        if np.any(k < 0.0):
            raise ConfigError(f"{name}.stiffness", "stiffness must be >= 0")
        self.k = k
        self._neg_k = -k
        self.K = np.diag(k)
        self.K.setflags(False)
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        self.J = np.zeros((m, robot.nv))
        self.J[np.arange(m), self.idx] = 1.0
        self.J.setflags(False)
        # Per-cycle index: a slice (views, no copies) if idx is a contiguous ascending range.
        i0 = int(self.idx[0])
        if np.array_equal(self.idx, np.arange(i0, i0 + m)):
            self._sel = slice(i0, i0 + m)
            self._block = (self._sel, self._sel)
        else:
            self._sel = self.idx
            self._block = np.ix_(self.idx, self.idx)
        self._damping = DiagonalStiffnessDamping(k, self.xi) if np.all(k > 0.0) else None
        self._target = np.zeros(m)
        self.set_target(robot.neutral()[self.idx] if target is None else target)

    @property
    def target(self) -> np.ndarray:
        t = self._target.copy()
        return t

    def set_target(self, target) -> None:
        """Desired joint values (m,) [rad | m] (copied in)."""
        self._target = as_vector(target, self.idx.size, f"{self.name}.target")

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        sel = self._sel
        x = state.y[sel] - self._target
        f_spring = self._neg_k * x  # -K x
        A = state.M_inv[self._block]  # J M^-1 J^T (3.20)
        D = self._damping(A) if self._damping is not None else damping_matrix_from_mobility(A, self.K, self.xi)  # (3.23)
        x_dot = state.y_dot[sel]  # J y_dot
        F = f_spring - D.dot(x_dot)
        tau = np.zeros(self.robot.nv)
        tau[sel] = F  # J^T F
        for a in (x, x_dot, F, tau, D):
            a.setflags(False)
        V = -0.5 * float(x.dot(f_spring))  # 1/2 x^T K x
        return new_evaluation(self.name, x, self.J, x_dot, F, tau, V, math.sqrt(x.dot(x)), self.K, D, None)
