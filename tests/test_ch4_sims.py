"""Short versions of the Chapter 4 simulations (Sec. 4.3.1, 4.4.3) with the findings asserted."""

from __future__ import annotations

import ch4_helpers as h  # noqa: F401  (sets up sys.path to examples/)
import ch4_sims as sims
import numpy as np
import pytest

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def sim1():
    return {label: sims.run_sim1(p, t_end=1.5) for label, p in sims.SIM1_METHODS.items()}


def _settle(r):
    e = r.errors
    return max(sims.settling_time(r.t, e[:, i], 0.02 * abs(e[0, i])) for i in range(3))


AUG = [
    "Augmented, statically cons., W=I",
    "Augmented, dynamically cons., W=M",
    "Augmented, dynamically cons., W=I",
]


def test_sim1_initial_state_matches_table_5_4():
    arm, q0, q_des = sims.sim1_initial_state()
    assert np.allclose(arm.tcp_pose(q0), [0.84, 0.96, -1.37], atol=1e-12)
    assert q0[0] == pytest.approx(0.40)
    assert np.linalg.norm(q_des - q0) == pytest.approx(0.85, abs=0.01)


def test_sim1_augmented_reach_zero_error_on_levels_1_to_3(sim1):
    for label in AUG:
        assert np.abs(sim1[label].errors[-1, :3]).max() < 1e-4, label
    # the level-4 joint goal conflicts: it keeps a large error
    for label in AUG:
        assert sim1[label].errors[-1, 3] > 0.5
    # no projection: every level keeps an error (> 1 cm / 0.1 rad)
    e = sim1["No null space projection"].errors[-1]
    assert abs(e[0]) > 0.01 and abs(e[1]) > 0.01 and abs(e[2]) > 0.1


def test_sim1_static_projections_settle_later(sim1):
    t_static = _settle(sim1["Augmented, statically cons., W=I"])
    t_dyn = _settle(sim1["Augmented, dynamically cons., W=M"])
    assert t_static > 1.2 * t_dyn  # measured 0.394 s vs 0.290 s
    # the successive, statically consistent solution never settles on level 3
    assert _settle(sim1["Successive, statically cons., W=I"]) == pytest.approx(1.5)


def test_sim1_successive_dynamic_worse_than_augmented_on_level_3(sim1):
    e_suc = abs(sim1["Successive, dynamically cons., W=M"].errors[-1, 2])
    e_aug = abs(sim1["Augmented, dynamically cons., W=M"].errors[-1, 2])
    e_none = abs(sim1["No null space projection"].errors[-1, 2])
    assert e_suc > 0.1 and e_aug < 1e-4
    assert e_suc > e_none  # "even larger than ... without applying any null space projections"
    # ... while level 1 is met perfectly ("excellent performance on the first priority level")
    assert abs(sim1["Successive, dynamically cons., W=M"].errors[-1, 0]) < 1e-4


def test_sim1_two_dynamically_consistent_augmented_end_in_different_configurations(
    sim1,
):
    e_m = sim1["Augmented, dynamically cons., W=M"].errors[-1, 3]
    e_i = sim1["Augmented, dynamically cons., W=I"].errors[-1, 3]
    assert abs(e_m - e_i) > 0.05  # measured 0.871 vs 1.014


@pytest.fixture(scope="module")
def sim2():
    return {label: sims.run_sim2(p, t_end=2.0) for label, p in sims.SIM2_METHODS.items()}


def test_sim2_stiffness_consistent_keeps_level_1_error_smallest(sim2):
    peak = {label: np.linalg.norm(r.errors[:, :2], axis=1).max() for label, r in sim2.items()}
    final = {label: np.linalg.norm(r.errors[-1, :2]) for label, r in sim2.items()}
    best = "Stiffness-consistent, W=K(q0)"
    for label in sim2:
        if label != best:
            assert peak[best] < 0.5 * peak[label], (label, peak)
            assert final[best] < 0.5 * final[label], (label, final)
    assert peak[best] < 0.03  # measured 0.017 m; the others 0.054-0.37 m
    assert final[best] > 1e-4  # a small error remains from the changed gravity torques (4.50)


@pytest.fixture(scope="module")
def sim3():
    return {
        "smooth": sims.run_sim3(True, t_end=3.5),
        "classic": sims.run_sim3(False, t_end=3.5),
    }


