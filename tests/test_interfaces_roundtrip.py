"""Every wbc_msgs message, service and action type crosses a real DDS graph between two
processes (this test and tests/nodes/interface_echo.py) with every field value intact."""

from __future__ import annotations

from pathlib import Path

import pytest

pytestmark = [pytest.mark.node, pytest.mark.timeout(90)]

ECHO = Path(__file__).resolve().parent / "nodes" / "interface_echo.py"


def test_samples_set_every_field():
    import interface_samples as samples

    for name, make in samples.MESSAGES.items():
        samples.assert_no_default_fields(make(), name)
    for make in (
        samples.set_hierarchy_request,
        samples.set_hierarchy_response,
        samples.execute_task_goal,
        samples.execute_task_feedback,
        samples.execute_task_result,
    ):
        samples.assert_no_default_fields(make(), make.__name__)


def test_every_message_type_round_trips(launch, graph):
    import interface_samples as samples
    import wbc_msgs.msg
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    echo = launch(ECHO)
    graph.wait_for_node("/interface_echo", process=echo)

    received: dict[str, list] = {name: [] for name in samples.MESSAGES}
    pubs, subs = {}, {}
    for name in samples.MESSAGES:
        msg_type = getattr(wbc_msgs.msg, name)
        pubs[name] = graph.node.create_publisher(msg_type, f"/roundtrip/in/{name}", qos)
        subs[name] = graph.node.create_subscription(
            msg_type, f"/roundtrip/out/{name}", received[name].append, qos
        )
    graph.spin_until(
        lambda: all(p.get_subscription_count() > 0 for p in pubs.values())
        and all(s.get_publisher_count() > 0 for s in subs.values()),
        20.0,
        "the echo node to match every topic",
    )
    for name, make in samples.MESSAGES.items():
        pubs[name].publish(make())
    graph.spin_until(lambda: all(received.values()), 10.0, "every message to come back")

    for name, make in samples.MESSAGES.items():
        assert len(received[name]) == 1, name
        assert received[name][0] == make(), f"{name} changed on the way: {received[name][0]}"


def test_set_hierarchy_service_round_trips(launch, graph):
    import interface_samples as samples
    from wbc_msgs.srv import SetHierarchy

    echo = launch(ECHO)
    graph.wait_for_node("/interface_echo", process=echo)
    seen: list = []
    graph.node.create_subscription(
        SetHierarchy.Request, "/roundtrip/out/SetHierarchy_Request", seen.append, 10
    )
    client = graph.node.create_client(SetHierarchy, "/roundtrip/set_hierarchy")
    graph.spin_until(client.service_is_ready, 20.0, "the SetHierarchy service")
    graph.spin_until(
        lambda: graph.node.count_publishers("/roundtrip/out/SetHierarchy_Request") > 0,
        10.0,
        "the request echo publisher",
    )

    future = client.call_async(samples.set_hierarchy_request())
    graph.spin_until(future.done, 10.0, "the SetHierarchy response")
    graph.spin_until(lambda: bool(seen), 5.0, "the server's copy of the request")

    assert future.result() == samples.set_hierarchy_response()
    assert seen[0] == samples.set_hierarchy_request()


def test_execute_task_action_round_trips(launch, graph):
    import interface_samples as samples
    from action_msgs.msg import GoalStatus
    from rclpy.action import ActionClient
    from wbc_msgs.action import ExecuteTask

    echo = launch(ECHO)
    graph.wait_for_node("/interface_echo", process=echo)
    goals_seen: list = []
    graph.node.create_subscription(
        ExecuteTask.Goal, "/roundtrip/out/ExecuteTask_Goal", goals_seen.append, 10
    )
    client = ActionClient(graph.node, ExecuteTask, "/roundtrip/execute_task")
    graph.spin_until(client.server_is_ready, 20.0, "the ExecuteTask action server")
    graph.spin_until(
        lambda: graph.node.count_publishers("/roundtrip/out/ExecuteTask_Goal") > 0,
        10.0,
        "the goal echo publisher",
    )

    feedback: list = []
    send = client.send_goal_async(samples.execute_task_goal(), feedback_callback=feedback.append)
    graph.spin_until(send.done, 10.0, "the goal to be accepted")
    handle = send.result()
    assert handle.accepted
    result_future = handle.get_result_async()
    graph.spin_until(result_future.done, 10.0, "the ExecuteTask result")
    graph.spin_until(lambda: bool(feedback) and bool(goals_seen), 5.0, "feedback and goal echo")

    wrapped = result_future.result()
    assert wrapped.status == GoalStatus.STATUS_SUCCEEDED
    assert wrapped.result == samples.execute_task_result()
    assert goals_seen[0] == samples.execute_task_goal()
    assert feedback[0].feedback == samples.execute_task_feedback()
    client.destroy()
