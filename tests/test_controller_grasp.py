"""Sec. 6.2 experiment #4 (Fig. 6.8) over DDS: the controller and the simulator (the household scene
with the table) as two processes; the right hand reaches the mug on the table along third-order
polynomials, grasps it, and carries it back to the initial TCP pose while the platform collision
avoidance keeps the base away from the table."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from ros_graph import REPO_ROOT
from sim_helpers import stamp_s, start_controller, start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(300)]


def _xyz(p) -> np.ndarray:
    return np.array([p.x, p.y, p.z])


def _rot(q) -> np.ndarray:
    return pin.Quaternion(q.w, q.x, q.y, q.z).toRotationMatrix()


def _trajectory(points, orientation):
    """wbc_msgs/CartesianTrajectory for right_tcp through (time [s], position) with zero velocities:
    the controller's cubic Hermite interpolation makes each segment a third-order polynomial."""
    from wbc_msgs.msg import CartesianTrajectory, CartesianTrajectoryPoint

    traj = CartesianTrajectory(task="right_tcp")
    for t, pos in points:
        pt = CartesianTrajectoryPoint()
        pt.time_from_start.sec, pt.time_from_start.nanosec = int(t), round((t % 1.0) * 1e9)
        pt.pose.position.x, pt.pose.position.y, pt.pose.position.z = (float(v) for v in pos)
        pt.pose.orientation = orientation
        traj.points.append(pt)
    return traj


