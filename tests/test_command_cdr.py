"""The controller's command writers: read back by rclpy as the message meant for every layout (name
and frame lengths shift the alignment of the doubles that follow), and byte for byte what
rmw_fastrtps puts on the wire when rclpy publishes the same message (a raw subscription in this
process receives both)."""

from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import TwistStamped
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from wbc_controller.command_cdr import EffortCommandCdr, TwistStampedCdr

pytestmark = pytest.mark.timeout(60)

FRAMES = ["", "a", "ab", "abc", "base", "base_link", "odom_frame"]  # every string length mod 4 and mod 8
STAMPS = [(0, 0), (1, 999_999_999), (-3, 5), (2**31 - 1, 123)]


def _effort_cases(rng, n_joints: int):
    for last in FRAMES:  # the last name's length decides where the doubles start
        names = [f"joint_{k}" for k in range(n_joints - 1)] + ([last or "j"] if n_joints else [])
        for sec, nanosec in STAMPS:
            efforts = {k: float(v) for k, v in zip(names, rng.normal(scale=50.0, size=n_joints))}
            msg = JointState(name=names, effort=list(efforts.values()))
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
            yield msg, EffortCommandCdr(names)(sec, nanosec, dict(reversed(efforts.items())))  # by name, not order


def _twist_cases(rng):
    for frame in FRAMES:
        for sec, nanosec in STAMPS:
            vx, vy, wz = (float(v) for v in rng.normal(size=3))
            msg = TwistStamped()
            msg.header.frame_id = frame
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
            msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z = vx, vy, wz
            yield msg, TwistStampedCdr(frame)(sec, nanosec, vx, vy, wz)


@pytest.mark.parametrize("n_joints", [0, 1, 2, 3, 7, 17])
def test_effort_command_reads_back_as_meant_for_every_alignment(n_joints):
    for msg, data in _effort_cases(np.random.default_rng(n_joints), n_joints):
        assert deserialize_message(data, JointState) == msg


def test_twist_reads_back_as_meant_for_every_frame():
    for msg, data in _twist_cases(np.random.default_rng(1)):
        assert deserialize_message(data, TwistStamped) == msg


def test_effort_command_names_a_missing_joint():
    write = EffortCommandCdr(["a", "b"])
    with pytest.raises(KeyError, match="'b'"):
        write(0, 0, {"a": 1.0})


def test_the_bytes_are_those_rclpy_s_publication_puts_on_the_wire(graph):
    rng = np.random.default_rng(2)
    cases = {JointState: [c for n in (1, 2, 3, 17) for c in _effort_cases(rng, n)], TwistStamped: list(_twist_cases(rng))}
    got: dict[type, list[bytes]] = {t: [] for t in cases}
    pubs = {}
    for t in cases:
        topic = f"/wire_{t.__name__}"
        graph.node.create_subscription(t, topic, got[t].append, 1000, raw=True)
        pubs[t] = graph.node.create_publisher(t, topic, 1000)
    graph.spin_until(lambda: all(p.get_subscription_count() for p in pubs.values()), 20.0, "the raw subscriptions")
    for t, pairs in cases.items():
        for msg, _ in pairs:
            pubs[t].publish(msg)  # rclpy's conversion and rmw_fastrtps' serialization
    graph.spin_until(lambda: all(len(got[t]) == len(cases[t]) for t in cases), 20.0, "every publication")
    for t, pairs in cases.items():
        for (msg, ours), wire in zip(pairs, got[t]):
            assert ours == wire, (t.__name__, msg.header.frame_id, list(getattr(msg, "name", [])))