def test_sim3_smooth_activation_bounds_the_torque_rate(sim3):
    """|a_dot j j^T tau2| <= N'_max |theta_dot| ||tau2|| (4.67), (4.69) at every step, while the
    classical SVD cut-off (4.62) jumps (Fig. 4.14)."""
    s, c = sim3["smooth"].extra, sim3["classic"].extra
    dt = 1e-3
    assert s["a"].max() == pytest.approx(1.0)  # the constraint is fully activated once
    assert np.all(s["ndot_tau2"] <= s["rate_bound"] * (1 + 1e-9) + 1e-9)
    smooth_rate = np.abs(np.diff(sim3["smooth"].tau, axis=0)).max() / dt
    classic_rate = np.abs(np.diff(sim3["classic"].tau, axis=0)).max() / dt
    classic_jump = np.abs(np.diff(c["tau2p"], axis=0)).max()
    assert classic_jump > 1.0  # [Nm] within one 1 ms cycle
    assert classic_rate > 10 * smooth_rate
    assert np.any(c["ndot_tau2"] > 10 * c["rate_bound"] + 1.0)  # the classical switch violates (4.69)


def test_sim3_full_activation_blocks_the_constraint_direction(sim3):
    s = sim3["smooth"].extra
    full = s["a"] >= 1.0
    assert full.sum() > 10
    assert np.abs(s["tau2p_j"][full]).max() < 1e-9  # no level-2 torque along j (Fig. 4.13)
    assert np.abs(s["tau2_j"][full]).max() > 0.5  # although level 2 pushes along j
    assert s["theta"].min() > 0.15  # the singularity (m_kin = 0) is never approached


def test_planar_model_kinematics_and_dynamics():
    """Jacobian vs finite differences, C dq vs Christoffel symbols of M, g vs the potential (Fig. 4.1 model)."""
    arm = sims.four_dof_arm()
    rng = np.random.default_rng(41)
    eps = 1e-6
    E = np.eye(4)
    for _ in range(3):
        q, dq = rng.uniform(-2, 2, 4), rng.uniform(-2, 2, 4)
        J_fd = np.array([(arm.tcp_pose(q + eps * E[i]) - arm.tcp_pose(q - eps * E[i])) / (2 * eps) for i in range(4)]).T
        assert np.abs(J_fd - arm.tcp_jacobian(q)).max() < 1e-8
        Mq, c, g = arm.dynamics_terms(q, dq)
        assert np.allclose(Mq, Mq.T) and np.linalg.eigvalsh(Mq).min() > 0
        dM = np.stack([(arm.mass_matrix(q + eps * E[k]) - arm.mass_matrix(q - eps * E[k])) / (2 * eps) for k in range(4)], axis=2)
        c_ref = np.einsum("ijk,j,k->i", dM, dq, dq) - 0.5 * np.einsum("jki,j,k->i", dM, dq, dq)
        assert np.abs(c - c_ref).max() < 1e-7

        def potential(qq):
            P = arm.joint_positions(qq)
            return 9.81 * 0.5 * (P[:-1, 1] + P[1:, 1]).sum()  # 1 kg at each link's middle

        g_ref = np.array([(potential(q + eps * E[i]) - potential(q - eps * E[i])) / (2 * eps) for i in range(4)])
        assert np.abs(g - g_ref).max() < 1e-7


def test_planar_ik_branches_and_angle_convention():
    arm = sims.four_dof_arm()
    for elbow in (-1, 1):
        q = arm.ik_4dof(0.84, 0.96, -1.37, 0.40, elbow=elbow)
        assert np.allclose(arm.tcp_pose(q), [0.84, 0.96, -1.37], atol=1e-12)
        assert np.sign(q[2]) == elbow
    # angles from +y: q = 0 points straight up
    assert np.allclose(arm.tcp_pose(np.zeros(4)), [0.0, 2.0, 0.0])
    # measured from +x (phi_x = phi_y + pi/2) the Table 5.4 pose is out of reach (DESIGN.md Sec. 7)
    with pytest.raises(ValueError, match="out of reach"):
        arm.ik_4dof(0.84, 0.96, -1.37 - np.pi / 2, 0.40 - np.pi / 2)
