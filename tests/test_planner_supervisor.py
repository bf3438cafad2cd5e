"""Storage-function supervision (Sec. 7.2) and reactions, on synthetic, seeded storage sequences."""

from __future__ import annotations

import numpy as np
import pytest
from ros_graph import REPO_ROOT
from task_planner import (
    ConflictLevel,
    Finish,
    RobotInfo,
    SendHierarchy,
    SendTrajectories,
    StorageMonitor,
    Supervision,
    TaskExecution,
    Verdict,
    load_task,
)
from task_planner.geometry import rot_y, transform

DT = 0.01  # [s] storage sample period (controller: 1 kHz / publish_decimation 10)
LEVELS = ("safety", "task_execution", "posture")
CONFIG = Supervision(
    execution_level="task_execution",
    thresholds={"approach": 0.1, "contact": 2.0, "execute": 2.0, "retreat": 0.1},
    rate_window=0.2, stall_rate=0.05, stall_time=0.5, converged_hold=0.2, settle_timeout=3.0,
    conflict_levels={"posture": ConflictLevel(threshold=1.0, rise_rate=0.2)},
)


def run(monitor, S_exec, S_post=None, S_safe=None, t0=0.0, seed=0, noise=1e-4):
    """Feed sequences sampled at DT; returns the first event (or None)."""
    rng = np.random.default_rng(seed)
    n = len(S_exec)
    S_post = np.full(n, 0.2) if S_post is None else S_post
    S_safe = np.zeros(n) if S_safe is None else S_safe
    for k in range(n):
        e = monitor.update(t0 + k * DT, {"safety": S_safe[k], "task_execution": S_exec[k] + noise * rng.normal(),
                                         "posture": S_post[k] + noise * rng.normal()})
        if e is not None:
            return e
    return None


def monitor(phase="approach", duration=1.0):
    m = StorageMonitor(CONFIG, LEVELS)
    m.start_phase(phase, 0.0, duration)
    return m


def test_convergence_completes_the_phase():
    t = np.arange(0.0, 5.0, DT)
    S = 2.0 * np.exp(-t / 0.4)  # S < 0.1 J after 0.4 ln 20 = 1.198 s
    e = run(monitor(duration=1.0), S)
    print(f"converged at {e.time:.3f} s: {e.reason}")
    assert e.verdict is Verdict.CONVERGED
    assert 1.198 + 0.2 - DT <= e.time <= 1.198 + 0.2 + 2 * DT
    assert "0.100 J" in e.reason


def test_no_decision_while_the_reference_moves():
    """A plateau during the motion (t < duration) is tracking, not a local minimum."""
    S = np.full(300, 0.5)
    assert run(monitor(duration=4.0), S) is None


def test_local_minimum_is_a_stall_above_the_threshold():
    t = np.arange(0.0, 5.0, DT)
    S = 0.4 + 1.6 * np.exp(-t / 0.1)  # stalls at 0.4 J > 0.1 J
    e = run(monitor(duration=1.0), S)
    print(f"local minimum at {e.time:.3f} s: {e.reason}")
    assert e.verdict is Verdict.LOCAL_MINIMUM
    assert e.storage == pytest.approx(0.4, abs=1e-3)
    assert abs(e.rate) < 0.05
    assert 1.0 + 0.5 - DT <= e.time <= 1.0 + 0.5 + 2 * DT  # at rest at 1.0 s, stalled for 0.5 s
    assert "stalled above 0.100 J" in e.reason


def test_slow_progress_is_no_stall_but_times_out():
    t = np.arange(0.0, 8.0, DT)
    S = 1.0 - 0.08 * t  # 0.08 W > stall_rate: still converging, never below 0.1 J before the timeout
    e = run(monitor(duration=1.0), S)
    assert e.verdict is Verdict.TIMEOUT
    assert e.time == pytest.approx(1.0 + 3.0, abs=2 * DT)


def test_conflict_lower_level_rises_while_execution_converged():
    t = np.arange(0.0, 5.0, DT)
    S_e = 0.02 * np.ones_like(t)  # converged
    S_p = 0.9 + 0.5 * t  # posture rises at 0.5 W through 1.0 J at 0.2 s
    e = run(monitor(duration=0.0), S_e, S_p)
    print(f"conflict at {e.time:.3f} s: {e.reason}")
    assert e.verdict is Verdict.CONFLICT and e.level == "posture"
    assert e.rate == pytest.approx(0.5, abs=0.01)
    assert 0.2 + 0.5 - DT <= e.time <= 0.2 + 0.5 + 3 * DT
    assert "rises" in e.reason


def test_conflict_needs_the_higher_levels_converged():
    t = np.arange(0.0, 1.5, DT)
    S_e = 1.0 + 0.0 * t  # execution not converged (above 0.1 J): a rising posture is no conflict yet
    e = run(monitor(duration=10.0), S_e, 0.9 + 0.5 * t)
    assert e is None


def test_lower_level_stall_above_threshold_is_a_conflict():
    t = np.arange(0.0, 3.0, DT)
    e = run(monitor(duration=0.0), 0.02 + 0 * t, 3.0 + 0 * t)
    assert e.verdict is Verdict.CONFLICT and "stalls" in e.reason


