"""Platform singularity avoidance (Sec. 3.2): ICR (3.25)-(3.27), J_sap (3.28), det (3.29),
repulsion (3.30)-(3.36), leg admittance (3.37)-(3.40), loop back (Fig. 3.10)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.model import ConfigError, RobotModel
from wbc_controller.tasks import PlatformSingularityAvoidance, gamma_rate, icr, j_sap
from wbc_testing import MINI_YAML

WHEELS = [(0.35, 0.35), (-0.35, 0.35), (-0.35, -0.35), (0.35, -0.35)]
LEGS = [(0.7071, 0.7071), (-0.7071, 0.7071), (-0.7071, -0.7071), (0.7071, -0.7071)]


def test_icr_hand_computed_cases():
    # forward 1 m/s, turning left at 1 rad/s: ICR 1 m to the left
    c = icr(1.0, 0.0, 1.0)
    assert np.allclose(c.p, [0.0, 1.0]) and c.radius == pytest.approx(1.0) and c.v == 1.0
    # same motion turning right: ICR 1 m to the right
    assert np.allclose(icr(1.0, 0.0, -1.0).p, [0.0, -1.0])
    # sideways left 0.5 m/s, turning left 0.25 rad/s: ICR 2 m behind
    assert np.allclose(icr(0.0, 0.5, 0.25).p, [-2.0, 0.0])
    # rigid-body check: v_origin = w x (0 - p_icr) for random motions
    rng = np.random.default_rng(60)
    for _ in range(50):
        xd, yd, w = rng.normal(size=3)
        p = icr(xd, yd, w).p
        assert np.allclose([w * p[1], -w * p[0]], [xd, yd])
    # pure rotation: the ICR is the platform center
    c = icr(0.0, 0.0, 0.7)
    assert np.allclose(c.p, 0.0) and c.radius == 0.0
    # pure translation limit theta_dot -> 0+: radius -> inf, ICR perpendicular to the motion
    for w in (1e-2, 1e-4, 1e-6):
        c = icr(0.6, 0.8, w)
        assert c.radius == pytest.approx(1.0 / w)
        assert abs(c.p @ np.array([0.6, 0.8])) < 1e-9 * c.radius
        assert np.allclose(c.p / c.radius, [-0.8, 0.6])
    c = icr(0.6, 0.8, 0.0)
    assert math.isinf(c.radius) and np.all(np.isinf(c.p))


def test_j_sap_derivatives_and_determinant():
    rng = np.random.default_rng(61)
    for _ in range(50):
        v, g, w = rng.uniform(0.1, 2.0), rng.uniform(-np.pi, np.pi), rng.choice([-1, 1]) * rng.uniform(0.1, 3.0)
        J = j_sap(v, g, w)
        assert np.isclose(np.linalg.det(J), v**2 / w**3, rtol=1e-12)  # (3.29)

        def p(gamma, wd, v=v):
            return v / abs(wd) * np.array([math.cos(gamma), math.sin(gamma)])  # (3.25)

        h = 1e-7
        J_fd = np.column_stack([(p(g + h, w) - p(g - h, w)) / (2 * h), (p(g, w + h) - p(g, w - h)) / (2 * h)])
        assert np.allclose(J, J_fd, atol=1e-6)


def _sap(**kw):
    return PlatformSingularityAvoidance(WHEELS, LEGS, d0=0.2, f_max=2.0, **kw)


def test_icr_is_repelled_from_the_nearest_wheel():
    sap = _sap()
    # ICR 0.1 m beside wheel 1: p_icr = (0.35, 0.25) with theta_dot = 1 -> v_body = (w p_y, -w p_x)
    w = 1.0
    p = np.array([0.35, 0.25])
    xd, yd = w * p[1], -w * p[0]
    cmd = sap.compute(xd, yd, w)
    assert cmd.active and cmd.nearest_wheel == 0 and cmd.d_sap == pytest.approx(0.1)
    assert cmd.force == pytest.approx(2.0 / 0.2**2 * (0.1 - 0.2) ** 2)
    # (3.36): the translational acceleration only rotates the velocity (v_dot = 0) ...
    assert abs(cmd.acc_sap[0] * xd + cmd.acc_sap[1] * yd) < 1e-12
    # ... at the rate gamma_dot_sap, and (3.32) gives p_icr_dot = eta F * 1 m/(Ns)
    g_dot = gamma_rate(xd, yd, cmd.acc_sap[0], cmd.acc_sap[1])
    c = icr(xd, yd, w)
    p_dot = j_sap(c.v, c.gamma, w) @ np.array([g_dot, cmd.acc_sap[2]])
    eta = (p - np.array(WHEELS[0])) / 0.1
    assert np.allclose(p_dot, eta * cmd.force)
    # integrate the base accelerations for a short time: d_sap increases
    dt = 1e-3
    vx, vy, wd = xd, yd, w
    for _ in range(20):
        a = sap.compute(vx, vy, wd).acc_sap
        vx, vy, wd = vx + dt * a[0], vy + dt * a[1], wd + dt * a[2]
    assert np.linalg.norm(icr(vx, vy, wd).p - np.array(WHEELS[0])) > 0.1
    # far from all wheels: inactive, nothing commanded
    far = sap.compute(0.0, -0.05, 1.0)
    assert not far.active and np.all(far.acc_sap == 0.0)


def test_leg_admittance_moves_the_wheel_away_from_the_icr():
    sap = _sap(leg_mass=5.0, leg_damping=50.0, leg_c1=1e4)
    w = 1.0
    p = np.array([0.30, 0.30])  # ICR on the leg line, inside of wheel 1 -> leg extends (3.39)
    xd, yd = w * p[1], -w * p[0]
    cmd = sap.compute(xd, yd, w)
    eta = (p - np.array(WHEELS[0])) / np.linalg.norm(p - np.array(WHEELS[0]))
    F_w = -eta @ np.array(LEGS[0]) * cmd.force
    assert F_w > 0.0 and cmd.leg_acc[0] == pytest.approx(F_w / 5.0)  # (3.40) at rest
    assert np.all(cmd.leg_acc[1:] == 0.0)
    d0 = np.linalg.norm(sap.wheel_points()[0] - p)
    for _ in range(200):
        sap.step_legs(sap.compute(xd, yd, w).leg_acc, 1e-3)
    assert np.linalg.norm(sap.wheel_points()[0] - p) > d0
    # restoring cubic spring (3.38): without repulsion the leg returns towards lambda_0
    far = sap.compute(0.0, -0.01, 1.0)
    assert not far.active and far.leg_acc[0] < 0.0


def test_loop_back_to_the_nominal_trajectory():
    """Outside the fields the PD loop (double pole at -2 rad/s) removes the deviation (Fig. 3.10);
    pure translation (ICR at infinity) and pure rotation (ICR at the center) never activate the field."""
    for r0 in (np.array([0.1, -0.05, 0.0]), np.array([0.0, 0.0, 0.3])):
        sap = _sap(loop_bandwidth=2.0)
        r, r_dot = r0.copy(), np.zeros(3)
        for _ in range(4000):  # 4 s
            acc, cmd = sap.base_acceleration(r, r_dot, np.zeros(3), np.zeros(3), np.zeros(3))
            assert not cmd.active
            r_dot = r_dot + 1e-3 * acc
            r = r + 1e-3 * r_dot
        # (1 + w t) e^{-w t} at w t = 8: 3.0e-3
        assert np.linalg.norm(r) < 4e-3 * np.linalg.norm(r0)


def test_from_robot_and_validation():
    robot = RobotModel.from_yaml(MINI_YAML)
    sap = PlatformSingularityAvoidance.from_robot(robot)
    assert np.allclose(sap.wheel_positions, WHEELS)
    with pytest.raises(ConfigError):
        PlatformSingularityAvoidance([(0.0, 0.0, 1.0)])
    with pytest.raises(ConfigError):
        PlatformSingularityAvoidance(WHEELS, d0=-1.0)
