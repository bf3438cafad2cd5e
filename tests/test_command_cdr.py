"""The controller's command writers against rclpy's own serialization, for every layout (name and
frame lengths shift the alignment of the doubles that follow): as long as rclpy's bytes and read
back by rclpy as the message meant. (Not byte for byte: Fast CDR leaves its padding bytes as it
finds them.)"""

from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import TwistStamped
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from wbc_controller.command_cdr import EffortCommandCdr, TwistStampedCdr

pytestmark = pytest.mark.timeout(60)

FRAMES = ["", "a", "ab", "abc", "base", "base_link", "odom_frame"]  # every string length mod 4 and mod 8
STAMPS = [(0, 0), (1, 999_999_999), (-3, 5), (2**31 - 1, 123)]


@pytest.mark.parametrize("n_joints", [0, 1, 2, 3, 7, 17])
def test_effort_command_reads_back_as_meant_for_every_alignment(n_joints):
    rng = np.random.default_rng(n_joints)
    for last in FRAMES:  # the last name's length decides where the doubles start
        names = [f"joint_{k}" for k in range(n_joints - 1)] + ([last or "j"] if n_joints else [])
        write = EffortCommandCdr(names)
        for sec, nanosec in STAMPS:
            efforts = {k: float(v) for k, v in zip(names, rng.normal(scale=50.0, size=n_joints))}
            expected = JointState(name=names, effort=list(efforts.values()))
            expected.header.stamp.sec, expected.header.stamp.nanosec = sec, nanosec
            data = write(sec, nanosec, dict(reversed(efforts.items())))  # by name, not by order
            assert len(data) == len(serialize_message(expected))
            back = deserialize_message(data, JointState)
            assert list(back.name) == names and list(back.effort) == list(efforts.values())
            assert (back.header.stamp.sec, back.header.stamp.nanosec) == (sec, nanosec)
            assert len(back.position) == 0 and len(back.velocity) == 0


def test_effort_command_names_a_missing_joint():
    write = EffortCommandCdr(["a", "b"])
    with pytest.raises(KeyError, match="'b'"):
        write(0, 0, {"a": 1.0})


@pytest.mark.parametrize("frame", FRAMES)
def test_twist_reads_back_as_meant_for_every_frame(frame):
    rng = np.random.default_rng(len(frame))
    write = TwistStampedCdr(frame)
    for sec, nanosec in STAMPS:
        vx, vy, wz = (float(v) for v in rng.normal(size=3))
        expected = TwistStamped()
        expected.header.frame_id = frame
        expected.header.stamp.sec, expected.header.stamp.nanosec = sec, nanosec
        expected.twist.linear.x, expected.twist.linear.y, expected.twist.angular.z = vx, vy, wz
        data = write(sec, nanosec, vx, vy, wz)
        assert len(data) == len(serialize_message(expected))
        back = deserialize_message(data, TwistStamped)
        assert back.header.frame_id == frame and (back.twist.linear.x, back.twist.linear.y) == (vx, vy)
        assert (back.twist.linear.z, back.twist.angular.x, back.twist.angular.y, back.twist.angular.z) == (0, 0, 0, wz)
