"""Activation matrices and smooth transitions for unilateral constraints (Sec. 4.4)."""

from __future__ import annotations

import ch4_helpers as h
import numpy as np
import pytest
from wbc_controller.hierarchy import (
    CubicTransition,
    HierarchyError,
    HierarchyLevel,
    TaskHierarchy,
    max_slope_from_torque_rate,
    null_space_projector,
    projector_1xn,
    projector_from_activation,
    self_collision_hierarchy,
    self_collision_projector,
    svd_activation,
)


def test_cubic_transition_meets_table_4_4():
    """N_des(theta1) = 0, N_des(theta2) = 1, zero slope at both ends, N'_max at the midpoint."""
    tr = CubicTransition.from_max_slope(0.05, 18.8)  # Table 4.5, experiment #1
    assert tr.theta2 == pytest.approx(0.05 + 1.5 / 18.8)
    assert tr.theta2 == pytest.approx(0.13, abs=1e-3)  # the table's theta2 = 0.13 m
    assert CubicTransition.from_max_slope(0.02, 9.4).theta2 == pytest.approx(0.18, abs=1e-3)  # exp. #2
    assert tr.projector_value(tr.theta1) == 0.0 and tr.projector_value(tr.theta2) == 1.0
    assert tr.slope(tr.theta1) == 0.0 and tr.slope(tr.theta2) == 0.0
    mid = 0.5 * (tr.theta1 + tr.theta2)
    assert tr.slope(mid) == pytest.approx(18.8, rel=1e-12)
    theta = np.linspace(0.0, 0.2, 20001)
    N = tr.projector_value(theta)
    numeric_slope = np.abs(np.diff(N)) / np.diff(theta)
    assert numeric_slope.max() <= 18.8 * (1 + 1e-6)
    assert numeric_slope.max() == pytest.approx(18.8, rel=1e-3)
    assert tr.activation(0.0) == 1.0 and tr.activation(0.2) == 0.0  # (4.65): locked below theta1
    # an affine transition with the same slope would need only 2/3 of the interval (Sec. 4.4.2)
    assert (1.0 / 18.8) / (tr.theta2 - tr.theta1) == pytest.approx(2.0 / 3.0)


def test_max_slope_from_torque_rate_eq_4_69():
    assert max_slope_from_torque_rate(60.0, 0.2, 10.0) == pytest.approx(30.0)
    with pytest.raises(HierarchyError):
        max_slope_from_torque_rate(0.0, 1.0, 1.0)
    with pytest.raises(HierarchyError):
        CubicTransition(0.1, 0.1)


def test_svd_activation_form_equals_projector_and_cuts_off():
    """(4.59)-(4.62): N = I - V A V^T equals (4.53) when all a_i = 1; a_i drops to 0 below eps."""
    rng = np.random.default_rng(21)
    J = rng.normal(size=(3, 7))
    V, a = svd_activation(J, eps=1e-6)
    assert np.all(a == 1.0)
    assert h.rel_err(projector_from_activation(V, a), null_space_projector(J)) < 1e-12
    # scale the last singular direction down across eps -> the activation jumps 1 -> 0
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    s_above, s_below = s.copy(), s.copy()
    s_above[-1], s_below[-1] = 1.01e-6, 0.99e-6
    a_above = svd_activation(U @ np.diag(s_above) @ Vt, eps=1e-6)[1]
    a_below = svd_activation(U @ np.diag(s_below) @ Vt, eps=1e-6)[1]
    assert a_above[-1] == 1.0 and a_below[-1] == 0.0
    # the projector jumps by a rank-1 matrix of norm 1 for a 2 % change of a tiny singular value
    N_above = projector_from_activation(svd_activation(U @ np.diag(s_above) @ Vt, 1e-6)[0], a_above)
    N_below = projector_from_activation(svd_activation(U @ np.diag(s_below) @ Vt, 1e-6)[0], a_below)
    assert np.linalg.norm(N_above - N_below, 2) == pytest.approx(1.0, abs=1e-9)


