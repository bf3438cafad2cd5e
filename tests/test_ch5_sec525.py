"""Sec. 5.2.5 simulations #1-#3 on the planar 4-DOF arm (Tables 5.4, 5.5), short versions.

Integration: RK4 with the controller evaluated inside every stage (continuous closed loop).
"""

from __future__ import annotations

import numpy as np
from wbc_controller.compliance.planar_dynamics import coriolis_matrix, tcp_jacobian_dot
from wbc_controller.compliance.planar_sims import initial_configuration, settling_time, simulate
from wbc_controller.planar import four_dof_arm

#: Convergence threshold of the higher levels: their storage below THRESHOLD * S_j(0).
THRESHOLD = 1e-6
#: Allowed increase of S_i once the higher levels are below THRESHOLD, relative to S_i(0).
TOLERANCE = 1e-6


def test_planar_coriolis_matrix_and_jacobian_dot_against_finite_differences():
    arm = four_dof_arm()
    rng = np.random.default_rng(0)
    q, dq = rng.normal(size=4), rng.normal(size=4)
    h = 1e-6
    C = coriolis_matrix(arm, q, dq)
    assert np.abs(C @ dq - arm.coriolis(q, dq)).max() < 1e-12
    M_dot = (arm.mass_matrix(q + h * dq) - arm.mass_matrix(q - h * dq)) / (2 * h)
    assert np.abs(M_dot - C - C.T).max() < 1e-8
    J_dot = (arm.tcp_jacobian(q + h * dq) - arm.tcp_jacobian(q - h * dq)) / (2 * h)
    assert np.abs(J_dot - tcp_jacobian_dot(arm, q, dq)).max() < 1e-8


def test_initial_configuration_reaches_table_5_4():
    q0 = initial_configuration()
    pose = four_dof_arm().tcp_pose(q0)
    assert np.allclose(pose, [0.84, 0.96, -1.37], atol=1e-12) and abs(q0[0] - 0.40) < 1e-12
    assert np.allclose(q0, [0.400, -0.50884, -1.65780, 0.39664], atol=1e-5)


def test_sim2_successive_convergence_of_the_storage_functions():
    r = simulate(2, T=2.0, dt=4e-3)
    S, S0 = r.S, r.S[0]
    # S_1 never increases (beyond integration error): measured max increment -4e-18 S_1(0)
    assert np.diff(S[:, 0]).max() <= 1e-9 * S0[0]
    # every S_i converges: measured S(2 s)/S(0) = (3e-15, 8e-10, 1.0e-6)
    assert np.all(S[-1] < 1e-5 * S0)
    # S_2, S_3 do increase before the levels above converged (conditional stability), ...
    assert np.diff(S[:, 1]).max() > 1e-2 * S0[1] and np.diff(S[:, 2]).max() > 1e-2 * S0[2]
    # ... but not once they are below THRESHOLD: measured 4.9e-8 (S_2 after 0.78 s), 3.6e-7 (S_3 after 1.3 s)
    k1 = int(np.argmax(S[:, 0] < THRESHOLD * S0[0]))
    k12 = int(np.argmax((S[:, 0] < THRESHOLD * S0[0]) & (S[:, 1] < THRESHOLD * S0[1])))
    assert 0 < k1 <= k12 < len(S) - 10
    assert np.diff(S[k1:, 1]).max() <= TOLERANCE * S0[1]
    assert np.diff(S[k12:, 2]).max() <= TOLERANCE * S0[2]
    # (5.65) is the rate of (5.64): compare with the numerical derivative of S_1
    Sd = np.gradient(S[:, 0], r.t)
    assert np.abs(Sd[5:-5] - r.S_dot[5:-5, 0]).max() < 2e-2 * np.abs(r.S_dot[:, 0]).max()


def test_sim1_decoupling_and_convergence_within_half_a_second():
    r = simulate(1, T=0.6, dt=2e-3, diagnostics=True, record_every=10)
    # thesis: all errors converge within less than 0.5 s; measured 2 %-settling 0.38/0.16/0.20/0.12 s
    for k in range(4):
        assert settling_time(r.t, r.errors[:, k]) < 0.5
    own = r.accel_coupling[:, 0, 0].max()
    # lower-level torques induce no task acceleration on higher levels (dynamic consistency)
    assert r.accel_coupling[:, 0, 1:].max() < 1e-9 * own
    assert r.accel_coupling[:, 1, 2].max() < 1e-9 * own
    # in the hierarchical velocities v every level's torque acts on its own level only (5.62)
    off = r.v_coupling * (1 - np.eye(3))
    assert off.max() < 1e-9 * r.v_coupling.max()


def test_sim3_model_error_couples_the_levels_but_stays_stable():
    r_wrong = simulate(3, T=2.0, dt=4e-3, diagnostics=True, record_every=25, gravity_model="controller")
    r_true = simulate(3, T=2.0, dt=4e-3, record_every=25, gravity_model="true")
    # couplings of the lower levels onto level 1 appear (measured max 42 m/s^2 from level 2, 4.8 from level 3)
    assert r_wrong.accel_coupling[:, 0, 1].max() > 1.0 and r_wrong.accel_coupling[:, 0, 2].max() > 1.0
    # with the wrong gravity model too: a steady offset of a few mm (measured 1.3/2.3 mm)
    assert 1e-4 < np.abs(r_wrong.errors[-1, :2]).max() < 5e-3
    # with exact gravity compensation and the wrong inertia only: converges (measured 2.5e-8 m, 4.4e-5 rad)
    assert np.abs(r_true.errors[-1, :2]).max() < 1e-6 and np.abs(r_true.errors[-1]).max() < 1e-3
