"""Sec. 5.1.4, critical admittance M_adm = diag(3, 3, 1), D_adm = diag(21, 21, 7) on the Justin model in
the MuJoCo simulator (closed loop through the library; 15 N touch on the right hand at 0.2-0.4 s).

Short version (3 s); the example ``examples/ch5_justin_admittance.py`` runs 10 s.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import ch5_justin_admittance as exp

T = 3.0


def _envelope(r, t0, t1):
    sel = (r.t >= t0) & (r.t < t1)
    return float(r.storage[sel].max())


@pytest.fixture(scope="module")
def runs():
    return {c: exp.run("critical", c, T) for c in (True, False)}


def test_with_compensation_the_storage_converges(runs):
    r = runs[True]
    assert r.stopped == "" and r.t[-1] > T - 0.01
    peak = r.storage.max()
    # measured: peak 0.047 J at the touch, 0.0024 J at 3 s; TCP error < 0.1 mm
    assert r.storage[-1] < 0.1 * peak
    assert _envelope(r, 2.5, 3.0) < _envelope(r, 1.0, 1.5) < _envelope(r, 0.5, 1.0)
    assert abs(r.tcp_x[-1] - r.tcp_x_des[-1]) < 1e-3


def test_without_compensation_the_storage_grows(runs):
    on, off = runs[True], runs[False]
    # measured envelopes: 0.55 J (0.5-1 s) -> 0.60 (1-1.5 s) -> 0.67 J (2.5-3 s): a growing oscillation
    if off.stopped:  # a safety limit ended the run: that is the thesis' outcome as well (Fig. 5.10)
        assert on.stopped == "" and off.t[-1] < T
        return
    assert _envelope(off, 2.5, 3.0) > 1.05 * _envelope(off, 1.0, 1.5) > 1.05 * _envelope(off, 0.5, 1.0)
    assert _envelope(off, 2.5, 3.0) > 50 * _envelope(on, 2.5, 3.0)
    assert np.abs(off.tcp_x - off.tcp_x_des)[off.t > 2.0].max() > 5e-3  # centimetre-scale oscillation
