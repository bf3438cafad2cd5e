"""Sec. 7.3 window wiping in process (no ROS): the pressing force over the first stroke, at 1 kHz.

Short version (the first stroke, 3.6 s of the execute phase, the contact settled for 0.2 s); the example
``examples/ch7_window_in_process.py`` runs the whole execute phase and more variants.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import ch7_window_in_process as exp

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name in ("as configured", "posture 20 Nm/rad"):
        overrides, posture = exp.VARIANTS[name]
        out[name] = exp.run(exp.controller_config(**overrides), contact_settle=0.2, execute_time=3.6,
                            posture_factor=posture)
    return out


def test_the_first_stroke_presses_within_the_band_of_table_7_1(runs):
    """+10 N saturated, reference 15 cm behind the pane: the blade stays in contact and every sample lies within
    10 % of 10 N. Measured 2026-12-21: 100 % in contact, 9.53..10.43 N, p5/p95 9.80/10.19 N, the base 1.4 cm
    on."""
    r = runs["as configured"]
    s = r.summary()
    print({k: round(float(v), 3) for k, v in s.items()})
    assert s["in contact [%]"] == 100.0
    assert s["min [N]"] > 9.2 and s["max [N]"] < 10.8
    assert 9.8 < np.median(r.force) < 10.2
    assert r.base_travel() < 0.025


def test_a_stiffer_posture_pushes_the_base_and_lifts_the_pressing_force(runs):
    """The posture's null-space reaction on the base (J_base^T Lambda J M^-1 tau, wbc_controller README) grows with
    its stiffness: at 20 Nm/rad it passes the base's 15 N dead band while the arm is carried sideways, the base
    creeps toward the pane and the force rises at the end of the stroke. Measured 2026-12-21: 9.25..11.02 N,
    the base 6.3 cm on; at window.yaml's 10 Nm/rad 1.4 cm, and at most 10.43 N."""
    stiff, soft = runs["posture 20 Nm/rad"], runs["as configured"]
    s = stiff.summary()
    print({k: round(float(v), 3) for k, v in s.items()})
    assert s["in contact [%]"] == 100.0
    assert stiff.base_travel() > max(0.04, 3.0 * soft.base_travel())
    assert stiff.base[-1, 0] > stiff.base[0, 0] + 0.01  # toward the pane (world x)
    end = (stiff.t > 3.0) & (stiff.t < 3.4)  # the stroke decelerates
    assert stiff.force[end].max() > 10.8
    assert stiff.force[end].max() > soft.force[(soft.t > 3.0) & (soft.t < 3.4)].max() + 0.4
