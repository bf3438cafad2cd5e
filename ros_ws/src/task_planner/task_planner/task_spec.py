"""Task parameterizations of Chapter 7 (Table 7.1, Sec. 7.1-7.3) from YAML, validated once. ROS-free.

A task file carries what the planner sends to the whole-body controller (Sec. 7.1: actuators, task
hierarchy, Cartesian stiffness and force limits in the TOOL frame of Table 7.1) and what execution
needs (tools and hands, grasp-to-tool transforms, surfaces of the object database, strokes, success
criteria and supervision thresholds of Sec. 7.2, reactions). The schema is documented in the package
README; every error names the file, the key path and the problem (:class:`TaskSpecError`).

Tool-frame handling: the controller's robot model does not contain a held tool. A Cartesian task
whose ``frame`` names a tool is therefore sent on the hand's grasp frame (``{hand}_grasp``) with the
tool frame as its ``tcp_*`` parameters (position, unit quaternion): the controller then acts on the
tool frame itself, so the Table 7.1 stiffness and limits stay along the tool axes and the rotational
stiffness acts about the tool's origin (the wiper blade, the sponge, the broom head). The
trajectories and the reported poses (``/wbc/tcp_pose/<task>``) are tool-frame poses.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from wbc_controller.hierarchy_spec import HierarchySpecData, HierarchySpecError, spec_from_mapping

from .errors import TaskSpecError
from .geometry import inverse, matrix_to_quat, rpy_to_matrix, transform

HANDS = ("left", "right")
REACTION_ACTIONS = ("retry_approach", "relax", "abort")
EVENT_KINDS = ("local_minimum", "conflict", "timeout")
PHASES = ("approach", "contact", "execute", "retreat")
RELAX_PARAMETERS = ("stiffness",)
_ARM_OF_HAND = {"left": "left_arm", "right": "right_arm"}


# ---------------------------------------------------------------------------------------- dataclasses
@dataclass(frozen=True)
class Tool:
    """A tool held rigidly by a hand. ``T_grasp_tool``: tool frame (Table 7.1 axes) in the grasp frame."""

    name: str
    hand: str
    grasp_frame: str
    T_grasp_tool: np.ndarray  # (4, 4)
    mass: float = 0.0  # [kg]; the controller adds it to its model (gravity compensation)
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)  # centre of mass in the grasp frame [m]


@dataclass(frozen=True)
class Surface:
    """A surface of the object database: x = normal pointing INTO the surface (pressing direction),
    y, z = in-plane coordinates of the strokes [m]; ``size`` = extent along y, z [m]."""

    name: str
    T_world_surface: np.ndarray  # (4, 4)
    size: tuple[float, float]


@dataclass(frozen=True)
class Stroke:
    """A polyline in the surface plane: (n, 2) points (y, z) [m]."""

    points: np.ndarray


@dataclass(frozen=True)
class Motion:
    """Strokes of one Cartesian task over one surface (Sec. 7.3: reference behind the surface)."""

    task: str
    surface: str
    R_surface_tool: np.ndarray  # (3, 3) tool orientation in the surface frame
    standoff: float  # [m] in front of the surface before/after contact
    depth: float  # [m] reference behind the surface while in contact (Sec. 7.3)
    speed: float  # [m/s] mean speed along the strokes
    approach_speed: float  # [m/s] mean speed of the free approach
    contact_speed: float  # [m/s] mean speed along the normal
    strokes: tuple[Stroke, ...]
    approach_alternatives: tuple[tuple[tuple[float, float, float], ...], ...]  # via points, surface frame [m]


@dataclass(frozen=True)
class Follower:
    """A Cartesian task that follows a leader task's controlled frame with a constant offset."""

    task: str
    leader: str
    T_leader_follower: np.ndarray  # (4, 4) in the leader's controlled (tool) frame; the YAML gives it in the model frame


@dataclass(frozen=True)
class ConflictLevel:
    threshold: float  # [J] storage above which the level counts as not converged
    rise_rate: float  # [W] storage rate that counts as rising


@dataclass(frozen=True)
class Supervision:
    """Thresholds of the storage-function supervision (Sec. 7.2); see supervisor.py."""

    execution_level: str
    thresholds: Mapping[str, float]  # phase -> [J]
    rate_window: float = 0.2  # [s] window of the least-squares storage rate
    stall_rate: float = 0.05  # [W] |dS/dt| below this counts as stalled
    stall_time: float = 0.5  # [s] how long a stall/rise must last
    converged_hold: float = 0.2  # [s] how long S must stay below its threshold
    settle_timeout: float = 5.0  # [s] after a phase's reference has stopped
    conflict_levels: Mapping[str, ConflictLevel] = field(default_factory=dict)


