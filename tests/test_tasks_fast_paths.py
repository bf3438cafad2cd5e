"""The per-cycle fast paths of the task library equal the reference formulations they replace.

* Diagonal-stiffness double diagonalization (3.23) == the generalized-eigenproblem form.
* Manipulability (3.55)-(3.57): the column-slice path == the general coupling-map path; the
  torque-only evaluation (no row where inactive) == the full one wherever the task acts.
* Cartesian potential: the closed form -f e - f^2 / (2 k) == the piecewise saturated quadratic.
* Every evaluation is frozen and hands out read-only arrays.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.damping import DiagonalStiffnessDamping, damping_matrix, damping_matrix_from_mobility
from wbc_controller.model import ConfigError, RobotModel
from wbc_controller.tasks import (
    CartesianImpedance,
    EndStops,
    JointImpedance,
    Manipulability,
    SelfCollisionAvoidance,
    TorsoWorkspace,
    saturated_quadratic,
)
from wbc_testing import JUSTIN_YAML, MINI_YAML


@pytest.fixture(scope="module")
def justin() -> RobotModel:
    return RobotModel.from_yaml(JUSTIN_YAML)


@pytest.mark.parametrize("m", [1, 2, 6, 17])
def test_diagonal_stiffness_damping_equals_double_diagonalization(m):
    rng = np.random.default_rng(40 + m)
    for cond in (1.0, 1e6):  # well conditioned and nearly singular mobility
        X = rng.normal(size=(m, m))
        U, _ = np.linalg.qr(X)
        A = (U * np.geomspace(1.0, 1.0 / cond, m)) @ U.T * 0.4
        k = rng.uniform(5.0, 800.0, m)
        for xi in (0.7, np.linspace(0.2, 1.3, m)):
            D = DiagonalStiffnessDamping(k, xi)(A)
            D_ref = damping_matrix_from_mobility(A, np.diag(k), xi)
            assert np.allclose(D, D_ref, rtol=1e-8, atol=1e-10 * np.max(np.abs(D_ref)))
            if cond == 1.0 and m > 1:  # and the (3.23) definition on Lambda = A^-1 itself
                assert np.allclose(D, damping_matrix(np.linalg.inv(A), np.diag(k), xi), rtol=1e-8, atol=1e-9 * np.max(np.abs(D)))
    with pytest.raises(ConfigError):
        DiagonalStiffnessDamping([1.0, 0.0], 0.7)


def test_manipulability_column_slice_path_equals_general_path(justin):
    rng = np.random.default_rng(41)
    fast = Manipulability(justin, "left_tcp", "left_arm", 10.0, 100.0)
    assert fast._pin_cols is not None  # one arm: plain Pinocchio coordinates
    ref = Manipulability(justin, "left_tcp", "left_arm", 10.0, 100.0)
    ref._pin_cols = None  # force the general path through the coupling map S
    for _ in range(5):
        st = justin.state(justin.random_configuration(rng), rng.normal(size=justin.nv))
        m1, g1 = fast.gradient(st)
        m2, g2 = ref.gradient(st)
        assert m1 == pytest.approx(m2, rel=1e-12)
        assert np.allclose(g1, g2, rtol=1e-10, atol=1e-12 * np.max(np.abs(g2)))


def test_manipulability_without_the_inactive_row_changes_no_torque(justin):
    """jacobian_if_inactive=False: below the threshold the evaluation is the full one; above it the
    force, torque and activation are zero as in the full one, x = m_kin exact, the row zero."""
    rng = np.random.default_rng(43)
    seen = {True: 0, False: 0}
    for _ in range(40):
        st = justin.state(justin.random_configuration(rng), rng.normal(size=justin.nv))
        m = Manipulability(justin, "left_tcp", "left_arm", 1.0, 100.0).measure(st)
        task = Manipulability(justin, "left_tcp", "left_arm", m * rng.choice([0.8, 1.25]), 100.0)  # both cases
        full, lean = task.evaluate(st), task.evaluate(st, jacobian_if_inactive=False)
        active = bool(full.activation[0])
        seen[active] += 1
        assert lean.x[0] == pytest.approx(full.x[0], rel=1e-12) and lean.x[0] == pytest.approx(m, rel=1e-9)
        assert np.array_equal(lean.tau, full.tau) and np.array_equal(lean.F, full.F)
        assert np.array_equal(lean.activation, full.activation)
        assert lean.potential == full.potential and lean.error_norm == full.error_norm
        if active:
            assert np.array_equal(lean.J, full.J) and np.array_equal(lean.D, full.D)
        else:
            assert not np.any(lean.J) and not np.any(lean.x_dot) and not np.any(full.tau)
            assert np.any(full.J)  # the full evaluation still hands out the gradient row
            assert not lean.J.flags.writeable and not lean.tau.flags.writeable
    assert seen[True] > 5 and seen[False] > 5


def test_cartesian_potential_closed_form_equals_piecewise_definition():
    rng = np.random.default_rng(42)
    k = np.array([100.0, 500.0, 1000.0, 30.0, 10.0, 10.0])
    lo = np.array([-np.inf, -20.0, -5.0, -np.inf, -1.0, -3.0])
    hi = np.array([10.0, 20.0, np.inf, np.inf, 1.0, 0.5])
    for _ in range(200):
        e = rng.normal(size=6) * 0.2
        V, f = saturated_quadratic(e, k, lo, hi)
        f_lin = -k * e
        for i in range(6):  # quadratic inside, tangent continuation beyond the force limit
            if f[i] == f_lin[i]:
                assert V[i] == pytest.approx(0.5 * k[i] * e[i] ** 2, rel=1e-12, abs=1e-15)
            else:
                e_b = -f[i] / k[i]
                assert V[i] == pytest.approx(0.5 * k[i] * e_b**2 - f[i] * (e[i] - e_b), rel=1e-12, abs=1e-15)


def test_evaluations_are_frozen_and_read_only(justin):
    rng = np.random.default_rng(43)
    mini = RobotModel.from_yaml(MINI_YAML)
    y = justin.neutral()
    y[justin.joint_index("torso_2")] = 0.3
    y[justin.joint_index("torso_3")] = 0.6
    for side, s in (("left", 1.0), ("right", -1.0)):  # hands near the body: pairs inside d0
        y[justin.joint_index(f"{side}_arm_2")] = 0.9 * s
        y[justin.joint_index(f"{side}_arm_4")] = 1.6 * s
        y[justin.joint_index(f"{side}_arm_1")] = 0.6 * s
    st = justin.state(y, rng.normal(size=justin.nv))
    cart = CartesianImpedance(justin, "left_tcp", force_limits=5.0)
    cart.set_target(pin.SE3(st.frame_pose("left_tcp")) * pin.SE3(pin.exp3(np.array([0.3, 0.0, 0.0])), np.array([0.1, 0.0, 0.0])))
    tasks = [
        cart,
        JointImpedance(justin, "upper_body", 20.0, 0.7),
        JointImpedance(justin, ["torso_2", "left_arm_3"], [0.0, 5.0], 0.7),  # zero stiffness: general path
        EndStops(justin, None, 100.0, 0.8, 0.7),  # wide margin: active rows
        Manipulability(justin, "left_tcp", "left_arm", 10.0, 100.0),
        SelfCollisionAvoidance(justin, 0.15, 25.0, 1.0),
        TorsoWorkspace(justin, 0.3, 50.0, 0.3, 470.0, math.pi / 2),
        JointImpedance(mini, "upper_body", 20.0, 0.7),
    ]
    for task in tasks:
        s = st if task.robot is justin else mini.state(mini.neutral(), np.ones(mini.nv))
        ev = task.evaluate(s)
        assert ev.dim > 0, task.name
        assert isinstance(ev.potential, float) and isinstance(ev.error_norm, float)
        with pytest.raises(dataclasses.FrozenInstanceError):
            ev.potential = 0.0
        for f in ("x", "J", "x_dot", "F", "tau", "K", "D", "activation"):
            a = getattr(ev, f)
            if a is not None:
                assert not a.flags.writeable, (task.name, f)
        assert np.allclose(ev.x_dot, ev.J @ s.y_dot) and np.allclose(ev.tau, ev.J.T @ ev.F)
