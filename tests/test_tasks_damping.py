"""Double-diagonalization damping design (3.21)-(3.23): requested damping ratios on linear systems."""

from __future__ import annotations

import numpy as np
import pytest
from wbc_controller.damping import check_damping_ratio, damping_matrix, pair_damping
from wbc_controller.model import ConfigError


def _random_spd(rng, m, scale=1.0, rank=None):
    A = rng.normal(size=(m, rank or m))
    return scale * (A @ A.T + (1e-1 * np.eye(m) if rank is None else 0.0))


def _modal_damping_ratios(M, D, K):
    """Damping ratios of the eigenvalues of M x'' + D x' + K x = 0 (complex pairs and real pairs)."""
    m = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Minv @ K, -Minv @ D]])
    lam = np.linalg.eigvals(A)
    return lam


@pytest.mark.parametrize("xi", [0.0, 0.3, 0.7, 0.9])
def test_underdamped_modes_get_requested_ratio(xi):
    rng = np.random.default_rng(10)
    for m in (2, 3, 6):
        M = _random_spd(rng, m, 2.0)
        K = _random_spd(rng, m, 100.0)
        D = damping_matrix(M, K, xi)
        assert np.allclose(D, D.T)
        lam = _modal_damping_ratios(M, D, K)
        zeta = -lam.real / np.abs(lam)
        assert np.max(np.abs(zeta - xi)) < 0.01 * max(xi, 1e-2)  # within 1 %


@pytest.mark.parametrize("xi", [1.3, 2.0])
def test_overdamped_modes_get_requested_ratio(xi):
    """Real root pairs l1, l2 of one mode: w^2 = l1 l2, 2 xi w = -(l1 + l2)."""
    rng = np.random.default_rng(11)
    m = 3
    M = _random_spd(rng, m, 1.0)
    K = _random_spd(rng, m, 50.0)
    D = damping_matrix(M, K, xi)
    # modal decomposition: each mode's characteristic polynomial s^2 + 2 xi w s + w^2
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    w2, V = np.linalg.eigh(Li @ K @ Li.T)
    Dm = V.T @ Li @ D @ Li.T @ V  # must be diag(2 xi w)
    assert np.max(np.abs(Dm - np.diag(np.diag(Dm)))) < 1e-9 * np.max(np.abs(Dm))
    assert np.allclose(np.diag(Dm) / (2.0 * np.sqrt(w2)), xi, rtol=1e-3)
    lam = np.sort(_modal_damping_ratios(M, D, K).real)
    # pair the roots mode by mode: the product of all roots = prod(w^2)
    assert np.isclose(np.prod(-lam), np.prod(w2), rtol=1e-6)


def test_simulated_two_mass_chain_decays_with_requested_ratio():
    """Simulate (RK4) a 2-DOF mass-spring chain from a single-mode initial displacement: the first
    undershoot of the modal coordinate is exp(-pi xi / sqrt(1 - xi^2)) for xi = 0.3 (within 1 %)."""
    xi = 0.3
    M = np.diag([1.0, 4.0])
    K = np.array([[300.0, -100.0], [-100.0, 100.0]])
    D = damping_matrix(M, K, xi)
    Minv = np.linalg.inv(M)
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    w2, V = np.linalg.eigh(Li @ K @ Li.T)

    def f(s):
        x, v = s[:2], s[2:]
        return np.concatenate([v, -Minv @ (D @ v + K @ x)])

    for k in range(2):
        mode = Li.T @ V[:, k]  # mode shape (M-orthonormal)
        s = np.concatenate([mode, np.zeros(2)])
        dt = 2 * np.pi / np.sqrt(w2[k]) / 2000
        amp = [mode @ M @ s[:2]]
        for _ in range(1500):  # 0.75 periods: past the first undershoot
            k1 = f(s)
            k2 = f(s + 0.5 * dt * k1)
            k3 = f(s + 0.5 * dt * k2)
            k4 = f(s + dt * k3)
            s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            amp.append(mode @ M @ s[:2])
        amp = np.array(amp)
        overshoot = -amp.min() / amp[0]
        expected = np.exp(-np.pi * xi / np.sqrt(1 - xi**2))
        assert abs(overshoot - expected) < 0.01 * expected


def test_pair_damping_equals_double_diagonalization():
    """Closed form c = 2 xi sqrt(k mu) for M = diag(m_i, m_j), K = k [[1,-1],[-1,1]] (3.13), (3.22)."""
    rng = np.random.default_rng(12)
    for _ in range(20):
        mi, mj, k, xi = rng.uniform(0.5, 20), rng.uniform(0.5, 20), rng.uniform(1, 500), rng.uniform(0, 1.5)
        D = damping_matrix(np.diag([mi, mj]), k * np.array([[1.0, -1.0], [-1.0, 1.0]]), xi)
        c = pair_damping(mi, mj, k, xi)
        assert np.allclose(D, c * np.array([[1.0, -1.0], [-1.0, 1.0]]), rtol=1e-6, atol=1e-6 * c)
    assert np.isclose(pair_damping(np.inf, 2.0, 8.0, 1.0), 2.0 * np.sqrt(8.0 * 2.0))


def test_invalid_damping_ratio_is_rejected():
    with pytest.raises(ConfigError):
        check_damping_ratio(-0.1)
    with pytest.raises(ConfigError):
        check_damping_ratio(float("nan"))


def test_mobility_form_equals_inertia_form():
    """Every task calls damping_matrix_from_mobility(J M^-1 J^T, K, xi): same D as (3.23) on Lambda."""
    from wbc_controller.damping import damping_matrix_from_mobility, mobility_damping

    rng = np.random.default_rng(13)
    for m in (2, 6, 17):
        A = _random_spd(rng, m, 0.5)
        K = _random_spd(rng, m, 80.0)
        D1 = damping_matrix_from_mobility(A, K, 0.7)
        D2 = damping_matrix(np.linalg.inv(A), K, 0.7)
        assert np.allclose(D1, D2, rtol=1e-6, atol=1e-8 * np.max(np.abs(D2)))
    assert np.allclose(mobility_damping(np.array([0.5, 0.0]), np.array([8.0, 3.0]), 1.0), [2 * np.sqrt(16.0), 0.0])
