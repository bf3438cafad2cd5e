"""Run-time (de)activation and reordering of levels without torque jumps (transition.py)."""

from __future__ import annotations

import ch4_helpers as h
import numpy as np
import pytest
from wbc_controller.hierarchy import (
    ActivationScheduler,
    HierarchyError,
    HierarchyLevel,
    ReorderBlend,
    TaskHierarchy,
    TimedTransition,
    duration_from_torque_rate,
)


@pytest.fixture(scope="module")
def scene():
    model, frames, _ = h.load_robot()
    rng = np.random.default_rng(31)
    _, M, Js = h.random_state(model, frames, rng)
    n = model.nv
    Jlv = [*h.full_rank_stack(Js, n, 3), np.eye(n)]
    taus = [rng.normal(size=n) * 5.0 for _ in Jlv]
    levels = [HierarchyLevel(J, t, name=f"task{i}") for i, (J, t) in enumerate(zip(Jlv, taus))]
    return M, levels


def test_duration_from_torque_rate():
    assert duration_from_torque_rate(100.0, 20.0) == pytest.approx(0.3)  # 1.5 * 20 / 100
    tr = TimedTransition(1.0, 0.3)
    assert tr.value(1.0) == 0.0 and tr.value(1.3) == 1.0 and tr.value(1.15) == pytest.approx(0.5)
    assert tr.rate(1.15) == pytest.approx(1.5 / 0.3)
    with pytest.raises(HierarchyError):
        TimedTransition(0.0, -1.0)


def test_deactivating_a_task_keeps_the_torque_rate_bounded(scene):
    """Switching task1 off at t = 0.1 s: the command changes by the same total amount as a
    hard switch, but |d tau / dt| stays below the configured 200 Nm/s (plus the margin of the
    worst-case estimate), whereas the hard switch jumps within one 1 ms cycle."""
    M, levels = scene
    hier = TaskHierarchy("augmented_dynamic")
    dt = 1e-3
    rate_max = 200.0
    t_off = 0.1
    tau_before = hier.evaluate(levels, M=M).tau
    tau_after = hier.evaluate([lv for lv in levels if lv.name != "task1"], M=M).tau
    delta = np.abs(tau_after - tau_before).max()
    sched = ActivationScheduler(torque_rate_max=rate_max, torque_max=delta)
    sched.set_active("task1", False, t_off)
    ts = np.arange(0.0, t_off + sched.duration + 0.05, dt)
    taus = np.array([hier.evaluate(sched.apply(levels, t), M=M).tau for t in ts])
    assert h.rel_err(taus[0], tau_before) < 1e-12
    assert h.rel_err(taus[-1], tau_after) < 1e-9
    rate = np.abs(np.diff(taus, axis=0)).max() / dt
    assert delta > 1.0  # a hard switch would jump by this much in one cycle
    assert delta / dt > 5 * rate_max
    # the cubic in the activation is exact for the torque of the faded task itself; the
    # null-space claim of its rows adds a small nonlinearity, hence the 25 % margin
    assert rate < 1.25 * rate_max
    # re-activation from the middle of the ramp continues from the current weight (no jump)
    t_mid = t_off + 0.5 * sched.duration
    w_mid = sched.weight("task1", t_mid)
    sched.set_active("task1", True, t_mid)
    assert sched.weight("task1", t_mid) == pytest.approx(w_mid)


def test_reordering_two_levels_is_continuous(scene):
    M, levels = scene
    hier = TaskHierarchy("augmented_static")
    old = [lv.name for lv in levels]
    new = [old[0], old[2], old[1], old[3]]  # swap the priorities of task1 and task2
    blend = ReorderBlend(old, new, start_time=0.0, duration=0.5)
    dt = 1e-3
    ts = np.arange(-0.01, 0.52, dt)
    taus = np.array([blend.evaluate(hier, levels, t) for t in ts])
    tau_old = hier.evaluate(levels, M=M).tau
    tau_new = hier.evaluate([levels[i] for i in (0, 2, 1, 3)], M=M).tau
    assert h.rel_err(taus[0], tau_old) < 1e-12 and h.rel_err(taus[-1], tau_new) < 1e-12
    delta = np.abs(tau_new - tau_old).max()
    assert delta > 1.0
    rate = np.abs(np.diff(taus, axis=0)).max() / dt
    assert rate <= 1.5 / 0.5 * delta * (1 + 1e-6)  # the cubic's peak slope 1.5 / T times the gap
    with pytest.raises(HierarchyError):
        ReorderBlend(old, old[:-1], 0.0, 0.5)
