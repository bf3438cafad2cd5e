"""Self-collision avoidance (Sec. 3.1, (3.2)-(3.24)).

Per cycle the collision model (capsules/spheres of the robot) is placed in C++ and the distances of
the non-excluded pairs are computed (see ``RobotState.collision_distances``); only the pairs with
d_(i,j) < d0 cost per-pair Python work.  For each such pair with witness points x_i, x_j and
direction e = (x_j - x_i) / d (3.5):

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

from ..damping import check_damping_ratio, mobility_damping
from ..model.robot_model import RobotModel
from ..model.state import LEVI_CIVITA, RobotState
from .base import Task, TaskEvaluation, check_positive, repulsive_potential, row_mobility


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
        z = [np.zeros(0), np.zeros((0, n)), np.zeros(0), np.zeros(0), np.zeros(n), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0)]
        for a in z:
            a.setflags(write=False)
        # no pair inside d0: a constant, read-only empty evaluation
        self._empty = TaskEvaluation(name, z[0], z[1], z[2], z[3], z[4], 0.0, float("inf"), z[5], z[6], z[7])

    def pair_names(self, pair_index: np.ndarray) -> list[tuple[str, str]]:
        """Geometry names of collision pairs (for diagnostics)."""
        g = self.robot.geom_names
        return [(g[a], g[b]) for a, b in self.robot.pair_geoms[np.asarray(pair_index, dtype=int)]]

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        cd = state.collision_distances(self.d0)
        self.last_pair_index = cd.pair_index
        k = cd.distance.size
        if k == 0:
            return self._empty
        robot = self.robot
        joints = robot.geom_parent_joints[robot.pair_geoms[cd.pair_index]]  # (k, 2)
        e = cd.direction
        # e^T (J_v - [p]x J_w) = (e, p x e) . (J_v, J_w): point Jacobian (3.15) projected (3.17);
        # J_w of a joint = data.J (WORLD, all joints) restricted to the joint's support columns.
        ca = np.concatenate([e, np.einsum("ijk,nj,nk->ni", LEVI_CIVITA, cd.point_a, e)], axis=1)  # (k, 6)
        cb = np.concatenate([e, np.einsum("ijk,nj,nk->ni", LEVI_CIVITA, cd.point_b, e)], axis=1)
        dJ = state.data.J  # (6, n_pin)
        Ji = ((ca @ dJ) * robot.joint_support[joints[:, 0]]) @ robot.S  # (k, n) (3.18)
        Jj = ((cb @ dJ) * robot.joint_support[joints[:, 1]]) @ robot.S
        J = Jj - Ji  # (k, n): d_dot = z_j_dot - z_i_dot
        V, F_sca, k_loc = repulsive_potential(cd.distance, self.d0, self.f_max)
        Minv = state.M_inv
        # reflected masses m_i = 1 / (J_i M^-1 J_i^T) (3.20); mu^-1 = 1/m_i + 1/m_j
        w_i = row_mobility(Ji, Minv)
        w_j = row_mobility(Jj, Minv)
        c = mobility_damping(w_i + w_j, k_loc, self.xi)  # = pair_damping(m_i, m_j, k, xi)
        x = np.array(cd.distance)
        x_dot = J @ state.y_dot
        F = F_sca - c * x_dot
        tau = J.T @ F
        K = np.diag(k_loc)
        D = np.diag(c)
        act = np.ones(k)
        for a in (x, J, x_dot, F, tau, K, D, act):
            a.setflags(write=False)
        return TaskEvaluation(
            name=self.name,
            x=x,
            J=J,
            x_dot=x_dot,
            F=F,
            tau=tau,
            potential=float(V.sum()),
            error_norm=float(np.min(x)),  # closest distance [m]
            K=K,
            D=D,
            activation=act,
        )
