"""The controller node's cycle-time window (wbc_controller.cycle_times, ROS-free)."""

from __future__ import annotations

import numpy as np
import pytest
from wbc_controller.cycle_times import CycleTimes

pytestmark = pytest.mark.timeout(10)


def test_statistics_cover_exactly_the_last_window_of_cycles():
    times = CycleTimes(window=100)
    assert times.summary() == {} and len(times) == 0
    rng = np.random.default_rng(3)
    old, recent = rng.uniform(5e-3, 6e-3, 150), rng.uniform(1e-4, 2e-4, 100)
    for t in np.concatenate((old, recent)):
        times.add(float(t))
    s = times.summary()
    assert len(times) == 100  # the 150 slow cycles have left the window
    assert s["median"] == pytest.approx(np.median(recent), rel=1e-12)
    assert s["p99"] == pytest.approx(np.percentile(recent, 99), rel=1e-12)
    assert s["max"] == recent.max() < old.min()


def test_a_partly_filled_window_uses_only_the_cycles_seen():
    times = CycleTimes(window=1000)
    for t in (3e-4, 1e-4, 2e-4):
        times.add(t)
    assert len(times) == 3
    assert times.summary() == {"median": 2e-4, "p99": pytest.approx(2.98e-4), "max": 3e-4}


def test_an_empty_window_is_rejected():
    with pytest.raises(ValueError, match="at least 1 cycle"):
        CycleTimes(window=0)
