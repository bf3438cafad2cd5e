"""Avoidance of mechanical end stops (Sec. 3.4.3, (3.58), (3.59)).

Per joint i:  V_i = k_i (q_i - q_i,lower)^2 for q_i <= q_i,lower, 0 in between,
k_i (q_i - q_i,upper)^2 for q_i >= q_i,upper (3.58), with q_lower = q_min + margin and
q_upper = q_max - margin.  Coordinates are Pinocchio joint coordinates, so a tendon-coupled joint
(q_t4 = -(q_t2 + q_t3)) gets its end stops through its row of the coupling map S.
Damping (3.59) is diagonal: d_i = 2 xi sqrt(m_i 2 k_i) on active joints with the reflected inertia
m_i = 1 / (J_i M^-1 J_i^T) (3.20), (3.23).  The task always has one row per joint; ``activation``
is 1 on joints inside their end-stop zone.
"""

from __future__ import annotations

import math

import numpy as np

from ..damping import check_damping_ratio, mobility_damping
from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from ..model.state import RobotState
from .base import Task, TaskEvaluation, as_vector, diag_matrix, make_evaluation, new_evaluation, row_mobility


class EndStops(Task):
    """Repulsion from the joint limits of ``joints`` (names in the reduced Pinocchio model,
    coupled joints allowed) or of every joint with finite limits (``joints=None``).

    Args:
        stiffness: k_i,mes [Nm/rad^2] (scalar or per joint), V = k (q - q_lower)^2.
        margin: [rad | m] distance from the mechanical limit where the potential starts.
        lower, upper: optional explicit mechanical limits (override the model's).
    """

    def __init__(
        self,
        robot: RobotModel,
        joints=None,
        stiffness=100.0,
        margin=0.1,
        damping_ratio: float = 0.7,
        lower=None,
        upper=None,
        name: str = "end_stops",
    ) -> None:
        self.name = name
        self.robot = robot
        model = robot.model
        lo_all = model.lowerPositionLimit.copy()
        hi_all = model.upperPositionLimit.copy()
        for i, n in enumerate(robot.pin_names):  # YAML overrides of independent joints
            if n in robot.config.joint_limits:
                lo_all[i], hi_all[i] = robot.config.joint_limits[n]
        if joints is None:
            rows = [
                i
                for i in range(len(robot.pin_names))
                if np.isfinite(lo_all[i]) and np.isfinite(hi_all[i]) and abs(lo_all[i]) < 1e10 and abs(hi_all[i]) < 1e10
            ]
        else:
            names = robot.config.joint_groups.get(joints, joints) if isinstance(joints, str) else joints
            rows = [robot.pin_coordinate_index(n) for n in names]
        if not rows:
            raise ConfigError(f"{name}.joints", "no joint with finite limits selected")
        self.rows = np.array(rows, dtype=int)
        self.joint_names = [robot.pin_names[i] for i in rows]
        m = self.rows.size
        qmin = lo_all[self.rows] if lower is None else as_vector(lower, m, f"{name}.lower")
        qmax = hi_all[self.rows] if upper is None else as_vector(upper, m, f"{name}.upper")
        if not (np.all(np.isfinite(qmin)) and np.all(np.isfinite(qmax))):
            raise ConfigError(f"{name}.joints", f"joints without finite limits: {self.joint_names}")
        margin = as_vector(margin, m, f"{name}.margin")
        self.q_lower = qmin + margin
        self.q_upper = qmax - margin
        if np.any(self.q_lower >= self.q_upper) or np.any(margin < 0.0):
            raise ConfigError(f"{name}.margin", "margin must be >= 0 and smaller than half the joint range")
        self.k = as_vector(stiffness, m, f"{name}.stiffness")
        if np.any(self.k <= 0.0):
            raise ConfigError(f"{name}.stiffness", "stiffness must be > 0")
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        self.J = np.ascontiguousarray(robot.S[self.rows])  # (m, n): q_i = S_i y + s0_i
        self.J.setflags(False)
        # q = S[rows] y + s0[rows] and J y_dot are the rows of the state's q_pin, v_pin (exactly):
        # a slice (read-only views) for a contiguous ascending range of rows
        r0 = rows[0]
        self._copies = rows != list(range(r0, r0 + m))
        self._sel = self.rows if self._copies else slice(r0, r0 + m)
        self._zm, self._zn, self._zmm = np.zeros(m), np.zeros(robot.nv), np.zeros((m, m))
        for a in (self._zm, self._zn, self._zmm):
            a.setflags(False)

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        q = state.q_pin[self._sel]  # S_i y + s0_i
        e = q - np.minimum(np.maximum(q, self.q_lower), self.q_upper)  # q - q_lower below, q - q_upper above, else 0
        if not np.count_nonzero(e):  # every joint inside its free range: V = 0, F = 0 (fast path)
            x_dot = state.v_pin[self._sel]  # J y_dot
            if self._copies:  # fancy indexing copied: hand out read-only arrays
                q.setflags(False)
                x_dot.setflags(False)
            return new_evaluation(self.name, q, self.J, x_dot, self._zm, self._zn, 0.0, 0.0, self._zmm, self._zmm, self._zm)
        active = e != 0.0
        grad = 2.0 * self.k * e  # dV/dq (3.58)
        k_loc = np.where(active, 2.0 * self.k, 0.0)
        w = row_mobility(self.J, state.M_inv)  # J_i M^-1 J_i^T = 1 / m_i
        D = diag_matrix(mobility_damping(w, k_loc, self.xi))  # (3.59)
        return make_evaluation(
            self.name,
            q,
            self.J,
            state,
            grad,
            float(self.k.dot(e * e)),
            diag_matrix(k_loc),
            D,
            math.sqrt(e.dot(e)),
            activation=active.astype(float),
        )
