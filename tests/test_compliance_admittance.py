"""Base admittance (5.1)-(5.5), compensation (5.14)-(5.15) and storage (5.21)-(5.22)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from wbc_controller.compliance import (
    CRITICAL_ADMITTANCE,
    TABLE_5_2_ADMITTANCE,
    AdmittanceImpedanceController,
    AdmittanceParams,
    BaseAdmittance,
    InvalidParameter,
    admittance_storage,
    impedance_torque,
)
from wbc_controller.model import RobotModel

CONFIG = Path(__file__).resolve().parents[1] / "config" / "robots" / "justin.yaml"


def test_gains_time_constants_and_validation():
    p = TABLE_5_2_ADMITTANCE
    assert np.allclose(p.gain, [1 / 24, 1 / 24, 1 / 8]) and np.allclose(p.time_constant, [7.5 / 24, 7.5 / 24, 2.5 / 8])
    assert np.allclose(p.max_velocity([48.0, 24.0, 8.0]), [2.0, 1.0, 1.0])  # K_i * F_max (5.4)
    assert np.allclose(AdmittanceParams.from_gain((3, 3, 1), (1 / 21, 1 / 21, 1 / 7)).damping, CRITICAL_ADMITTANCE.damping)
    with pytest.raises(InvalidParameter, match=r"admittance\.mass"):
        AdmittanceParams(mass=(1.0, 0.0, 1.0), damping=(1.0, 1.0, 1.0))
    with pytest.raises(InvalidParameter, match=r"3 values"):
        AdmittanceParams(mass=(1.0, 1.0), damping=(1.0, 1.0, 1.0))


def test_admittance_is_a_first_order_low_pass():
    """Constant force F: r_dot(T_i) = (1 - 1/e) K_i F (5.4); higher mass -> slower response."""
    p = CRITICAL_ADMITTANCE
    adm = BaseAdmittance(p)
    F = np.array([21.0, -42.0, 7.0])
    dt = 1e-3
    n = round(p.time_constant[0] / dt)  # T_1 = 1/7 s
    a0 = adm.acceleration(F)
    assert np.allclose(a0, F / np.asarray(p.mass))  # (5.15) at rest
    for _ in range(n):
        out = adm.step(F, dt)
    expected = (1 - np.exp(-n * dt / p.time_constant)) * p.gain * F
    assert np.allclose(out.base_velocity_command, expected, rtol=1e-12)
    heavy = BaseAdmittance(AdmittanceParams(mass=(30.0, 30.0, 10.0), damping=p.damping))
    for _ in range(n):
        v_heavy = heavy.step(F, dt).base_velocity_command
    assert abs(v_heavy[0]) < 0.5 * abs(expected[0])
    with pytest.raises(ValueError):
        adm.velocity[0] = 1.0  # read-only view


def test_coupling_from_the_coriolis_product_equals_the_one_from_C():
    """(5.14) with C_qr r_dot given as C (r_dot, 0) (two RNEA passes, C not read) = with the matrix C."""
    robot = RobotModel.from_yaml(CONFIG)
    rng = np.random.default_rng(5)
    D_qq = 5.0 * np.eye(robot.nv - 3)
    for _ in range(3):
        y, y_dot = robot.random_configuration(rng), rng.normal(size=robot.nv)
        s = robot.state(y, y_dot)
        tau_imp = 20.0 * rng.normal(size=robot.nv)
        u = np.zeros(robot.nv)
        u[:3] = y_dot[:3]
        outs = []
        for C, C_r_dot in ((s.C, None), (None, s.coriolis_product(u, physical=True))):
            ctrl = AdmittanceImpedanceController(CRITICAL_ADMITTANCE)
            ctrl.admittance.reset(y_dot[:3])
            outs.append(ctrl.update(s.M, C, s.g, y_dot, tau_imp, 1.0, D_qq, dt=1e-3, C_r_dot=C_r_dot))
        coupling = s.C[3:, :3] @ y_dot[:3]
        assert np.max(np.abs(coupling)) > 0.1  # the term is there to be compared
        np.testing.assert_allclose(outs[1].tau_comp, outs[0].tau_comp, rtol=0, atol=1e-12 * np.max(np.abs(s.C)))
        np.testing.assert_allclose(outs[1].tau_q, outs[0].tau_q, rtol=0, atol=1e-12 * np.max(np.abs(s.C)))


@pytest.mark.parametrize("compensate", [True, False])
def test_storage_rate_equals_5_22_only_with_compensation(compensate):
    """Ideal closed loop (5.6) (r_dot = r_dot_des) on the Justin model: dV/dt of (5.21) vs (5.22)."""
    robot = RobotModel.from_yaml(CONFIG)
    rng = np.random.default_rng(2)
    y = robot.random_configuration(rng, margin=0.2)
    y_dot = 0.3 * rng.normal(size=robot.nv)
    st = robot.state(y, y_dot)
    x_des = st.frame_pose("right_tcp").translation + np.array([0.05, -0.03, 0.02])
    K = 1000.0 * np.eye(3)
    D_qq = 5.0 * np.eye(robot.nv - 3)

    def closed_loop(yy, yyd):
        s = robot.state(yy, yyd)
        J = s.frame_jacobian("right_tcp")[:3]
        tau_imp, V = impedance_torque(J, s.frame_pose("right_tcp").translation - x_des, K)
        ctrl = AdmittanceImpedanceController(CRITICAL_ADMITTANCE, compensate=compensate)
        ctrl.admittance.reset(yyd[:3])  # r_dot = r_dot_des
        out = ctrl.update(s.M, s.C, s.g, yyd, tau_imp, V, D_qq, dt=1e-3)
        r_dd = out.r_ddot
        b = out.tau_q - s.M[3:, :3] @ r_dd - (s.C @ yyd)[3:] - s.g[3:]
        q_dd = np.linalg.solve(s.M[3:, 3:], b)  # second row of (5.6)
        return out, np.concatenate([r_dd, q_dd]), s

    out, y_dd, _ = closed_loop(y, y_dot)
    h = 1e-6

    def V_at(sign):
        yy, yyd = y + sign * h * y_dot, y_dot + sign * h * y_dd
        s = robot.state(yy, yyd)
        _, Vimp = impedance_torque(s.frame_jacobian("right_tcp")[:3], s.frame_pose("right_tcp").translation - x_des, K)
        return admittance_storage(CRITICAL_ADMITTANCE.M_adm, s.M[3:, 3:], yyd, Vimp)[1]

    V_dot = (V_at(1) - V_at(-1)) / (2 * h)
    err = abs(V_dot - out.storage_rate) / abs(out.storage_rate)
    if compensate:
        assert err < 1e-5, (V_dot, out.storage_rate)
        assert out.storage_rate < 0
    else:  # the coupling M_qr r_ddot + C_qr r_dot feeds power into V: (5.22) does not hold
        assert err > 1e-2, (V_dot, out.storage_rate)
