"""Self-collision avoidance (Sec. 3.1, (3.2)-(3.24)).

Per cycle the collision model (capsules/spheres of the robot) is placed in C++ and the distances of
the non-excluded pairs are computed (see ``RobotState.collision_distances``); only the pairs with
d_(i,j) < d0 cost per-pair Python work (the rows J_d and mobilities below come from
``RobotState.collision_rows``, once per cycle for all tasks).  For each such pair with witness
points x_i, x_j and direction e = (x_j - x_i) / d (3.5):

    J_i = e^T J_xi,  J_j = e^T J_xj                          (3.7), (3.18)
    m_i = 1 / (J_i M^-1 J_i^T),  m_j likewise                (3.20)
    V = F_max / (3 d0^2) (d0 - d)^3,  F_sca = F_max / d0^2 (d - d0)^2      (3.8), (3.10)
    K_(i,j) = dF/dd-stiffness [[1,-1],[-1,1]],  D_(i,j) by double diagonalization (3.21)-(3.23)
    tau = sum [J_i; J_j]^T ([-F_sca; F_sca] - D_(i,j) [z_i_dot; z_j_dot])  (3.24)

Task coordinates are the distances x = d (one row per pair inside d0, so m varies per cycle) with
J_d = J_j - J_i (d_dot = z_j_dot - z_i_dot); then (3.24) is exactly tau = J_d^T F with
F = F_sca(d) - c d_dot and c = 2 xi sqrt(k mu), mu = m_i m_j / (m_i + m_j) (closed form of (3.23)
for (3.13), (3.22)).  ``activation`` is 1 for every reported pair.
"""

from __future__ import annotations

import numpy as np

from ..damping import check_damping_ratio
from ..model.robot_model import RobotModel
from ..model.state import RobotState
from .base import Task, TaskEvaluation, check_positive, distance_rows_evaluation, empty_rows_evaluation


class SelfCollisionAvoidance(Task):
    """Repulsive potentials between all active collision pairs closer than ``d0``.

    Args:
        d0: activation distance [m] (Table 3.1: 0.15 m).
        f_max: force at contact d = 0 [N] (Table 3.1: 25 N).
        damping_ratio: xi [-] for both directions of every pair (Table 3.1: 0 ... 1.3).
    """

    def __init__(
        self,
        robot: RobotModel,
        d0: float = 0.15,
        f_max: float = 25.0,
        damping_ratio: float = 1.0,
        name: str = "self_collision",
    ) -> None:
        self.name = name
        self.robot = robot
        self.d0 = check_positive(d0, f"{name}.d0")
        self.f_max = check_positive(f_max, f"{name}.f_max")
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        self.last_pair_index = np.zeros(0, dtype=int)
        self._empty = empty_rows_evaluation(name, robot.nv)  # no pair inside d0
        robot.request_collision_distance(self.d0)  # one shared narrow phase per cycle
        self._c = self.f_max / (self.d0 * self.d0)
        self._two_xi = 2.0 * self.xi

    def pair_names(self, pair_index: np.ndarray) -> list[tuple[str, str]]:
        """Geometry names of collision pairs (for diagnostics)."""
        g = self.robot.geom_names
        return [(g[a], g[b]) for a, b in self.robot.pair_geoms[np.asarray(pair_index, dtype=int)]]

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        cd, J, w = state.collision_rows(self.d0)  # J_d = J_j - J_i (3.18), w = 1/m_i + 1/m_j (3.20)
        self.last_pair_index = cd.pair_index
        if cd.distance.size == 0:
            return self._empty
        # (3.8), (3.10), (3.22), (3.23) with mu = m_i m_j / (m_i + m_j): all pairs have d < d0
        return distance_rows_evaluation(self.name, cd.distance, J, w, state.y_dot, self.d0, self._c, self._two_xi)
