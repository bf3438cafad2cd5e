"""The controller's CDR readers against rclpy's own serialization: same values for every layout
(string lengths shift the alignment), and a clear CdrError, never a wrong value, for bad bytes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from wbc_controller.state_cdr import CdrError, read_joint_state, read_odometry

pytestmark = pytest.mark.timeout(60)

FRAMES = ["", "a", "ab", "abc", "base", "odom_frame"]  # every string length mod 4 and mod 8


def joint_state(rng, names, frame="", n_vel=None, n_eff=3) -> JointState:
    n = len(names)
    m = JointState(name=list(names), position=list(rng.normal(size=n)),
                   velocity=list(rng.normal(size=n if n_vel is None else n_vel)), effort=list(rng.normal(size=n_eff)))
    m.header.frame_id = frame
    m.header.stamp.sec, m.header.stamp.nanosec = int(rng.integers(0, 2**31)), int(rng.integers(0, 10**9))
    return m


def odometry(rng, frame="", child="") -> Odometry:
    m = Odometry()
    m.header.frame_id, m.child_frame_id = frame, child
    m.header.stamp.sec, m.header.stamp.nanosec = -3, 999_999_999
    p, q = m.pose.pose.position, m.pose.pose.orientation
    p.x, p.y, p.z = rng.normal(size=3)
    q.x, q.y, q.z, q.w = rng.normal(size=4)
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = rng.normal(size=6)
    m.pose.covariance = rng.normal(size=36)
    m.twist.covariance = rng.normal(size=36)
    return m


@pytest.mark.parametrize("frame", FRAMES)
def test_joint_state_values_equal_what_was_serialized(frame):
    rng = np.random.default_rng(len(frame))
    for names in ([], ["j"], ["ab", "c", "defg", "hijkl", "é"], [f"arm_{i}" for i in range(17)]):
        for n_vel in (0, len(names)):
            m = joint_state(rng, names, frame, n_vel)
            v = read_joint_state(serialize_message(m))
            assert (v.sec, v.nanosec) == (m.header.stamp.sec, m.header.stamp.nanosec)
            assert v.name == tuple(names)
            assert v.position.tolist() == list(m.position) and v.velocity.tolist() == list(m.velocity)
            assert not v.position.flags.writeable  # views into the message bytes


@pytest.mark.parametrize("frame", FRAMES)
def test_odometry_values_equal_what_was_serialized(frame):
    rng = np.random.default_rng(7 + len(frame))
    for child in FRAMES:
        m = odometry(rng, frame, child)
        v = read_odometry(serialize_message(m))
        p, q, tw = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
        assert (v.sec, v.nanosec) == (-3, 999_999_999)
        assert v.position.tolist() == [p.x, p.y, p.z] and v.orientation.tolist() == [q.x, q.y, q.z, q.w]
        assert v.linear.tolist() == [tw.linear.x, tw.linear.y, tw.linear.z]
        assert v.angular.tolist() == [tw.angular.x, tw.angular.y, tw.angular.z]


def test_names_are_decoded_once_while_they_stay_the_same():
    rng = np.random.default_rng(1)
    names = [f"joint_{i}" for i in range(17)]
    first = read_joint_state(serialize_message(joint_state(rng, names, "base")))
    again = read_joint_state(serialize_message(joint_state(rng, names, "base")), first)
    assert again.name is first.name  # reused, not decoded again
    other = [f"joint_{i}" for i in range(16)] + ["joint_X"]  # same lengths, one byte differs
    changed = read_joint_state(serialize_message(joint_state(rng, other, "base")), first)
    assert changed.name == tuple(other)
    moved = read_joint_state(serialize_message(joint_state(rng, names, "base_link")), first)  # block elsewhere
    assert moved.name == first.name
    fewer = read_joint_state(serialize_message(joint_state(rng, names[:5], "base")), first)
    assert fewer.name == tuple(names[:5]) and fewer.position.size == 5


def test_every_truncation_is_an_error_or_the_full_values():
    """A cut message never yields other values, nor a foreign exception (IndexError, struct.error)."""
    rng = np.random.default_rng(2)
    js = serialize_message(joint_state(rng, ["a", "bcd", "efghi"], "xy"))
    full = read_joint_state(js)
    od = serialize_message(odometry(rng, "odom", "base"))
    full_od = read_odometry(od)
    errors = 0
    for cut in range(len(js)):
        try:
            v = read_joint_state(js[:cut])
        except CdrError:
            errors += 1
            continue
        assert v.name == full.name and np.array_equal(v.position, full.position)
        assert np.array_equal(v.velocity, full.velocity)
    assert errors >= len(js) - (4 + 4 + 3 * 8)  # only cuts inside the efforts (count, padding, 3 values: not read) parse
    for cut in range(len(od)):
        try:
            v = read_odometry(od[:cut])
        except CdrError:
            continue
        assert cut > len(od) - 8 * 36 - 1  # only cuts inside the twist covariance (not read) parse
        assert np.array_equal(v.angular, full_od.angular)


def test_foreign_bytes_name_the_problem():
    rng = np.random.default_rng(3)
    js = bytearray(serialize_message(joint_state(rng, ["a", "b"])))
    with pytest.raises(CdrError, match="encapsulation 0000"):
        read_joint_state(bytes([0, 0]) + bytes(js[2:]))  # big-endian CDR
    with pytest.raises(CdrError, match="too short"):
        read_odometry(b"\x00\x01\x00\x00")
    bad = bytearray(js)
    bad[4 + 8] = 250  # header.frame_id claims 250 bytes, more than the message
    with pytest.raises(CdrError, match="frame_id"):
        read_joint_state(bytes(bad))
    utf = serialize_message(joint_state(rng, ["ab"]))
    i = utf.index(b"ab\x00")
    with pytest.raises(CdrError, match="UTF-8"):
        read_joint_state(utf[:i] + b"\xff\xfe" + utf[i + 2:])
    nan = joint_state(rng, ["a"])
    nan.position = [math.nan]
    assert math.isnan(read_joint_state(serialize_message(nan)).position[0])  # values are the caller's to check
