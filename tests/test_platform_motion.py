"""The base command shaped by the platform singularity avoidance (Sec. 3.2, Fig. 3.10):
pass-through outside the field, the ICR kept off a steering axis, the legs, the loop back."""

from __future__ import annotations

import math

import numpy as np
import pytest
from wbc_controller.platform_motion import PlatformShaper
from wbc_controller.tasks import PlatformSingularityAvoidance, icr

WHEELS = [(0.322, 0.322), (-0.322, 0.322), (-0.322, -0.322), (0.322, -0.322)]  # config/robots/justin.yaml
LEGS = [(0.7071, 0.7071), (-0.7071, 0.7071), (-0.7071, -0.7071), (0.7071, -0.7071)]
DT = 0.001


def _shaper() -> PlatformShaper:
    return PlatformShaper(PlatformSingularityAvoidance(WHEELS, LEGS, d0=0.2, f_max=2.0), leg_length=0.075)


def _world(v_body, yaw: float) -> tuple[float, float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * v_body[0] - s * v_body[1], s * v_body[0] + c * v_body[1], v_body[2])


def _icr_distance(sh: PlatformShaper, twist_world) -> float:
    """Distance of the commanded motion's ICR (3.25) from the nearest wheel (3.30) [m]."""
    yaw = sh.r_cmd[2]
    c, s = math.cos(yaw), math.sin(yaw)
    vx, vy, wz = twist_world
    p = icr(c * vx + s * vy, -s * vx + c * vy, wz).p
    return min(math.hypot(p[0] - x, p[1] - y) for x, y in sh.sap.wheel_points())


def _run(icr_path, seconds: float, w: float = 0.5):
    """Drive with a reference whose ICR (body frame) follows icr_path(t); returns per-step records."""
    sh, yaw, rows = _shaper(), 0.0, []
    for k in range(round(seconds / DT)):
        px, py = icr_path(k * DT)
        ref = _world((w * py, -w * px, w), yaw)  # origin velocity of a rotation about p: w x (0 - p)
        out = sh.step(ref, (0.0, 0.0, 0.0), DT)
        yaw += w * DT
        rows.append((k * DT, ref, out, _icr_distance(sh, out.twist_world), sh.tracking_error))
    return sh, rows


def test_outside_the_field_the_command_passes_through_unchanged():
    _, rows = _run(lambda t: (0.0, 1.0 + 0.1 * t), 3.0)  # ICR 1..1.3 m to the left: far from every wheel
    for _, ref, out, d, err in rows:
        assert not out.command.active and d > 0.2
        np.testing.assert_allclose(out.twist_world, ref, rtol=0, atol=1e-12)
        assert err < 1e-12
    np.testing.assert_array_equal(rows[-1][2].leg_lengths, 0.075)


def test_the_icr_is_kept_off_the_steering_axis_it_would_cross():
    """The reference ICR runs straight through the front-left wheel; the commanded one stays out."""
    path = lambda t: (0.322, max(0.6 - 0.1 * t, 0.0))  # noqa: E731 -- crosses (0.322, 0.322) at t = 2.78 s
    ref_min = min(math.hypot(x - 0.322, y - 0.322) for x, y in (path(k * DT) for k in range(20000)))
    _, rows = _run(path, 20.0)
    d_min = min(r[3] for r in rows)
    active = [r for r in rows if r[2].command.active]
    print(f"ICR distance from the wheel: reference min {ref_min:.4f} m, commanded min {d_min:.4f} m; "
          f"field active {active[0][0]:.2f}..{active[-1][0]:.2f} s; max leg deflection "
          f"{max(abs(r[2].leg_lengths - 0.075).max() for r in rows) * 1e3:.2f} mm")
    assert ref_min < 1e-9
    assert d_min > 0.15  # d0 = 0.2 m: the field holds the ICR near its edge
    # the nearest (front-left) wheel's leg gives way along its leg direction (3.37)-(3.40); the others do not move
    legs = np.array([r[2].leg_lengths for r in rows])
    assert legs[:, 0].min() < 0.075 - 1e-3
    np.testing.assert_allclose(legs[:, 1:], 0.075, atol=1e-12)
    # loop back (Fig. 3.10): once the ICR is out of the field, the command returns to the reference
    t_out = active[-1][0]
    assert t_out < 14.0  # the reference ICR left the field at 4.8 s; the commanded one lags, then follows
    _, ref, out, _, err = rows[-1]
    print(f"{20.0 - t_out:.2f} s after leaving the field: tracking error {err * 1e3:.2f} mm, "
          f"twist error {np.abs(np.subtract(out.twist_world, ref)).max():.4f}")
    assert err < 0.005
    assert np.abs(np.subtract(out.twist_world, ref)).max() < 0.01


def test_reset_starts_at_the_measured_pose_at_rest():
    sh = _shaper()
    out = sh.step((0.1, 0.0, 0.0), (1.0, 2.0, 0.5), DT)
    np.testing.assert_allclose(sh.r_cmd, [1.0 + 0.1 * DT, 2.0, 0.5])
    np.testing.assert_allclose(out.twist_world, (0.1, 0.0, 0.0), atol=1e-12)
    sh.reset((0.0, 0.0, 0.0))
    assert sh.tracking_error == pytest.approx(0.0) and not sh.v_cmd.any()
