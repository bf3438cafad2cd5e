"""Summary numbers of a recorded run, in the thesis' terms. ROS-free.

- storage functions (5.21, 5.64): initial and final value, convergence time (the time after which
  S_i stays below ``fraction`` of its initial value), and whether S_i is non-increasing once every
  higher level has converged (the conditional stability of Sec. 5.2.4);
- task errors of Cartesian tasks; contact-force peaks against an optional limit;
- activations of unilateral tasks (Sec. 4.4): number and length of active intervals;
- base speed, yaw rate and steering-rate peaks (Sec. 3.2);
- loop rate and state-to-command latency; diagnostics errors.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .series import RunSeries

FORCE_AXES = {"norm": None, "x": 0, "y": 1, "z": 2}  # --force-axis -> column of the (n, 6) wrench samples


@dataclass(frozen=True)
class StorageSummary:
    level: str
    initial: float  # [J]
    final: float  # [J]
    converged_at: float | None  # [s]; None: never below fraction * initial to the end
    monotonic_after: float | None  # [s] when the higher levels had converged (None: they never did)
    max_increase: float | None  # largest rise of S after monotonic_after [J]
    monotonic: bool | None  # max_increase <= tolerance (None: not decidable, higher levels never converged)


@dataclass(frozen=True)
class ActivationSummary:
    task: str
    count: int  # number of intervals with activation > threshold
    lengths: tuple[float, ...]  # [s]
    max_ratio: float  # largest projected-torque ratio seen


@dataclass(frozen=True)
class RunSummary:
    duration: float  # [s]
    storage: tuple[StorageSummary, ...] = ()
    task_errors: dict[str, dict[str, float]] = field(default_factory=dict)
    contact_force_peak: dict[str, float] = field(default_factory=dict)  # topic -> peak |F| (or |F_axis|) [N]
    contact_force_limit_ok: dict[str, bool] = field(default_factory=dict)
    contact_force_axis: str = "norm"  # what the peaks are of: the force's norm or one component (x, y, z)
    contact_force_limit: float | None = None  # [N] the peaks were checked against
    activations: tuple[ActivationSummary, ...] = ()
    base_speed_peak: float | None = None  # [m/s]
    base_yaw_rate_peak: float | None = None  # [rad/s]
    steering_rate_peak: float | None = None  # [rad/s]
    loop_rate: float | None = None  # states per second of run time [Hz]
    latency_ms: dict[str, float] = field(default_factory=dict)  # p50, p99, max of command - state log time
    first_command_wait_ms: float | None = None  # the first answered state's wait: start-up, not in latency_ms
    cycle_time_ms: dict[str, float] = field(default_factory=dict)
    diagnostics: dict[str, object] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return asdict(self)


def convergence_time(t: np.ndarray, s: np.ndarray, fraction: float) -> float | None:
    """First time after which s stays at or below ``fraction * s[0]`` until the end (None if never)."""
    if len(s) == 0:
        return None
    above = np.flatnonzero(s > fraction * s[0])
    if len(above) == 0:
        return float(t[0])
    last = above[-1]
    return None if last == len(s) - 1 else float(t[last + 1])


def intervals(t: np.ndarray, active: np.ndarray) -> list[tuple[float, float]]:
    """(start, end) times of the runs where ``active`` is true."""
    out = []
    edges = np.diff(np.concatenate(([0], active.astype(np.int8), [0])))
    for i0, i1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        out.append((float(t[i0]), float(t[min(i1, len(t) - 1)])))
    return out


def summarize(
    run: RunSeries,
    *,
    fraction: float = 0.01,
    tolerance: float = 1e-6,
    activation_threshold: float = 1e-6,
    force_limit: float | None = None,
    force_axis: str = "norm",
) -> RunSummary:
    """Compute the :class:`RunSummary` of a run.

    Args:
        fraction: convergence threshold relative to the initial storage [-].
        tolerance: allowed rise of a storage function once the higher levels converged [J].
        activation_threshold: activation above which a unilateral task counts as active [-].
        force_limit: contact-force limit [N] the peaks are checked against, if given.
        force_axis: ``norm`` (peaks of |F|) or ``x``, ``y``, ``z`` (peaks of |F_x| ... in the frame the
            wrench topic reports in, e.g. a tool frame whose x is the pressing direction).
    """
    ends = [ts[-1] for ts, _ in run.storage.values() if len(ts)]
    ends += [ts[-1] for ts, _ in run.activation.values() if len(ts)]
    if run.base_twist is not None:
        ends.append(run.base_twist[0][-1])
    duration = float(max(ends)) if ends else 0.0

    storage = []
    higher_converged: dict[str, float] = {}  # per hierarchy: when all its levels so far had converged
    for name, (t, s) in run.storage.items():
        conv = convergence_time(t, s, fraction)
        hierarchy = name.rsplit("/", 1)[0] if "/" in name else ""
        since = 0.0 if name == "mobile_base" else higher_converged.get(hierarchy, 0.0)
        if np.isfinite(since):
            after = s[t >= since]
            rise = float(np.max(after - np.minimum.accumulate(after))) if len(after) else 0.0
            storage.append(StorageSummary(name, float(s[0]), float(s[-1]), conv, since, rise, rise <= tolerance))
        else:
            storage.append(StorageSummary(name, float(s[0]), float(s[-1]), conv, None, None, None))
        if name != "mobile_base":
            higher_converged[hierarchy] = max(higher_converged.get(hierarchy, 0.0),
                                              conv if conv is not None else float("inf"))

    task_errors = {}
    for name, (_t, e) in run.task_error.items():
        if run.task_type.get(name) == "cartesian_impedance":
            task_errors[name] = {
                "mean": float(np.mean(e)), "rms": float(np.sqrt(np.mean(e**2))),
                "max": float(np.max(e)), "final": float(e[-1]),
            }

    if force_axis not in FORCE_AXES:
        raise ValueError(f"force_axis must be one of {sorted(FORCE_AXES)}, got {force_axis!r}")
    axis = FORCE_AXES[force_axis]
    peaks = {topic: float(np.max(np.linalg.norm(w[:, :3], axis=1) if axis is None else np.abs(w[:, axis])))
             for topic, (_, w) in run.wrench.items()}
    limit_ok = {topic: peak <= force_limit for topic, peak in peaks.items()} if force_limit is not None else {}

    activations = []
    for name, (t, a) in run.activation.items():
        if np.all(a >= 1.0 - 1e-12):
            continue  # a bilateral task: always fully active
        spans = intervals(t, a > activation_threshold)
        activations.append(ActivationSummary(
            name, len(spans), tuple(round(e - s, 6) for s, e in spans), float(np.max(run.ratio[name][1]))
        ))

    summary = dict(
        duration=duration,
        storage=tuple(storage),
        task_errors=task_errors,
        contact_force_peak=peaks,
        contact_force_limit_ok=limit_ok,
        contact_force_axis=force_axis,
        contact_force_limit=force_limit,
        activations=tuple(activations),
        counts=dict(run.counts),
    )
    if run.base_twist is not None:
        tw = run.base_twist[1]
        summary["base_speed_peak"] = float(np.max(np.hypot(tw[:, 0], tw[:, 1])))
        summary["base_yaw_rate_peak"] = float(np.max(np.abs(tw[:, 2])))
    if run.steering_rate is not None:
        summary["steering_rate_peak"] = float(np.nanmax(np.abs(run.steering_rate[1])))
    if run.state_stamps_log is not None:
        stamps, logs = run.state_stamps_log
        span = logs[-1] - logs[0]
        summary["loop_rate"] = float((len(logs) - 1) / span) if span > 0 else None
        if run.command_stamps_log is not None:
            summary.update(_latency(stamps, logs, *run.command_stamps_log))
    if run.cycle_time is not None:
        c = run.cycle_time[1] * 1e3
        summary["cycle_time_ms"] = {"p50": float(np.percentile(c, 50)), "p99": float(np.percentile(c, 99))}
    errors = [(name, msg) for _t, level, name, msg in run.diagnostics if level >= 2]
    summary["diagnostics"] = {
        "messages": len(run.diagnostics),
        "warnings": sum(1 for d in run.diagnostics if d[1] == 1),
        "errors": len(errors),
        "error_messages": sorted({f"{name}: {msg}" for name, msg in errors}),
    }
    return RunSummary(**summary)


def _latency(state_stamps, state_logs, command_stamps, command_logs) -> dict:
    """State-to-command latency: a command's log time minus the first log time of the state it answers
    (its header stamp), so that a state the simulator repeats because no answer came counts from its
    first sending.  The first answered state is the exception: the simulator repeats it while the
    controller starts, so its wait is the start-up time, not a cycle's latency; it is reported apart
    (``first_command_wait_ms``) and left out of the percentiles."""
    first_log = {}
    for s, lg in zip(state_stamps.tolist(), state_logs.tolist()):
        first_log.setdefault(round(s, 9), lg)
    lat = [lg - first_log[round(s, 9)] for s, lg in zip(command_stamps.tolist(), command_logs.tolist())
           if round(s, 9) in first_log]
    if not lat:
        return {}
    out = {"first_command_wait_ms": lat[0] * 1e3}
    if len(lat) > 1:
        lat_ms = np.array(lat[1:]) * 1e3
        out["latency_ms"] = {"p50": float(np.percentile(lat_ms, 50)), "p99": float(np.percentile(lat_ms, 99)),
                             "max": float(np.max(lat_ms))}
    return out


def format_summary(s: RunSummary) -> str:
    """The summary as a plain-text table."""
    lines = [f"run duration: {s.duration:.3f} s"]
    if s.storage:
        lines.append(f"\n{'storage function':<44} {'initial [J]':>12} {'final [J]':>12} {'converged at [s]':>17} "
                     f"{'non-increasing after [s]':>25}")
        for st in s.storage:
            conv = f"{st.converged_at:.3f}" if st.converged_at is not None else "not converged"
            if st.monotonic is None:
                mono = f"{'n/a (a higher level never converged)':>25}"
            else:
                verdict = "yes" if st.monotonic else f"NO (+{st.max_increase:.2e} J)"
                mono = f"{st.monotonic_after:>10.3f}: {verdict}"
            # S_m (5.21) holds the admittance's kinetic energy and every level's potential: the whole system
            label = "mobile_base: S_m (5.21), whole system" if st.level == "mobile_base" else st.level
            lines.append(f"{label:<44} {st.initial:>12.4g} {st.final:>12.4g} {conv:>17} {mono}")
        if any(st.monotonic is False for st in s.storage):
            lines.append("(non-increasing is what Sec. 5.2.4 guarantees for fixed references, no external force: a moving "
                         "reference, a new goal, a switch or a held load adds energy, so NO in such a run is no instability)")
    for name, e in s.task_errors.items():
        lines.append(f"task error {name}: mean {e['mean']:.4g}, rms {e['rms']:.4g}, max {e['max']:.4g}, "
                     f"final {e['final']:.4g}")
    for topic, peak in s.contact_force_peak.items():
        ok = s.contact_force_limit_ok.get(topic)
        along = "" if s.contact_force_axis == "norm" else f" along {s.contact_force_axis}"
        lines.append(f"contact force peak {topic}: {peak:.3f} N{along}"
                     + ("" if ok is None else f" (limit {s.contact_force_limit:g} N: {'ok' if ok else 'EXCEEDED'})"))
    for a in s.activations:
        lengths = ", ".join(f"{x:.3f}" for x in a.lengths) or "-"
        lines.append(f"activations {a.task}: {a.count} (lengths [s]: {lengths}); max torque ratio {a.max_ratio:.3f}")
    if s.base_speed_peak is not None:
        lines.append(f"base speed peak {s.base_speed_peak:.3f} m/s, yaw rate peak {s.base_yaw_rate_peak:.3f} rad/s")
    if s.steering_rate_peak is not None:
        lines.append(f"steering rate peak {s.steering_rate_peak:.3f} rad/s")
    if s.loop_rate is not None:
        lines.append(f"state rate {s.loop_rate:.1f} Hz (wall)")
    if s.latency_ms:
        lines.append("state-to-command latency: " + ", ".join(f"{k} {v:.3f} ms" for k, v in s.latency_ms.items()))
    if s.first_command_wait_ms is not None:
        lines.append(f"first command {s.first_command_wait_ms:.3f} ms after its state (start-up, not in the latency)")
    if s.cycle_time_ms:
        # /hierarchy_state carries the cycles that publish, state to command (their reports come after it)
        lines.append("controller cycle (publishing cycles): " + ", ".join(f"{k} {v:.3f} ms" for k, v in s.cycle_time_ms.items()))
    d = s.diagnostics
    lines.append(f"diagnostics: {d.get('messages', 0)} statuses, {d.get('warnings', 0)} warnings, {d.get('errors', 0)} errors")
    lines.extend(f"  ERROR {m}" for m in d.get("error_messages", []))
    return "\n".join(lines)
