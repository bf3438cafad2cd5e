"""Properties of the null-space projectors (Sec. 4.1-4.2, App. B) on random Justin configurations.

Every test is seeded and asserts the numbers the theory gives, the negative ones included.
"""

from __future__ import annotations

import ch4_helpers as h
import numpy as np
import pytest
from wbc_controller.hierarchy import (
    acceleration_projector,
    augmented_acceleration_projectors,
    augmented_projector_direct,
    augmented_projectors,
    dynamically_consistent_weight,
    null_space_projector,
    null_space_projector_from_null_basis,
    range_null_bases,
    successive_projectors,
)

TOL = 1e-9


@pytest.fixture(scope="module")
def robot():
    model, frames, source = h.load_robot()
    print(f"robot model: {source}, nv = {model.nv}")
    return model, frames


def _states(robot, seed: int, count: int = 3, levels: int = 5):
    model, frames = robot
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        _, M, Js = h.random_state(model, frames, rng)
        out.append((M, h.full_rank_stack(Js, model.nv, levels)))
    return out


def _rel(A: np.ndarray, scale: float) -> float:
    return float(np.abs(A).max() / scale)


def random_spd(n: int, rng: np.random.Generator, cond: float = 50.0) -> np.ndarray:
    Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    return Q @ np.diag(np.geomspace(1.0, cond, n)) @ Q.T * 100.0


@pytest.mark.parametrize("weight", ["I", "M", "K"])
def test_augmented_idempotent_and_statically_consistent(robot, weight):
    """(4.9)/(4.13): N_i N_i = N_i and N_i J_j^T = 0 for all j < i (Def. 4.1), any W."""
    rng = np.random.default_rng(7)
    worst_idem = worst_static = 0.0
    for M, Js in _states(robot, seed=1):
        W = {"I": None, "M": M, "K": random_spd(M.shape[0], rng)}[weight]
        Ns = augmented_projectors([*Js, np.eye(M.shape[0])], W)
        for i, N in enumerate(Ns):
            nN = np.linalg.norm(N, 2)
            worst_idem = max(worst_idem, _rel(N @ N - N, nN))
            for J in Js[:i]:
                worst_static = max(worst_static, _rel(N @ J.T, nN * np.linalg.norm(J, 2)))
            if i >= 2:  # the recursion (4.11)-(4.13) equals the direct form (4.9) with (4.10)
                assert h.rel_err(N, augmented_projector_direct(Js[:i], W)) < TOL
    assert worst_idem < TOL
    assert worst_static < TOL


def test_dynamically_consistent_W_M_and_static_is_not(robot):
    """W = M: J_j M^-1 N_i = 0 for j < i (Def. 4.2, (4.23)); W = I violates it (> 1 %)."""
    worst_dyn = 0.0
    worst_static_dyn = 0.0
    for M, Js in _states(robot, seed=2):
        Minv = np.linalg.inv(M)
        for W, store in ((M, "dyn"), (None, "static")):
            Ns = augmented_projectors([*Js, np.eye(M.shape[0])], W)
            for i, N in enumerate(Ns[1:], start=1):
                for J in Js[:i]:
                    JMi = J @ Minv
                    e = _rel(JMi @ N, np.linalg.norm(JMi, 2) * np.linalg.norm(N, 2))
                    if store == "dyn":
                        worst_dyn = max(worst_dyn, e)
                    else:
                        worst_static_dyn = max(worst_static_dyn, e)
    assert worst_dyn < TOL
    assert worst_static_dyn > 1e-2  # the statically consistent projector is not dynamically consistent


def test_general_dynamically_consistent_family_gives_one_projector(robot):
    """(4.33) with Khatib, Park and random B_X, B_Y (and B_X = 0 via (B.8)) -> the W = M projector (App. B.2)."""
    rng = np.random.default_rng(3)
    worst = 0.0
    worst_dyn = 0.0
    for M, Js in _states(robot, seed=3, count=2, levels=3):
        n = M.shape[0]
        J = np.vstack(Js)  # the augmented Jacobian of the three levels above
        N_M = null_space_projector(J, M)
        choices = {
            "khatib": (M, np.eye(n)),
            "park": (J.T @ J, M),
            "random": (
                rng.normal(size=(n, n)),
                np.eye(n) + 0.3 * rng.normal(size=(n, n)) / np.sqrt(n),
            ),
            "random_spd": (random_spd(n, rng), random_spd(n, rng)),
        }
        for B_X, B_Y in choices.values():
            W = dynamically_consistent_weight(J, M, B_X, B_Y)
            for N in (
                null_space_projector(J, W),
                null_space_projector_from_null_basis(J, W),
            ):
                worst = max(worst, h.rel_err(N, N_M))
                JMi = J @ np.linalg.inv(M)
                worst_dyn = max(
                    worst_dyn,
                    _rel(JMi @ N, np.linalg.norm(JMi, 2) * np.linalg.norm(N, 2)),
                )
        # B_X = 0 is allowed with (B.8) (no W^-1 needed)
        W0 = dynamically_consistent_weight(J, M, np.zeros((n, n)), np.eye(n))
        worst = max(worst, h.rel_err(null_space_projector_from_null_basis(J, W0), N_M))
    assert worst < TOL
    assert worst_dyn < TOL


