"""Storage-function supervision of one execution phase (Sec. 7.2). ROS-free.

Input: the per-level storage functions S_i [J] of the controller (5.64), highest priority first,
with their controller time stamps. The rates are the least-squares slopes of S_i over the last
``rate_window`` seconds (the controller's per-cycle finite difference is too noisy to threshold).
With S_e the storage of the execution level (the level of the Cartesian task), th the phase's
threshold, and the phase's reference at rest after ``duration``:

- CONVERGED: after the reference has stopped, S_e < th for ``converged_hold`` and no conflict is
  pending -> the phase is complete;
- LOCAL_MINIMUM: after the reference has stopped, S_e >= th while |dS_e/dt| < ``stall_rate`` for
  ``stall_time``: the execution task is stuck in an undesired equilibrium;
- CONFLICT: a monitored lower level L (below the execution level) has S_L > th_L and either rises
  (dS_L/dt > rise_rate) or stalls (|dS_L/dt| < stall_rate) for ``stall_time`` while every higher
  level has converged (the execution level: S_e < th; the others: |dS/dt| < stall_rate);
- TIMEOUT: the reference has been at rest for ``settle_timeout`` without any of the above.
"""

from __future__ import annotations

import enum
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .task_spec import Supervision


class Verdict(enum.Enum):
    RUNNING = "running"
    CONVERGED = "converged"
    LOCAL_MINIMUM = "local_minimum"
    CONFLICT = "conflict"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class Event:
    """A supervision decision: what, when [s, controller time], which level, and why."""

    verdict: Verdict
    phase: str
    time: float
    level: str
    storage: float  # [J]
    rate: float  # [W]
    reason: str


class StorageMonitor:
    """Watches the storage functions of one phase; :meth:`update` returns an Event once decided."""

    def __init__(self, config: Supervision, levels: Sequence[str]) -> None:
        if config.execution_level not in levels:
            raise ValueError(f"execution level {config.execution_level!r} not in {list(levels)}")
        self.config = config
        self.levels = tuple(levels)
        self.exec_index = self.levels.index(config.execution_level)
        self._samples: deque[tuple[float, np.ndarray]] = deque()
        self.phase, self.t_start, self.duration = "", 0.0, 0.0
        self._since: dict[str, float | None] = {}
        self.last_rates: dict[str, float] = {}
        self.last_storage: dict[str, float] = {}

    def start_phase(self, phase: str, t_start: float, duration: float) -> None:
        """Begin watching ``phase`` whose reference moves during [t_start, t_start + duration] [s]."""
        self.phase, self.t_start, self.duration = phase, float(t_start), float(duration)
        self._since = {"converged": None, "stall": None}
        self._since.update({f"conflict:{lvl}": None for lvl in self.config.conflict_levels})

    def _rates(self) -> np.ndarray | None:
        if len(self._samples) < 3:
            return None
        t = np.array([s[0] for s in self._samples])
        if t[-1] - t[0] < 0.5 * self.config.rate_window:
            return None
        S = np.array([s[1] for s in self._samples])  # (n, levels)
        tc = t - t.mean()
        return (tc @ (S - S.mean(axis=0))) / float(tc @ tc)

    def _held(self, key: str, active: bool, t: float, needed: float) -> bool:
        if not active:
            self._since[key] = None
            return False
        if self._since[key] is None:
            self._since[key] = t
        return t - self._since[key] >= needed

    def update(self, t: float, storage: Mapping[str, float]) -> Event | None:
        """Feed one sample (controller time [s], level name -> S [J]); an Event when decided."""
        S = np.array([float(storage[name]) for name in self.levels])
        self._samples.append((float(t), S))
        while self._samples and self._samples[0][0] < t - self.config.rate_window:
            self._samples.popleft()
        rates = self._rates()
        self.last_storage = dict(zip(self.levels, S.tolist()))
        if rates is None:
            return None
        self.last_rates = dict(zip(self.levels, rates.tolist()))
        c = self.config
        th = c.thresholds[self.phase]
        e = self.exec_index
        S_e, r_e = float(S[e]), float(rates[e])
        exec_converged = S_e < th
        at_rest = t >= self.t_start + self.duration
        higher_settled = all(abs(rates[i]) < c.stall_rate for i in range(e))

        conflict_pending = False
        for lvl, cl in c.conflict_levels.items():
            i = self.levels.index(lvl)
            others = all(abs(rates[k]) < c.stall_rate for k in range(e + 1, i))
            r_l = float(rates[i])
            bad = S[i] > cl.threshold and (r_l > cl.rise_rate or abs(r_l) < c.stall_rate)
            active = bool(bad and exec_converged and higher_settled and others)
            conflict_pending |= active
            if self._held(f"conflict:{lvl}", active, t, c.stall_time):
                trend = "rises" if r_l > cl.rise_rate else "stalls"
                return Event(Verdict.CONFLICT, self.phase, t, lvl, float(S[i]), r_l,
                             f"conflict in phase {self.phase}: level {lvl!r} storage {S[i]:.3f} J {trend} "
                             f"(rate {r_l:+.3f} W) above {cl.threshold:.3f} J for {c.stall_time:.2f} s while the "
                             f"higher levels converged ({c.execution_level!r} {S_e:.3f} J < {th:.3f} J)")
        if self._held("converged", at_rest and exec_converged and not conflict_pending, t, c.converged_hold):
            return Event(Verdict.CONVERGED, self.phase, t, c.execution_level, S_e, r_e,
                         f"phase {self.phase} completed: {c.execution_level!r} storage {S_e:.3f} J < "
                         f"{th:.3f} J for {c.converged_hold:.2f} s")
        stalled = at_rest and not exec_converged and abs(r_e) < c.stall_rate
        if self._held("stall", stalled, t, c.stall_time):
            return Event(Verdict.LOCAL_MINIMUM, self.phase, t, c.execution_level, S_e, r_e,
                         f"local minimum in phase {self.phase}: {c.execution_level!r} storage {S_e:.3f} J stalled "
                         f"above {th:.3f} J (rate {r_e:+.4f} W, |rate| < {c.stall_rate} W for {c.stall_time:.2f} s)")
        if at_rest and t - (self.t_start + self.duration) > c.settle_timeout:
            return Event(Verdict.TIMEOUT, self.phase, t, c.execution_level, S_e, r_e,
                         f"timeout in phase {self.phase}: {c.execution_level!r} storage {S_e:.3f} J not below "
                         f"{th:.3f} J {c.settle_timeout:.1f} s after the reference stopped")
        return None
