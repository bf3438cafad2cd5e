"""Fig. 5.3: stability of the linear 3-DOF mobile system (Fig. 5.2, Table 5.1) over (m_adm, d_adm)."""

from __future__ import annotations

import numpy as np
from wbc_controller.compliance import LinearMobileSystem

GRID = np.logspace(-2, 1, 16)  # m_adm [kg] and d_adm [kg/s], 0.01 .. 10


def test_with_compensation_every_positive_parameterization_is_stable():
    sysm = LinearMobileSystem()
    Z = sysm.stability_map(GRID, GRID, compensate=True)
    assert Z.max() < 1e-9  # measured 2e-15 (two zero eigenvalues: the redundant directions)
    # random positive parameters far outside the grid as well
    rng = np.random.default_rng(0)
    for m, d in 10.0 ** rng.uniform(-3, 3, size=(50, 2)):
        assert sysm.max_real_eigenvalue(m, d, compensate=True) < 1e-9


def test_without_compensation_an_unstable_region_contains_the_small_mass_corner():
    sysm = LinearMobileSystem()
    Z = sysm.stability_map(GRID, GRID, compensate=False)
    unstable = Z > 1e-9
    assert 0.2 < unstable.mean() < 0.8  # measured: a large region, not everything
    assert unstable[0, 0] and sysm.max_real_eigenvalue(0.01, 0.01, False) > 0.5  # small m, small d: unstable
    assert sysm.max_real_eigenvalue(1.0, 0.1, False) > 0.0
    # large admittance mass and damping (and Table 5.1 masses of 1 kg) are stable
    assert not unstable[-1, -1] and sysm.max_real_eigenvalue(10.0, 10.0, False) < 1e-9
    # the compensated system is stable in the very same corner
    assert sysm.max_real_eigenvalue(0.01, 0.01, True) < 1e-9
