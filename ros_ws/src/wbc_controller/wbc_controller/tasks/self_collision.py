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
from ..readonly_arrays import ones as ones_readonly
from .base import Task, TaskEvaluation, check_positive, diag_pair_readonly, new_evaluation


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
        n = robot.nv
        z = [np.zeros(0), np.zeros((0, n)), np.zeros(0), np.zeros(0), np.zeros(n), np.zeros((0, 0)), np.zeros((0, 0))]
        for a in z:
            a.setflags(write=False)
        # no pair inside d0: a constant, read-only empty evaluation
        self._empty = TaskEvaluation(name, z[0], z[1], z[2], z[3], z[4], 0.0, float("inf"), z[5], z[6], ones_readonly(0))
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
        k = cd.distance.size
        if k == 0:
            return self._empty
        # (3.8), (3.10), (3.22) (as repulsive_potential; all k pairs have d < d0)
        x = cd.distance  # read-only already
        sgap = self.d0 - x
        cs = self._c * sgap
        F_sca = cs * sgap
        k_loc = 2.0 * cs
        # closed form of (3.23) for (3.13), (3.22): c = 2 xi sqrt(k mu) = pair_damping(m_i, m_j, k, xi)
        if min(w.tolist()) > 0.0:
            c = self._two_xi * np.sqrt(k_loc / w)
        else:  # a pair whose points cannot move along e: nothing to damp (mobility_damping)
            c = self._two_xi * np.sqrt(np.divide(k_loc, w, out=np.zeros(k), where=w > 0.0))
        x_dot = J.dot(state.y_dot)
        F = F_sca - c * x_dot
        tau = F.dot(J)  # (3.24) = J_d^T F
        (K, D), act = diag_pair_readonly(k_loc, c), ones_readonly(k)
        for a in (x_dot, F, tau):
            a.setflags(write=False)
        xl = x.tolist()
        return new_evaluation(
            self.name,
            x,
            J,
            x_dot,
            F,
            tau,
            float(F_sca.dot(sgap)) / 3.0,  # sum of (3.8)
            min(xl),  # closest distance [m]
            K,
            D,
            act,
        )
