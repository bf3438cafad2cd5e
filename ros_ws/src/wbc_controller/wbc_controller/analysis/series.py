"""Time series of a recorded run, read from a rosbag2 bag with rosbags' AnyReader. ROS-free.

Every series is indexed by the message's header stamp where it has one (sim time when the sim
publishes /clock), else by the recording time, in seconds from the first sample of the run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


def _deserialize(reader, data: bytes, msgtype: str):
    """rosbags' strict CDR deserialization, tolerating trailing bytes after the message.

    rclpy's serialize_message returns Fast CDR's size estimate, which can exceed the message by a
    few alignment bytes; bags written from it are valid for ROS tools but fail rosbags' strict
    length check.
    """
    try:
        return reader.deserialize(data, msgtype)
    except Exception as err:
        if "size mismatch" not in str(err) or bytes(data[:2]) != b"\x00\x01":
            raise
        msgdef = reader.typestore.get_msgdef(msgtype)
        return msgdef.deserialize_cdr_le(data[4:], 0, msgdef.cls, reader.typestore)[0]


def _stamp(msg) -> float | None:
    header = getattr(msg, "header", None)
    if header is None:
        return None
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


@dataclass
class RunSeries:
    """The signals the analysis needs, as numpy arrays (time [s] first)."""

    storage: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # level -> (t, S)
    storage_rate: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    activation: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # task -> (t, a)
    ratio: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # task -> (t, r)
    task_error: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # task -> (t, |e|)
    task_type: dict[str, str] = field(default_factory=dict)
    cycle_time: tuple[np.ndarray, np.ndarray] | None = None
    wrench: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  # topic -> (t, (k, 6))
    base_twist: tuple[np.ndarray, np.ndarray] | None = None  # (t, (k, 3)) vx, vy, wz
    base_pose: tuple[np.ndarray, np.ndarray] | None = None  # (t, (k, 3)) x, y, yaw
    icr: tuple[np.ndarray, np.ndarray] | None = None  # (t, (k, 2)) in the base frame
    steering_rate: tuple[np.ndarray, np.ndarray] | None = None  # (t, (k, n_wheels))
    state_stamps_log: tuple[np.ndarray, np.ndarray] | None = None  # (stamp, log time) of /joint_states
    command_stamps_log: tuple[np.ndarray, np.ndarray] | None = None  # (stamp, log time) of the effort command
    diagnostics: list[tuple[float, int, str, str]] = field(default_factory=list)  # (t, level, name, message)
    counts: dict[str, int] = field(default_factory=dict)
    t0: float = 0.0


def read_run(bag: Path) -> RunSeries:
    """Read a bag into a :class:`RunSeries` (custom wbc_msgs types come from the bag's schemas)."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    raw: dict[str, list[tuple[float, float, object]]] = {}
    with AnyReader([Path(bag)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, log_ns, data in reader.messages():
            msg = _deserialize(reader, data, conn.msgtype)
            stamp = _stamp(msg)
            log = log_ns * 1e-9
            raw.setdefault(conn.topic, []).append((stamp if stamp is not None else log, log, msg))
    stamped = [rows[0][0] for rows in raw.values() if rows]
    run = RunSeries(counts={topic: len(rows) for topic, rows in raw.items()})
    run.t0 = t0 = min(stamped) if stamped else 0.0
    _storage(run, raw.get("/storage_functions", []), t0)
    _hierarchy(run, raw.get("/hierarchy_state", []), t0)
    for topic, rows in raw.items():
        if topic.startswith("/tool_wrenches/") and rows:
            run.wrench[topic] = (
                np.array([r[0] - t0 for r in rows]),
                np.array([[w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z]
                          for w in (r[2].wrench for r in rows)]),
            )
    if rows := raw.get("/odom"):
        t = np.array([r[0] - t0 for r in rows])
        run.base_twist = (t, np.array([[m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z]
                                       for _, _, m in rows]))
        run.base_pose = (t, np.array([[m.pose.pose.position.x, m.pose.pose.position.y,
                                       2 * np.arctan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w)]
                                      for _, _, m in rows]))
    if rows := raw.get("/icr"):
        run.icr = (np.array([r[0] - t0 for r in rows]), np.array([[m.point.x, m.point.y] for _, _, m in rows]))
    if rows := raw.get("/joint_states"):
        steer = [i for i, n in enumerate(rows[0][2].name) if n.endswith("_steer")]
        if steer:
            run.steering_rate = (
                np.array([r[0] - t0 for r in rows]),
                np.array([[m.velocity[i] for i in steer] if len(m.velocity) else [np.nan] * len(steer)
                          for _, _, m in rows]),
            )
        run.state_stamps_log = (np.array([r[0] for r in rows]), np.array([r[1] for r in rows]))
    if rows := raw.get("/joint_effort_command"):
        run.command_stamps_log = (np.array([r[0] for r in rows]), np.array([r[1] for r in rows]))
    for t, _log, msg in raw.get("/diagnostics", []):
        for status in msg.status:
            run.diagnostics.append((t - t0, int(status.level), status.name, status.message))
    return run


def _storage(run: RunSeries, rows, t0: float) -> None:
    """Per-level storage series; when the run switched hierarchies, levels are named
    ``<hierarchy>/<level>`` (their storages are not comparable across hierarchies)."""
    several = len({msg.hierarchy for _, _, msg in rows}) > 1
    series: dict[str, list[tuple[float, float, float]]] = {}
    for t, _log, msg in rows:
        for level in msg.levels:
            if level.name:
                key = f"{msg.hierarchy}/{level.name}" if several else level.name
                series.setdefault(key, []).append((t - t0, level.storage, level.storage_rate))
        if msg.mobile_base.name:
            b = msg.mobile_base
            series.setdefault(b.name, []).append((t - t0, b.storage, b.storage_rate))
    for name, values in series.items():
        arr = np.array(values)
        run.storage[name] = (arr[:, 0], arr[:, 1])
        run.storage_rate[name] = (arr[:, 0], arr[:, 2])


def _hierarchy(run: RunSeries, rows, t0: float) -> None:
    act: dict[str, list[tuple[float, float, float, float]]] = {}
    cycle = []
    for t, _log, msg in rows:
        cycle.append((t - t0, msg.cycle_time))
        for task in msg.tasks:
            run.task_type[task.name] = task.type
            act.setdefault(task.name, []).append((t - t0, task.activation, task.projected_torque_ratio, task.error_norm))
    for name, values in act.items():
        arr = np.array(values)
        run.activation[name] = (arr[:, 0], arr[:, 1])
        run.ratio[name] = (arr[:, 0], arr[:, 2])
        run.task_error[name] = (arr[:, 0], arr[:, 3])
    if cycle:
        arr = np.array(cycle)
        run.cycle_time = (arr[:, 0], arr[:, 1])
