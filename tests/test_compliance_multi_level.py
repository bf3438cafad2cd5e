"""Multi-level compliance (Sec. 5.2.2-5.2.3, App. C) on random configurations of the Justin model.

Seeded; every test asserts numbers. Hierarchy: right TCP 6-D, left TCP 6-D, torso_center position
3-D, joint compliance 20-D (v_4 has the remaining 5 dimensions).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from wbc_controller.compliance import (
    FORMULATIONS,
    HierarchyDimensionError,
    MultiLevelComplianceController,
    ProjectorStackController,
    UnknownFormulation,
    coriolis_mu,
    decompose,
    make_formulation,
    off_block_diagonal,
    tau_mu,
    tau_mu_from_terms,
)
from wbc_controller.compliance.multi_level import decompose_reference
from wbc_controller.compliance.robot_levels import justin_four_levels, targets_at
from wbc_controller.hierarchy import UnknownProjectorType, augmented_projectors
from wbc_controller.model import RobotModel

CONFIG = Path(__file__).resolve().parents[1] / "config" / "robots" / "justin.yaml"


@pytest.fixture(scope="module")
def robot():
    return RobotModel.from_yaml(CONFIG)


def _case(robot, rng):
    y = robot.random_configuration(rng, margin=0.1)
    y_dot = rng.normal(size=robot.nv)
    st = robot.state(y, y_dot)
    tg = targets_at(st, offset=0.05)
    y_des = y + rng.normal(scale=0.1, size=robot.nv)
    return y, y_dot, st, tg, y_des, justin_four_levels(st, tg, y_des)


def _rel(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def test_decomposition_identities_on_random_justin_configurations(robot):
    rng = np.random.default_rng(20260513)
    worst = dict(lam=0.0, inv=0.0, mu=0.0, c550=0.0)
    for _ in range(6):
        _, y_dot, st, _, _, lv = _case(robot, rng)
        Js = [lv_.J for lv_ in lv]
        dec = decompose(st.M, Js, [lv_.J_dot for lv_ in lv], C=st.C, M_inv=st.M_inv)
        # (5.55): Lambda = J_bar^-T M J_bar^-1 block-diagonal (App. C.3)
        L = dec.J_bar_inv.T @ st.M @ dec.J_bar_inv
        worst["lam"] = max(worst["lam"], np.abs(off_block_diagonal(L, dec.slices)).max() / np.abs(L).max())
        # (5.52): J_bar times its inverse is the identity (App. C.2)
        worst["inv"] = max(worst["inv"], np.abs(dec.J_bar @ dec.J_bar_inv - np.eye(robot.nv)).max())
        # (5.60): tau_mu is power-conserving
        v = dec.J_bar @ y_dot
        t_mu = tau_mu(dec, coriolis_mu(dec, st.M, st.C), v)
        assert np.linalg.norm(t_mu) > 1e-3  # not trivially zero
        assert _rel(tau_mu_from_terms(dec, st.M, st.C, v), t_mu) < 1e-9  # the controller's mu-free form
        worst["mu"] = max(worst["mu"], abs(t_mu @ y_dot) / (np.linalg.norm(t_mu) * np.linalg.norm(y_dot)))
        # (5.50) on every level against the Chapter 4 augmented projectors with W = M (4.9)-(4.13)
        N = augmented_projectors(Js, st.M)
        for i, lvl in enumerate(lv):
            lhs = dec.J_bar[dec.slices[i]].T @ dec.Z[i] @ lvl.J.T
            worst["c550"] = max(worst["c550"], _rel(lhs, N[i] @ lvl.J.T))
    assert worst["lam"] < 1e-9, worst
    assert worst["inv"] < 1e-9, worst
    assert worst["mu"] < 1e-9, worst
    assert worst["c550"] < 1e-9, worst


def test_fast_decomposition_matches_the_literal_equations(robot):
    """decompose (Cholesky) vs decompose_reference ((5.45), (5.51) per level, SVD) -- and tau_mu."""
    rng = np.random.default_rng(7)
    for _ in range(3):
        _, y_dot, st, _, _, lv = _case(robot, rng)
        args = ([lv_.J for lv_ in lv], [lv_.J_dot for lv_ in lv])
        a = decompose(st.M, *args, C=st.C, M_inv=st.M_inv)
        b = decompose_reference(st.M, *args, C=st.C, M_inv=st.M_inv)
        for i in range(3):  # levels 1..r-1 are unique
            assert _rel(a.Z[i], b.Z[i]) < 1e-9
            assert _rel(a.Z_dot[i], b.Z_dot[i]) < 1e-9
            assert _rel(a.Lambda_blocks[i], b.Lambda_blocks[i]) < 1e-9
        s = a.slices[3]  # last level: basis-dependent, J_bar_r^T Z_r is not
        assert _rel(a.J_bar[s].T @ a.Z[3], b.J_bar[s].T @ b.Z[3]) < 1e-9
        ta = tau_mu(a, coriolis_mu(a, st.M, st.C), a.J_bar @ y_dot)
        tb = tau_mu(b, coriolis_mu(b, st.M, st.C), b.J_bar @ y_dot)
        assert _rel(ta, tb) < 1e-9


def test_mu_satisfies_lambda_dot_and_z_dot_matches_finite_differences(robot):
    """mu + mu^T = Lambda_dot (2.7 analogue) and the analytic Z_dot vs central differences."""
    rng = np.random.default_rng(11)
    y, y_dot, st, tg, y_des, lv = _case(robot, rng)
    dec = decompose(st.M, [x.J for x in lv], [x.J_dot for x in lv], C=st.C, M_inv=st.M_inv)
    mu = coriolis_mu(dec, st.M, st.C)
    h = 1e-6

    def dec_at(yy):
        s = robot.state(yy, y_dot)
        return decompose_reference(s.M, [x.J for x in justin_four_levels(s, tg, y_des, with_dots=False)])

    dp, dm = dec_at(y + h * y_dot), dec_at(y - h * y_dot)
    u = dec.slices[2].stop  # levels 1..3 (unique bases)
    Ld = (dp.Lambda - dm.Lambda)[:u, :u] / (2 * h)
    assert _rel((mu + mu.T)[:u, :u], Ld) < 1e-6
    off = off_block_diagonal(mu + mu.T, dec.slices)  # skew off-diagonal blocks: mu_ij = -mu_ji^T
    assert np.abs(off).max() < 1e-9 * np.abs(mu).max()
    Zd_fd = (np.vstack(dp.Z[:3]) - np.vstack(dm.Z[:3])) / (2 * h)
    assert _rel(np.vstack(dec.Z_dot[:3]), Zd_fd) < 1e-6


def test_both_formulations_share_projected_torques_and_storages(robot):
    """By (5.50) the Ch. 4 augmented dynamic projectors give the same tau_p; only tau_mu differs."""
    rng = np.random.default_rng(5)
    _, y_dot, st, _, _, lv = _case(robot, rng)
    ml = make_formulation("multi_level").compute(st.M, st.C, st.g, y_dot, lv, M_inv=st.M_inv)
    ps = make_formulation("projector_stack").compute(st.M, st.C, st.g, y_dot, lv, M_inv=st.M_inv)
    for a, b in zip(ml.tau_p, ps.tau_p):
        assert _rel(a, b) < 1e-8
    assert _rel(ml.tau - ps.tau, ml.tau_mu) < 1e-8
    assert np.allclose(ml.storage_values, ps.storage_values, rtol=1e-10, atol=0.0)
    assert ml.formulation == "multi_level" and ps.formulation == "projector_stack"
    assert set(FORMULATIONS) == {"multi_level", "projector_stack"}
    # tau = sum tau_p + tau_mu + g (5.58)
    assert _rel(ml.tau, np.sum(ml.tau_p, axis=0) + ml.tau_mu + st.g) < 1e-12


def test_storage_rate_formula_matches_the_model_closed_loop(robot):
    """(5.65) against S_dot computed from the closed-loop acceleration of the model (tau_ext = 0)."""
    rng = np.random.default_rng(3)
    y, y_dot, st, tg, y_des, lv = _case(robot, rng)
    ctrl = MultiLevelComplianceController()
    out = ctrl.compute(st.M, st.C, st.g, y_dot, lv, M_inv=st.M_inv)
    y_ddot = st.M_inv @ (out.tau - st.C @ y_dot - st.g)
    h = 1e-6

    def S(yy, yyd):
        s = robot.state(yy, yyd)
        lv2 = justin_four_levels(s, tg, y_des, with_dots=False)
        return ProjectorStackController().compute(s.M, s.C, s.g, yyd, lv2, M_inv=s.M_inv).storage_values

    Sd_fd = (S(y + h * y_dot, y_dot + h * y_ddot) - S(y - h * y_dot, y_dot - h * y_ddot)) / (2 * h)
    assert np.abs(out.storage_rates - Sd_fd).max() < 1e-5 * np.abs(Sd_fd).max()


def test_typed_errors_name_the_valid_choices():
    with pytest.raises(UnknownFormulation, match=r"multi_level.*projector_stack"):
        make_formulation("osf")
    with pytest.raises(UnknownProjectorType, match=r"augmented_dynamic"):
        make_formulation("projector_stack", projector_type="khatib")
    with pytest.raises(HierarchyDimensionError, match="no null space"):
        decompose(np.eye(3), [np.eye(3)[:2], np.eye(3)[2:], np.eye(3)])


def test_compliance_core_is_ros_and_simulator_free():
    """STYLE practice 1: the math modules import neither rclpy, message types, MuJoCo nor the simulator."""
    pkg = Path(__file__).resolve().parents[1] / "ros_ws" / "src" / "wbc_controller" / "wbc_controller" / "compliance"
    files = sorted(pkg.glob("*.py"))
    assert len(files) >= 8
    for f in files:
        text = f.read_text()
        for banned in ("import rclpy", "from rclpy", "_msgs", "import mujoco", "justin_sim"):
            assert banned not in text, f"{f.name} contains {banned!r}"
