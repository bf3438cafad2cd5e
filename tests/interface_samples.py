"""Sample values for every wbc_msgs interface, shared by the round-trip test and its echo node.

Every field of every sample differs from its default value (`assert_no_default_fields` checks
that recursively), so a round trip that loses or corrupts any field is detected. Strings carry
non-ASCII text, limits carry +-inf.
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Point, Pose, Quaternion, Twist, Vector3
from std_msgs.msg import Header
from wbc_msgs.action import ExecuteTask
from wbc_msgs.msg import (
    CartesianTrajectory,
    CartesianTrajectoryPoint,
    HierarchySpec,
    HierarchyState,
    LevelSpec,
    LevelStorage,
    StorageFunctions,
    TaskSpec,
    TaskState,
)
from wbc_msgs.srv import SetHierarchy

INF = math.inf


def header(sec: int = 12, frame: str = "world") -> Header:
    return Header(stamp=Time(sec=sec, nanosec=345_000_000), frame_id=frame)


def level_storage(i: int = 1) -> LevelStorage:
    return LevelStorage(
        name=f"level_{i}_ä",
        storage=1.5 * i,
        storage_rate=-0.25 * i,
        kinetic=0.5 * i,
        potential=1.0 * i,
    )


def storage_functions() -> StorageFunctions:
    return StorageFunctions(
        header=header(),
        hierarchy="justin_default",
        levels=[level_storage(1), level_storage(2), level_storage(3)],
        mobile_base=LevelStorage(
            name="mobile_base", storage=0.75, storage_rate=-0.1, kinetic=0.7, potential=0.05
        ),
        total=9.75,
    )


def task_state(i: int = 0) -> TaskState:
    return TaskState(
        name=f"right_tcp_impedance_{i}",
        type="cartesian_impedance",
        level=i + 1,
        activation=0.625,
        error_norm=0.0125 * (i + 1),
        potential=0.33,
        projected_torque_ratio=0.875,
    )


def hierarchy_state() -> HierarchyState:
    return HierarchyState(
        header=header(13),
        name="justin_default",
        projector_type="augmented_dynamic",
        cycle_time=0.000412,
        transition_progress=0.5,
        tasks=[task_state(0), task_state(1)],
    )


def task_spec(i: int = 0) -> TaskSpec:
    return TaskSpec(
        name=f"wiper_{i}",
        type="cartesian_impedance",
        frame="right_tcp",
        reference_frame="window",
        stiffness=[1000.0, 1000.0, 500.0, 100.0, 100.0, 50.0],
        damping_ratio=[0.7] * 6,
        force_min=[-INF, -INF, -INF, -INF, -INF, -INF],
        force_max=[10.0, INF, INF, INF, INF, INF],
        joints=["torso_1", "right_arm_1"],
        parameters=[KeyValue(key="tool", value="wiper"), KeyValue(key="d0", value="0.15")],
    )


def hierarchy_spec() -> HierarchySpec:
    return HierarchySpec(
        name="window_wiping",
        projector_type="multi_level_compliance",
        levels=[
            LevelSpec(name="safety", tasks=[task_spec(0)]),
            LevelSpec(name="task_execution", tasks=[task_spec(1), task_spec(2)]),
        ],
    )


def trajectory_point(k: int) -> CartesianTrajectoryPoint:
    return CartesianTrajectoryPoint(
        time_from_start=Duration(sec=k, nanosec=500_000_000),
        pose=Pose(
            position=Point(x=0.6 + 0.1 * k, y=-0.2, z=1.1),
            orientation=Quaternion(x=0.5, y=-0.5, z=0.5, w=0.5),
        ),
        twist=Twist(linear=Vector3(x=0.1, y=-0.05, z=0.02), angular=Vector3(x=0.01, y=0.2, z=-0.3)),
    )


def cartesian_trajectory() -> CartesianTrajectory:
    return CartesianTrajectory(
        header=header(14, "window"),
        task="wiper_1",
        points=[trajectory_point(1), trajectory_point(2), trajectory_point(3)],
    )


# One sample per message type, keyed by the type's name.
MESSAGES = {
    "LevelStorage": level_storage,
    "StorageFunctions": storage_functions,
    "TaskState": task_state,
    "HierarchyState": hierarchy_state,
    "TaskSpec": task_spec,
    "LevelSpec": lambda: hierarchy_spec().levels[1],
    "HierarchySpec": hierarchy_spec,
    "CartesianTrajectoryPoint": lambda: trajectory_point(7),
    "CartesianTrajectory": cartesian_trajectory,
}


def set_hierarchy_request() -> SetHierarchy.Request:
    return SetHierarchy.Request(hierarchy=hierarchy_spec(), transition_time=0.75)


def set_hierarchy_response() -> SetHierarchy.Response:
    return SetHierarchy.Response(accepted=True, reason="accepted 2 levels, 3 tasks — ok")


def execute_task_goal() -> ExecuteTask.Goal:
    return ExecuteTask.Goal(task_name="window", task_file="config/tasks/window.yaml")


def execute_task_feedback() -> ExecuteTask.Feedback:
    return ExecuteTask.Feedback(phase="execute", progress=0.4, storage_functions=storage_functions())


def execute_task_result() -> ExecuteTask.Result:
    return ExecuteTask.Result(success=True, reason="completed: all strokes done", duration=42.5)


def assert_no_default_fields(msg: object, path: str = "") -> None:
    """Fail if any (nested) field of `msg` still has its default value or a sequence is empty."""
    default = type(msg)()
    for field in msg.get_fields_and_field_types():  # type: ignore[attr-defined]
        value = getattr(msg, field)
        where = f"{path}.{field}" if path else field
        if hasattr(value, "get_fields_and_field_types"):
            assert_no_default_fields(value, where)
        elif isinstance(value, (list, tuple)) and value and hasattr(value[0], "get_fields_and_field_types"):
            for k, item in enumerate(value):
                assert_no_default_fields(item, f"{where}[{k}]")
        else:
            if hasattr(value, "__len__"):
                assert len(value) > 0, f"{where} is empty"
            assert value != getattr(default, field), f"{where} has its default value {value!r}"
