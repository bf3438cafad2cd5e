"""The controller node's watchdog in process, with its timing controlled: a slow cycle is not stale state.

The node is built from config/controller.yaml and fed one state by hand; its compute is slowed down to
80 ms (the first cycle takes ~20 ms, several times that on a loaded machine). Right after such a cycle
the next state may still wait in the executor's queue behind the watchdog's timer, so the watchdog
gives it one period; a state that really stays away is still caught after the timeout.
"""

from __future__ import annotations

import time

import pytest
from ros_graph import REPO_ROOT, isolate_dds

pytestmark = pytest.mark.timeout(60)

SLOW_CYCLE = 0.08  # [s], > state_timeout (0.05 s in config/controller.yaml)


@pytest.fixture
def node():
    import rclpy
    from rclpy.context import Context
    from wbc_controller.controller_node import ControllerNode

    isolate_dds()
    context = Context()
    rclpy.init(context=context, args=["--ros-args", "--params-file", str(REPO_ROOT / "config" / "controller.yaml"),
                                      "-p", f"robot_yaml:={REPO_ROOT / 'config/robots/justin.yaml'}",
                                      "-p", f"hierarchy_file:={REPO_ROOT / 'config/hierarchies/justin_default.yaml'}",
                                      "-p", f"environment_file:={REPO_ROOT / 'config/environment.yaml'}"])
    n = ControllerNode(context=context)
    try:
        yield n
    finally:
        n.destroy_node()
        rclpy.shutdown(context=context)


def _feed_state(node, stamp_ns: int) -> None:
    from justin_sim import SimConfig, Simulator
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState

    s = Simulator(SimConfig(scene="robot")).state(include_tools=False)
    js = JointState(name=list(s.joint_names), position=[float(v) for v in s.position],
                    velocity=[0.0] * len(s.joint_names), effort=[0.0] * len(s.joint_names))
    js.header.stamp.sec, js.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    od = Odometry()
    od.header.stamp = js.header.stamp
    od.pose.pose.orientation.w = 1.0
    node._on_odom(od)
    node._on_joint_states(js)


def test_a_slow_cycle_does_not_trip_the_watchdog_but_missing_state_does(node, monkeypatch):
    compute = node.ctl.compute

    def slow(*args, **kwargs):
        time.sleep(SLOW_CYCLE)
        return compute(*args, **kwargs)

    monkeypatch.setattr(node.ctl, "compute", slow)
    _feed_state(node, 1_000_000)
    assert node._counts["cycles"] == 1
    node._watchdog()  # at once after the cycle: the state is SLOW_CYCLE old, but the next may be queued
    assert node._holding_reason == "" and node._counts["holds"] == 0
    time.sleep(node.state_timeout + 0.01)  # no state comes
    node._watchdog()
    assert node._holding_reason.startswith("no state for") and node._counts["holds"] == 1
