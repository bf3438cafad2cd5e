"""task_planner node with the real justin_sim and wbc_controller nodes (lockstep), from an
ExecuteTask goal to its result: a bad task file is rejected, then a short task runs end to end."""

from __future__ import annotations

import itertools
import time

import numpy as np
import pytest
from ros_graph import REPO_ROOT, entry_script
from sim_helpers import stamp_s, start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(300)]

DATA = REPO_ROOT / "tests" / "data" / "planner"


def start_stack(launch, graph):
    ctl = launch(entry_script("wbc_controller", "controller_node"), "--ros-args", "--params-file",
                 str(REPO_ROOT / "config" / "controller.yaml"), "-p", "state_timeout:=0.5")
    graph.wait_for_node("/wbc_controller", timeout=40.0, process=ctl)
    planner = launch(entry_script("task_planner", "planner_node"), "--ros-args", "--params-file",
                     str(REPO_ROOT / "config" / "planner.yaml"))
    graph.wait_for_node("/task_planner", timeout=30.0, process=planner)
    start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=2.0",
              "-p", "scene:=scene", "-p", "attach_tools:=['right:wiper']", "-p", "aux_decimation:=10")
    return planner


def send_goal(graph, client, *, task_name="", task_file="", timeout=200.0, cancel_in_phase=""):
    from wbc_msgs.action import ExecuteTask

    feedback = []
    goal = ExecuteTask.Goal(task_name=task_name, task_file=task_file)
    fut = client.send_goal_async(goal, feedback_callback=lambda m: feedback.append(m.feedback))
    graph.spin_until(fut.done, 20.0, "the goal to be accepted")
    handle = fut.result()
    assert handle.accepted
    res = handle.get_result_async()
    if cancel_in_phase:
        graph.spin_until(lambda: any(f.phase == cancel_in_phase for f in feedback), timeout, cancel_in_phase)
        cancel = handle.cancel_goal_async()
        graph.spin_until(cancel.done, 20.0, "the cancel response")
    graph.spin_until(res.done, timeout, "the ExecuteTask result")
    return res.result(), feedback


