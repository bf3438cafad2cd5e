"""The controller's two state messages read straight from their serialized CDR bytes.

rclpy turns a taken message into Python objects field by field: 14-23 us for a 17-joint
sensor_msgs/JointState, 50-70 us for a nav_msgs/Odometry (eleven nested messages, two 36-double
covariances) on this machine, every cycle. The controller needs a few fields of each, so it
subscribes raw and reads them here (1-3 us): numbers with ``struct``, arrays as numpy views.

The layout is OMG CDR (XCDR1, what rmw_fastrtps writes for ROS 2 types): a 4-byte encapsulation
header, then the fields in declaration order, each primitive aligned to its size relative to the
end of that header; a string is a uint32 length (with its NUL) and the bytes; a sequence is a
uint32 count and the elements. Anything else (big-endian or XCDR2 encapsulation, truncated bytes,
inconsistent lengths) raises :class:`CdrError` with the reason.
"""

from __future__ import annotations

import struct
from typing import NamedTuple

import numpy as np

_LE_CDR = b"\x00\x01"  # encapsulation id CDR_LE
_HEADER = 4
_u32 = struct.Struct("<I").unpack_from
_stamp = struct.Struct("<iI").unpack_from


class CdrError(ValueError):
    """Bytes that are not a little-endian CDR message of the expected type."""


class JointStateView(NamedTuple):
    sec: int
    nanosec: int
    name_block: bytes  # the serialized name sequence (count and strings)
    name: tuple[str, ...]
    position: np.ndarray  # read-only views into the message bytes
    velocity: np.ndarray


class OdometryView(NamedTuple):
    sec: int
    nanosec: int
    position: np.ndarray  # (x, y, z) [m] in header.frame_id
    orientation: np.ndarray  # (x, y, z, w)
    linear: np.ndarray  # (x, y, z) [m/s] in child_frame_id
    angular: np.ndarray  # (x, y, z) [rad/s]


def _check(buf: bytes, kind: str) -> None:
    if len(buf) < _HEADER + 12:
        raise CdrError(f"{kind}: {len(buf)} bytes, too short for a header")
    if buf[:2] != _LE_CDR:
        raise CdrError(f"{kind}: encapsulation {buf[:2].hex()} (only little-endian CDR, 0001, is read)")


def _skip_string(buf: bytes, o: int, kind: str, field: str) -> int:
    """Offset after the string at (4-aligned) payload offset ``o``."""
    o += -o & 3
    (n,) = _u32(buf, _HEADER + o)
    end = o + 4 + n
    if n == 0 or _HEADER + end > len(buf) or buf[_HEADER + end - 1] != 0:
        raise CdrError(f"{kind}: {field} is not a NUL-terminated string inside the message")
    return end


def _doubles(buf: bytes, o: int, kind: str, field: str) -> tuple[np.ndarray, int]:
    """The float64 sequence at payload offset ``o`` (a view) and the offset after it."""
    o += -o & 3
    (n,) = _u32(buf, _HEADER + o)
    o += 4
    if n:
        o += -o & 7
    end = o + 8 * n
    if _HEADER + end > len(buf):
        raise CdrError(f"{kind}: {field} has {n} values, more than the message holds")
    return np.frombuffer(buf, np.float64, n, _HEADER + o), end


def read_joint_state(buf: bytes, last: JointStateView | None = None) -> JointStateView:
    """sensor_msgs/JointState: stamp, names, positions, velocities (efforts are not read).

    ``last``: the previous view; if the message's name block starts with the same bytes, its decoded
    names are reused (a name block is self-delimiting: equal leading bytes, equal names)."""
    kind = "sensor_msgs/JointState"
    _check(buf, kind)
    try:
        sec, nanosec = _stamp(buf, _HEADER)
        o = _skip_string(buf, 8, kind, "header.frame_id")
        o += -o & 3
        start = o
        if last is not None and buf[_HEADER + start:_HEADER + start + len(last.name_block)] == last.name_block:
            block, names = last.name_block, last.name  # the same names as last time: no per-name work
            o += len(block)
        else:
            (count,) = _u32(buf, _HEADER + o)
            o += 4
            bounds = []
            for i in range(count):
                o += -o & 3
                e = _skip_string(buf, o, kind, f"name[{i}]")
                bounds.append((o + 4, e - 1))
                o = e
            block = buf[_HEADER + start:_HEADER + o]
            names = tuple(buf[_HEADER + a:_HEADER + b].decode() for a, b in bounds)
        position, o = _doubles(buf, o, kind, "position")
        velocity, _ = _doubles(buf, o, kind, "velocity")
    except struct.error as err:
        raise CdrError(f"{kind}: truncated ({err})") from None
    except UnicodeDecodeError:
        raise CdrError(f"{kind}: a joint name is not UTF-8") from None
    return JointStateView(sec, nanosec, block, names, position, velocity)


def read_odometry(buf: bytes) -> OdometryView:
    """nav_msgs/Odometry: stamp, pose and twist (the covariances and frame names are not read)."""
    kind = "nav_msgs/Odometry"
    _check(buf, kind)
    try:
        sec, nanosec = _stamp(buf, _HEADER)
        o = _skip_string(buf, 8, kind, "header.frame_id")
        o = _skip_string(buf, o, kind, "child_frame_id")
    except struct.error as err:
        raise CdrError(f"{kind}: truncated ({err})") from None
    o += -o & 7
    # pose.pose: position (3), orientation (4), pose.covariance (36); twist.twist: linear (3), angular (3), covariance (36)
    if _HEADER + o + 8 * 85 > len(buf):
        raise CdrError(f"{kind}: {len(buf)} bytes, too short for pose and twist")
    v = np.frombuffer(buf, np.float64, 85, _HEADER + o)
    return OdometryView(sec, nanosec, v[0:3], v[3:7], v[43:46], v[46:49])
