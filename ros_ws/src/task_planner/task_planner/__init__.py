"""task_planner: the Chapter 7 task parameterizations (Table 7.1) from YAML, stroke trajectories,
storage-function supervision (Sec. 7.2) and the ExecuteTask node (``planner_node``, the only module
that imports rclpy)."""

from .errors import PlanningError, TaskSpecError
from .executive import Decision, Finish, SendHierarchy, SendTrajectories, TaskExecution
from .supervisor import Event, StorageMonitor, Verdict
from .task_spec import (
    ConflictLevel,
    Motion,
    Reaction,
    RobotInfo,
    Supervision,
    Surface,
    TaskDefinition,
    Tool,
    load_task,
    relaxed_hierarchy,
    task_from_mapping,
)
from .trajectory import FrameTrajectory, PhasePlan, StrokePlanner, frame_trajectory, hold, min_jerk, plan_phase

__all__ = [
    "ConflictLevel", "Decision", "Event", "Finish", "FrameTrajectory", "Motion", "PhasePlan", "PlanningError",
    "Reaction", "RobotInfo", "SendHierarchy", "SendTrajectories", "StorageMonitor", "StrokePlanner", "Supervision",
    "Surface", "TaskDefinition", "TaskExecution", "TaskSpecError", "Tool", "Verdict", "frame_trajectory", "hold",
    "load_task", "min_jerk", "plan_phase", "relaxed_hierarchy", "task_from_mapping",
]
