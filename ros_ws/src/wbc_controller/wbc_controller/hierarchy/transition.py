"""Run-time task (de)activation and level reordering without torque jumps (Sec. 4.4.5).

"In dynamic task hierarchies, tasks are basically deactivated on one priority level and
reactivated on another level" (Sec. 4.4.5). Both use the cubic (4.68) with time as the
transition variable theta = t, so theta_dot = 1 and (4.69) gives the duration from a
maximum torque rate: T = 1.5 |tau| / tau_dot_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .activation import CUBIC_PEAK_SLOPE
from .errors import HierarchyError
from .hierarchy import HierarchyLevel


def duration_from_torque_rate(torque_rate_max: float, torque_max: float) -> float:
    """Transition time [s] so that |d tau / dt| <= torque_rate_max [Nm/s] for |tau| <= torque_max [Nm].

    (4.69) with theta = t: N'_max = tau_dot_max / tau_max, interval 1.5 / N'_max (Table 4.4).
    """
    if torque_rate_max <= 0.0 or torque_max < 0.0:
        raise HierarchyError("torque_rate_max must be > 0 and torque_max >= 0")
    return CUBIC_PEAK_SLOPE * torque_max / torque_rate_max


@dataclass(frozen=True)
class TimedTransition:
    """A value moving from ``start_value`` to ``end_value`` along the cubic (4.68) in time.

    ``start_time`` [s], ``duration`` [s] (0 = step, only for tests of the classical switch).
    """

    start_time: float
    duration: float
    start_value: float = 0.0
    end_value: float = 1.0

    def __post_init__(self) -> None:
        if self.duration < 0.0 or not np.isfinite(self.duration):
            raise HierarchyError(f"duration must be finite and >= 0 [s], got {self.duration}")

    def value(self, t: float) -> float:
        if self.duration == 0.0:
            s = 1.0 if t >= self.start_time else 0.0
        else:
            s = min(max((t - self.start_time) / self.duration, 0.0), 1.0)
            s = s * s * (3.0 - 2.0 * s)
        return self.start_value + (self.end_value - self.start_value) * s

    def rate(self, t: float) -> float:
        """d value / dt [1/s]."""
        if self.duration == 0.0:
            return 0.0
        s = (t - self.start_time) / self.duration
        if s <= 0.0 or s >= 1.0:
            return 0.0
        return (self.end_value - self.start_value) * 6.0 * s * (1.0 - s) / self.duration

    def done(self, t: float) -> bool:
        return t >= self.start_time + self.duration


def faded_level(level: HierarchyLevel, weight: float) -> HierarchyLevel:
    """The level with its torque scaled by ``weight`` and all its rows activated by ``weight``.

    weight = 0 removes the task from the stack (no torque, no null-space claim),
    weight = 1 is the unchanged task; in between both change continuously.
    """
    w = float(np.clip(weight, 0.0, 1.0))
    base = np.ones(level.dim) if level.activation is None else level.activation
    return HierarchyLevel(level.J, w * level.tau, level.K, w * base, level.name)


class ActivationScheduler:
    """Per-task activation weights that ramp in time instead of switching.

    ``torque_rate_max`` [Nm/s] and ``torque_max`` [Nm] (worst-case task torque) fix the
    ramp duration by :func:`duration_from_torque_rate`.
    """

    def __init__(self, torque_rate_max: float, torque_max: float) -> None:
        self.duration = duration_from_torque_rate(torque_rate_max, torque_max)
        self._ramps: dict[str, TimedTransition] = {}

    def set_active(self, name: str, active: bool, t: float) -> None:
        """Start a ramp of task ``name`` towards 1 (active) or 0 (inactive) at time ``t`` [s]."""
        current = self.weight(name, t)
        target = 1.0 if active else 0.0
        if current == target and name in self._ramps:
            return
        # a partial ramp is continued from its current value with a proportional duration
        self._ramps[name] = TimedTransition(t, self.duration * abs(target - current), current, target)

    def weight(self, name: str, t: float, default: float = 1.0) -> float:
        ramp = self._ramps.get(name)
        return default if ramp is None else ramp.value(t)

    def apply(self, levels: list[HierarchyLevel], t: float) -> list[HierarchyLevel]:
        """Levels with their scheduled weights (unscheduled names keep weight 1)."""
        return [lv if lv.name not in self._ramps else faded_level(lv, self.weight(lv.name, t)) for lv in levels]


class ReorderBlend:
    """Change of the priority order at run time: tau = (1 - s) tau_old + s tau_new.

    s(t) follows the cubic (4.68) from ``start_time`` over ``duration`` [s], so the command
    is C^1 in time and |d tau/dt| <= 1.5 / duration * |tau_new - tau_old| plus the rates
    of the two hierarchies themselves. Both orders are evaluated during the blend only.
    """

    def __init__(
        self,
        old_order: list[str],
        new_order: list[str],
        start_time: float,
        duration: float,
    ) -> None:
        if sorted(old_order) != sorted(new_order):
            raise HierarchyError(f"reorder must permute the same level names, got {old_order} -> {new_order}")
        self.old_order = list(old_order)
        self.new_order = list(new_order)
        self.ramp = TimedTransition(start_time, duration)

    @staticmethod
    def _ordered(levels: list[HierarchyLevel], order: list[str]) -> list[HierarchyLevel]:
        by_name = {lv.name: lv for lv in levels}
        missing = [n for n in order if n not in by_name]
        if missing:
            raise HierarchyError(f"levels {missing} not found; have {sorted(by_name)}")
        return [by_name[n] for n in order]

    def evaluate(self, hierarchy, levels: list[HierarchyLevel], t: float, M=None, K=None) -> np.ndarray:
        """Blended total torque [Nm] at time ``t`` [s] for the named ``levels``."""
        s = self.ramp.value(t)
        if s >= 1.0:
            return np.array(hierarchy.evaluate(self._ordered(levels, self.new_order), M, K).tau)
        old = hierarchy.evaluate(self._ordered(levels, self.old_order), M, K).tau
        if s <= 0.0:
            return np.array(old)
        new = hierarchy.evaluate(self._ordered(levels, self.new_order), M, K).tau
        return (1.0 - s) * old + s * new
