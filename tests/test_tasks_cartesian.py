"""Cartesian impedance (3.54, Table 7.1): SO(3) error Jacobian, potential gradient, exact force limits."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import ConfigError, RobotModel
from wbc_controller.tasks import CartesianImpedance, saturated_quadratic
from wbc_testing import MINI_YAML, fd_gradient, fd_jacobian

INF = np.inf


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.from_yaml(MINI_YAML)


def _task(robot, **kw):
    t = CartesianImpedance(robot, "left_tcp", (100.0, 500.0, 1000.0), (500.0, 10.0, 10.0), 0.7, **kw)
    rng = np.random.default_rng(5)
    t.set_target(pin.SE3(pin.exp3(rng.normal(size=3) * 0.8), np.array([0.4, 0.3, 1.0])))
    return t


def test_jacobian_and_gradient_match_finite_differences(robot):
    rng = np.random.default_rng(20)
    worst_J = worst_g = 0.0
    for limits in (None, [[-INF, 10.0], [-INF, INF], [-INF, INF]]):
        task = _task(robot, force_limits=limits)
        for _ in range(8):
            y = robot.random_configuration(rng)
            ev = task.evaluate(robot.state(y))
            J_fd = fd_jacobian(lambda z, t=task: t.evaluate(robot.state(z)).x, y)
            g_fd = fd_gradient(lambda z, t=task: t.evaluate(robot.state(z)).potential, y)
            worst_J = max(worst_J, np.max(np.abs(J_fd - ev.J)))
            worst_g = max(worst_g, np.max(np.abs(g_fd + ev.tau)) / max(1.0, np.max(np.abs(ev.tau))))
    assert worst_J < 1e-6
    assert worst_g < 1e-6


def test_force_limits_hold_exactly_for_any_error_and_velocity(robot):
    """Window wiper (Table 7.1): x in [-inf, +10] N, y, z unlimited; torques limited to +-2 Nm."""
    rng = np.random.default_rng(21)
    lo = np.array([-INF, -INF, -INF, -2.0, -2.0, -2.0])
    hi = np.array([10.0, INF, INF, 2.0, 2.0, 2.0])
    task = CartesianImpedance(
        robot,
        "left_tcp",
        (100.0, 500.0, 1000.0),
        (500.0, 10.0, 10.0),
        1.0,
        force_limits=[[-INF, 10.0], [-INF, INF], [-INF, INF]],
        torque_limits=2.0,
    )
    n_sat = 0
    for _ in range(300):
        task.set_target(pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3)))
        st = robot.state(robot.random_configuration(rng), rng.normal(size=robot.nv) * 3.0)
        F = task.evaluate(st).F
        assert np.all(lo <= F) and np.all(hi >= F)
        n_sat += int(np.any(hi == F) or np.any(lo == F))
    assert n_sat > 50  # the limits were actually reached in many samples


def test_zero_error_zero_force_and_translation_in_tool_frame(robot):
    task = _task(robot)
    st = robot.state(robot.neutral())
    task.set_target_from_state(st)
    ev = task.evaluate(st)
    assert np.allclose(ev.x, 0.0) and np.allclose(ev.F, 0.0) and ev.potential == 0.0
    # displace the target 1 cm along the tool x axis: F_x = k_x * 0.01 in the tool frame
    T = st.frame_pose("left_tcp")
    task.set_target(pin.SE3(T.rotation, T.translation + T.rotation[:, 0] * 0.01))
    ev = task.evaluate(st)
    assert np.allclose(ev.F[:3], [100.0 * 0.01, 0.0, 0.0], atol=1e-9)


def test_saturated_quadratic_is_c1():
    k, lo, hi = np.array([100.0]), np.array([-5.0]), np.array([10.0])
    e = np.linspace(-1.0, 1.0, 2001)
    V = np.array([saturated_quadratic(np.array([x]), k, lo, hi)[0][0] for x in e])
    f = np.array([saturated_quadratic(np.array([x]), k, lo, hi)[1][0] for x in e])
    assert np.max(np.abs(-np.gradient(V, e) - f)) < 0.2  # force = -dV/de (grid resolution)
    assert f.max() == 10.0 and f.min() == -5.0


def test_invalid_parameters_are_rejected(robot):
    with pytest.raises(ConfigError):
        CartesianImpedance(robot, "left_tcp", (100.0, -1.0, 1.0))
    with pytest.raises(ConfigError):
        CartesianImpedance(robot, "left_tcp", force_limits=[[1.0, 10.0], [-1, 1], [-1, 1]])  # lower > 0


def test_a_held_tool_is_controlled_at_its_own_frame(robot):
    """tcp = the tool frame in the model frame (Table 7.1: stiffness about the tool's origin): the task
    equals one on a model frame placed there -- same error, Jacobian (finite differences), force."""
    rng = np.random.default_rng(22)
    tcp = pin.SE3(pin.exp3(np.array([0.0, -np.pi / 2, 0.0])), np.array([0.0, 0.0, 0.27]))  # the wiper's
    task = _task(robot, force_limits=[[-INF, 10.0], [-INF, INF], [-INF, INF]], tcp=tcp)
    worst_J = worst_g = 0.0
    for _ in range(6):
        y = robot.random_configuration(rng)
        st = robot.state(y, rng.normal(size=robot.nv))
        ev = task.evaluate(st)
        T_tool = st.frame_pose("left_tcp") * tcp
        assert task.pose(st).isApprox(T_tool, 1e-12)
        e_p = T_tool.rotation.T @ (T_tool.translation - task.target.translation)
        np.testing.assert_allclose(ev.x[:3], e_p, atol=1e-12)  # the error of the tool frame, in tool axes
        J_fd = fd_jacobian(lambda z: task.evaluate(robot.state(z)).x, y)
        g_fd = fd_gradient(lambda z: task.evaluate(robot.state(z)).potential, y)
        worst_J = max(worst_J, np.max(np.abs(J_fd - ev.J)))
        worst_g = max(worst_g, np.max(np.abs(g_fd + task.evaluate(robot.state(y)).tau)))
        assert ev.F[0] <= 10.0  # the pressing limit along the tool x axis
    assert worst_J < 1e-6 and worst_g < 1e-5
    # at rest with the target 1 cm behind the tool along its x axis: F_x = 100 N/m * 0.01 m, nothing else
    st = robot.state(robot.neutral())
    T = task.pose(st)
    task.set_target(pin.SE3(T.rotation, T.translation + T.rotation[:, 0] * 0.01))
    np.testing.assert_allclose(task.evaluate(st).F, [1.0, 0, 0, 0, 0, 0], atol=1e-9)
    task.set_target_from_state(st)
    assert task.target.isApprox(T, 1e-12)
    with pytest.raises(ConfigError, match="rigid transform"):
        CartesianImpedance(robot, "left_tcp", tcp=pin.SE3(2.0 * np.eye(3), np.zeros(3)))


def _moving(pose: pin.SE3, velocity: np.ndarray, dt: float) -> pin.SE3:
    """``pose`` moved for ``dt`` with the constant world-frame velocity (v, w)."""
    return pin.SE3(pin.exp3(velocity[3:] * dt) @ pose.rotation, pose.translation + velocity[:3] * dt)


def test_a_moving_target_adds_its_motion_to_the_error_rate(robot):
    """x_dot is the time derivative of the error coordinates when robot AND target move (central
    finite differences), and F = f_spring - D x_dot: the damping acts on the error rate."""
    rng = np.random.default_rng(22)
    task = _task(robot)
    worst = 0.0
    for _ in range(8):
        y, y_dot = robot.random_configuration(rng), rng.normal(size=robot.nv)
        target, vel = pin.SE3(pin.exp3(rng.normal(size=3) * 0.8), rng.normal(size=3)), rng.normal(size=6)
        task.set_target(target, vel)
        ev = task.evaluate(robot.state(y, y_dot))
        h = 1e-6
        x = []
        for s in (h, -h):
            task.set_target(_moving(target, vel, s))
            x.append(task.evaluate(robot.state(y + s * y_dot)).x)
        worst = max(worst, np.max(np.abs((x[0] - x[1]) / (2 * h) - ev.x_dot)))
        spring = np.minimum(np.maximum(-task.k * ev.x, task.lo), task.hi)
        assert np.allclose(ev.F, spring - ev.D @ ev.x_dot, atol=1e-12)
        assert not np.allclose(ev.x_dot, ev.J @ y_dot)  # the target's part is there
    assert worst < 1e-6


def test_a_tool_keeping_pace_with_its_target_feels_no_damping(robot):
    """On the target (zero error) and moving with it: no force at all. The same motion towards a
    fixed target is damped (-D J y_dot), as is the regulation case of (3.54)."""
    rng = np.random.default_rng(23)
    task = _task(robot)
    y, y_dot = robot.random_configuration(rng), rng.normal(size=robot.nv)
    st = robot.state(y, y_dot)
    task.set_target_from_state(st)
    fixed = task.evaluate(st)
    assert np.allclose(fixed.x_dot, fixed.J @ y_dot) and np.linalg.norm(fixed.F) > 1.0
    pose = task.pose(st)
    twist_local = fixed.J @ y_dot  # at zero error J is the LOCAL tool twist (v, w)
    task.set_target(pose, np.concatenate([pose.rotation @ twist_local[:3], pose.rotation @ twist_local[3:]]))
    ev = task.evaluate(st)
    assert np.max(np.abs(ev.x_dot)) < 1e-12 and np.max(np.abs(ev.F)) < 1e-10
    task.set_target(pose, np.zeros(6))  # zeros: a fixed target again
    assert np.allclose(task.evaluate(st).F, fixed.F, atol=1e-14)
    with pytest.raises(ValueError, match="target velocity must be 6 finite values"):
        task.set_target(pose, [0.0, np.nan, 0.0, 0.0, 0.0, 0.0])


def _tool_twist_world(robot, task, y, y_dot):
    """World-frame (v, w) of the task's tool frame at (y, y_dot): R (J_local y_dot)."""
    st = robot.state(y, y_dot)
    Jl = st.frame_jacobian(task.frame_id, pin.LOCAL)
    if task.tcp is not None:
        Jl = task.tcp.inverse().action @ Jl
    nu, R = Jl @ y_dot, task.pose(st).rotation
    return np.concatenate([R @ nu[:3], R @ nu[3:]])


@pytest.mark.parametrize("tcp, base_inertia", [(None, None), ((0.3, -0.2, 0.5), (150.0, 150.0, 30.0))])
def test_the_feedforward_gives_the_tool_its_target_acceleration(robot, tcp, base_inertia):
    """Sec. 2.2.1's feed-forward J^T (Lambda nu_dot_des + mu nu_des): a tool on its target and moving
    with it (y_dot = J^+ nu, no null-space motion) gets, under tau alone (gravity compensated apart),
    exactly the target's world-frame linear and angular acceleration. The acceleration comes from
    finite differences of the tool's twist along y(t) = y + t y_dot + t^2/2 y_ddot, with
    y_ddot = M^-1 (tau - C y_dot) of the state the task acts on (M_bar, C_bar with ``base_inertia``);
    without the feed-forward the tool does not follow."""
    rng = np.random.default_rng(31)
    T_tcp = None if tcp is None else pin.SE3(pin.exp3(np.array([0.4, -0.7, 0.2])), np.array(tcp))
    on = CartesianImpedance(robot, "left_tcp", (300.0, 300.0, 300.0), (30.0, 30.0, 30.0), 0.7, tcp=T_tcp,
                            feedforward=True)
    off = CartesianImpedance(robot, "left_tcp", (300.0, 300.0, 300.0), (30.0, 30.0, 30.0), 0.7, tcp=T_tcp)
    h, worst, worst_off = 1e-5, 0.0, 0.0
    for _ in range(5):
        y = robot.random_configuration(rng, margin=0.2)
        st0 = robot.state(y, np.zeros(robot.nv), base_inertia=base_inertia)
        Jl = st0.frame_jacobian(on.frame_id, pin.LOCAL)
        if T_tcp is not None:
            Jl = T_tcp.inverse().action @ Jl
        Lam = np.linalg.inv(Jl @ st0.M_inv @ Jl.T)
        y_dot = st0.M_inv @ Jl.T @ Lam @ rng.normal(scale=0.5, size=6)  # J^+ nu
        st = robot.state(y, y_dot, data=robot.model.createData(), base_inertia=base_inertia)  # kept alive
        acc = rng.normal(size=6)
        for task in (on, off):
            task.set_target(task.pose(st), _tool_twist_world(robot, task, y, y_dot), acc)
        ev_on, ev_off = on.evaluate(st), off.evaluate(st)
        assert np.max(np.abs(ev_on.F)) < 1e-9 and np.max(np.abs(ev_off.F)) < 1e-9  # no error, no error rate
        for ev, task in ((ev_on, on), (ev_off, off)):
            y_ddot = st.M_inv @ (ev.tau - st.C @ y_dot)
            plus = _tool_twist_world(robot, task, y + h * y_dot + 0.5 * h * h * y_ddot, y_dot + h * y_ddot)
            minus = _tool_twist_world(robot, task, y - h * y_dot + 0.5 * h * h * y_ddot, y_dot - h * y_ddot)
            err = np.max(np.abs((plus - minus) / (2 * h) - acc))
            if task is on:
                worst = max(worst, err)
            else:
                worst_off = max(worst_off, err)
    print(f"tool acceleration error with the feed-forward {worst:.2e}, without {worst_off:.2e}")
    # the residual (3.3e-5 m/s^2 on 2026-12-18) is the damped inverse of reflected_inertia (1e-9 of the
    # trace; 2.6e-7 with the plain inverse); without the feed-forward the error is 13-27 m/s^2
    assert worst < 1e-4
    assert worst_off > 0.1


def test_the_feedforward_leaves_a_fixed_target_and_the_impedance_force_alone(robot):
    """Regulation (a fixed target): the torque with the feed-forward is the torque without it, bit
    for bit. A moving target: F (the impedance force within its limits) is the same, tau differs."""
    rng = np.random.default_rng(41)
    lim = np.array([[-INF, 10.0], [-5.0, 5.0], [-INF, INF]])
    on = _task(robot, feedforward=True, force_limits=lim)
    off = _task(robot, force_limits=lim)
    target = on.target
    for _ in range(5):
        y, y_dot = robot.random_configuration(rng), rng.normal(size=robot.nv)
        st = robot.state(y, y_dot)
        for task in (on, off):
            task.set_target(target)
        a, b = on.evaluate(st), off.evaluate(st)
        assert np.array_equal(a.tau, b.tau) and np.array_equal(a.F, b.F)
        vel, acc = rng.normal(size=6), rng.normal(size=6)
        for task in (on, off):
            task.set_target(target, vel, acc)
        a, b = on.evaluate(st), off.evaluate(st)
        assert np.array_equal(a.F, b.F) and a.F[0] <= 10.0 and abs(a.F[1]) <= 5.0
        assert np.linalg.norm(a.tau - b.tau) > 1e-3
    with pytest.raises(ValueError, match="target acceleration must be 6 finite values"):
        on.set_target(on.target, vel, [0.0, np.inf, 0.0, 0.0, 0.0, 0.0])
