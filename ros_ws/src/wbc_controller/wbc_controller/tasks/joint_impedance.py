"""Joint impedance: V = 1/2 (q - q_des)^T K (q - q_des) on a set of generalized coordinates.

x = y[idx] - y_des [rad | m], J = selection rows (m, n), F = -K x - D x_dot, D by double
diagonalization of (J M^-1 J^T)^-1 and K (3.23).  Used on the lowest level of the hierarchies
(Ch. 4, 6) to resolve the remaining redundancy.
"""

from __future__ import annotations

import numpy as np

from ..damping import check_damping_ratio
from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from ..model.state import RobotState
from .base import Task, TaskEvaluation, as_vector, make_evaluation, task_damping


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
        self.K = np.diag(k)
        self.K.setflags(write=False)
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        self.J = np.zeros((m, robot.nv))
        self.J[np.arange(m), self.idx] = 1.0
        self.J.setflags(write=False)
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
        x = state.y[self.idx] - self._target
        grad = self.K @ x
        D = task_damping(state, self.J, self.K, self.xi)
        return make_evaluation(self.name, x, self.J, state, grad, 0.5 * x @ grad, self.K, D, float(np.linalg.norm(x)))