def test_1xn_fast_path_and_invariance_eq_4_77():
    """(4.72) equals the SVD form (4.71); v^T N = (1 - a) v^T in the critical, v^T N = v^T elsewhere."""
    rng = np.random.default_rng(22)
    j = rng.normal(size=6) * 3.0
    for a in (0.0, 0.3, 1.0):
        N = projector_1xn(j, a)
        V, _ = svd_activation(j[None, :], 1e-9)
        assert h.rel_err(N, projector_from_activation(V, [a])) < 1e-12
        v = j / np.linalg.norm(j)
        assert np.allclose(v @ N, (1.0 - a) * v, atol=1e-12)
        w = rng.normal(size=6)
        w -= (w @ v) * v
        assert np.allclose(w @ N, w, atol=1e-12)
    assert h.rel_err(projector_1xn(j, 1.0), null_space_projector(j[None, :])) < 1e-12


def test_self_collision_projector_eq_4_73_to_4_76():
    rng = np.random.default_rng(23)
    n = 7
    Ji, Jj = rng.normal(size=n), rng.normal(size=n)
    N = self_collision_projector(Ji, Jj, 1.0)
    assert np.abs(N @ Ji).max() < 1e-12 and np.abs(N @ Jj).max() < 1e-12  # both rows locked
    Nh = self_collision_projector(Ji, Jj, 0.25)
    assert np.allclose(Nh @ Ji, 0.75 * Ji) and np.allclose(Nh @ Jj, 0.75 * Jj)
    w = np.linalg.svd(np.vstack([Ji, Jj]))[2][2]  # a direction outside the pair's span
    assert np.allclose(Nh @ w, w)
    # (4.76): tau = tau_up + N_up (tau_sca + N_(1) N_(2) tau_down)
    N2 = self_collision_projector(rng.normal(size=n), rng.normal(size=n), 0.5)
    N_up = null_space_projector(rng.normal(size=(2, n)))
    t_up, t_sca, t_dn = rng.normal(size=(3, n))
    tau = self_collision_hierarchy(t_up, N_up, t_sca, [N, N2], t_dn)
    assert np.allclose(tau, t_up + N_up @ (t_sca + N @ N2 @ t_dn))


def _sweep_activation(hier, Jlv, taus, M, activations):
    out = []
    for a in activations:
        lv = [HierarchyLevel(Jlv[0], taus[0], activation=np.full(Jlv[0].shape[0], a))]
        lv += [HierarchyLevel(J, t) for J, t in zip(Jlv[1:], taus[1:])]
        out.append(hier.evaluate(lv, M=M).tau)
    return np.array(out)


@pytest.mark.parametrize("name", ["augmented_static", "augmented_dynamic", "successive_static"])
def test_level_activation_is_continuous_and_exact_at_the_ends(name):
    """A level's activation moves its null-space claim continuously: a = 0 equals the stack
    without that level's claim, a = 1 the full hierarchy; the torque is Lipschitz in a."""
    model, frames, _ = h.load_robot()
    rng = np.random.default_rng(24)
    _, M, Js = h.random_state(model, frames, rng)
    n = model.nv
    Jlv = [*h.full_rank_stack(Js, n, 3), np.eye(n)]
    taus = [np.zeros(n)] + [rng.normal(size=n) * 10 for _ in Jlv[1:]]  # a constraint with no torque of its own
    hier = TaskHierarchy(name)
    a = np.linspace(0.0, 1.0, 201)
    tau = _sweep_activation(hier, Jlv, taus, M, a)
    full = hier.evaluate([HierarchyLevel(J, t) for J, t in zip(Jlv, taus)], M=M).tau
    without = hier.evaluate([HierarchyLevel(J, t) for J, t in zip(Jlv[1:], taus[1:])], M=M).tau
    assert h.rel_err(tau[-1], full) < 1e-9
    assert h.rel_err(tau[0], without) < 1e-9
    steps = np.linalg.norm(np.diff(tau, axis=0), axis=1)
    total = np.linalg.norm(full - without)
    assert total > 1.0  # the level's claim matters ...
    assert steps.max() < 0.05 * total  # ... and is released in small steps (no jump)