# ---------------------------------------------------------------------------------- the executive
@pytest.fixture(scope="module")
def window():
    return load_task(REPO_ROOT / "config" / "tasks" / "window.yaml",
                     RobotInfo.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml"))


def storage(window, S_exec, S_sing=0.0):
    return {"task_execution": S_exec, "safety": 0.0, "singularity": S_sing, "posture_and_limits": 5.0}


def drive(ex, t, S_of_t, until):
    """Feed samples from t to until at DT; returns (t, commands of the first sample that gave any)."""
    while t < until:
        t += DT
        out = ex.on_storage(t, S_of_t(t))
        if out:
            return t, out
    return t, []


START = {"wiper": transform(rot_y(np.pi / 2), [0.8, -0.3, 1.2])}


def test_executive_runs_all_phases_to_success(window):
    ex = TaskExecution(window)
    out = ex.start(0.0, START)
    assert [type(c) for c in out].count(SendTrajectories) == 1 and ex.phase == "approach"
    t, phases = 0.0, []
    while ex.finished is None and t < 100.0:
        t_phase_end = ex.monitor.t_start + ex.monitor.duration
        t, out = drive(ex, t, lambda s, t_end=t_phase_end: storage(window, 0.01 if s > t_end else 0.5), t + 60.0)
        phases += [c.phase for c in out if isinstance(c, SendTrajectories)]
    assert phases == ["contact", "execute", "retreat"]
    assert ex.finished == Finish(True, "completed: all phases converged (window)")
    assert ex.progress == 1.0
    kinds = [d.kind for d in ex.decisions]
    assert kinds == ["start", "phase"] + ["converged", "phase"] * 3 + ["converged", "success"]


def test_local_minimum_retries_the_approach_then_aborts(window):
    """window.yaml: local_minimum -> retry_approach once (alternative 1), then abort with the reason."""
    ex = TaskExecution(window)
    ex.start(0.0, START)
    first_duration = ex.plan.duration
    stuck = lambda s: storage(window, 0.6)  # noqa: E731 - stalled above 0.1 J
    t, out = drive(ex, 0.0, stuck, 60.0)
    kinds = [c.kind for c in out if hasattr(c, "kind")]
    assert kinds == ["local_minimum", "retry_approach", "phase"]
    assert ex.counters.alternative == 1 and ex.phase == "approach"
    # detected stall_time (0.8 s) after the reference stopped (the approach's duration)
    assert ex.events[0].time == pytest.approx(first_duration + 0.8, abs=2 * DT)
    retry = next(c for c in out if isinstance(c, SendTrajectories))
    via = np.array([1.29 - 0.35, -0.3, 1.0])
    assert np.linalg.norm(retry.trajectories[0].tool_positions - via, axis=1).min() < 1e-9
    t, out = drive(ex, t, stuck, t + 60.0)
    fin = next(c for c in out if isinstance(c, Finish))
    print(f"abort after {t:.2f} s: {fin.reason}")
    assert not fin.success
    assert fin.reason.startswith("local_minimum: local minimum in phase approach")
    assert "retry_approach tried 1 time(s), max_attempts 1" in fin.reason
    hold = next(c for c in out if isinstance(c, SendTrajectories))
    assert hold.phase == "hold" and len(hold.trajectories[0].times) == 1


def test_local_minimum_detected_within_bounded_time(window):
    """Detection time = reference duration + stall_time (+ rate window start-up), here 0.8 s."""
    ex = TaskExecution(window)
    ex.start(0.0, START)
    duration = ex.plan.duration
    t, _ = drive(ex, 0.0, lambda s: storage(window, 0.6), 60.0)
    print(f"approach {duration:.2f} s, local minimum at {t:.2f} s")
    assert duration + 0.8 - DT <= t <= duration + 0.8 + 2 * DT


def test_conflict_relaxes_the_wiper_stiffness_then_aborts(window):
    ex = TaskExecution(window)
    ex.start(0.0, START)
    t_end = ex.plan.duration
    rising = lambda s: storage(window, 0.01, 0.4 + 0.5 * max(0.0, s - t_end))  # noqa: E731
    t, out = drive(ex, 0.0, rising, 60.0)
    hier = [c for c in out if isinstance(c, SendHierarchy)]
    assert [c.kind for c in out if hasattr(c, "kind")] == ["conflict", "relax"]
    wiper = next(t for lvl in hier[0].hierarchy["levels"] for t in lvl["tasks"] if t["name"] == "wiper")
    assert wiper["stiffness"] == [50.0, 250.0, 500.0, 250.0, 5.0, 5.0]  # x0.5 of Table 7.1 (tool axes)
    assert wiper["parameters"]["tcp_z"] == pytest.approx(0.27)  # still on the wiper's frame
    t, out = drive(ex, t, rising, t + 60.0)
    fin = next(c for c in out if isinstance(c, Finish))
    assert not fin.success and fin.reason.startswith("conflict: conflict in phase approach: level 'singularity'")


def test_cancel_holds_and_reports(window):
    ex = TaskExecution(window)
    ex.start(0.0, START)
    out = ex.cancel("canceled by the client")
    assert out[-1] == Finish(False, "canceled by the client")
    hold = out[0]
    np.testing.assert_allclose(hold.trajectories[0].positions[0], START["wiper"][:3, 3])
    assert ex.cancel() == []  # only once
