"""Self-collision avoidance (Sec. 3.1): potential (3.8)-(3.10), collision Jacobians (3.7), damping
(3.20)-(3.23), total torque (3.24); Justin: repulsion separates two volumes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "data"))
from wbc_controller.damping import damping_matrix
from wbc_controller.model import RobotModel
from wbc_controller.tasks import SelfCollisionAvoidance, repulsive_potential
from wbc_testing import JUSTIN_XML, JUSTIN_YAML, MINI_YAML, fd_gradient

F_MAX, D0 = 25.0, 0.15  # Table 3.1


def test_repulsive_potential_table_3_1():
    V, F, k = repulsive_potential(np.array([0.0, D0, D0 + 0.01]), D0, F_MAX)
    assert F[0] == pytest.approx(F_MAX, rel=1e-12)  # F(0) = F_max
    assert F[1] == 0.0 and V[1] == 0.0 and F[2] == 0.0 and V[2] == 0.0  # F(d0) = 0
    h = 1e-7
    left = (repulsive_potential(D0, D0, F_MAX)[1] - repulsive_potential(D0 - h, D0, F_MAX)[1]) / h
    right = (repulsive_potential(D0 + h, D0, F_MAX)[1] - repulsive_potential(D0, D0, F_MAX)[1]) / h
    # dF/dd continuous (= 0) at d0 (C^2 potential): one-sided quotients -> 0 with h, k(d0) = 0
    assert abs(left) < 2e3 * h and right == 0.0
    assert repulsive_potential(D0, D0, F_MAX)[2] == 0.0
    d = np.linspace(-0.05, 0.2, 501)
    V, F, k = repulsive_potential(d, D0, F_MAX)
    assert np.max(np.abs(-np.gradient(V, d) - F)[1:-1]) < 1e-3  # F = -dV/dd (3.9)
    assert np.max(np.abs(-np.gradient(F, d) - k)[1:-1]) < 0.5  # local stiffness (3.22)
    assert V[0] == pytest.approx(F_MAX / (3 * D0**2) * (D0 + 0.05) ** 3)


@pytest.fixture(scope="module")
def mini() -> RobotModel:
    return RobotModel.from_yaml(MINI_YAML)


def test_collision_jacobians_and_gradient_match_finite_differences(mini):
    rng = np.random.default_rng(40)
    task = SelfCollisionAvoidance(mini, d0=D0, f_max=F_MAX, damping_ratio=1.0)
    worst_J = worst_g = 0.0
    n_rows = 0
    for _ in range(8):
        y = mini.random_configuration(rng)
        st = mini.state(y)
        ev = task.evaluate(st)
        idx = np.array(task.last_pair_index)
        n_rows += idx.size
        h = 1e-6
        J_fd = np.zeros((idx.size, mini.nv))
        for k in range(mini.nv):
            e = np.zeros(mini.nv)
            e[k] = h
            dp = mini.state(y + e).all_pair_distances()[idx]
            dm = mini.state(y - e).all_pair_distances()[idx]
            J_fd[:, k] = (dp - dm) / (2 * h)
        if idx.size:
            worst_J = max(worst_J, np.max(np.abs(J_fd - ev.J)))
        g_fd = fd_gradient(lambda z: task.evaluate(mini.state(z)).potential, y)
        worst_g = max(worst_g, np.max(np.abs(g_fd + ev.tau)) / max(1.0, np.max(np.abs(ev.tau))))
    assert n_rows > 20
    assert worst_J < 1e-5, worst_J
    assert worst_g < 1e-5, worst_g


def test_distances_of_reported_pairs_equal_the_full_computation(mini):
    rng = np.random.default_rng(41)
    for _ in range(10):
        st = mini.state(mini.random_configuration(rng))
        close = st.collision_distances(D0)
        full = st.all_pair_distances()
        assert np.allclose(full[close.pair_index], close.distance, atol=1e-9)
        assert set(np.flatnonzero(full < D0)) == set(close.pair_index.tolist())  # broad phase misses none


def test_temporal_broad_phase_misses_no_pair_along_a_trajectory():
    """Along a 1 kHz-like random walk (and after jumps) the pairs inside d0 equal the full computation."""
    robot = RobotModel.from_yaml(JUSTIN_YAML) if JUSTIN_XML.is_file() else RobotModel.from_yaml(MINI_YAML)
    rng = np.random.default_rng(44)
    y = robot.neutral()
    checked = []
    for step in range(400):
        y = y + rng.normal(size=robot.nv) * (0.02 if step % 100 else 1.0)  # mostly small steps, some jumps
        y = np.clip(y, robot.lower, robot.upper)
        st = robot.state(y)
        close = st.collision_distances(D0)
        checked.append(close.n_checked)
        full = st.all_pair_distances()
        assert set(np.flatnonzero(full < D0).tolist()) == set(close.pair_index.tolist())
        assert np.allclose(full[close.pair_index], close.distance, atol=1e-9)
    # the bound prunes: on small steps far fewer pairs than all are evaluated
    assert np.median(checked) < 0.5 * robot.pair_geoms.shape[0]


def test_pair_damping_is_double_diagonalization_of_reflected_masses(mini):
    """Per pair: c [[1,-1],[-1,1]] = D(diag(m_i, m_j), K_(i,j), xi) with m = 1/(J M^-1 J^T) (3.20)-(3.23)."""
    rng = np.random.default_rng(42)
    task = SelfCollisionAvoidance(mini, d0=D0, f_max=F_MAX, damping_ratio=0.7)
    y = mini.random_configuration(rng)
    yd = rng.normal(size=mini.nv)
    st = mini.state(y, yd)
    ev = task.evaluate(st)
    assert ev.dim > 0
    F_sca = repulsive_potential(ev.x, D0, F_MAX)[1]
    assert np.allclose(ev.F, F_sca - np.diag(ev.D) * ev.x_dot)
    assert np.allclose(ev.tau, ev.J.T @ ev.F)
    assert np.all(np.diag(ev.D) >= 0.0) and np.allclose(ev.activation, 1.0)
    k = np.diag(ev.K)
    assert np.allclose(k, 2 * F_MAX * (D0 - ev.x) / D0**2)
    # every pair against the generic helper, with the reflected masses (3.20) rebuilt independently
    cd = st.collision_distances(D0)
    joints = mini.geom_parent_joints[mini.pair_geoms[cd.pair_index]]
    for r in range(ev.dim):
        e = cd.direction[r]
        Ji = e @ st.point_jacobian(int(joints[r][0]), cd.point_a[r])  # (3.18)
        Jj = e @ st.point_jacobian(int(joints[r][1]), cd.point_b[r])
        assert np.allclose(Jj - Ji, ev.J[r])
        mi, mj = 1.0 / (Ji @ st.M_inv @ Ji), 1.0 / (Jj @ st.M_inv @ Jj)
        D2 = damping_matrix(np.diag([mi, mj]), k[r] * np.array([[1.0, -1.0], [-1.0, 1.0]]), 0.7)
        assert np.isclose(D2[0, 0], ev.D[r, r], rtol=1e-6, atol=1e-9)


@pytest.mark.skipif(not JUSTIN_XML.is_file(), reason="justin.xml not available")
def test_justin_two_volumes_pushed_together_are_repelled():
    robot = RobotModel.from_yaml(JUSTIN_YAML)
    task = SelfCollisionAvoidance(robot, d0=D0, f_max=F_MAX, damping_ratio=1.0)
    rng = np.random.default_rng(43)
    arms = np.concatenate([robot.joint_groups["left_arm"], robot.joint_groups["right_arm"]])
    found = 0
    for _ in range(400):
        y = robot.neutral()
        y[arms] = robot.random_configuration(rng)[arms]
        st = robot.state(y)
        ev = task.evaluate(st)
        if ev.dim != 1 or not 0.0 < ev.x[0] < D0 * 0.8:
            continue
        k = int(task.last_pair_index[0])
        d_before = ev.x[0]
        tau = ev.tau.copy()
        assert np.linalg.norm(tau) > 0.0
        # a small step along the repulsive torque (gradient descent of V_sca) increases the distance
        eps = 1e-3 / max(np.linalg.norm(tau), 1e-9)
        d_after = robot.state(y + eps * tau).all_pair_distances()[k]
        assert d_after > d_before
        # and so does the motion the torque causes: y_ddot = M^-1 tau
        step = st.M_inv @ tau
        d_dyn = robot.state(y + 1e-3 / np.linalg.norm(step) * step).all_pair_distances()[k]
        assert d_dyn > d_before
        found += 1
        if found == 5:
            break
    assert found == 5


def test_tasks_with_different_d0_share_one_narrow_phase_with_equal_results():
    """A smaller query selects from the shared narrow phase at the largest announced d0: same pairs,
    distances and rows (3.18), (3.20) as a query of its own; the larger task is unchanged."""
    robot = RobotModel.from_yaml(MINI_YAML)
    own = RobotModel.from_yaml(MINI_YAML)  # only the small task: its own narrow phase
    strong = SelfCollisionAvoidance(robot, d0=0.06, f_max=100.0)
    SelfCollisionAvoidance(robot, d0=D0, f_max=F_MAX)
    strong_own = SelfCollisionAvoidance(own, d0=0.06, f_max=100.0)
    assert robot.collision_query_distance == D0 and own.collision_query_distance == 0.06
    rng = np.random.default_rng(45)
    n_rows = 0
    for _ in range(30):
        y, yd = robot.random_configuration(rng), rng.normal(size=robot.nv)
        st, st_own = robot.state(y, yd), own.state(y, yd)
        full = st.all_pair_distances()
        cd = st.collision_distances(0.06)
        assert cd.pair_index.tolist() == np.flatnonzero(full < 0.06).tolist()
        np.testing.assert_allclose(cd.distance, full[cd.pair_index], atol=1e-9)
        np.testing.assert_array_equal(cd.points.reshape(-1, 2, 3)[:, 0], cd.point_a)
        ev, ev_own = strong.evaluate(st), strong_own.evaluate(st_own)
        n_rows += ev.dim
        for f in ("x", "J", "x_dot", "F", "tau", "D"):
            np.testing.assert_allclose(getattr(ev, f), getattr(ev_own, f), rtol=1e-12, atol=1e-12)
        _, J_big, w_big = st.collision_rows(D0)
        sel = np.flatnonzero(st.collision_distances(D0).distance < 0.06)
        np.testing.assert_array_equal(J_big[sel], ev.J)
        np.testing.assert_array_equal(st.collision_rows(0.06)[2], w_big[sel])
    assert n_rows > 5