def test_range_and_null_bases_are_orthogonal(robot):
    (M, Js), *_ = _states(robot, seed=4, count=1)
    X, Y = range_null_bases(np.vstack(Js))
    assert np.abs(X @ Y.T).max() < 1e-12
    assert np.abs(X.T @ X + Y.T @ Y - np.eye(M.shape[0])).max() < 1e-12


def test_acceleration_projector_properties(robot):
    """(4.38)-(4.42), W = I: idempotent and dynamically consistent, but not statically consistent."""
    worst_idem = worst_dyn = 0.0
    min_static_violation = np.inf
    for M, Js in _states(robot, seed=5):
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        Ns = augmented_acceleration_projectors([*Js, np.eye(n)], M)
        for i, N in enumerate(Ns[1:], start=1):
            nN = np.linalg.norm(N, 2)
            worst_idem = max(worst_idem, _rel(N @ N - N, nN))
            Jaug = np.vstack(Js[:i])
            worst_dyn = max(worst_dyn, _rel(Jaug @ Minv @ N, np.linalg.norm(Jaug @ Minv, 2) * nN))
            min_static_violation = min(min_static_violation, _rel(N @ Jaug.T, nN * np.linalg.norm(Jaug, 2)))
        # two-level form (4.38) and the recursion agree; with W = M it is Khatib's projector
        assert h.rel_err(acceleration_projector(Js[0], M), Ns[1]) < TOL
        assert h.rel_err(acceleration_projector(Js[0], M, W=M), null_space_projector(Js[0], M)) < TOL
    assert worst_idem < TOL
    assert worst_dyn < TOL
    assert min_static_violation > 1e-2


def test_successive_consistent_only_with_level_directly_above(robot):
    """Sec. 4.3.3 on a 3-level stack: N_3^suc = N(J_1) N(J_2) (4.6) is not idempotent and
    statically consistent only with the level directly above (N_3 J_2^T = 0, N_3 J_1^T != 0).
    With W = M the left factor makes it dynamically consistent with level 1 only
    (J_1 M^-1 N_3 = 0, J_2 M^-1 N_3 != 0): "excellent performance on the first priority
    level, but ... not strictly ensured, neither dynamically nor statically" (Sec. 4.3.1)."""
    viol_above = []
    viol_two_up = []
    idem = []
    dyn_above = []
    dyn_two_up = []
    for M, Js in _states(robot, seed=6, levels=2):
        n = M.shape[0]
        J1, J2 = Js
        N3 = successive_projectors([J1, J2, np.eye(n)])[2]
        nN = np.linalg.norm(N3, 2)
        viol_above.append(_rel(N3 @ J2.T, nN * np.linalg.norm(J2, 2)))
        viol_two_up.append(_rel(N3 @ J1.T, nN * np.linalg.norm(J1, 2)))
        idem.append(_rel(N3 @ N3 - N3, nN))
        N3d = successive_projectors([J1, J2, np.eye(n)], M)[2]
        Minv = np.linalg.inv(M)
        dyn_above.append(_rel(J2 @ Minv @ N3d, np.linalg.norm(J2 @ Minv, 2) * np.linalg.norm(N3d, 2)))
        dyn_two_up.append(_rel(J1 @ Minv @ N3d, np.linalg.norm(J1 @ Minv, 2) * np.linalg.norm(N3d, 2)))
    assert max(viol_above) < TOL
    assert min(viol_two_up) > 1e-3
    assert min(idem) > 1e-3
    assert min(dyn_above) > 1e-3
    assert max(dyn_two_up) < TOL


def test_stiffness_consistent_projector(robot):
    """(4.44): J_j K^-1 N_i = 0 with W = K (4.51); static consistency too; W = I violates (4.44)."""
    rng = np.random.default_rng(8)
    worst = worst_static = 0.0
    min_violation_I = np.inf
    for M, Js in _states(robot, seed=7):
        n = M.shape[0]
        K = random_spd(n, rng, cond=200.0)
        Kinv = np.linalg.inv(K)
        for W, is_K in ((K, True), (None, False)):
            Ns = augmented_projectors([*Js, np.eye(n)], W)
            for i, N in enumerate(Ns[1:], start=1):
                Jaug = np.vstack(Js[:i])
                e = _rel(
                    Jaug @ Kinv @ N,
                    np.linalg.norm(Jaug @ Kinv, 2) * np.linalg.norm(N, 2),
                )
                if is_K:
                    worst = max(worst, e)
                    worst_static = max(
                        worst_static,
                        _rel(N @ Jaug.T, np.linalg.norm(N, 2) * np.linalg.norm(Jaug, 2)),
                    )
                else:
                    min_violation_I = min(min_violation_I, e)
    assert worst < TOL
    assert worst_static < TOL
    assert min_violation_I > 1e-3


def test_load_independence(robot):
    """(4.36)-(4.37): adding a load J^T L J to M does not change the W = M projector of J."""
    rng = np.random.default_rng(9)
    (M, Js), *_ = _states(robot, seed=9, count=1)
    J = Js[0]
    A = rng.normal(size=(J.shape[0], J.shape[0]))
    Mload = M + J.T @ (A @ A.T + np.eye(J.shape[0])) @ J
    assert h.rel_err(null_space_projector(J, Mload), null_space_projector(J, M)) < TOL
    # the acceleration-based projector with W = I is not load independent (Sec. 4.2.2)
    assert h.rel_err(acceleration_projector(J, Mload), acceleration_projector(J, M)) > 1e-3
