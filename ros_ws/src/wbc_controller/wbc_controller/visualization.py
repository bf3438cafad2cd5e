"""What a viewer needs to show the controller's collision model (Fig. 3.2): the swept-sphere
volumes in the world and the pairs closer than a distance, with their witness points. ROS-free."""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class Volume:
    name: str
    kind: str  # "sphere" or "capsule" (capsule axis: the volume frame's z axis)
    transform_world_volume: pin.SE3
    radius: float  # [m]
    length: float  # cylinder length between the two half spheres [m] (0 for spheres)


@dataclass(frozen=True)
class ClosePair:
    name_a: str
    name_b: str
    point_a: np.ndarray  # (3,) witness point on a, world [m]
    point_b: np.ndarray
    distance: float  # [m]


def collision_volumes(state) -> list[Volume]:
    """Every sphere and capsule of the robot's collision model at the state's configuration."""
    robot = state.robot
    gd = state.geom_data
    pin.updateGeometryPlacements(robot.model, state.data, robot.geom_model, gd)
    out = []
    for k, go in enumerate(robot.geom_model.geometryObjects):
        g = go.geometry
        if isinstance(g, coal.Capsule):
            out.append(Volume(go.name, "capsule", pin.SE3(gd.oMg[k]), float(g.radius), 2.0 * float(g.halfLength)))
        elif isinstance(g, coal.Sphere):
            out.append(Volume(go.name, "sphere", pin.SE3(gd.oMg[k]), float(g.radius), 0.0))
    return out


def close_pairs(state, d_max: float) -> list[ClosePair]:
    """Collision pairs with distance below ``d_max`` [m] (e.g. the avoidance's d0)."""
    robot = state.robot
    res = state.collision_distances(d_max)
    names = [go.name for go in robot.geom_model.geometryObjects]
    out = []
    for i, k in enumerate(res.pair_index):
        pair = robot.geom_model.collisionPairs[int(k)]
        out.append(ClosePair(names[pair.first], names[pair.second], np.array(res.point_a[i]),
                             np.array(res.point_b[i]), float(res.distance[i])))
    return out
