"""The controller node in process, fed serialized states by hand (its subscriptions are raw).

The watchdog with its timing controlled: compute is slowed down to 80 ms (the first cycle takes
~20 ms, several times that on a loaded machine). Right after such a cycle the next state may still
wait in the executor's queue behind the watchdog's timer, so the watchdog gives it one period; a
state that really stays away is still caught after the timeout.

Malformed state bytes: counted, reported with the reason, never computed on.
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
    from rclpy.experimental import EventsExecutor
    from wbc_controller.controller_node import ControllerNode

    isolate_dds()
    context = Context()
    rclpy.init(context=context, args=["--ros-args", "--params-file", str(REPO_ROOT / "config" / "controller.yaml"),
                                      "-p", f"robot_yaml:={REPO_ROOT / 'config/robots/justin.yaml'}",
                                      "-p", f"hierarchy_file:={REPO_ROOT / 'config/hierarchies/justin_default.yaml'}",
                                      "-p", f"environment_file:={REPO_ROOT / 'config/environment.yaml'}"])
    n = ControllerNode(context=context)
    executor = EventsExecutor(context=context)  # as the node's main(): a state's cycle is a task queued on it
    executor.add_node(n)
    try:
        yield n
    finally:
        executor.shutdown()
        n.destroy_node()
        rclpy.shutdown(context=context)


def _state_messages(stamp_ns: int):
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
    return js, od


def _feed_state(node, stamp_ns: int) -> None:
    from rclpy.serialization import serialize_message

    js, od = _state_messages(stamp_ns)
    node._on_odom(serialize_message(od))
    node._on_joint_states(serialize_message(js))
    _run_cycle(node)


def _run_cycle(node) -> None:
    """Spin the node's executor until the cycle queued for the state fed is done."""
    assert node._cycle_task is not None, "no cycle was queued"
    node.executor.spin_until_future_complete(node._cycle_task, timeout_sec=10.0)
    assert node._cycle_task.done(), "the queued cycle did not run within 10 s"
    if node.failure is not None:
        raise node.failure


def test_an_exception_in_the_cycle_is_kept_for_main_not_left_in_the_executor(node, monkeypatch):
    """rclpy 7.1.5's events executor crashes the process (SIGSEGV) on a task that raised."""

    def broken(*_args, **_kwargs):
        raise RuntimeError("a bug in the cycle")

    monkeypatch.setattr(node.ctl, "command", broken)
    with pytest.raises(RuntimeError, match="a bug in the cycle"):
        _feed_state(node, 1_000_000)  # spins the executor: the process is still here
    assert node._cycle_task.done() and node._cycle_task.exception() is None
    assert node._counts["cycles"] == 0


def test_a_slow_cycle_does_not_trip_the_watchdog_but_missing_state_does(node, monkeypatch):
    command = node.ctl.command

    def slow(*args, **kwargs):
        time.sleep(SLOW_CYCLE)
        return command(*args, **kwargs)

    monkeypatch.setattr(node.ctl, "command", slow)
    for timer in node.timers:  # the test calls the watchdog itself, at chosen times
        timer.cancel()
    _feed_state(node, 1_000_000)
    assert node._counts["cycles"] == 1
    node._watchdog()  # at once after the cycle: the state is SLOW_CYCLE old, but the next may be queued
    assert node._holding_reason == "" and node._counts["holds"] == 0
    time.sleep(node.state_timeout + 0.01)  # no state comes
    node._watchdog()
    assert node._holding_reason.startswith("no state for") and node._counts["holds"] == 1


def test_malformed_state_bytes_are_counted_with_the_reason_and_never_computed(node):
    import math

    from rclpy.serialization import serialize_message

    js, od = _state_messages(1_000_000)
    bad_odom = serialize_message(od)
    od.twist.twist.angular.z = math.nan
    cases = [
        ("joint_states", serialize_message(js)[:40], "joint_states: sensor_msgs/JointState: name[0] is not a NUL-terminated string"),
        ("joint_states", b"\x00\x00" + serialize_message(js)[2:], "encapsulation 0000"),
        ("odom", serialize_message(od), "odom: non-finite values"),
        ("odom", bad_odom[:100], "odom: nav_msgs/Odometry: 100 bytes, too short for pose and twist"),
    ]
    js.position = js.position[:-1]
    cases.append(("joint_states", serialize_message(js), "joint_states: lengths differ"))
    for n, (topic, raw, reason) in enumerate(cases, start=1):
        (node._on_joint_states if topic == "joint_states" else node._on_odom)(raw)
        assert node._counts["malformed_states"] == n and reason in node._last_rejection, node._last_rejection
    _feed_state(node, 2_000_000)  # none was stored: the first good state is computed
    assert node._counts["cycles"] == 1 and node._counts["holds"] == 0


def test_a_reporting_cycle_publishes_its_command_before_it_computes_its_report(node, monkeypatch):
    """Every ``publish_decimation``-th cycle publishes storages and task reports; their cost comes
    after that cycle's command is out (``command`` then ``cycle_report``), the others compute none."""
    events = []
    publish, cycle_report = node.pub_cmd.publish, node.ctl.cycle_report

    def published(msg):
        events.append("command")
        publish(msg)

    def reported():
        events.append("report")
        return cycle_report()

    monkeypatch.setattr(node.pub_cmd, "publish", published)
    monkeypatch.setattr(node.ctl, "cycle_report", reported)
    for k in range(1, 2 * node.decimation + 1):
        _feed_state(node, k * 1_000_000)
    assert node._counts["cycles"] == 2 * node.decimation and node.decimation == 10  # config/controller.yaml
    expected = (["command"] * (node.decimation - 1) + ["command", "report"]) * 2
    assert events == expected
