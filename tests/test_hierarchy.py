"""TaskHierarchy: the per-cycle evaluation equals the reference projectors; typed errors; ratios."""

from __future__ import annotations

import ch4_helpers as h
import numpy as np
import pytest
from wbc_controller.hierarchy import (
    PROJECTOR_TYPES,
    HierarchyLevel,
    LevelSpecError,
    MissingMatrixError,
    NotPositiveDefinite,
    ProjectorType,
    TaskHierarchy,
    UnknownProjectorType,
    augmented_acceleration_projectors,
    augmented_projectors,
    evaluate_hierarchy,
    successive_projectors,
)


@pytest.fixture(scope="module")
def stack():
    model, frames, _ = h.load_robot()
    rng = np.random.default_rng(11)
    _, M, Js = h.random_state(model, frames, rng)
    n = model.nv
    Jlv = [*h.full_rank_stack(Js, n, 5), np.eye(n)]
    taus = [rng.normal(size=n) * 10.0 for _ in Jlv]
    Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    K = Q @ np.diag(rng.uniform(20.0, 500.0, n)) @ Q.T
    return M, K, Jlv, taus


def _reference(name: str, Jlv, M, K):
    structure, consistency = name.split("_", 1)
    n = M.shape[0]
    if consistency == "acceleration":
        if structure == "augmented":
            return augmented_acceleration_projectors(Jlv, M)
        Minv = np.linalg.inv(M)
        return [M @ N @ Minv for N in successive_projectors(Jlv)]  # successive on acceleration level
    W = {"static": None, "dynamic": M, "stiffness": K}[consistency]
    f = augmented_projectors if structure == "augmented" else successive_projectors
    out = f(Jlv, W)
    assert out[0].shape == (n, n)
    return out


@pytest.mark.parametrize("name", PROJECTOR_TYPES)
def test_hierarchy_equals_reference_projectors(stack, name):
    """Cholesky/recursive evaluation == dense (4.4)-(4.13), (4.38)-(4.42) to 1e-10; tau = sum N_i tau_i (4.7)."""
    M, K, Jlv, taus = stack
    levels = [HierarchyLevel(J, t, name=f"L{i}") for i, (J, t) in enumerate(zip(Jlv, taus))]
    res = TaskHierarchy(name, compute_projectors=True).evaluate(levels, M=M, K=K)
    ref = _reference(name, Jlv, M, K)
    worst = max(h.rel_err(N, R) for N, R in zip(res.projectors, ref))
    assert worst < 1e-10
    tau_ref = sum(R @ t for R, t in zip(ref, taus))
    assert h.rel_err(res.tau, tau_ref) < 1e-10
    assert h.rel_err(res.tau_projected[2], ref[2] @ taus[2]) < 1e-10
    ratios = np.linalg.norm(res.tau_projected, axis=1) / np.linalg.norm(taus, axis=1)
    assert np.allclose(res.ratios, ratios, rtol=1e-12)
    assert res.ratios[0] == pytest.approx(1.0)  # level 1 is never projected
    assert np.all(res.ratios[1:] < 1.0 + 1e-9) or name.endswith(("acceleration", "dynamic", "stiffness"))


def test_augmented_hierarchy_is_strict(stack):
    """Level i's projected torque accelerates no higher level j < i (W = M, (4.23))."""
    M, _, Jlv, taus = stack
    levels = [HierarchyLevel(J, t) for J, t in zip(Jlv, taus)]
    res = TaskHierarchy("augmented_dynamic").evaluate(levels, M=M)
    Minv = np.linalg.inv(M)
    worst = 0.0
    for i in range(1, len(levels)):
        for j in range(i):
            # dynamic consistency: no acceleration of higher tasks, J_j M^-1 tau_p_i = 0 (4.23)
            a = Jlv[j] @ Minv @ res.tau_projected[i]
            worst = max(
                worst,
                np.abs(a).max() / (np.linalg.norm(Jlv[j] @ Minv, 2) * np.linalg.norm(taus[i])),
            )
    assert worst < 1e-10


