"""The controller's two commands written as serialized CDR bytes, for ``Publisher.publish(bytes)``.

rclpy builds a message from Python objects and converts it field by field when publishing: ~80 us
for one cycle's geometry_msgs/TwistStamped and 17-joint sensor_msgs/JointState on this machine
(2026-12-23, a slow hour), against ~11 us for these bytes. Per cycle only the stamp (the first
field) and the values (the last) change: the bytes in between are written once.

The layout is the one ``state_cdr`` reads (XCDR1, little endian; alignment relative to the end
of the 4-byte encapsulation header), byte for byte what rmw_fastrtps puts on the wire for the
same message: padding zeroed, nothing after the last field. (``rclpy.serialization.
serialize_message`` returns a few more bytes after it, which strict readers such as rosbags'
reject as a size mismatch, and leaves its padding as it finds it.)
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence

_STAMP = struct.Struct("<iI")  # builtin_interfaces/Time: int32 sec, uint32 nanosec
_ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR_LE


class _Writer:
    """Payload bytes after the stamp (payload offset 8), aligned as CDR aligns them."""

    def __init__(self) -> None:
        self.buf = bytearray()
        self.offset = 8  # the stamp before

    def align(self, n: int) -> None:
        pad = -(self.offset + len(self.buf)) % n
        self.buf += bytes(pad)

    def u32(self, v: int) -> None:
        self.align(4)
        self.buf += struct.pack("<I", v)

    def string(self, s: str) -> None:
        data = s.encode() + b"\x00"
        self.u32(len(data))
        self.buf += data

    def doubles_count(self, n: int) -> None:
        """A float64 sequence's count; its values follow (8-aligned when there are any)."""
        self.u32(n)
        if n:
            self.align(8)


class EffortCommandCdr:
    """sensor_msgs/JointState with ``name`` and ``effort`` only, for fixed joint names, frame_id ''."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = tuple(names)
        w = _Writer()
        w.string("")  # header.frame_id
        w.u32(len(self.names))
        for name in self.names:
            w.string(name)
        w.u32(0)  # position: none
        w.u32(0)  # velocity: none
        w.doubles_count(len(self.names))  # effort
        self._middle = bytes(w.buf)
        self._values = struct.Struct(f"<{len(self.names)}d").pack

    def __call__(self, sec: int, nanosec: int, efforts: Mapping[str, float]) -> bytes:
        """The message stamped (sec, nanosec), with ``efforts[name]`` [N m] for every name (KeyError if one is missing)."""
        values = self._values(*[efforts[k] for k in self.names])
        return b"".join((_ENCAPSULATION, _STAMP.pack(sec, nanosec), self._middle, values))


class TwistStampedCdr:
    """geometry_msgs/TwistStamped of a planar base (linear x, y and angular z) in a fixed frame."""

    def __init__(self, frame_id: str) -> None:
        w = _Writer()
        w.string(frame_id)
        w.align(8)  # twist.linear.x
        self._middle = bytes(w.buf)
        self._values = struct.Struct("<6d").pack

    def __call__(self, sec: int, nanosec: int, vx: float, vy: float, wz: float) -> bytes:
        """The twist (vx, vy [m/s], wz [rad/s]) stamped (sec, nanosec)."""
        values = self._values(vx, vy, 0.0, 0.0, 0.0, wz)
        return b"".join((_ENCAPSULATION, _STAMP.pack(sec, nanosec), self._middle, values))
