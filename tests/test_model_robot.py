"""Robot model: YAML validation, locking, exact torso coupling, M/C/g consistency (Sec. 2.1, 3.41)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import (
    ConfigError,
    FrameNotFound,
    JointNotFound,
    RobotConfig,
    RobotModel,
    StateError,
)
from wbc_testing import MINI_YAML, fd_jacobian


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.from_yaml(MINI_YAML)


def _raw():
    import yaml

    return yaml.safe_load(MINI_YAML.read_text())["robot"]


def test_config_errors_name_key_and_choices():
    d = _raw()
    d["bse"] = {}
    with pytest.raises(ConfigError) as e:
        RobotConfig.from_dict(d, MINI_YAML.parent)
    assert e.value.key == "robot.bse" and "base" in e.value.choices
    d = _raw()
    d["base"]["type"] = "omni"
    with pytest.raises(ConfigError) as e:
        RobotConfig.from_dict(d, MINI_YAML.parent)
    assert e.value.key == "robot.base.type" and e.value.choices == ("planar", "fixed")
    d = _raw()
    d["locked_joints"]["no_such_joint"] = 0.0
    with pytest.raises(JointNotFound) as e:
        RobotModel(RobotConfig.from_dict(d, MINI_YAML.parent))
    assert "head_pan" in e.value.choices
    d = _raw()
    d["tool_frames"]["tcp"] = "nowhere"
    with pytest.raises(FrameNotFound):
        RobotModel(RobotConfig.from_dict(d, MINI_YAML.parent))


def test_coordinates_locking_and_coupling(robot):
    # y = (r, q): base first, locked wheel/leg/head and the coupled torso_4 removed
    assert robot.joint_names[:3] == ["base_x", "base_y", "base_yaw"]
    for locked in ("leg_1", "steer_1", "drive_1", "head_pan", "torso_4"):
        assert locked not in robot.joint_names
    assert robot.nv == 12 and robot.model.nv == 13
    i4 = robot.pin_coordinate_index("torso_4")
    row = robot.S[i4]
    assert row[robot.joint_index("torso_2")] == -1.0 and row[robot.joint_index("torso_3")] == -1.0
    assert np.count_nonzero(row) == 2
    with pytest.raises(StateError):
        robot.state(np.zeros(robot.nv + 1))
    with pytest.raises(StateError):
        robot.state(np.full(robot.nv, np.nan))


def test_chest_stays_upright_under_coupling(robot):
    """(3.41) with constant 0: the chest keeps its orientation for any q_t2, q_t3."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        y = robot.random_configuration(rng)
        y[robot.joint_index("base_yaw")] = 0.0
        y[robot.joint_index("torso_1")] = 0.0
        R = robot.state(y).frame_pose("torso_4").rotation
        assert np.allclose(R, np.eye(3), atol=1e-12)


def test_reduced_dynamics_match_independent_algorithms(robot):
    """M_y = S^T M S against the kinetic energy (RNEA-free path), g_y against the FD gradient of V_g."""
    rng = np.random.default_rng(2)
    model = robot.model
    data = model.createData()
    for _ in range(10):
        y = robot.random_configuration(rng)
        yd = rng.normal(size=robot.nv)
        st = robot.state(y, yd)
        q, v = robot.q_pin(y), robot.S @ yd
        T = pin.computeKineticEnergy(model, data, q, v)
        assert abs(0.5 * yd @ st.M @ yd - T) < 1e-10 * max(1.0, T)

        def Vg(z):
            return pin.computePotentialEnergy(model, data, robot.q_pin(z))

        g_fd = fd_jacobian(lambda z: np.array([Vg(z)]), y)[0]
        assert np.max(np.abs(g_fd - st.g)) < 1e-6
        # C y_dot + g equals the projected bias forces S^T nle (RNEA)
        nle = pin.nonLinearEffects(model, data, q, v)
        assert np.max(np.abs(st.C @ yd + st.g - robot.S.T @ nle)) < 1e-9
        assert np.allclose(st.M_inv @ st.M, np.eye(robot.nv), atol=1e-9)