def test_rank_deficient_level_is_dropped_smoothly(stack):
    """A level inside the span of the levels above has no null-space claim (activation 0) and
    the hierarchy stays strict for the levels below (no algorithmic-singularity blow-up)."""
    M, _, Jlv, taus = stack
    n = M.shape[0]
    dependent = 0.5 * Jlv[0] + 0.2 * Jlv[1]
    levels = [
        HierarchyLevel(Jlv[0], taus[0]),
        HierarchyLevel(Jlv[1], taus[1]),
        HierarchyLevel(dependent, taus[2]),
        HierarchyLevel(np.eye(n), taus[3]),
    ]
    res = TaskHierarchy("augmented_static", compute_projectors=True).evaluate(levels)
    assert np.all(res.activations[2] == 0.0)
    assert h.rel_err(res.projectors[3], res.projectors[2]) < 1e-12  # it claims no null space
    N4 = res.projectors[3]
    assert np.abs(N4 @ Jlv[0].T).max() < 1e-10 and np.abs(N4 @ Jlv[1].T).max() < 1e-10
    assert np.all(np.isfinite(res.tau)) and np.abs(res.tau).max() < 1e3


def test_unknown_projector_name_lists_valid_names():
    with pytest.raises(UnknownProjectorType) as exc:
        TaskHierarchy("augmented_khatib")
    for valid in PROJECTOR_TYPES:
        assert valid in str(exc.value)
    assert len(PROJECTOR_TYPES) == 8
    assert ProjectorType.from_name("successive_stiffness").consistency == "stiffness"


def test_missing_matrices_and_bad_levels_raise_typed_errors():
    n = 4
    lv = [
        HierarchyLevel(np.eye(n)[:1], np.ones(n)),
        HierarchyLevel(np.eye(n), np.ones(n)),
    ]
    with pytest.raises(MissingMatrixError, match="inertia M"):
        TaskHierarchy("augmented_dynamic").evaluate(lv)
    with pytest.raises(MissingMatrixError, match="joint stiffness K"):
        TaskHierarchy("augmented_stiffness").evaluate(lv, M=np.eye(n))
    with pytest.raises(NotPositiveDefinite):
        TaskHierarchy("augmented_dynamic").evaluate(lv, M=-np.eye(n))
    with pytest.raises(LevelSpecError, match="tau"):
        HierarchyLevel(np.eye(n), np.ones(n + 1))
    with pytest.raises(LevelSpecError, match="activation"):
        HierarchyLevel(np.eye(n)[:2], np.ones(n), activation=[0.5, 1.5])
    with pytest.raises(LevelSpecError, match="finite"):
        HierarchyLevel(np.eye(n), np.full(n, np.nan))


def test_levels_copy_inputs_and_results_are_read_only():
    J = np.eye(3)[:1].copy()
    tau = np.array([1.0, 2.0, 3.0])
    lv = HierarchyLevel(J, tau)
    J[0, 0] = 5.0
    tau[0] = 7.0
    assert lv.J[0, 0] == 1.0 and lv.tau[0] == 1.0
    res = evaluate_hierarchy([lv, HierarchyLevel(np.eye(3), np.ones(3))], "augmented_static")
    with pytest.raises(ValueError):
        res.tau[0] = 0.0
    # level 2 loses exactly its component along J_1 (N_2 = I - J_1^T J_1 for a unit row)
    assert np.allclose(res.tau_projected[1], [0.0, 1.0, 1.0])
    assert res.ratios[1] == pytest.approx(np.sqrt(2.0 / 3.0))


