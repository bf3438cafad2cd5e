"""The controller's two commands written as serialized CDR bytes, for ``Publisher.publish(bytes)``.

rclpy builds a message from Python objects and converts it field by field when publishing: ~80 us
for one cycle's geometry_msgs/TwistStamped and 17-joint sensor_msgs/JointState on this machine
(2026-12-23, a slow hour), against ~11 us for these bytes. Per cycle only the stamp and the values
change. Each writer lets rclpy serialize a template once (frame, joint names, a marker stamp and
marker values), finds the markers in its bytes and then writes only the stamp and the values: the
bytes are rclpy's own, alignment padding and the few bytes it leaves after the last field
included (the layout is described in ``state_cdr``).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Mapping, Sequence

from geometry_msgs.msg import TwistStamped
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

_STAMP = struct.Struct("<iI")  # builtin_interfaces/Time: int32 sec, uint32 nanosec
_MARK_STAMP = (-1234567891, 987654321)


def _marker_values(n: int) -> list[float]:
    return [math.pi * (k + 1) * 1.000000123 for k in range(n)]


def _split(template: bytes, n_values: int) -> tuple[bytes, bytes, bytes]:
    """(before the stamp, between the stamp and the values, after the values) of a template serialized
    with the marker stamp and the ``n_values`` marker doubles, each found once in its bytes."""
    stamp = _STAMP.pack(*_MARK_STAMP)
    values = struct.pack(f"<{n_values}d", *_marker_values(n_values))
    i = template.find(stamp)
    j = template.find(values, i + len(stamp)) if n_values else len(template)
    if i < 0 or j < 0 or template.count(stamp) != 1 or (n_values and template.count(values) != 1):
        raise ValueError("the template's stamp or values are not found once in its serialized bytes")
    return template[:i], template[i + len(stamp):j], template[j + len(values):]


class EffortCommandCdr:
    """sensor_msgs/JointState with ``name`` and ``effort`` only, for fixed joint names."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = tuple(names)
        n = len(self.names)
        template = JointState(name=list(self.names), effort=_marker_values(n))
        template.header.stamp.sec, template.header.stamp.nanosec = _MARK_STAMP
        self._head, self._middle, self._tail = _split(serialize_message(template), n)
        self._values = struct.Struct(f"<{n}d").pack

    def __call__(self, sec: int, nanosec: int, efforts: Mapping[str, float]) -> bytes:
        """The message stamped (sec, nanosec), with ``efforts[name]`` [N m] for every name (KeyError if one is missing)."""
        values = self._values(*[efforts[k] for k in self.names])
        return b"".join((self._head, _STAMP.pack(sec, nanosec), self._middle, values, self._tail))


class TwistStampedCdr:
    """geometry_msgs/TwistStamped of a planar base (linear x, y and angular z) in a fixed frame."""

    def __init__(self, frame_id: str) -> None:
        template = TwistStamped()
        template.header.frame_id = frame_id
        template.header.stamp.sec, template.header.stamp.nanosec = _MARK_STAMP
        t = template.twist
        t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = _marker_values(6)
        self._head, self._middle, self._tail = _split(serialize_message(template), 6)
        self._values = struct.Struct("<6d").pack

    def __call__(self, sec: int, nanosec: int, vx: float, vy: float, wz: float) -> bytes:
        """The twist (vx, vy [m/s], wz [rad/s]) stamped (sec, nanosec)."""
        values = self._values(vx, vy, 0.0, 0.0, 0.0, wz)
        return b"".join((self._head, _STAMP.pack(sec, nanosec), self._middle, values, self._tail))
