"""Platform collision avoidance (Fig. 6.3, Sec. 6.2): the mobile base is repelled from static obstacles.

The same repulsive field as the self-collision avoidance (Sec. 3.1), between every volume of the
platform (robot YAML ``collision.platform_volumes``) and every obstacle of the controller's world
model (:mod:`..environment`, boxes in the odometry frame). Per cycle the volumes are placed and all
platform-obstacle distances computed in one Pinocchio/coal C++ call; each pair with witness points
x_i (platform) and x_j (obstacle, at rest) and e = (x_j - x_i) / d inside d0 gives one row:

    J_d = -e^T J_xi          d_dot = J_d y_dot  (the obstacle does not move)       (3.7), (3.18)
    m = 1 / (J_d M^-1 J_d^T)                                                       (3.20)
    V = F_max / (3 d0^2) (d0 - d)^3,  F_sca = F_max / d0^2 (d - d0)^2               (3.8), (3.10)
    F = F_sca - c d_dot,  c = 2 xi sqrt(k m),  k = dF_sca/dd-stiffness              (3.22), (3.23)
    tau = J_d^T F                                                                  (3.24)

The platform volumes are rigid on the base, so tau acts on the base coordinates only and reaches the
wheels through the admittance (Ch. 5). Rows change per cycle like the self-collision's; ``activation``
is 1 for every reported pair.
"""

from __future__ import annotations

import fnmatch

import coal
import numpy as np
import pinocchio as pin

from ..damping import check_damping_ratio
from ..environment import Obstacle
from ..model.errors import ConfigError, GeometryNotFound
from ..model.robot_model import RobotModel
from ..model.state import _CROSS, RobotState
from .base import Task, TaskEvaluation, check_positive, distance_rows_evaluation, empty_rows_evaluation, row_mobility


class PlatformCollisionAvoidance(Task):
    """Repulsive potentials between the platform's volumes and static obstacles closer than ``d0``.

    Args:
        obstacles: the world model (may be empty: the task then never acts).
        d0: activation distance [m]; f_max: force at contact d = 0 [N]; damping_ratio: xi [-].
    """

    def __init__(
        self,
        robot: RobotModel,
        obstacles: tuple[Obstacle, ...],
        d0: float = 0.2,
        f_max: float = 100.0,
        damping_ratio: float = 1.0,
        name: str = "platform_collision",
    ) -> None:
        self.name = name
        self.robot = robot
        self.d0 = check_positive(d0, f"{name}.d0")
        self.f_max = check_positive(f_max, f"{name}.f_max")
        self.xi = check_damping_ratio(damping_ratio, f"{name}.damping_ratio")
        patterns = robot.config.collision.platform_volumes
        if not patterns:
            raise ConfigError(f"{name}", "the robot YAML names no collision.platform_volumes")
        src = robot.geom_model
        names = [src.geometryObjects[i].name for i in range(src.ngeoms)]
        volumes = sorted({i for p in patterns for i in range(len(names)) if fnmatch.fnmatchcase(names[i], p)})
        for p in patterns:
            if not fnmatch.filter(names, p):
                raise GeometryNotFound("robot.collision.platform_volumes", f"{p!r} matches no geometry", names)
        gm = pin.GeometryModel()
        for i in volumes:
            gm.addGeometryObject(pin.GeometryObject(src.geometryObjects[i]))
        for ob in obstacles:
            place = pin.SE3(pin.utils.rotate("z", ob.yaw), np.array(ob.position, dtype=float))
            gm.addGeometryObject(pin.GeometryObject(f"obstacle_{ob.name}", 0, place, coal.Box(*ob.extents)))
        nv = len(volumes)
        for a in range(nv):
            for b in range(len(obstacles)):
                gm.addCollisionPair(pin.CollisionPair(a, nv + b))
        self.geom_model = gm
        self.geom_data = pin.GeometryData(gm)
        # references into geom_data's results (updated in place by every computeDistances): iterating
        # the bound std::vector itself costs ~2 us per element and cycle
        self._results = list(self.geom_data.distanceResults)
        self._closest_index = 0
        self.pairs = [(names[volumes[a]], obstacles[b].name) for a in range(nv) for b in range(len(obstacles))]
        self._pair_joint = [int(gm.geometryObjects[gm.collisionPairs[k].first].parentJoint)
                            for k in range(len(gm.collisionPairs))]
        self._c = self.f_max / (self.d0 * self.d0)
        self.last_pairs: list[tuple[str, str]] = []  # the pairs inside d0 at the last evaluation
        self._empty = empty_rows_evaluation(name, robot.nv)  # no pair inside d0

    def distances(self, state: RobotState) -> list:
        """coal DistanceResults of every platform-obstacle pair at ``state`` (one C++ call)."""
        pin.updateGeometryPlacements(self.robot.model, state.data, self.geom_model, self.geom_data)
        self._closest_index = pin.computeDistances(self.geom_model, self.geom_data)  # the pair with the smallest d
        return self._results

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        if not self.pairs:
            return self._empty
        results = self.distances(state)
        if results[self._closest_index].min_distance >= self.d0:  # nearest pair outside: nothing to do
            self.last_pairs = []
            return self._empty
        d0 = self.d0
        dist = [r.min_distance for r in results]
        inside = [k for k, dk in enumerate(dist) if dk < d0]
        self.last_pairs = [self.pairs[k] for k in inside]
        rs = [results[k] for k in inside]
        x = np.array([dist[k] for k in inside])
        pts = np.array([p for r in rs for p in (r.getNearestPoint1(), r.getNearestPoint2())])  # x_i, x_j
        diff = pts[1::2] - pts[0::2]
        nd = np.sqrt((diff * diff).sum(axis=1))
        if x.min() > 1e-9 and nd.min() > 1e-12:
            E = diff / nd[:, None]  # (3.5)
        else:  # touching/penetrating: coal's normal instead of (x_j - x_i) / |.|
            E = np.array([r.normal if (dk <= 1e-9 or n_ <= 1e-12) else dv / n_
                          for r, dk, n_, dv in zip(rs, x.tolist(), nd.tolist(), diff)])
        # (3.7) with the point Jacobian (3.15) of x_i on its joint, the obstacle at rest:
        # J_d = -e^T (J_v - [x_i]x J_w) = -(e . J_v + (x_i x e) . J_w)
        pxe = (pts[0::2, :, None] * E[:, None, :]).reshape(-1, 9).dot(_CROSS)  # rows x_i x e
        Ce = np.concatenate((E, pxe), axis=1)  # (k, 6)
        joints = [self._pair_joint[k] for k in inside]
        if len(set(joints)) == 1:
            J = -Ce.dot(state.joint_jacobian_world(joints[0]))
        else:
            J = -np.array([c.dot(state.joint_jacobian_world(j)) for c, j in zip(Ce, joints)])
        x.setflags(False)
        J.setflags(False)
        return distance_rows_evaluation(self.name, x, J, row_mobility(J, state.M_inv), state.y_dot, d0, self._c,
                                        2.0 * self.xi)  # row_mobility: 1/m (3.20)