def test_reach_grasp_and_carry_the_mug_with_the_platform_kept_off_the_table(launch, graph):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from std_srvs.srv import Trigger
    from wbc_controller.environment import load_environment
    from wbc_controller.model import RobotModel
    from wbc_controller.tasks import PlatformCollisionAvoidance
    from wbc_msgs.msg import CartesianTrajectory

    # the right TCP from the measured joints (/wbc/tcp_pose/*; /tool_poses/right is the mug's frame once held)
    tcp, mug, odom = [], [], []
    graph.node.create_subscription(PoseStamped, "/wbc/tcp_pose/right_tcp", tcp.append, 100)
    graph.node.create_subscription(PoseStamped, "/object_poses/mug", mug.append, 100)
    graph.node.create_subscription(Odometry, "/odom", odom.append, 100)
    diag: dict[str, str] = {}  # the controller's counters: a watchdog hold resets the posture targets
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diag.update(
        {kv.key: kv.value for st in m.status if st.name == "wbc_controller" for kv in st.values}), 10)
    pub = graph.node.create_publisher(CartesianTrajectory, "/cartesian_trajectory", 10)
    grasp = graph.node.create_client(Trigger, "/right_hand/grasp")
    # a 0.5 s watchdog: on this shared 2-core VM the lockstep loop has paused > 50 ms mid-task (one hold,
    # 2026-12-23, the task still done) and 0.34 s before it; the 50 ms watchdog has tests of its own
    ctl = start_controller(launch, graph, state_timeout=0.5)
    start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=2.0", "-p", "aux_decimation:=5")
    graph.spin_until(lambda: len(tcp) > 60 and mug and pub.get_subscription_count(), 60.0, "the loop")
    assert grasp.wait_for_service(timeout_sec=10.0)
    diag.clear()
    graph.spin_until(lambda: "holds" in diag, 5.0, "the controller's diagnostics")
    # a hold while the loop starts restarts nothing of the task
    holds_at_start = diag["holds"]

    # the object frame as the tracking system would give it, and the hand's grasp point in the TCP frame
    robot = RobotModel.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml")
    st = robot.state(robot.neutral())
    tcp_T, grasp_T = st.frame_pose("right_tcp"), st.frame_pose("right_grasp")
    grasp_in_tcp = tcp_T.rotation.T @ (grasp_T.translation - tcp_T.translation)
    start_pose = tcp[-1].pose
    start, R0 = _xyz(start_pose.position), _rot(start_pose.orientation)
    mug0 = _xyz(mug[-1].pose.position)
    goal = mug0 - R0 @ grasp_in_tcp  # TCP target: the hand's grasp point on the mug's, orientation kept
    above = goal + np.array([0.0, 0.0, 0.12])
    t0 = stamp_s(tcp[-1].header.stamp)
    pub.publish(_trajectory([(0.0, start), (3.0, above), (4.5, goal)], start_pose.orientation))
    graph.spin_until(lambda: stamp_s(tcp[-1].header.stamp) > t0 + 5.5, 150.0, "the approach")
    hand = _xyz(tcp[-1].pose.position) + _rot(tcp[-1].pose.orientation) @ grasp_in_tcp
    reach_error = float(np.linalg.norm(hand - mug0))

    future = grasp.call_async(Trigger.Request())
    graph.spin_until(future.done, 20.0, "the grasp service")
    assert future.result().success, f"{future.result().message} (hand {reach_error * 100:.1f} cm from the mug)"
    assert "'mug'" in future.result().message
    t1 = stamp_s(tcp[-1].header.stamp)
    pub.publish(_trajectory([(0.0, goal), (1.5, above), (3.5, start)], start_pose.orientation))
    graph.spin_until(lambda: stamp_s(tcp[-1].header.stamp) > t1 + 4.5, 150.0, "the way back")

    end = tcp[-1].pose
    tcp_error = float(np.linalg.norm(_xyz(end.position) - start))
    rot_error = float(np.linalg.norm(pin.log3(R0.T @ _rot(end.orientation))))
    hand_end = _xyz(end.position) + _rot(end.orientation) @ grasp_in_tcp
    mug_end = _xyz(mug[-1].pose.position)
    carried = float(np.linalg.norm((mug_end - mug0)[:2]))
    in_hand = float(np.linalg.norm(mug_end - hand_end))
    # the platform's distance to the table along the run (the base volumes ride on the base only)
    table = [o for o in load_environment(REPO_ROOT / "config" / "environment.yaml") if o.name == "table"]
    field = PlatformCollisionAvoidance(robot, tuple(table), d0=1.0)
    y = robot.neutral()
    distances, base_path = [], []
    for m in odom[::20]:
        q = m.pose.pose.orientation
        y[:3] = (m.pose.pose.position.x, m.pose.pose.position.y, 2.0 * math.atan2(q.z, q.w))
        distances.append(min(r.min_distance for r in field.distances(robot.state(y))))
        base_path.append(y[:2].copy())
    base_moved = float(max(np.linalg.norm(p - base_path[0]) for p in base_path))
    print(f"exp #4: hand {reach_error * 100:.1f} cm from the mug at the grasp; back at the start pose within "
          f"{tcp_error * 1e3:.1f} mm / {math.degrees(rot_error):.2f} deg; mug carried {carried:.2f} m, "
          f"{in_hand * 100:.1f} cm from the hand; base moved up to {base_moved * 1e3:.0f} mm, closest to the "
          f"table {min(distances):.3f} m; controller holds {holds_at_start} at the start, {diag.get('holds')} at the end")
    assert reach_error < 0.05  # the grasp reach (grasp_distance), asserted by the service too
    assert tcp_error < 0.02 and rot_error < math.radians(3.0)  # the same TCP pose as at the beginning
    assert carried > 0.4 and in_hand < 0.06 and mug_end[2] > 0.6  # the mug came along, off the table
    assert min(distances) > 0.2  # repelled: without the obstacles the base creeps on to < 0.1 m
    # no watchdog hold during the task (a stall): it would restart the targets
    assert diag.get("holds") == holds_at_start, [ln for ln in ctl.output().splitlines() if "watchdog" in ln]
    assert base_moved > 0.02  # the whole body took part


def test_a_bad_environment_file_stops_the_controller_naming_the_key(launch, graph, tmp_path):
    from ros_graph import entry_script

    bad = tmp_path / "environment.yaml"
    bad.write_text("environment:\n  obstacles:\n    - {name: table, extents: [0.8, -0.6, 0.72], position: [0, 0, 0]}\n")
    proc = launch(entry_script("wbc_controller", "controller_node"), "--ros-args", "--params-file",
                  str(REPO_ROOT / "config" / "controller.yaml"), "-p", f"environment_file:={bad}")
    graph.spin_until(lambda: not proc.running, 60.0, "the controller to exit")
    assert proc.proc.returncode == 2
    assert f"{bad}.environment.obstacles[0].extents: side lengths must be > 0" in proc.output()
