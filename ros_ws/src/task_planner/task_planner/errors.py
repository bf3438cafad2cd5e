"""Typed errors of the task planner. ROS-free."""

from __future__ import annotations


class TaskSpecError(ValueError):
    """A task file is invalid; the message names the file, the key path and the problem.

    Attributes:
        file: the task file (or ``"<mapping>"`` for an in-memory specification).
        path: dotted key path inside the file, e.g. ``hierarchy.levels[0].tasks[1].stiffness[2]``.
        problem: what is wrong, with the valid choices where there is a finite set.
    """

    def __init__(self, file: str, path: str, problem: str) -> None:
        super().__init__(f"{file}: {path}: {problem}")
        self.file = file
        self.path = path
        self.problem = problem


class PlanningError(RuntimeError):
    """A trajectory cannot be generated (e.g. no start pose for a Cartesian task)."""
