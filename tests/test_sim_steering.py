"""Steering kinematics: ICR (3.25)-(3.27) and wheel alignment perpendicular to the ICR line (Fig. 3.7)."""

from __future__ import annotations

import numpy as np
from justin_sim import (
    BaseGeometry,
    SteeringController,
    icr,
    steering_targets,
    wheel_velocities,
    wrap_half,
)


def test_icr_is_the_point_at_rest():
    rng = np.random.default_rng(3)
    for _ in range(20):
        twist = rng.uniform(-1, 1, 3)
        p = icr(twist)
        v = wheel_velocities(twist, p[None, :])[0]
        assert np.linalg.norm(v) < 1e-12
    assert icr(np.array([0.5, 0.0, 0.0])) is None


def test_targets_are_perpendicular_to_the_icr_line():
    geo = BaseGeometry()
    pos = geo.wheel_positions(np.full(4, 0.1))
    np.testing.assert_allclose(np.linalg.norm(pos, axis=1), 0.48)
    twist = np.array([0.3, -0.2, 0.5])
    target, speed = steering_targets(
        wheel_velocities(twist, pos), np.zeros(4), np.zeros(4), 1e-3
    )
    heading = np.stack([np.cos(target), np.sin(target)], axis=1)
    to_icr = icr(twist)[None, :] - pos
    np.testing.assert_allclose(np.einsum("ij,ij->i", heading, to_icr), 0.0, atol=1e-12)
    # the nearer of theta and theta + pi is chosen; rolling speed then carries the sign
    assert np.all(np.abs(target) <= np.pi / 2)
    np.testing.assert_allclose(
        np.abs(speed), np.linalg.norm(wheel_velocities(twist, pos), axis=1)
    )


def test_controller_limits_rate_and_holds_angle_at_rest():
    ctrl = SteeringController(
        BaseGeometry(), rate_limit=2.0, gain=20.0, margin=0.97, min_speed=1e-3
    )
    theta = np.zeros(4)
    ctrl.reset(theta)
    cmd = ctrl.update(np.array([0.0, 0.5, 0.0]), np.zeros(4), np.zeros(4), theta, 1e-3)
    np.testing.assert_allclose(
        cmd.target, np.pi / 2 * np.sign(cmd.target)
    )  # sideways: +-90 deg
    np.testing.assert_allclose(np.abs(cmd.rate_command), 0.97 * 2.0)
    np.testing.assert_allclose(
        cmd.rate_desired, 0.0
    )  # the wheels started from rest: no previous direction
    rest = ctrl.update(np.zeros(3), np.zeros(4), np.zeros(4), theta, 1e-3)
    np.testing.assert_allclose(rest.target, cmd.target)  # held, not reset to 0
    np.testing.assert_allclose(rest.wheel_speed, 0.0)
    assert np.allclose(wrap_half(np.pi + 0.1), 0.1)