def test_christoffel_skew_symmetry(robot):
    """M_dot - 2C is skew-symmetric (2.7); M_dot by central differences along y_dot."""
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(10):
        y = robot.random_configuration(rng)
        yd = rng.normal(size=robot.nv)
        h = 1e-6
        Mp = robot.state(y + h * yd).M.copy()
        Mm = robot.state(y - h * yd).M.copy()
        Mdot = (Mp - Mm) / (2 * h)
        C = robot.state(y, yd).C
        N = Mdot - 2 * C
        worst = max(worst, np.max(np.abs(N + N.T)) / max(1.0, np.max(np.abs(Mdot))))
        assert np.max(np.abs(Mdot - C - C.T)) < 1e-6
    assert worst < 1e-6


def test_frame_jacobian_matches_finite_differences(robot):
    """J_y = J S: the LOCAL twist equals log6(T(y)^-1 T(y + h dy)) / h."""
    rng = np.random.default_rng(4)
    for _ in range(10):
        y = robot.random_configuration(rng)
        dy = rng.normal(size=robot.nv)
        for frame in ("left_tcp", "right_tcp", "torso_4"):
            st = robot.state(y)
            J = st.frame_jacobian(frame, pin.LOCAL).copy()
            T0 = st.frame_pose(frame)
            h = 1e-6
            Tp = robot.state(y + h * dy).frame_pose(frame)
            Tm = robot.state(y - h * dy).frame_pose(frame)
            tw = (pin.log6(T0.inverse() * Tp).vector - pin.log6(T0.inverse() * Tm).vector) / (2 * h)
            assert np.max(np.abs(tw - J @ dy)) < 1e-6


def test_stale_state_is_detected(robot):
    s1 = robot.state(robot.neutral())
    robot.state(robot.neutral())
    with pytest.raises(StateError):
        s1.frame_jacobian("left_tcp")
    own = robot.state(robot.neutral(), data=robot.model.createData())
    robot.state(robot.neutral())
    assert own.frame_jacobian("left_tcp").shape == (6, robot.nv)


def test_kinematic_hessian_matches_finite_differences(robot):
    """H[:, a, b] = d J[:, a] / d y_b of the WORLD joint Jacobian (incl. the coupled torso)."""
    rng = np.random.default_rng(5)
    jid = robot.model.getJointId("left_arm_3")
    for _ in range(3):
        y = robot.random_configuration(rng)
        H = robot.state(y).kinematic_hessian(jid)
        H_fd = np.zeros_like(H)
        h = 1e-6
        for b in range(robot.nv):
            e = np.zeros(robot.nv)
            e[b] = h
            Jp = robot.state(y + e).joint_jacobian_world(jid).copy()
            Jm = robot.state(y - e).joint_jacobian_world(jid).copy()
            H_fd[:, :, b] = (Jp - Jm) / (2 * h)
        assert np.max(np.abs(H - H_fd)) < 1e-6


def test_named_vectors_round_trip(robot):
    y = np.arange(robot.nv, dtype=float) * 0.01
    named = robot.named(y)
    assert list(named) == robot.joint_names
    assert np.array_equal(robot.y_from_positions({**named, "torso_4": 9.0, "head_pan": 9.0}), y)


def test_another_robot_from_urdf_needs_only_a_yaml():
    """tests/data/planar_arm.urdf + planar_arm.yaml: model, Jacobians, a task and collisions work."""
    from wbc_controller.tasks import CartesianImpedance, SelfCollisionAvoidance
    from wbc_testing import DATA, fd_gradient

    arm = RobotModel.from_yaml(DATA / "planar_arm.yaml")
    assert arm.joint_names == ["base_x", "base_y", "base_yaw", "j1", "j2", "j3", "j4"]
    assert len(arm.geom_model.collisionPairs) == 4
    rng = np.random.default_rng(6)
    task = CartesianImpedance(arm, "tcp", (300.0, 300.0, 300.0), (20.0, 20.0, 20.0))
    task.set_target(pin.SE3(pin.exp3(np.array([0.3, -0.2, 0.1])), np.array([0.5, 0.2, 1.0])))
    sca = SelfCollisionAvoidance(arm, d0=0.3, f_max=25.0)
    for _ in range(5):
        y = arm.random_configuration(rng)
        st = arm.state(y)
        J = st.frame_jacobian("tcp", pin.LOCAL_WORLD_ALIGNED).copy()
        J_fd = fd_jacobian(lambda z: arm.state(z).frame_pose("tcp").translation, y)
        assert np.max(np.abs(J_fd - J[:3])) < 1e-6
        for t in (task, sca):
            tau = t.evaluate(arm.state(y)).tau.copy()
            g = fd_gradient(lambda z, t=t: t.evaluate(arm.state(z)).potential, y)
            assert np.max(np.abs(g + tau)) < 1e-5 * max(1.0, np.max(np.abs(tau)))