@dataclass(frozen=True)
class Reaction:
    action: str  # retry_approach | relax | abort
    max_attempts: int = 1
    task: str = ""  # relax: task whose parameter is scaled ("" = the motion task for depth)
    parameter: str = ""  # relax: stiffness | depth
    factor: float = 0.5  # relax: multiplier


@dataclass(frozen=True)
class TaskDefinition:
    """A validated task file."""

    name: str
    description: str
    source: str
    actuators: tuple[str, ...]
    tools: Mapping[str, Tool]
    surfaces: Mapping[str, Surface]
    hierarchy: HierarchySpecData  # as sent to the controller (tool frames resolved to grasp frames)
    hierarchy_mapping: Mapping  # the same as a plain mapping (wbc_controller hierarchy schema)
    motions: Mapping[str, Motion]
    followers: Mapping[str, Follower]
    supervision: Supervision
    reactions: Mapping[str, Reaction]
    transition_time: float
    task_frames: Mapping[str, str]  # Cartesian task -> model frame it is sent on (a held tool: its grasp frame)
    task_tools: Mapping[str, str]  # Cartesian task -> tool name ("" = no tool: the frame itself)


# ---------------------------------------------------------------------------------------- readers
class _Reader:
    """Typed access to a mapping with key paths for the error messages."""

    def __init__(self, file: str) -> None:
        self.file = file

    def fail(self, path: str, problem: str) -> TaskSpecError:
        return TaskSpecError(self.file, path, problem)

    def mapping(self, value, path: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> Mapping:
        if not isinstance(value, Mapping):
            raise self.fail(path or "<top level>", f"must be a mapping, got {type(value).__name__}")
        valid = required + optional
        for key in value:
            if key not in valid:
                raise self.fail(f"{path}.{key}" if path else str(key), f"unknown key; valid keys: {sorted(valid)}")
        for key in required:
            if key not in value:
                raise self.fail(f"{path}.{key}" if path else key, "missing required field")
        return value

    def number(self, value, path: str, *, positive: bool = False, nonneg: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(path, f"must be a number, got {value!r}")
        v = float(value)
        if not math.isfinite(v):
            raise self.fail(path, f"{v} must be finite")
        if positive and not v > 0.0:
            raise self.fail(path, f"{v} must be > 0")
        if nonneg and v < 0.0:
            raise self.fail(path, f"{v} must be >= 0")
        return v

    def vector(self, value, path: str, n: int) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise self.fail(path, f"must be a list of {n} numbers, got {value!r}")
        return np.array([self.number(v, f"{path}[{i}]") for i, v in enumerate(value)])

    def string(self, value, path: str, choices: tuple[str, ...] | None = None) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail(path, f"must be a non-empty string, got {value!r}")
        if choices is not None and value not in choices:
            raise self.fail(path, f"{value!r} is not valid; valid: {list(choices)}")
        return value

    def pose(self, value, path: str) -> np.ndarray:
        m = self.mapping(value, path, ("position",), ("rpy",))
        p = self.vector(m["position"], f"{path}.position", 3)
        rpy = self.vector(m.get("rpy", [0.0, 0.0, 0.0]), f"{path}.rpy", 3)
        return transform(rpy_to_matrix(rpy), p)

    def names(self, value, path: str) -> tuple[str, ...]:
        if not isinstance(value, list) or not value:
            raise self.fail(path, f"must be a non-empty list of names, got {value!r}")
        return tuple(self.string(v, f"{path}[{i}]") for i, v in enumerate(value))


# ---------------------------------------------------------------------------------------- robot info
@dataclass(frozen=True)
class RobotInfo:
    """What the planner needs from the robot YAML (config/robots/justin.yaml): joint groups and the
    frames a controller task may name."""

    joint_groups: Mapping[str, tuple[str, ...]]
    frames: tuple[str, ...]

    @classmethod
    def from_yaml(cls, path: Path) -> RobotInfo:
        data = yaml.safe_load(Path(path).read_text())["robot"]
        groups = {k: tuple(v) for k, v in data.get("joint_groups", {}).items()}
        frames = set(data.get("tool_frames", {})) | set(data.get("tool_frames", {}).values())
        return cls(groups, tuple(sorted(frames)))


# ---------------------------------------------------------------------------------------- loader
_TOP_REQUIRED = ("name", "actuators", "hierarchy", "supervision")
_TOP_OPTIONAL = ("description", "tools", "surfaces", "motion", "followers", "reactions", "transition_time")


def load_task(path: str | Path, robot: RobotInfo) -> TaskDefinition:
    """Read and validate a task YAML file. Raises TaskSpecError naming file, key path and problem."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as err:
        raise TaskSpecError(str(path), "<file>", f"cannot read: {err.strerror or err}") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else "<file>"
        raise TaskSpecError(str(path), where, f"not valid YAML: {getattr(err, 'problem', err)}") from None
    return task_from_mapping(data, robot, source=str(path))


def task_from_mapping(data, robot: RobotInfo, source: str = "<mapping>") -> TaskDefinition:
    """Validate an in-memory task specification (the content of a task file)."""
    r = _Reader(source)
    top = r.mapping(data, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    name = r.string(top["name"], "name")
    actuators = r.names(top["actuators"], "actuators")
    for i, a in enumerate(actuators):
        if a not in robot.joint_groups:
            raise r.fail(f"actuators[{i}]", f"unknown joint group {a!r}; valid: {sorted(robot.joint_groups)}")
    tools = _tools(r, top.get("tools") or {}, robot, actuators)
    surfaces = _surfaces(r, top.get("surfaces") or {})
    hierarchy_raw = top["hierarchy"]
    spec, mapping, frames, task_tools = _hierarchy(r, hierarchy_raw, tools, robot, actuators)
    cartesian = set(frames)
    motions = _motions(r, top.get("motion") or {}, cartesian, task_tools, surfaces, actuators)
    followers = _followers(r, top.get("followers") or {}, cartesian, motions, task_tools, tools)
    supervision = _supervision(r, top["supervision"], spec)
    reactions = _reactions(r, top.get("reactions") or {}, spec, motions)
    transition_time = r.number(top.get("transition_time", 0.5), "transition_time", positive=True)
    return TaskDefinition(
        name=name, description=str(top.get("description", "")), source=source, actuators=actuators,
        tools=tools, surfaces=surfaces, hierarchy=spec, hierarchy_mapping=mapping, motions=motions,
        followers=followers, supervision=supervision, reactions=reactions, transition_time=transition_time,
        task_frames=frames, task_tools=task_tools,
    )


def _tools(r: _Reader, raw, robot: RobotInfo, actuators) -> dict[str, Tool]:
    if not isinstance(raw, Mapping):
        raise r.fail("tools", "must be a mapping of tool name -> {hand, grasp_tcp}")
    out = {}
    for name, t in raw.items():
        path = f"tools.{name}"
        m = r.mapping(t, path, ("hand", "grasp_tcp"), ("grasp_frame", "mass", "com"))
        hand = r.string(m["hand"], f"{path}.hand", HANDS)
        grasp = r.string(m.get("grasp_frame", f"{hand}_grasp"), f"{path}.grasp_frame")
        if grasp not in robot.frames:
            raise r.fail(f"{path}.grasp_frame", f"unknown frame {grasp!r}; valid robot frames: {list(robot.frames)}")
        if _ARM_OF_HAND[hand] not in actuators:
            raise r.fail(f"{path}.hand", f"the {hand} hand holds {name!r} but {_ARM_OF_HAND[hand]!r} is not in "
                         f"actuators {list(actuators)}")
        mass = r.number(m.get("mass", 0.0), f"{path}.mass", nonneg=True)
        com = tuple(float(v) for v in r.vector(m.get("com", [0.0, 0.0, 0.0]), f"{path}.com", 3))
        out[str(name)] = Tool(str(name), hand, grasp, r.pose(m["grasp_tcp"], f"{path}.grasp_tcp"), mass, com)
    return out


def _surfaces(r: _Reader, raw) -> dict[str, Surface]:
    if not isinstance(raw, Mapping):
        raise r.fail("surfaces", "must be a mapping of surface name -> {position, rpy, size}")
    out = {}
    for name, s in raw.items():
        path = f"surfaces.{name}"
        m = r.mapping(s, path, ("position", "size"), ("rpy",))
        T = r.pose({k: m[k] for k in ("position", "rpy") if k in m}, path)
        size = r.vector(m["size"], f"{path}.size", 2)
        if np.any(size <= 0.0):
            raise r.fail(f"{path}.size", f"{size.tolist()} must be > 0")
        out[str(name)] = Surface(str(name), T, (float(size[0]), float(size[1])))
    return out


def _hierarchy(r: _Reader, raw, tools, robot: RobotInfo, actuators):
    """Validate with wbc_controller's schema (tool axes), then resolve tool frames to grasp frames."""
    try:
        spec_from_mapping(raw)  # first pass: key paths refer to the file as written
    except HierarchySpecError as err:
        raise r.fail(f"hierarchy.{err.path}" if not err.path.startswith("hierarchy") else err.path,
                     err.problem) from None
    resolved = {"name": raw.get("name", ""), "projector_type": raw.get("projector_type", "augmented_dynamic"),
                "levels": []}
    frames, task_tools = {}, {}
    valid_frames = sorted(set(robot.frames) | set(tools))
    for i, lvl in enumerate(raw["levels"]):
        tasks = []
        for j, t in enumerate(lvl["tasks"]):
            path = f"hierarchy.levels[{i}].tasks[{j}]"
            t = dict(t)
            frame = str(t.get("frame", "") or "")
            if frame and frame not in valid_frames:
                raise r.fail(f"{path}.frame", f"unknown frame {frame!r}; valid: tools {sorted(tools)} or robot "
                             f"frames {list(robot.frames)}")
            for k, joint in enumerate(t.get("joints") or ()):
                if not any(joint in g for g in robot.joint_groups.values()):
                    raise r.fail(f"{path}.joints[{k}]", f"unknown joint {joint!r}")
            if t.get("type") == "cartesian_impedance":
                hand = tools[frame].hand if frame in tools else _hand_of_frame(frame)
                if hand and _ARM_OF_HAND[hand] not in actuators:
                    raise r.fail(f"{path}.frame", f"{frame!r} moves the {hand} arm, which is not in actuators "
                                 f"{list(actuators)}")
                if frame in tools:
                    t = _on_grasp_frame(t, tools[frame])
                frames[t["name"]] = t["frame"]
                task_tools[t["name"]] = frame if frame in tools else ""
            tasks.append(t)
        resolved["levels"].append({"name": lvl.get("name", f"level_{i}"), "tasks": tasks})
    try:
        spec = spec_from_mapping(resolved)
    except HierarchySpecError as err:  # a tool's tcp_* next to the task's own parameters
        raise r.fail(f"hierarchy.{err.path}", err.problem) from None
    return spec, resolved, frames, task_tools


def _hand_of_frame(frame: str) -> str:
    for hand in HANDS:
        if frame.startswith(f"{hand}_"):
            return hand
    return ""


def _on_grasp_frame(t: dict, tool: Tool) -> dict:
    """A Cartesian task on a held tool -> on the tool's grasp frame with the tool frame as its tcp
    (stiffness and limits unchanged: along the tool axes, about the tool's origin) and its mass as payload."""
    qx, qy, qz, qw = (float(v) for v in matrix_to_quat(tool.T_grasp_tool[:3, :3]))
    x, y, z = (float(v) for v in tool.T_grasp_tool[:3, 3])
    params = {**dict(t.get("parameters") or {}), "tcp_x": x, "tcp_y": y, "tcp_z": z,
              "tcp_qx": qx, "tcp_qy": qy, "tcp_qz": qz, "tcp_qw": qw}
    if tool.mass > 0.0:  # the held tool's weight, compensated by the controller
        params.update(payload_mass=tool.mass, payload_com_x=tool.com[0], payload_com_y=tool.com[1],
                      payload_com_z=tool.com[2])
    return dict(t, frame=tool.grasp_frame, parameters=params)


def _motions(r: _Reader, raw, cartesian, task_tools, surfaces, actuators) -> dict[str, Motion]:
    if not isinstance(raw, Mapping):
        raise r.fail("motion", "must be a mapping of Cartesian task name -> strokes")
    out = {}
    for task, m in raw.items():
        path = f"motion.{task}"
        if task not in cartesian:
            raise r.fail(path, f"{task!r} is not a cartesian_impedance task of the hierarchy; valid: {sorted(cartesian)}")
        m = r.mapping(m, path, ("surface", "strokes", "speed"),
                      ("tool_rpy", "standoff", "depth", "approach_speed", "contact_speed", "approach_alternatives"))
        surface = r.string(m["surface"], f"{path}.surface")
        if surface not in surfaces:
            raise r.fail(f"{path}.surface", f"unknown surface {surface!r}; valid: {sorted(surfaces)}")
        size = surfaces[surface].size
        strokes = []
        raw_strokes = m["strokes"]
        if not isinstance(raw_strokes, list) or not raw_strokes:
            raise r.fail(f"{path}.strokes", "must be a non-empty list of strokes ({line: [[y, z], ...]} or "
                         "{circle: {center, radius, turns}})")
        for k, s in enumerate(raw_strokes):
            strokes.append(_stroke(r, s, f"{path}.strokes[{k}]", size))
        alternatives = [()]
        raw_alt = m.get("approach_alternatives")
        if raw_alt is not None:
            if not isinstance(raw_alt, list) or not raw_alt:
                raise r.fail(f"{path}.approach_alternatives", "must be a non-empty list of via-point lists")
            alternatives = []
            for k, alt in enumerate(raw_alt):
                if not isinstance(alt, list):
                    raise r.fail(f"{path}.approach_alternatives[{k}]", "must be a list of [x, y, z] via points")
                alternatives.append(tuple(tuple(r.vector(p, f"{path}.approach_alternatives[{k}][{n}]", 3).tolist())
                                          for n, p in enumerate(alt)))
        out[str(task)] = Motion(
            task=str(task), surface=surface,
            R_surface_tool=rpy_to_matrix(r.vector(m.get("tool_rpy", [0.0, 0.0, 0.0]), f"{path}.tool_rpy", 3)),
            standoff=r.number(m.get("standoff", 0.05), f"{path}.standoff", nonneg=True),
            depth=r.number(m.get("depth", 0.0), f"{path}.depth", nonneg=True),
            speed=r.number(m["speed"], f"{path}.speed", positive=True),
            approach_speed=r.number(m.get("approach_speed", 0.15), f"{path}.approach_speed", positive=True),
            contact_speed=r.number(m.get("contact_speed", 0.05), f"{path}.contact_speed", positive=True),
            strokes=tuple(strokes), approach_alternatives=tuple(alternatives),
        )
    return out


def _stroke(r: _Reader, s, path: str, size) -> Stroke:
    if not isinstance(s, Mapping) or len(s) != 1 or next(iter(s)) not in ("line", "circle"):
        raise r.fail(path, f"must be {{line: [[y, z], ...]}} or {{circle: {{center, radius, turns}}}}, got {s!r}")
    if "line" in s:
        pts = s["line"]
        if not isinstance(pts, list) or len(pts) < 2:
            raise r.fail(f"{path}.line", "needs at least two [y, z] points")
        P = np.array([r.vector(p, f"{path}.line[{n}]", 2) for n, p in enumerate(pts)])
    else:
        c = r.mapping(s["circle"], f"{path}.circle", ("center", "radius"), ("turns", "points_per_turn"))
        center = r.vector(c["center"], f"{path}.circle.center", 2)
        radius = r.number(c["radius"], f"{path}.circle.radius", positive=True)
        turns = r.number(c.get("turns", 1.0), f"{path}.circle.turns", positive=True)
        n = int(r.number(c.get("points_per_turn", 48), f"{path}.circle.points_per_turn", positive=True))
        a = np.linspace(0.0, 2.0 * math.pi * turns, max(3, round(n * turns)) + 1)
        P = center + radius * np.stack([np.cos(a), np.sin(a)], axis=1)
    half = np.array(size) / 2.0
    out = np.flatnonzero(np.any(np.abs(P) > half + 1e-9, axis=1))
    if out.size:
        raise r.fail(path, f"point {P[out[0]].round(4).tolist()} lies outside the surface "
                     f"(|y| <= {half[0]}, |z| <= {half[1]} m)")
    return Stroke(P)


def _followers(r: _Reader, raw, cartesian, motions, task_tools, tools) -> dict[str, Follower]:
    """The offset is given in the leader's model (grasp) frame and re-expressed in its controlled (tool)
    frame; without one the follower controls the leader's own frame (a second hand on the leader's tool)."""
    if not isinstance(raw, Mapping):
        raise r.fail("followers", "must be a mapping of Cartesian task name -> {leader, offset}")
    out = {}
    for task, f in raw.items():
        path = f"followers.{task}"
        if task not in cartesian:
            raise r.fail(path, f"{task!r} is not a cartesian_impedance task of the hierarchy; valid: {sorted(cartesian)}")
        if task in motions:
            raise r.fail(path, f"{task!r} already has a motion; a task either moves or follows")
        m = r.mapping(f, path, ("leader",), ("offset",))
        leader = r.string(m["leader"], f"{path}.leader")
        if leader not in motions:
            raise r.fail(f"{path}.leader", f"unknown leader {leader!r}; valid (tasks with a motion): {sorted(motions)}")
        offset = np.eye(4)
        if "offset" in m:
            offset = r.pose(m["offset"], f"{path}.offset")
            if task_tools.get(leader, ""):
                offset = inverse(tools[task_tools[leader]].T_grasp_tool) @ offset
        out[str(task)] = Follower(str(task), leader, offset)
    return out


def _supervision(r: _Reader, raw, spec: HierarchySpecData) -> Supervision:
    m = r.mapping(raw, "supervision", ("execution_level", "thresholds"),
                  ("rate_window", "stall_rate", "stall_time", "converged_hold", "settle_timeout", "conflict_levels"))
    levels = [lvl.name for lvl in spec.levels]
    execution = r.string(m["execution_level"], "supervision.execution_level", tuple(levels))
    th = r.mapping(m["thresholds"], "supervision.thresholds", PHASES)
    thresholds = {p: r.number(th[p], f"supervision.thresholds.{p}", positive=True) for p in PHASES}
    conflicts = {}
    raw_c = m.get("conflict_levels") or {}
    if not isinstance(raw_c, Mapping):
        raise r.fail("supervision.conflict_levels", "must be a mapping of level name -> {threshold, rise_rate}")
    for lvl, c in raw_c.items():
        path = f"supervision.conflict_levels.{lvl}"
        if lvl not in levels:
            raise r.fail(path, f"unknown level {lvl!r}; valid: {levels}")
        if levels.index(lvl) <= levels.index(execution):
            raise r.fail(path, f"level {lvl!r} is not below the execution level {execution!r}: a conflict is a "
                         "lower level that cannot converge while the higher ones have")
        c = r.mapping(c, path, ("threshold",), ("rise_rate",))
        conflicts[str(lvl)] = ConflictLevel(r.number(c["threshold"], f"{path}.threshold", positive=True),
                                            r.number(c.get("rise_rate", 0.2), f"{path}.rise_rate", positive=True))
    kw = {k: r.number(m[k], f"supervision.{k}", positive=True)
          for k in ("rate_window", "stall_rate", "stall_time", "converged_hold", "settle_timeout") if k in m}
    return Supervision(execution_level=execution, thresholds=thresholds, conflict_levels=conflicts, **kw)


def _reactions(r: _Reader, raw, spec: HierarchySpecData, motions) -> dict[str, Reaction]:
    m = r.mapping(raw, "reactions", (), EVENT_KINDS)
    out = {kind: Reaction("abort") for kind in EVENT_KINDS}
    names = spec.task_names()
    for kind, rc in m.items():
        path = f"reactions.{kind}"
        c = r.mapping(rc, path, ("action",), ("max_attempts", "task", "parameter", "factor"))
        action = r.string(c["action"], f"{path}.action", REACTION_ACTIONS)
        attempts = r.number(c.get("max_attempts", 1), f"{path}.max_attempts", nonneg=True)
        if attempts != int(attempts):
            raise r.fail(f"{path}.max_attempts", f"{attempts} must be an integer")
        task, parameter, factor = "", "", 0.5
        if action == "retry_approach" and not any(len(mo.approach_alternatives) > 1 for mo in motions.values()):
            raise r.fail(f"{path}.action", "retry_approach needs approach_alternatives in a motion")
        if action == "relax":
            parameter = r.string(c.get("parameter", ""), f"{path}.parameter", RELAX_PARAMETERS)
            factor = r.number(c.get("factor", 0.5), f"{path}.factor", positive=True)
            if factor >= 1.0:
                raise r.fail(f"{path}.factor", f"{factor}: relaxing needs a factor < 1")
            task = r.string(c.get("task", ""), f"{path}.task", tuple(names))
        out[str(kind)] = Reaction(action, int(attempts), task, parameter, factor)
    return out


def relaxed_hierarchy(mapping: Mapping, task_name: str, factor: float) -> dict:
    """A resolved hierarchy ``mapping`` with the stiffness of ``task_name`` scaled by ``factor``."""
    out = {**mapping, "levels": []}
    for lvl in mapping["levels"]:
        tasks = []
        for t in lvl["tasks"]:
            if t["name"] == task_name and t.get("stiffness"):
                k = t["stiffness"] if isinstance(t["stiffness"], list) else [t["stiffness"]]
                t = dict(t, stiffness=[float(v) * factor for v in k])
            tasks.append(t)
        out["levels"].append({"name": lvl["name"], "tasks": tasks})
    return out
