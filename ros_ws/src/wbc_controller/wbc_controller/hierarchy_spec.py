"""Task-hierarchy specifications (what the planner sends, or a YAML file) and their validation.

A specification mirrors ``wbc_msgs/HierarchySpec``: a name, a projector type and ordered levels
(highest priority first), each a list of tasks (type, name, frame, per-axis stiffness, damping
ratio, one-sided or infinite force/torque limits, joints, type-specific parameters). Every check
happens here, once, before a hierarchy is built; errors name the offending key path and the valid
choices. ROS-free.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .hierarchy import PROJECTOR_TYPES


class HierarchySpecError(ValueError):
    """A hierarchy specification is invalid; the message names the key path and the problem."""

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = path
        self.problem = problem


# type -> (allowed parameter keys with defaults, needs frame, stiffness sizes allowed, limit size)
TASK_TYPES: dict[str, dict] = {
    # tcp_*: a held tool's frame in ``frame`` (position [m], unit quaternion); stiffness and limits
    # are then along the tool axes, about the tool's origin (Table 7.1). payload_*: the held tool's mass
    # [kg] and centre of mass in ``frame`` [m], added to the robot's dynamics (gravity compensation).
    # feedforward: 1 adds the tracking feed-forward of a moving target (Sec. 2.2.1), 0 does not
    "cartesian_impedance": {"params": {"tcp_x": 0.0, "tcp_y": 0.0, "tcp_z": 0.0, "tcp_qx": 0.0, "tcp_qy": 0.0,
                                       "tcp_qz": 0.0, "tcp_qw": 1.0, "payload_mass": 0.0, "payload_com_x": 0.0,
                                       "payload_com_y": 0.0, "payload_com_z": 0.0, "feedforward": 0.0},
                            "frame": True, "stiffness": (0, 6), "limits": (0, 6)},
    "joint_impedance": {"params": {}, "frame": False, "stiffness": None, "limits": (0,)},
    "end_stops": {"params": {"margin": 0.1}, "frame": False, "stiffness": (0, 1), "limits": (0,)},
    "manipulability": {"params": {"threshold": 0.05, "gain": 50.0}, "frame": True, "stiffness": (0,), "limits": (0,)},
    "self_collision": {"params": {"d0": 0.15, "f_max": 25.0}, "frame": False, "stiffness": (0,), "limits": (0,)},
    "platform_collision": {"params": {"d0": 0.2, "f_max": 100.0}, "frame": False, "stiffness": (0,), "limits": (0,)},
    "torso_workspace": {
        "params": {"d0": 0.1, "f_max": 50.0, "load_force": 470.0, "load_angle": 1.5707963267948966,
                   "tau2_limit": 140.0, "tau3_limit": 140.0},
        "frame": False, "stiffness": (0,), "limits": (0,),
    },
}


@dataclass(frozen=True)
class TaskSpecData:
    """One task: see ``wbc_msgs/TaskSpec`` for the fields and their units."""

    name: str
    type: str
    frame: str = ""
    reference_frame: str = ""
    stiffness: tuple[float, ...] = ()
    damping_ratio: tuple[float, ...] = ()
    force_min: tuple[float, ...] = ()
    force_max: tuple[float, ...] = ()
    joints: tuple[str, ...] = ()
    parameters: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class LevelSpecData:
    name: str
    tasks: tuple[TaskSpecData, ...]


@dataclass(frozen=True)
class HierarchySpecData:
    name: str
    projector_type: str
    levels: tuple[LevelSpecData, ...]

    def task_names(self) -> list[str]:
        return [t.name for lvl in self.levels for t in lvl.tasks]


def _numbers(values, path: str) -> tuple[float, ...]:
    if values is None:
        return ()
    if isinstance(values, (int, float)) and not isinstance(values, bool):
        values = [values]
    try:
        out = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise HierarchySpecError(path, f"must be a list of numbers, got {values!r}") from None
    if any(math.isnan(v) for v in out):
        raise HierarchySpecError(path, "NaN is not allowed")
    return out


def _check_task(t: TaskSpecData, path: str) -> None:
    if not t.name:
        raise HierarchySpecError(f"{path}.name", "a task needs a non-empty name")
    if t.type not in TASK_TYPES:
        raise HierarchySpecError(f"{path}.type", f"unknown task type {t.type!r}; valid types: {sorted(TASK_TYPES)}")
    rule = TASK_TYPES[t.type]
    if rule["frame"] and not t.frame:
        raise HierarchySpecError(f"{path}.frame", f"a {t.type} task needs a frame")
    if t.reference_frame not in ("", "world"):
        raise HierarchySpecError(f"{path}.reference_frame", f"{t.reference_frame!r}: only '' or 'world' is supported")
    if rule["stiffness"] is not None and len(t.stiffness) not in rule["stiffness"]:
        raise HierarchySpecError(f"{path}.stiffness", f"{len(t.stiffness)} values; a {t.type} task takes "
                                 f"{' or '.join(str(n) for n in rule['stiffness'])}")
    if t.type == "joint_impedance" and len(t.stiffness) not in (0, 1, len(t.joints)):
        raise HierarchySpecError(f"{path}.stiffness", f"{len(t.stiffness)} values for {len(t.joints)} joints; "
                                 "give 1 or one per joint")
    for k, v in enumerate(t.stiffness):
        if not math.isfinite(v) or v <= 0.0:
            raise HierarchySpecError(f"{path}.stiffness[{k}]", f"{v} must be finite and > 0")
    if len(t.damping_ratio) > 1:
        raise HierarchySpecError(f"{path}.damping_ratio", "give one damping ratio per task")
    for v in t.damping_ratio:
        if not math.isfinite(v) or v < 0.0:
            raise HierarchySpecError(f"{path}.damping_ratio", f"{v} must be finite and >= 0")
    for key in ("force_min", "force_max"):
        n = len(getattr(t, key))
        if n not in rule["limits"]:
            raise HierarchySpecError(f"{path}.{key}", f"{n} values; a {t.type} task takes "
                                     f"{' or '.join(str(x) for x in rule['limits'])}")
    if len(t.force_min) != len(t.force_max):
        raise HierarchySpecError(f"{path}.force_min", "force_min and force_max need the same length")
    for k, (lo, hi) in enumerate(zip(t.force_min, t.force_max)):
        if lo > 0.0 or hi < 0.0:
            raise HierarchySpecError(f"{path}.force_min[{k}]", f"limits [{lo}, {hi}] must contain 0")
    for key, value in t.parameters.items():
        if key not in rule["params"]:
            raise HierarchySpecError(f"{path}.parameters.{key}", f"unknown parameter for {t.type}; valid: "
                                     f"{sorted(rule['params'])}")
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
            raise HierarchySpecError(f"{path}.parameters.{key}", f"{value!r} must be a finite number")
    if t.parameters.get("feedforward", 0.0) not in (0.0, 1.0):
        raise HierarchySpecError(f"{path}.parameters.feedforward", f"{t.parameters['feedforward']!r} must be 0 (off) or 1 (on)")
    if t.parameters.get("payload_mass", 0.0) < 0.0:
        raise HierarchySpecError(f"{path}.parameters.payload_mass", f"{t.parameters['payload_mass']!r} kg must be >= 0")


def validate(spec: HierarchySpecData) -> HierarchySpecData:
    """Check a specification; returns it unchanged or raises HierarchySpecError."""
    if spec.projector_type not in PROJECTOR_TYPES:
        raise HierarchySpecError("projector_type", f"{spec.projector_type!r}; valid: {list(PROJECTOR_TYPES)}")
    if not spec.levels:
        raise HierarchySpecError("levels", "a hierarchy needs at least one level")
    seen: set[str] = set()
    for i, level in enumerate(spec.levels):
        if not level.tasks:
            raise HierarchySpecError(f"levels[{i}]", f"level {level.name or i} has no tasks")
        for j, task in enumerate(level.tasks):
            path = f"levels[{i}].tasks[{j}]"
            _check_task(task, path)
            if task.name in seen:
                raise HierarchySpecError(f"{path}.name", f"duplicate task name {task.name!r}")
            seen.add(task.name)
    return spec


def _parse_parameters(raw, path: str) -> dict[str, float]:
    if raw is None:
        return {}
    if isinstance(raw, Mapping):
        items = raw.items()
    else:  # [{key, value}] as in diagnostic_msgs/KeyValue
        try:
            items = [(kv["key"], kv["value"]) for kv in raw]
        except (TypeError, KeyError):
            raise HierarchySpecError(path, "must be a mapping or a list of {key, value}") from None
    out = {}
    for key, value in items:
        if isinstance(value, str):
            try:  # float() first: YAML 1.1 reads '-9e-05' (no dot), as str(float) writes it, as a string
                value = float(value)
            except ValueError:
                try:
                    value = yaml.safe_load(value)
                except yaml.YAMLError:
                    raise HierarchySpecError(f"{path}.{key}", f"{value!r} is not a YAML scalar") from None
        out[str(key)] = value
    return out


_TASK_KEYS = {f for f in TaskSpecData.__dataclass_fields__}


def spec_from_mapping(data: Mapping, source: str = "hierarchy") -> HierarchySpecData:
    """Build and validate a specification from a mapping (YAML file content)."""
    if not isinstance(data, Mapping):
        raise HierarchySpecError(source, "must be a mapping with name, projector_type and levels")
    unknown = set(data) - {"name", "projector_type", "levels"}
    if unknown:
        raise HierarchySpecError(f"{source}.{sorted(unknown)[0]}", "unknown key; valid: name, projector_type, levels")
    levels = []
    for i, lvl in enumerate(data.get("levels") or []):
        if not isinstance(lvl, Mapping):
            raise HierarchySpecError(f"levels[{i}]", "must be a mapping with name and tasks")
        tasks = []
        for j, t in enumerate(lvl.get("tasks") or []):
            path = f"levels[{i}].tasks[{j}]"
            if not isinstance(t, Mapping):
                raise HierarchySpecError(path, "must be a mapping")
            bad = set(t) - _TASK_KEYS
            if bad:
                raise HierarchySpecError(f"{path}.{sorted(bad)[0]}", f"unknown key; valid: {sorted(_TASK_KEYS)}")
            tasks.append(TaskSpecData(
                name=str(t.get("name", "")),
                type=str(t.get("type", "")),
                frame=str(t.get("frame", "") or ""),
                reference_frame=str(t.get("reference_frame", "") or ""),
                stiffness=_numbers(t.get("stiffness"), f"{path}.stiffness"),
                damping_ratio=_numbers(t.get("damping_ratio"), f"{path}.damping_ratio"),
                force_min=_numbers(t.get("force_min"), f"{path}.force_min"),
                force_max=_numbers(t.get("force_max"), f"{path}.force_max"),
                joints=tuple(str(j) for j in (t.get("joints") or ())),
                parameters=_parse_parameters(t.get("parameters"), f"{path}.parameters"),
            ))
        levels.append(LevelSpecData(name=str(lvl.get("name", f"level_{i}")), tasks=tuple(tasks)))
    return validate(HierarchySpecData(
        name=str(data.get("name", "")), projector_type=str(data.get("projector_type", "augmented_dynamic")),
        levels=tuple(levels),
    ))


def load_hierarchy(path: Path) -> HierarchySpecData:
    """Read and validate a hierarchy YAML file; errors name the file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise HierarchySpecError(str(path), f"cannot read: {err}") from None
    try:
        return spec_from_mapping(data)
    except HierarchySpecError as err:
        raise HierarchySpecError(f"{path}: {err.path}", err.problem) from None

