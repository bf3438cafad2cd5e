"""Execution of one task: phases, supervision events and the configured reactions. ROS-free.

The node feeds :meth:`TaskExecution.start` the controlled-frame poses once the task's hierarchy runs,
then every storage-function sample to :meth:`TaskExecution.on_storage`; both return the commands the
node carries out (send trajectories, send a hierarchy, finish) and the decisions it logs and
publishes. Reactions (Sec. 7.2: "stop task, adapt symbolic plan, replan trajectory"):

- ``retry_approach``: back to the approach phase with the next approach alternative (a re-planned
  approach), from the current pose;
- ``relax``: resend the hierarchy with the named task's stiffness scaled by ``factor`` and watch the
  same phase again (its trajectory keeps running in the controller);
- ``abort``: hold the current poses and end with the reason.
Each reaction is tried at most ``max_attempts`` times per event kind; then the task aborts.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .supervisor import Event, StorageMonitor, Verdict
from .task_spec import PHASES, TaskDefinition, relaxed_hierarchy
from .trajectory import FrameTrajectory, PhasePlan, hold, plan_phase


@dataclass(frozen=True)
class SendTrajectories:
    phase: str
    trajectories: tuple[FrameTrajectory, ...]


@dataclass(frozen=True)
class SendHierarchy:
    hierarchy: Mapping  # wbc_controller hierarchy schema
    transition_time: float


@dataclass(frozen=True)
class Decision:
    """Something to log and publish: kind (``start``, ``phase``, ``converged``, ``local_minimum``,
    ``conflict``, ``timeout``, ``retry_approach``, ``relax``, ``abort``, ``success``) and text."""

    kind: str
    text: str
    time: float


@dataclass(frozen=True)
class Finish:
    success: bool
    reason: str


@dataclass
class _Counters:
    attempts: dict[str, int] = field(default_factory=dict)
    alternative: int = 0


class TaskExecution:
    """State machine over the phases of :data:`PHASES` for one :class:`TaskDefinition`."""

    def __init__(self, task: TaskDefinition) -> None:
        self.task = task
        self.monitor = StorageMonitor(task.supervision, [lvl.name for lvl in task.hierarchy.levels])
        self.phase_index = 0
        self.plan: PhasePlan | None = None
        self.counters = _Counters()
        self.finished: Finish | None = None
        self.decisions: list[Decision] = []
        self.events: list[Event] = []
        self.poses: dict[str, np.ndarray] = {}
        self.t = 0.0
        self._hierarchy = dict(task.hierarchy_mapping)

    # ------------------------------------------------------------------ helpers
    @property
    def phase(self) -> str:
        return PHASES[self.phase_index]

    @property
    def progress(self) -> float:
        """Phases done plus the fraction of the current phase's reference time, over 4, in [0, 1]."""
        if self.finished is not None and self.finished.success:
            return 1.0
        frac = 0.0
        if self.plan is not None and self.plan.duration > 0.0:
            frac = min(1.0, max(0.0, (self.t - self.monitor.t_start) / self.plan.duration))
        return (self.phase_index + frac) / len(PHASES)

    def _decide(self, kind: str, text: str, out: list) -> None:
        d = Decision(kind, text, self.t)
        self.decisions.append(d)
        out.append(d)

    def _begin_phase(self, index: int, t: float, out: list) -> None:
        self.phase_index = index
        self.plan = plan_phase(self.task, self.phase, self.poses, self.counters.alternative)
        self.monitor.start_phase(self.phase, t, self.plan.duration)
        moves = ", ".join(f"{n} {np.round(tr.tool_positions[0], 3).tolist()} -> {np.round(tr.tool_positions[-1], 3).tolist()}"
                          for n, tr in self.plan.trajectories.items())
        self._decide("phase", f"phase {self.phase}: {self.plan.duration:.2f} s, approach alternative "
                     f"{self.counters.alternative}; tool frames {moves}", out)
        out.append(SendTrajectories(self.phase, tuple(self.plan.trajectories.values())))

    def _finish(self, success: bool, reason: str, out: list) -> None:
        self.finished = Finish(success, reason)
        if not success:  # stop where we are
            out.append(SendTrajectories("hold", tuple(hold(n, T) for n, T in self.poses.items())))
        self._decide("success" if success else "abort", reason, out)
        out.append(self.finished)

    # ------------------------------------------------------------------ inputs
    def start(self, t: float, poses: Mapping[str, np.ndarray]) -> list:
        """Begin with the approach; ``poses``: controlled-frame T_world_frame (4, 4) per Cartesian task."""
        self.t = float(t)
        self.update_poses(poses)
        out: list = []
        self._decide("start", f"task {self.task.name!r} from {self.task.source}", out)
        self._begin_phase(0, t, out)
        return out

    def update_poses(self, poses: Mapping[str, np.ndarray]) -> None:
        for name, T in poses.items():
            self.poses[name] = np.array(T, dtype=float)

    def cancel(self, reason: str = "canceled") -> list:
        out: list = []
        if self.finished is None:
            self._finish(False, reason, out)
        return out

    def on_storage(self, t: float, storage: Mapping[str, float]) -> list:
        """One storage-function sample (controller time [s], level -> S [J]); returns commands."""
        self.t = float(t)
        if self.finished is not None or self.plan is None:
            return []
        event = self.monitor.update(t, storage)
        if event is None:
            return []
        self.events.append(event)
        out: list = []
        self._decide(event.verdict.value, event.reason, out)
        if event.verdict is Verdict.CONVERGED:
            if self.phase_index + 1 < len(PHASES):
                self._begin_phase(self.phase_index + 1, t, out)
            else:
                self._finish(True, f"completed: all phases converged ({self.task.name})", out)
            return out
        self._react(event, out)
        return out

    def _react(self, event: Event, out: list) -> None:
        kind = event.verdict.value
        reaction = self.task.reactions[kind]
        used = self.counters.attempts.get(kind, 0)
        if reaction.action == "abort" or used >= reaction.max_attempts:
            why = "configured reaction: abort" if reaction.action == "abort" else (
                f"{reaction.action} tried {used} time(s), max_attempts {reaction.max_attempts}")
            self._finish(False, f"{kind}: {event.reason}; {why}", out)
            return
        self.counters.attempts[kind] = used + 1
        if reaction.action == "retry_approach":
            self.counters.alternative += 1
            self._decide("retry_approach", f"re-planned approach (alternative {self.counters.alternative}) "
                         f"after {kind} in phase {event.phase}, attempt {used + 1}/{reaction.max_attempts}", out)
            self._begin_phase(0, event.time, out)
        else:  # relax
            self._hierarchy = relaxed_hierarchy(self._hierarchy, reaction.task, reaction.factor)
            self._decide("relax", f"relaxed {reaction.parameter} of {reaction.task!r} by x{reaction.factor} after "
                         f"{kind} in phase {event.phase}, attempt {used + 1}/{reaction.max_attempts}", out)
            out.append(SendHierarchy(dict(self._hierarchy), self.task.transition_time))
            remaining = max(0.0, self.monitor.t_start + self.monitor.duration - event.time)
            self.monitor.start_phase(self.phase, event.time, remaining + self.task.transition_time)


__all__ = ["Decision", "Finish", "SendHierarchy", "SendTrajectories", "TaskExecution"]
