"""The controller's /wbc/collision_markers (visualization_msgs/MarkerArray): the swept-sphere volumes
(green; a capsule as a cylinder and two spheres), the pairs closer than a distance (red lines) and
the obstacles of the platform collision avoidance (grey boxes).

The markers are built once; a later call changes only the stamps, the volumes' poses and the
lines. Building the 54 markers of the Justin model anew took ~5 ms a call and their publication ~2
ms (2026-12-23, a slow hour), one cycle in ``marker_decimation`` (100) that waited that long.
"""

from __future__ import annotations

import math

import pinocchio as pin
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker, MarkerArray

from .visualization import close_pairs, collision_volumes


class CollisionMarkers:
    def __init__(self, obstacles=()) -> None:
        self._obstacles = tuple(obstacles)
        self._array: MarkerArray | None = None
        self._volume_parts: list[list[tuple[Marker, float]]] = []  # per volume: (marker, offset along its z [m])
        self._lines: Marker | None = None

    def __call__(self, state, d_max: float, stamp: Time) -> MarkerArray:
        """The array for ``state`` (the same object every call: publish it before the next call)."""
        volumes = collision_volumes(state)
        if self._array is None:
            self._build(volumes)
        for m in self._array.markers:
            m.header.stamp = stamp
        for vol, parts in zip(volumes, self._volume_parts):
            T = vol.transform_world_volume
            qx, qy, qz, qw = (float(v) for v in pin.Quaternion(T.rotation).coeffs())
            p, z = T.translation, T.rotation[:, 2]
            for m, offset in parts:
                pos, ori = m.pose.position, m.pose.orientation
                pos.x, pos.y, pos.z = (float(v) for v in p + offset * z)
                ori.x, ori.y, ori.z, ori.w = qx, qy, qz, qw
        self._lines.points = [Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))
                              for pair in close_pairs(state, d_max) for v in (pair.point_a, pair.point_b)]
        return self._array

    def _build(self, volumes) -> None:
        markers = []
        for k, ob in enumerate(self._obstacles):
            m = Marker(ns="obstacles", id=k, type=Marker.CUBE, action=Marker.ADD, text=ob.name)
            m.header.frame_id = "world"
            m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in ob.position)
            m.pose.orientation.z, m.pose.orientation.w = math.sin(ob.yaw / 2), math.cos(ob.yaw / 2)
            m.scale.x, m.scale.y, m.scale.z = (float(v) for v in ob.extents)
            m.color.r = m.color.g = m.color.b = 0.5
            m.color.a = 0.3
            markers.append(m)
        mid = 0
        for vol in volumes:
            d = 2.0 * vol.radius
            parts = [(Marker.SPHERE, d, 0.0)]
            if vol.kind == "capsule":
                parts = [(Marker.CYLINDER, vol.length, 0.0), (Marker.SPHERE, d, vol.length / 2),
                         (Marker.SPHERE, d, -vol.length / 2)]
            self._volume_parts.append([])
            for kind, height, offset in parts:
                m = Marker(ns="collision_volumes", id=mid, type=kind, action=Marker.ADD)
                m.header.frame_id = "world"
                m.scale.x = m.scale.y = float(d)
                m.scale.z = float(height)
                m.color.r, m.color.g, m.color.b, m.color.a = 0.2, 0.8, 0.2, 0.3
                markers.append(m)
                self._volume_parts[-1].append((m, offset))
                mid += 1
        lines = Marker(ns="active_pairs", id=0, type=Marker.LINE_LIST, action=Marker.ADD)
        lines.header.frame_id = "world"
        lines.pose.orientation.w = 1.0
        lines.scale.x = 0.01
        lines.color.r, lines.color.a = 1.0, 1.0
        markers.append(lines)
        self._lines = lines
        self._array = MarkerArray(markers=markers)