def test_level_from_task_adapter():
    class Task:  # what the Chapter 3 task library produces
        J = np.eye(4)[:2]
        tau = np.arange(4.0)
        K = np.diag([100.0, 200.0])
        activation = np.array([1.0, 0.25])
        name = "cartesian"

    lv = HierarchyLevel.from_task(Task())
    assert lv.name == "cartesian" and lv.K[1, 1] == 200.0 and lv.activation[1] == 0.25
    res = evaluate_hierarchy([lv, HierarchyLevel(np.eye(4), np.ones(4))], "augmented_static")
    # row 1 fully locked, row 2 at 25 %: the posture torque keeps 0 resp. 75 % along them
    assert np.allclose(res.tau_projected[1], [0.0, 0.75, 1.0, 1.0])


def test_hierarchy_package_is_ros_free():
    """Core math never imports rclpy, messages or a viewer (STYLE practice 1)."""
    import ast
    from pathlib import Path

    import wbc_controller.hierarchy as pkg
    import wbc_controller.planar as planar

    files = [*list(Path(pkg.__file__).parent.glob("*.py")), Path(planar.__file__)]
    imported = set()
    for f in files:
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                imported.add(node.module.split(".")[0])
    assert len(files) >= 7
    assert imported <= {"__future__", "collections", "dataclasses", "functools", "numpy", "eigenpy"}, imported


def test_stacked_level_equals_one_level_with_all_rows(stack):
    M, _, Jlv, taus = stack
    a = HierarchyLevel(Jlv[0], taus[0], K=np.eye(3) * 100.0, name="pos")
    b = HierarchyLevel(Jlv[1], taus[1], K=np.eye(3) * 10.0, name="rot")
    both = HierarchyLevel.stack([a, b], name="tcp")
    assert both.dim == 6 and both.K[4, 4] == 10.0 and both.activation is None
    posture = HierarchyLevel(np.eye(M.shape[0]), taus[5])
    res = TaskHierarchy("augmented_dynamic").evaluate([both, posture], M=M)
    ref = augmented_projectors([np.vstack(Jlv[:2]), np.eye(M.shape[0])], M)
    assert h.rel_err(res.tau, taus[0] + taus[1] + ref[1] @ taus[5]) < 1e-10


def test_projected_torque_ratio_reveals_aggressive_scaling():
    """r = ||N tau|| / ||tau||: <= 1 for the symmetric W = I projector, but the acceleration-based
    projector M N^s M^-1 scales torques by up to cond(M)-like factors (Sec. 4.3.2: the cause of
    the instability in experiment #1); W = M lies in between."""
    model, frames, _ = h.load_robot()
    n = model.nv
    rng = np.random.default_rng(51)
    worst = dict.fromkeys(("augmented_static", "augmented_dynamic", "augmented_acceleration"), 0.0)
    for _ in range(5):
        _, M, Js = h.random_state(model, frames, rng)
        Jlv = h.full_rank_stack(Js, n, 2)
        for _ in range(20):
            lv = [HierarchyLevel(J, np.zeros(n)) for J in Jlv] + [HierarchyLevel(np.eye(n), rng.normal(size=n))]
            for name in worst:
                worst[name] = max(worst[name], TaskHierarchy(name).evaluate(lv, M=M).ratios[-1])
    assert worst["augmented_static"] <= 1.0 + 1e-12  # measured 0.99
    assert worst["augmented_dynamic"] > 1.5  # measured 5.6
    assert worst["augmented_acceleration"] > 50.0  # measured 529


def test_a_unilateral_level_with_no_active_rows_claims_nothing():
    """A collision task with no pair inside d0 yields a (0, n) level with an empty activation."""
    rng = np.random.default_rng(7)
    n = 6
    A = rng.normal(size=(n, n))
    M = A @ A.T + n * np.eye(n)
    empty = HierarchyLevel(J=np.zeros((0, n)), tau=np.zeros(n), activation=np.zeros(0))
    task = HierarchyLevel(J=rng.normal(size=(2, n)), tau=rng.normal(size=n))
    for kind in ("augmented_dynamic", "successive_static"):
        with_empty = TaskHierarchy(kind).evaluate([empty, task], M).tau
        np.testing.assert_allclose(with_empty, task.tau, atol=1e-12)  # nothing above: unprojected


