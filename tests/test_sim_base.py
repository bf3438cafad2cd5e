"""Kinematically controlled base: twist tracking, ICR steering under the rate limit, push rejection (Sec. 3.2.1, 5.1.1)."""

from __future__ import annotations

import numpy as np
import pytest
from justin_sim import SimConfig, Simulator

LIMIT = 2.0  # steering-rate limit used in these tests [rad/s]


def make_sim(**kw) -> Simulator:
    return Simulator(SimConfig(scene="empty", steering_rate_limit=LIMIT, **kw))


def run_twist(sim: Simulator, twist, steps: int, every: int = 10) -> None:
    for k in range(steps):
        if k % every == 0:
            sim.set_base_twist(twist)
            sim.set_joint_torques(sim.safe_torques())
        sim.step()


def test_commanded_twist_is_tracked_and_steering_rate_limited():
    sim = make_sim()
    twist = np.array([0.3, 0.1, 0.2])
    run_twist(sim, twist, 3000)
    errs = []
    for _ in range(500):  # steady state: the last 0.5 s
        run_twist(sim, twist, 1)
        errs.append(np.abs(sim.state().base_twist - twist))
    err = np.max(errs, axis=0)
    print(f"steady-state twist error (vx, vy, wz): {err}")
    assert np.all(err < 1e-3)  # [m/s], [m/s], [rad/s]
    st = sim.state()
    assert sim.stats.max_steering_rate <= LIMIT
    assert (
        np.max(np.abs(st.steering_target - st.steering_angle)) < 1e-2
    )  # wheels aligned with the ICR
    # each wheel's spin equals its ICR ground speed / radius (rolls without slip)
    pos = sim.geometry.wheel_positions(st.leg_length)
    v_ground = np.hypot(
        twist[0] - twist[2] * pos[:, 1], twist[1] + twist[2] * pos[:, 0]
    )
    np.testing.assert_allclose(
        np.abs(st.wheel_speed), v_ground / sim.geometry.wheel_radius, rtol=1e-2
    )


def test_pure_rotation_aligns_wheels_tangentially():
    sim = make_sim()
    run_twist(sim, (0.0, 0.0, 0.5), 3000)
    st = sim.state()
    assert st.base_twist[2] == pytest.approx(0.5, abs=1e-3)
    assert np.max(np.abs(st.base_twist[:2])) < 1e-3
    # ICR at the centre: each wheel rolls perpendicular to its leg, i.e. steering = leg angle +- 90 deg
    phi = np.asarray(sim.geometry.leg_angles)
    axis_err = (st.steering_angle - phi - np.pi / 2 + np.pi / 2) % np.pi - np.pi / 2
    assert np.max(np.abs(axis_err)) < 1e-2
    assert sim.stats.max_steering_rate <= LIMIT


def test_icr_passing_a_wheel_saturates_the_steering_rate():
    """The ICR sweeps across the front-left wheel: the ICR-consistent steering rate explodes, the steering
    rate stays within its limit (the wheel lags its ICR angle instead)."""
    sim = make_sim()
    wz = 0.4
    x_w = sim.geometry.wheel_positions(sim.state().leg_length)[
        0
    ]  # front-left wheel (x, y) [m]
    # ICR = (-vy / wz, vx / wz): keep its x 1 cm beside the wheel, sweep its y across the wheel's y
    vy = -(x_w[0] + 0.01) * wz
    max_err = 0.0
    for k in range(4000):
        icr_y = x_w[1] - 0.4 + 0.8 * k / 4000
        if k % 5 == 0:
            sim.set_base_twist((icr_y * wz, vy, wz))
            sim.set_joint_torques(sim.safe_torques())
        sim.step()
        st = sim.state(include_tools=False)
        max_err = max(max_err, abs(st.steering_target[0] - st.steering_angle[0]))
    stats = sim.stats
    print(
        f"max ICR steering rate {stats.max_steering_rate_desired:.1f} rad/s, measured {stats.max_steering_rate:.3f}"
    )
    assert stats.max_steering_rate_desired > 10 * LIMIT
    assert stats.max_steering_rate <= LIMIT
    assert stats.max_steering_rate > 0.9 * LIMIT  # it did saturate
    assert max_err > 0.1  # and the wheel fell behind its ICR angle [rad]


@pytest.mark.parametrize("ki", [0.0, 20.0])
def test_push_on_the_base_is_rejected_by_the_velocity_loop(ki):
    """A 400 N lateral push: with the P loop the velocity error is F / kv; the PI loop removes it."""
    sim = make_sim(base_ki=ki)
    ref = make_sim(base_ki=ki)
    twist = (0.2, 0.0, 0.0)
    run_twist(sim, twist, 500)
    run_twist(ref, twist, 500)
    force = 400.0
    sim.apply_external_wrench("base_link", (0.0, force, 0.0))
    err = 0.0
    for _ in range(1000):
        run_twist(sim, twist, 1)
        run_twist(ref, twist, 1)
        err = max(err, abs(sim.state().base_twist[1]))
    final = abs(sim.state().base_twist[1])
    offset = np.linalg.norm(sim.state().base_pose[:2] - ref.state().base_pose[:2])
    kv = sim.config.base_kv_linear
    print(
        f"ki={ki}: push {force} N: max lateral velocity {err:.2e} m/s (F/kv = {force / kv:.2e}), "
        f"after 1 s {final:.2e} m/s, offset {offset * 1e3:.3f} mm"
    )
    assert err < 1.2 * force / kv
    if ki == 0.0:
        assert final == pytest.approx(
            force / kv, rel=0.1
        )  # proportional loop: steady error F / kv
        assert offset < 2.5e-3
    else:
        assert final < 0.02 * force / kv  # integral action rejects the push
        assert offset < 0.2e-3  # [m]
    # the loop's force balances the push
    assert sim.data.qfrc_actuator[sim._base_v[1]] == pytest.approx(-force, rel=0.05)