def test_lazy_coriolis_of_a_stale_state_leaves_the_newer_state_intact(robot):
    """C (2.7) is computed on first read; read from an older state it uses a Data of its own."""
    rng = np.random.default_rng(8)
    (y1, y2), (v1, v2) = [robot.random_configuration(rng) for _ in range(2)], rng.normal(size=(2, robot.nv))
    old = robot.state(y1, v1)
    new = robot.state(y2, v2)
    J_new = np.array(new.data.J)
    C_old = old.C
    np.testing.assert_array_equal(new.data.J, J_new)  # the newer state's kinematics untouched
    ref = robot.state(y1, v1, data=robot.model.createData())
    np.testing.assert_allclose(C_old, ref.C, rtol=1e-12, atol=1e-12)
    L = new.M_cholesky
    np.testing.assert_allclose(L @ L.T, new.M, rtol=1e-12, atol=1e-12)


def test_closed_loop_inertia_of_an_admittance_base(robot):
    """base_inertia: M = diag(M_adm, M_qq) (5.16) with its inverse and Cholesky factor, C its Christoffel
    matrix: C y_dot = M_dot y_dot - d/dy (1/2 y_dot^T M y_dot) (Lagrange), by central differences."""
    rng = np.random.default_rng(7)
    m_adm = np.array([150.0, 120.0, 30.0])
    nb = robot.n_base
    for _ in range(5):
        y = robot.random_configuration(rng)
        yd = rng.normal(size=robot.nv)
        phys = robot.state(y, yd)
        M_phys, C_phys = phys.M.copy(), phys.C.copy()
        st = robot.state(y, yd, base_inertia=m_adm)
        assert np.array_equal(st.M[:nb, :nb], np.diag(m_adm))
        assert not np.any(st.M[:nb, nb:]) and not np.any(st.M[nb:, :nb])
        assert np.array_equal(st.M[nb:, nb:], M_phys[nb:, nb:])
        assert np.array_equal(st.M_physical, M_phys)
        assert np.allclose(st.M_inv @ st.M, np.eye(robot.nv), atol=1e-9)
        assert np.allclose(st.M_cholesky @ st.M_cholesky.T, st.M, atol=1e-9)
        assert np.array_equal(st.C_physical, C_phys)
        u = rng.normal(size=robot.nv)  # C u by two RNEA passes, without forming C
        scale = np.max(np.abs(C_phys)) * np.max(np.abs(u))
        assert np.max(np.abs(st.coriolis_product(u, physical=True) - C_phys @ u)) < 1e-12 * scale
        assert np.max(np.abs(phys.coriolis_product(u) - C_phys @ u)) < 1e-12 * scale
        assert np.max(np.abs(st.coriolis_product(u) - st.C @ u)) < 1e-12 * scale

        def M_bar(z):
            return robot.state(z, base_inertia=m_adm).M.copy()

        h = 1e-6
        Mdot = (M_bar(y + h * yd) - M_bar(y - h * yd)) / (2 * h)
        grad_T = np.array([(yd @ M_bar(y + h * e) @ yd - yd @ M_bar(y - h * e) @ yd) / (4 * h) for e in np.eye(robot.nv)])
        C = robot.state(y, yd, base_inertia=m_adm).C
        assert np.max(np.abs(C @ yd - (Mdot @ yd - grad_T))) < 1e-6 * max(1.0, np.max(np.abs(Mdot)))
        assert np.max(np.abs(Mdot - C - C.T)) < 1e-6 * max(1.0, np.max(np.abs(Mdot)))  # (2.7)
        assert not np.any(C[:nb]) and not np.any(C[:, :nb])
    y = robot.neutral()
    for bad in ([150.0, 150.0], [150.0, -1.0, 30.0], [150.0, float("nan"), 30.0]):
        with pytest.raises(StateError, match="base_inertia"):
            robot.state(y, base_inertia=bad)