def test_an_empty_level_between_two_others_changes_nothing():
    """A (0, n) level inside the stack (the extended fields with no pair inside d0): every projector type
    gives the torques of the stack without it, and the projector below it is the one above it."""
    rng = np.random.default_rng(8)
    n = 7
    A = rng.normal(size=(n, n))
    M = A @ A.T + n * np.eye(n)
    top, low = (HierarchyLevel(J=rng.normal(size=(m, n)), tau=rng.normal(size=n)) for m in (3, 2))
    last = HierarchyLevel(J=np.eye(n), tau=rng.normal(size=n))
    empty = HierarchyLevel(J=np.zeros((0, n)), tau=np.zeros(n), activation=np.zeros(0))
    for kind in ("augmented_dynamic", "successive_static", "augmented_acceleration", "successive_dynamic"):
        hier = TaskHierarchy(kind, compute_projectors=True)
        ref, got = hier.evaluate([top, low, last], M), hier.evaluate([top, empty, low, last], M)
        np.testing.assert_allclose(got.tau, ref.tau, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(got.tau_projected[[0, 2, 3]], ref.tau_projected, atol=1e-12)
        np.testing.assert_allclose(got.projectors[2], got.projectors[1], atol=1e-12)
        assert got.activations[1].shape == (0,)


@pytest.mark.parametrize("name", ["augmented_static", "augmented_dynamic", "augmented_stiffness"])
def test_one_factorization_of_all_levels_equals_the_level_by_level_filter(stack, name):
    """Without projectors, a fully active augmented stack is filtered from one Cholesky of all its
    projected rows (``_stacked_torques``); it equals the level-by-level filter (what
    compute_projectors=True takes) to 1e-10, also with an empty level inside, and near a rank loss
    it hands over to the level-by-level path (the dependent level then claims nothing)."""
    M, K, Jlv, taus = stack
    n = M.shape[0]
    full = [HierarchyLevel(J, t) for J, t in zip(Jlv, taus)]
    empty = HierarchyLevel(np.zeros((0, n)), np.zeros(n), activation=np.zeros(0))
    dependent = HierarchyLevel(0.5 * Jlv[0] + 0.2 * Jlv[1], taus[2])
    cases = {"full rank": (full, True), "empty level inside": ([*full[:2], empty, *full[2:]], True),
             "rank loss": ([*full[:2], dependent, *full[3:]], False)}
    for case, (levels, stacked) in cases.items():
        ref = TaskHierarchy(name, compute_projectors=True).evaluate(levels, M=M, K=K)
        hier = TaskHierarchy(name)
        calls = []

        def spy(*args, plain=hier._stacked_torques, calls=calls):
            calls.append(plain(*args))
            return calls[-1]

        hier._stacked_torques = spy
        got = hier.evaluate(levels, M=M, K=K)
        assert len(calls) == 1 and (calls[0] is not None) == stacked, case
        scale = np.abs(ref.tau_projected).max()
        np.testing.assert_allclose(got.tau_projected, ref.tau_projected, rtol=0, atol=1e-10 * scale, err_msg=case)
        np.testing.assert_allclose(got.tau, ref.tau, rtol=0, atol=1e-10 * scale, err_msg=case)
        np.testing.assert_allclose(got.ratios, ref.ratios, rtol=1e-9, err_msg=case)
        assert [a.tolist() for a in got.activations] == [a.tolist() for a in ref.activations], case
        if name == "augmented_dynamic":  # the caller's M^-1 without L: the fallback factorizes M itself
            given = TaskHierarchy(name).evaluate(levels, M=M, M_factor=(None, np.linalg.inv(M)))
            np.testing.assert_allclose(given.tau, ref.tau, rtol=0, atol=1e-9 * scale, err_msg=case)
    assert not any(ref.activations[2])  # the dependent level dropped (by the SVD of the level-by-level path)


def test_given_cholesky_factor_and_skipped_ratios_change_nothing():
    """evaluate(M_factor=(L, M^-1)) equals factorizing M itself; ratios=False only drops the ratios."""
    model, frames, _ = h.load_robot(allow_sample=True)
    rng = np.random.default_rng(7)
    _, M, Js = h.random_state(model, frames, rng)
    n = model.nv
    levels = [HierarchyLevel(J, rng.normal(size=n)) for J in [*h.full_rank_stack(Js, n, 3), np.eye(n)]]
    L = np.linalg.cholesky(M)
    for name in ("augmented_dynamic", "successive_dynamic", "augmented_acceleration"):
        hier = TaskHierarchy(name)
        ref = hier.evaluate(levels, M=M)
        fast = hier.evaluate(levels, M=M, M_factor=(L, np.linalg.inv(M)), ratios=False)
        np.testing.assert_allclose(fast.tau, ref.tau, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref.tau)))
        assert fast.ratios is None and ref.ratios.shape == (len(levels),)


