"""The controller's collision-volume MarkerArray: built once, updated after; an update gives what a
fresh build gives, and the build puts every marker where its volume is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from visualization_msgs.msg import Marker
from wbc_controller.collision_markers import CollisionMarkers
from wbc_controller.environment import Obstacle
from wbc_controller.model import RobotModel
from wbc_controller.visualization import close_pairs, collision_volumes

pytestmark = pytest.mark.timeout(60)

ROOT = Path(__file__).resolve().parents[1]
OBSTACLES = (Obstacle("table", (0.8, 0.6, 0.7), (1.0, -1.05, 0.35), 0.3),)
D_MAX = 0.6  # [m]: many pairs closer, so the lines are compared too


def _fields(m: Marker) -> tuple:
    p, o = m.pose.position, m.pose.orientation
    return (m.ns, m.id, m.type, m.text, m.header.frame_id, (m.header.stamp.sec, m.header.stamp.nanosec),
            (p.x, p.y, p.z, o.x, o.y, o.z, o.w), (m.scale.x, m.scale.y, m.scale.z),
            (m.color.r, m.color.g, m.color.b, m.color.a), [(q.x, q.y, q.z) for q in m.points])


@pytest.fixture(scope="module")
def robot():
    return RobotModel.from_yaml(ROOT / "config" / "robots" / "justin.yaml")


def test_an_updated_array_equals_a_fresh_one(robot):
    rng = np.random.default_rng(5)
    kept = CollisionMarkers(OBSTACLES)
    for k in range(3):
        state = robot.state(robot.random_configuration(rng, margin=0.1))
        stamp = Time(sec=k, nanosec=1000 * k)
        updated = [_fields(m) for m in kept(state, D_MAX, stamp).markers]
        fresh = [_fields(m) for m in CollisionMarkers(OBSTACLES)(state, D_MAX, stamp).markers]
        assert updated == fresh, k
    lines = next(m for m in kept(state, D_MAX, stamp).markers if m.ns == "active_pairs")
    assert len(lines.points) == 2 * len(close_pairs(state, D_MAX)) > 0


def test_every_marker_sits_on_its_volume(robot):
    state = robot.state(robot.random_configuration(np.random.default_rng(6), margin=0.1))
    markers = CollisionMarkers(OBSTACLES)(state, D_MAX, Time(sec=3))
    volumes = collision_volumes(state)
    shown = [m for m in markers.markers if m.ns == "collision_volumes"]
    assert len(shown) == sum(3 if v.kind == "capsule" else 1 for v in volumes)
    it = iter(shown)
    for v in volumes:
        T = v.transform_world_volume
        parts = [next(it) for _ in range(3 if v.kind == "capsule" else 1)]
        centre = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in parts])
        assert np.allclose(centre[0], T.translation, atol=1e-12)
        if v.kind == "capsule":  # cylinder, then the end spheres half a length up and down its axis
            assert parts[0].type == Marker.CYLINDER and parts[0].scale.z == pytest.approx(v.length)
            assert np.allclose(centre[1:], T.translation + np.outer([0.5, -0.5], v.length * T.rotation[:, 2]), atol=1e-12)
        q = parts[0].pose.orientation
        R = _rotation(q.x, q.y, q.z, q.w)
        assert np.allclose(R[:, 2], T.rotation[:, 2], atol=1e-9)  # the capsule axis (a sphere's: any)
        assert all(m.scale.x == m.scale.y == pytest.approx(2 * v.radius) for m in parts)
    box = next(m for m in markers.markers if m.ns == "obstacles")
    assert (box.text, box.scale.x, box.pose.position.y) == ("table", 0.8, -1.05)
    assert all(m.header.stamp.sec == 3 for m in markers.markers)


def _rotation(x, y, z, w) -> np.ndarray:
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
