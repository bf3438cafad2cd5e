"""The Justin model through config/robots/justin.yaml: coordinates, coupling, dynamics consistency,
collision model, and the torso geometry of (3.42) against the MJCF."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import RobotModel
from wbc_controller.tasks import TorsoWorkspace
from wbc_testing import JUSTIN_XML, JUSTIN_YAML, fd_jacobian

pytestmark = pytest.mark.skipif(not JUSTIN_XML.is_file(), reason="justin.xml not available")


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.from_yaml(JUSTIN_YAML)


def test_coordinates_and_collision_model(robot):
    assert robot.nv == 20  # r (3) + torso (3) + 2 x 7 arm joints
    assert robot.joint_names[:3] == ["base_x", "base_y", "base_yaw"]
    assert "torso_4" not in robot.joint_names and "head_pan" not in robot.joint_names
    assert all(n.startswith("col_") for n in robot.geom_names)
    n = robot.geom_model.ngeoms
    pairs = len(robot.geom_model.collisionPairs)
    assert n >= 25 and 250 <= pairs <= n * (n - 1) // 2  # the thesis' model: 28 volumes, 302 pairs
    # no excluded pair is inside d0 = 0.15 m at the neutral pose: nothing permanently active
    d = robot.state(robot.neutral()).all_pair_distances()
    assert d.min() > 0.15


def test_dynamics_consistency(robot):
    rng = np.random.default_rng(70)
    model, data = robot.model, robot.model.createData()
    for _ in range(5):
        y = robot.random_configuration(rng)
        yd = rng.normal(size=robot.nv)
        st = robot.state(y, yd)
        v = robot.S @ yd
        assert abs(0.5 * yd @ st.M @ yd - pin.computeKineticEnergy(model, data, robot.q_pin(y), v)) < 1e-9
        nle = pin.nonLinearEffects(model, data, robot.q_pin(y), v)
        assert np.max(np.abs(st.C @ yd + st.g - robot.S.T @ nle)) < 1e-8
        h = 1e-6
        Mdot = (robot.state(y + h * yd).M - robot.state(y - h * yd).M) / (2 * h)
        C = robot.state(y, yd).C
        assert np.max(np.abs(Mdot - C - C.T)) < 1e-5  # (2.7): M_dot - 2C skew-symmetric
        # chest upright (3.41): torso_4 body pitch cancels the torso pitch
        st = robot.state(y)
        R_t1 = st.frame_pose("torso_1").rotation
        R_chest = st.frame_pose("torso_center").rotation
        assert np.allclose(R_t1.T @ R_chest, np.eye(3), atol=1e-12)


def test_tcp_jacobian_matches_finite_differences(robot):
    rng = np.random.default_rng(71)
    y = robot.random_configuration(rng)
    dy = rng.normal(size=robot.nv)
    st = robot.state(y)
    J = st.frame_jacobian("left_tcp", pin.LOCAL_WORLD_ALIGNED).copy()
    p = lambda z: robot.state(z).frame_pose("left_tcp").translation  # noqa: E731
    assert np.max(np.abs(fd_jacobian(p, y) - J[:3])) < 1e-6
    assert np.allclose(fd_jacobian(lambda t: p(y + t[0] * dy), np.zeros(1))[:, 0], J[:3] @ dy, atol=1e-6)


def test_torso_center_point_formula_matches_the_model(robot):
    """p_t of (3.42) with the YAML lengths equals torso_center - torso_2 axis in the torso_1 frame."""
    ws = TorsoWorkspace(robot)
    rng = np.random.default_rng(72)
    for _ in range(10):
        y = robot.random_configuration(rng)
        q2 = rng.uniform(-80, 80) * math.pi / 180
        q3 = rng.uniform(max(0.0, -q2), min(2.3, 2.3 - q2))
        y[robot.joint_index("torso_2")], y[robot.joint_index("torso_3")] = q2, q3
        st = robot.state(y)
        T1 = st.frame_pose("torso_1")
        rel = T1.rotation.T @ (st.frame_pose("torso_center").translation - st.frame_pose("torso_2").translation)
        p, _ = ws.center_point(q2, q3)
        assert np.allclose([rel[0], rel[2]], p, atol=1e-9) and abs(rel[1]) < 1e-9


def test_a_payload_adds_its_weight_and_inertia_and_is_removed_again():
    """A held tool as a point mass m at c in the right grasp frame: the gravity torques grow by the gradient
    of its potential m g0 z_c(y) (finite differences), M by m J_c^T J_c (J_c: linear Jacobian of the point),
    M_dot - 2C stays skew-symmetric (2.7), and set_payloads(()) restores the model bitwise."""
    robot = RobotModel.from_yaml(JUSTIN_YAML)
    rng = np.random.default_rng(71)
    m, c = 0.7, np.array([0.0, 0.0, 0.675])  # the broom of config/tasks/broom.yaml
    y, yd = robot.random_configuration(rng), rng.normal(size=robot.nv)
    bare = robot.state(y, yd)
    g0, M0, C0 = bare.g.copy(), bare.M.copy(), bare.C.copy()
    robot.set_payloads((("right_grasp", m, c),))
    loaded = robot.state(y, yd)

    def z_point(yy):
        return (robot.state(yy).frame_pose("right_grasp").act(c))[2]

    grad = fd_jacobian(lambda yy: np.array([m * 9.81 * z_point(yy)]), y)[0]
    assert np.max(np.abs(loaded.g - g0 - grad)) < 1e-5
    T = robot.state(y).frame_pose("right_grasp")
    J = robot.state(y).point_jacobian(robot.model.frames[robot.frame_id("right_grasp")].parentJoint, T.act(c))
    assert np.max(np.abs(loaded.M - M0 - m * J.T @ J)) < 1e-9
    h = 1e-6
    Mdot = (robot.state(y + h * yd).M - robot.state(y - h * yd).M) / (2 * h)
    assert np.max(np.abs(Mdot - loaded.C - loaded.C.T)) < 1e-5
    assert np.max(np.abs(loaded.C - C0)) > 1e-3  # the payload is in C as well
    robot.set_payloads(())
    again = robot.state(y, yd)
    np.testing.assert_array_equal(again.g, g0)
    np.testing.assert_array_equal(again.M, M0)