@pytest.mark.parametrize("m, rank", [(1, 1), (6, 6), (12, 7), (30, 20), (40, 20)])
def test_pinv_quadratic_form_equals_the_one_of_numpy_s_pinv(m, rank):
    """x^T A^+ x of A = J M^-1 J^T (rank-deficient when J has more rows than its rank), as numpy's
    pinv with the same cut gives it; also for x outside A's range (only the range part counts)."""
    from wbc_controller.hierarchy.pseudoinverse import pinv_quadratic_form

    rng = np.random.default_rng(m)
    J = rng.normal(size=(rank, 20))
    J = np.vstack([J, rng.normal(size=(m - rank, rank)) @ J])  # dependent rows
    B = rng.normal(size=(20, 20))
    A = J @ np.linalg.inv(B @ B.T + np.eye(20)) @ J.T
    for x in (J @ rng.normal(size=20), rng.normal(size=m)):
        ref = float(x @ np.linalg.pinv(A, rcond=1e-8) @ x)
        assert pinv_quadratic_form(A, x, rcond=1e-8) == pytest.approx(ref, rel=1e-7, abs=1e-9)


@pytest.mark.parametrize("m, rank", [(6, 6), (12, 7), (20, 20), (20, 17), (37, 17), (40, 20)])
def test_rows_kinetic_form_equals_the_pinv_of_the_mobility(m, rank):
    """2 T = (J v)^T (J M^-1 J^T)^+ (J v) by an (n, n) pencil for m >= n equals numpy's pinv of the
    (m, m) mobility with the same cut, for rank-deficient J too (Fig. 6.3's lowest level: 37 rows of
    rank 17 on n = 20); and T stays below the whole kinetic energy 1/2 v^T M v, equal to it at full
    column rank."""
    from wbc_controller.hierarchy.pseudoinverse import rows_kinetic_form

    rng = np.random.default_rng(100 + m + rank)
    n = 20
    J = rng.normal(size=(rank, n))
    J = np.vstack([J, rng.normal(size=(m - rank, rank)) @ J])[rng.permutation(m)]  # dependent rows
    B = rng.normal(size=(n, n))
    M = B @ B.T + np.eye(n)
    M_inv = np.linalg.inv(M)
    for _ in range(3):
        v = rng.normal(size=n)
        ref = float((J @ v) @ np.linalg.pinv(J @ M_inv @ J.T, rcond=1e-8) @ (J @ v))
        two_T = rows_kinetic_form(J, M, M_inv, v, rcond=1e-8)
        assert two_T == pytest.approx(ref, rel=1e-8, abs=1e-10)
        full = float(v @ M @ v)
        assert two_T <= full * (1 + 1e-12)
        if rank == n:
            assert two_T == pytest.approx(full, rel=1e-9)
        else:
            assert two_T < 0.99 * full