def test_bad_file_rejected_then_short_task_completes(launch, graph):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from rclpy.action import ActionClient
    from wbc_msgs.action import ExecuteTask
    from wbc_msgs.msg import CartesianTrajectory

    decisions, truth, trajs = [], [], []

    def on_diag(msg):
        for s in msg.status:
            kv = {v.key: v.value for v in s.values}
            if s.name == "task_planner" and kv.get("decision") != "status":
                decisions.append((kv.get("decision"), s.level, s.message))

    graph.node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 100)
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", truth.append, 1000)
    graph.node.create_subscription(CartesianTrajectory, "/cartesian_trajectory", trajs.append, 100)
    model: list = []  # the wiper's frame from the measured joints (the controller's model + the tool's tcp)
    graph.node.create_subscription(PoseStamped, "/wbc/tcp_pose/wiper", model.append, 1000)
    client = ActionClient(graph.node, ExecuteTask, "/execute_task")
    start_stack(launch, graph)
    assert client.wait_for_server(timeout_sec=20.0)

    # 1) a bad file: rejected with file, key path and problem; the node keeps serving
    bad = DATA / "bad_negative_stiffness.yaml"
    result = send_goal(graph, client, task_file=str(bad), timeout=30.0)[0].result
    print(f"bad file: {result.reason}")
    assert not result.success
    assert result.reason == (f"invalid task file: {bad}: hierarchy.levels[0].tasks[0].stiffness[2]: "
                             "-1000.0 must be finite and > 0")
    result = send_goal(graph, client, task_name="no_such_task", timeout=30.0)[0].result
    assert not result.success and "unknown task 'no_such_task'; known: ['broom', 'mug', 'window']" in result.reason

    # 2) the short task, end to end
    wall = time.monotonic()
    wrapped, feedback = send_goal(graph, client, task_file=str(DATA / "short_air_stroke.yaml"))
    result = wrapped.result
    wall = time.monotonic() - wall
    graph.spin_for(0.5)
    kinds = [d[0] for d in decisions]
    print(f"short task: success={result.success}, reason={result.reason!r}, {result.duration:.2f} s sim, "
          f"{wall:.1f} s wall; decisions {kinds}")
    assert result.success, result.reason
    assert result.reason == "completed: all phases converged (short_air_stroke)"
    assert 1.5 < result.duration < 15.0
    exec_kinds = kinds[kinds.index("hierarchy", 1):]  # after the two rejected goals
    assert exec_kinds == ["hierarchy", "start", "phase", "converged", "phase", "converged", "phase",
                          "converged", "phase", "converged", "success"]
    # feedback: phases in order, progress non-decreasing, storage functions of the task's hierarchy
    phases = [f.phase for f in feedback]
    seen = [p for k, p in enumerate(phases) if k == 0 or p != phases[k - 1]]
    assert seen == ["approach", "contact", "execute", "retreat"][: len(seen)] and len(seen) >= 3
    progress = [f.progress for f in feedback]
    assert all(b >= a - 1e-9 for a, b in itertools.pairwise(progress))
    assert feedback[-1].storage_functions.hierarchy == "short_air_stroke"
    assert [lv.name for lv in feedback[-1].storage_functions.levels] == ["task_execution", "posture"]
    # the trajectories went to the wiper task; the measured tool frame followed the stroke
    wiper = [m for m in trajs if m.task == "wiper"]
    assert len(wiper) == 4
    stroke = wiper[2]
    p_cmd = np.array([[pt.pose.position.x, pt.pose.position.y, pt.pose.position.z] for pt in stroke.points])
    p_true = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in truth])
    t_true = np.array([stamp_s(m.header.stamp) for m in truth])
    # the commanded points are tool-frame poses (the controller acts on the wiper's frame itself)
    tool_start_cmd, tool_end_cmd = p_cmd[0], p_cmd[-1]
    d_start_end = np.linalg.norm(tool_end_cmd - tool_start_cmd)
    err_start = np.linalg.norm(p_true - tool_start_cmd, axis=1).min()
    err_end = np.linalg.norm(p_true - tool_end_cmd, axis=1).min()
    p_model = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in model])
    model_end = np.linalg.norm(p_model - tool_end_cmd, axis=1).min()
    truth_vs_model = np.linalg.norm(p_true[-1] - p_model[-1])
    print(f"stroke: commanded tool travel {d_start_end:.4f} m; closest measured tool frame to the stroke start "
          f"{err_start * 1e3:.1f} mm, to its end {err_end * 1e3:.1f} mm; model tool frame to its commanded end "
          f"{model_end * 1e3:.1f} mm, to the ground truth at the end {truth_vs_model * 1e3:.1f} mm; "
          f"{len(t_true)} ground-truth poses over {t_true[-1] - t_true[0]:.2f} s")
    assert d_start_end == pytest.approx(0.05, abs=1e-6)
    # a phase ends when S < 0.1 J for 0.2 s: with 500 N/m along the tool y that admits ~2 cm, and the
    # controller does not model the wiper's 0.23 kg
    assert model_end < 0.015 and err_start < 0.02 and err_end < 0.02  # measured 8.0, 13.9, 8.0 mm
    assert truth_vs_model < 0.005  # the tcp parameters are the simulator's wiper frame (5 ms of lag allowed)

    # 3) the same task again, canceled during its contact phase: held, reported as canceled
    from action_msgs.msg import GoalStatus

    n_before = len(trajs)
    wrapped, feedback = send_goal(graph, client, task_file=str(DATA / "short_air_stroke.yaml"),
                                  cancel_in_phase="contact")
    print(f"canceled: status {wrapped.status}, reason {wrapped.result.reason!r}")
    assert wrapped.status == GoalStatus.STATUS_CANCELED
    assert not wrapped.result.success and wrapped.result.reason == "canceled by the client"
    graph.spin_for(0.5)
    hold = trajs[-1]
    assert len(trajs) > n_before and hold.task == "wiper" and len(hold.points) == 1  # the hold trajectory


@pytest.mark.parametrize("name", ["mug", "window", "broom"])
def test_hierarchy_message_is_what_the_controller_validates(name):
    """planner_node.hierarchy_msg -> wbc_controller's spec_from_msg gives back the planner's spec."""
    from task_planner import RobotInfo, load_task
    from task_planner.planner_node import hierarchy_msg
    from wbc_controller.controller_node import spec_from_msg

    task = load_task(REPO_ROOT / "config" / "tasks" / f"{name}.yaml",
                     RobotInfo.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml"))
    assert spec_from_msg(hierarchy_msg(task.hierarchy_mapping)) == task.hierarchy
