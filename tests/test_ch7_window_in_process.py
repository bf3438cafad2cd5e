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
    return {name: exp.run(exp.controller_config(**exp.VARIANTS[name]), contact_settle=0.2, execute_time=3.6)
            for name in ("as configured", "base never moving")}


def test_the_first_stroke_presses_within_the_band_of_table_7_1(runs):
    """+10 N saturated, reference 15 cm behind the pane: the blade stays in contact and the force near 10 N.
    Measured 2026-12-21: 100 % in contact, 9.25..11.02 N, p5/p95 9.93/10.92 N; the maximum is a smooth bump
    while the stroke decelerates (t = 3.29 s of the 3.33 s stroke)."""
    s = runs["as configured"].summary()
    print({k: round(float(v), 3) for k, v in s.items()})
    assert s["in contact [%]"] == 100.0
    assert s["min [N]"] > 9.0 and s["max [N]"] < 11.3
    assert 9.5 < np.median(runs["as configured"].force) < 10.5


def test_without_base_motion_the_end_of_the_stroke_has_no_bump(runs):
    """The bump is the base's (#8): with an infinite dead band before the admittance the base never moves;
    measured 2026-12-21: 9.60..10.46 N, p5/p95 9.78/10.21 N, at the end of the stroke (3.0-3.4 s) at most
    9.94 N against 11.02 N with the base moving. A fix of the bump will make the last assertion fail:
    then this test has done its job and its numbers change."""
    base = runs["base never moving"]
    s = base.summary()
    print({k: round(float(v), 3) for k, v in s.items()})
    assert s["in contact [%]"] == 100.0
    assert s["min [N]"] > 9.0 and s["max [N]"] < 10.6
    end = (base.t > 3.0) & (base.t < 3.4)  # where the configured run peaks
    assert base.force[end].max() < runs["as configured"].force[end].max() - 0.5
