"""wbc_controller node with the real justin_sim node over DDS (both from their entry scripts)."""

from __future__ import annotations

import math
import os
import re
import signal
import time
from itertools import pairwise

import numpy as np
import pytest
from sim_helpers import STATE_TIMEOUT, stamp_s, start_controller, start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(180)]


def lockstep_sim(launch, graph):
    return start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=2.0",
                     "-p", "scene:=empty", "-p", "aux_decimation:=5")


def test_right_tcp_step_response_settles_within_half_a_second(launch, graph):
    """Sec. 6.2 experiment #1: Delta x = 0.2 m, k_tra = 500 N/m (config/hierarchies/justin_default.yaml)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PointStamped, PoseStamped
    from visualization_msgs.msg import Marker, MarkerArray
    from wbc_msgs.msg import CartesianTrajectory, CartesianTrajectoryPoint

    truth: list = []
    commanded: list = []
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", truth.append, 100)
    graph.node.create_subscription(PoseStamped, "/wbc/tcp_pose/right_tcp", commanded.append, 100)
    pub = graph.node.create_publisher(CartesianTrajectory, "/cartesian_trajectory", 10)
    markers: list = []
    icrs: list = []
    graph.node.create_subscription(MarkerArray, "/wbc/collision_markers", markers.append, 10)
    graph.node.create_subscription(PointStamped, "/wbc/icr", icrs.append, 100)
    diag: dict[str, str] = {}
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diag.update(
        {kv.key: kv.value for st in m.status if st.name == "wbc_controller" for kv in st.values}), 10)
    start_controller(launch, graph)
    lockstep_sim(launch, graph)
    graph.spin_until(lambda: len(truth) > 100 and commanded, 60.0, "0.5 s of closed-loop lockstep")
    p0 = truth[-1].pose.position
    start = np.array([p0.x, p0.y, p0.z])
    goal = start + np.array([0.2, 0.0, 0.0])
    t_step = stamp_s(truth[-1].header.stamp)
    traj = CartesianTrajectory(task="right_tcp")
    point = CartesianTrajectoryPoint()
    point.pose.position.x, point.pose.position.y, point.pose.position.z = (float(v) for v in goal)
    point.pose.orientation = commanded[-1].pose.orientation  # keep the orientation
    traj.points = [point]
    pub.publish(traj)
    graph.spin_until(lambda: stamp_s(truth[-1].header.stamp) > t_step + 1.5, 90.0, "1.5 s after the step")

    t = np.array([stamp_s(m.header.stamp) for m in truth]) - t_step
    p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in truth])
    err = np.linalg.norm(p - goal, axis=1)
    after = t > 0.05
    e_half = err[after & (t <= 0.5)][-1]
    e_end = err[t > 1.4].mean()
    print(f"TCP error: start 0.200 m, at 0.5 s {e_half:.4f} m, final {e_end:.4f} m, "
          f"overshoot {max(0.0, (p[after, 0] - goal[0]).max()):.4f} m")
    assert e_end < 0.03  # PD impedance: a small steady-state error remains (Sec. 6.2)
    assert abs(e_half - e_end) < 0.01  # settled within 0.5 s (Fig. 6.4)
    # the collision model for viewers: 27 volumes (capsules as cylinder + 2 spheres) and a pair list
    volumes = [m for m in markers[-1].markers if m.ns == "collision_volumes"]
    assert sum(m.type == Marker.CYLINDER for m in volumes) + sum(m.type == Marker.SPHERE for m in volumes) >= 27
    assert next(m for m in markers[-1].markers if m.ns == "active_pairs").type == Marker.LINE_LIST
    boxes = {m.text: m for m in markers[-1].markers if m.ns == "obstacles"}  # config/environment.yaml
    assert set(boxes) == {"table", "window"} and boxes["table"].type == Marker.CUBE
    assert (boxes["table"].scale.x, boxes["table"].scale.y, boxes["table"].pose.position.y) == (0.8, 0.6, -1.05)
    assert icrs and all(math.isfinite(m.point.x) and math.isfinite(m.point.y) for m in icrs)  # the base moved
    # the node's own cycle statistics (last 1000 cycles): ordered, and the last cycle within them
    cyc = {k: float(diag[f"cycle_time_{k}_ms"]) for k in ("median", "p99", "max")}
    print(f"controller cycle in the node: {cyc} ms over {diag['cycles']} cycles")
    assert int(diag["cycles"]) > 1000 and 0.0 < cyc["median"] <= cyc["p99"] <= cyc["max"] < 1e3
    assert 0.0 < float(diag["cycle_time_ms"]) <= cyc["max"]


BURST = 40  # states published back to back


def test_watchdog_holds_within_timeout_resumes_and_answers_the_newest_state(launch, graph):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from justin_sim import SimConfig, Simulator
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState

    sim = Simulator(SimConfig(scene="robot"))  # a realistic state to publish ourselves
    s = sim.state(include_tools=False)
    pub_js = graph.node.create_publisher(JointState, "/joint_states", 10)
    pub_odom = graph.node.create_publisher(Odometry, "/odom", 10)
    cmds: list = []
    errors: list = []

    def on_cmd(msg):
        cmds.append((time.monotonic(), stamp_s(msg.header.stamp)))

    def on_diag(msg):
        if msg.status[0].name == "wbc_controller" and msg.status[0].level == DiagnosticStatus.ERROR:
            errors.append((time.monotonic(), msg.status[0].message))

    graph.node.create_subscription(JointState, "/joint_effort_command", on_cmd, 100)
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    start_controller(launch, graph)
    graph.spin_until(lambda: pub_js.get_subscription_count() and pub_odom.get_subscription_count(), 20.0,
                     "the controller's subscriptions")

    sent: list[float] = []  # wall time of every published state

    def publish_states(k0: int, n: int, period: float = 0.01) -> float:
        last = 0.0
        for k in range(k0, k0 + n):
            sec, nsec = divmod(k * 1_000_000, 1_000_000_000)
            js = JointState(name=list(s.joint_names), position=[float(v) for v in s.position],
                            velocity=[0.0] * len(s.joint_names), effort=[0.0] * len(s.joint_names))
            js.header.stamp.sec, js.header.stamp.nanosec = sec, nsec
            od = Odometry()
            od.header.stamp = js.header.stamp
            od.pose.pose.orientation.w = 1.0
            pub_js.publish(js)
            pub_odom.publish(od)
            last = time.monotonic()
            sent.append(last)
            if period:
                graph.spin_for(period)  # 100 Hz: no backlog even when a cycle takes several ms on a loaded machine
        return last

    def unexplained(t0: float, t1: float) -> list:
        """ERRORs between t0 and t1 that no gap of >= STATE_TIMEOUT in our own publishing explains (a loaded
        machine may stall this process: then the state is really missing; a slow cycle of the controller is not)."""
        gaps = [(a, b) for a, b in pairwise(sent) if b - a >= STATE_TIMEOUT]
        return [e for e in errors if t0 < e[0] < t1 and not any(a + STATE_TIMEOUT <= e[0] <= b + 0.1 for a, b in gaps)]

    last = publish_states(1, 100)
    graph.spin_until(lambda: len(cmds) >= 50, 10.0, "commands for the published states")
    n_before = len(cmds)
    graph.spin_until(lambda: any(e[0] > last for e in errors), 5.0, "the watchdog ERROR")
    assert not unexplained(0.0, last)  # while states flow: no ERROR
    first = next(e for e in errors if e[0] > last)
    delay = first[0] - last
    holds = [c for c in cmds[n_before - 1:] if c[0] > last]
    print(f"watchdog: ERROR {delay * 1e3:.1f} ms after the last state (timeout {STATE_TIMEOUT * 1e3:.0f} ms)")
    assert "watchdog" in first[1]
    assert STATE_TIMEOUT <= delay < STATE_TIMEOUT + 0.010 + 0.010  # timeout + 10 ms (+ DDS/scheduling slack)
    assert holds and holds[0][1] == pytest.approx(0.1)  # the hold command, stamped with the last state
    # recovery: while states flow again, commands come back and no ERROR is reported
    t_resume = time.monotonic()
    t_end = publish_states(1000, 200)
    graph.spin_until(lambda: cmds[-1][1] > 1.19, 10.0, "commands for the new states")
    assert not unexplained(t_resume + 0.3, t_end)
    assert len([c for c in cmds if c[0] > t_resume]) >= 150
    # states faster than the node can compute (a burst, back to back): it answers the newest, not a backlog
    publish_states(2000, BURST, period=0.0)
    newest = (2000 + BURST - 1) * 1e-3
    t_burst = sent[-1]  # no state follows the burst: the watchdog holds after it
    graph.spin_until(lambda: any(e[0] > t_burst for e in errors), 10.0, "the watchdog's ERROR after the burst")
    graph.spin_for(0.2)
    at_newest = [c[0] - t_burst for c in cmds if abs(c[1] - newest) < 1e-6]
    print(f"commands for the burst's newest state {[round(dt * 1e3, 1) for dt in at_newest]} ms after it")
    # entering the hold sends one command, stamped with the newest state; any other one is computed (a hold
    # that came first, after a stall of this machine, ends with that cycle and holds once more)
    assert len(at_newest) >= 2
    answered = sorted({round(c[1], 6) for c in cmds if c[1] > 1.9995})
    last_ten = [round(newest - k * 1e-3, 6) for k in range(10)]
    print(f"burst of {BURST} states in {(sent[-1] - sent[-BURST]) * 1e3:.1f} ms: {len(answered)} answered, {answered}")
    assert sum(t in answered for t in last_ten) <= 5  # a queue of 10 would have them all answered, one by one


def test_with_sim_time_the_watchdog_holds_when_the_simulator_stops(launch, graph):
    """use_sim_time: a simulator that stops takes /clock with it; the watchdog and /diagnostics must not stop."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState

    cmds: list[float] = []
    diags: list[tuple[float, bool, str]] = []  # (time, ERROR?, message)

    def on_diag(msg):
        for st in msg.status:
            if st.name == "wbc_controller":
                diags.append((time.monotonic(), st.level == DiagnosticStatus.ERROR, st.message))

    last_state = [0.0]  # when the simulator's newest state reached this process

    def on_state(_msg):
        last_state[0] = time.monotonic()

    graph.node.create_subscription(JointState, "/joint_effort_command", lambda _m: cmds.append(time.monotonic()), 100)
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    graph.node.create_subscription(JointState, "/joint_states", on_state, 10)
    sim = start_sim(launch, graph, "--ros-args", "-p", "mode:=realtime", "-p", "scene:=empty")
    ctl = start_controller(launch, graph, "-p", "use_sim_time:=true")
    graph.spin_until(lambda: len(cmds) > 200, 40.0, "commands on sim time")
    # states come faster than the node computes (~1 kHz against a few hundred cycles/s): its timers must
    # keep their period all the same (on rclpy's events executor they once waited behind the state stream)
    t_flow = time.monotonic()
    graph.spin_for(2.0)
    flowing = [d[0] for d in diags if d[0] > t_flow]
    gaps = np.diff([t_flow, *flowing, time.monotonic()])
    print(f"diagnostics while states flow: {len(flowing)} in 2 s, largest gap {gaps.max():.3f} s")
    assert len(flowing) >= 7 and gaps.max() < 0.4, gaps  # 4 Hz
    t_stop = time.monotonic()
    # the simulator stops: no state, no /clock. SIGINT, not SIGKILL: twice in full-suite runs, after a SIGKILL
    # nothing of the controller's (which had logged its hold) reached this process for over a second, as if
    # the killed process had left a Fast DDS shared-memory port locked
    os.killpg(sim.proc.pid, signal.SIGINT)
    graph.spin_for(1.0)
    sim.proc.wait(5.0)
    errors = [d for d in diags if d[0] > t_stop and d[1]]
    after = [d[1:] for d in diags if d[0] > t_stop]
    assert errors, (f"no ERROR in the second after the simulator stopped; diagnostics after it: {after[:3]} ({len(after)}); "
                    f"controller alive: {ctl.proc.poll() is None}, its log: {ctl.output()[-1500:]}")
    # from the last state, not from SIGINT: how long the simulator takes to stop publishing is its own
    # shutdown (under 1 ms here, about 60 ms once in CI on a loaded machine), not the watchdog's
    delay = errors[0][0] - last_state[0]
    age = re.search(r"no state for (\d+) ms", errors[0][2])  # the state's age when the controller held
    print(f"sim time, simulator stopped: last state {(last_state[0] - t_stop) * 1e3:.1f} ms after SIGINT, ERROR "
          f"received {delay * 1e3:.1f} ms after it, '{errors[0][2]}'; "
          f"{sum(d[0] > t_stop for d in diags)} diagnostics in the second after")
    assert age, errors[0][2]
    assert STATE_TIMEOUT * 1e3 <= int(age.group(1)) < (STATE_TIMEOUT + 0.010) * 1e3  # timeout + 10 ms
    assert last_state[0] > t_stop - 0.1  # states flowed up to the stop
    # the controller's age is from its own receipt: this process may have had that state some ms later
    assert STATE_TIMEOUT - 0.010 <= delay < STATE_TIMEOUT + 0.040  # timeout + 10 ms + DDS/scheduling slack
    assert any(c > t_stop + STATE_TIMEOUT for c in cmds)  # the hold command
    assert sum(d[0] > t_stop for d in diags) >= 3  # the 4 Hz diagnostics go on without /clock


BAD_HIERARCHIES = {
    "empty hierarchy": ({"levels": []}, "at least one level"),
    "empty level": ({"levels": [{"name": "l1", "tasks": []}]}, "has no tasks"),
    "unknown task type": ({"type": "teleport"}, "unknown task type"),
    "unknown frame": ({"frame": "no_such_frame"}, "no_such_frame"),
    "negative stiffness": ({"stiffness": [500, 500, -1, 50, 50, 50]}, "stiffness[2]"),
    "NaN stiffness": ({"stiffness": [500, 500, math.nan, 50, 50, 50]}, "NaN"),
    "wrong stiffness size": ({"stiffness": [500, 500]}, "2 values"),
    "negative damping": ({"damping_ratio": [-0.5]}, "damping_ratio"),
    "limits without 0": ({"force_min": [1] * 6, "force_max": [10] * 6}, "must contain 0"),
    "unknown projector": ({"projector_type": "magic"}, "projector_type"),
    "duplicate task names": ({"duplicate": True}, "duplicate task name"),
    "unknown joint": ({"type": "joint_impedance", "frame": "", "stiffness": [10.0], "joints": ["elbow_99"]},
                      "elbow_99"),
}


def _bad_request(change: dict):
    from diagnostic_msgs.msg import KeyValue  # noqa: F401 - message module import check
    from wbc_msgs.msg import HierarchySpec, LevelSpec, TaskSpec
    from wbc_msgs.srv import SetHierarchy

    task = TaskSpec(name="right_tcp", type="cartesian_impedance", frame="right_tcp",
                    stiffness=[500.0, 500.0, 500.0, 50.0, 50.0, 50.0], damping_ratio=[0.7])
    for key in ("type", "frame", "stiffness", "damping_ratio", "force_min", "force_max", "joints"):
        if key in change:
            setattr(task, key, [float(v) for v in change[key]] if key not in ("type", "frame", "joints")
                    else change[key])
    spec = HierarchySpec(name="bad", projector_type=change.get("projector_type", "augmented_dynamic"),
                         levels=[LevelSpec(name="l1", tasks=[task, task] if change.get("duplicate") else [task])])
    if "levels" in change:
        spec.levels = [LevelSpec(name=lv["name"], tasks=[]) for lv in change["levels"]]
    return SetHierarchy.Request(hierarchy=spec, transition_time=0.2)


def test_malformed_requests_are_rejected_while_the_running_hierarchy_goes_on(launch, graph):
    from geometry_msgs.msg import PoseStamped
    from wbc_msgs.msg import CartesianTrajectory, CartesianTrajectoryPoint, HierarchyState
    from wbc_msgs.srv import SetHierarchy

    states: list = []
    poses: list = []
    graph.node.create_subscription(HierarchyState, "/hierarchy_state", states.append, 50)
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", poses.append, 50)
    start_controller(launch, graph)
    lockstep_sim(launch, graph)
    client = graph.node.create_client(SetHierarchy, "/set_hierarchy")
    graph.spin_until(lambda: client.service_is_ready() and states and poses, 40.0, "the controller running")
    p_before = poses[-1].pose.position
    for what, (change, expected) in BAD_HIERARCHIES.items():
        future = client.call_async(_bad_request(change))
        graph.spin_until(future.done, 10.0, f"the answer to the {what} request")
        res = future.result()
        assert not res.accepted, what
        assert expected in res.reason, f"{what}: {res.reason}"
    # malformed trajectories: rejected (counted in /diagnostics), nothing moves
    pub = graph.node.create_publisher(CartesianTrajectory, "/cartesian_trajectory", 10)
    graph.spin_until(lambda: pub.get_subscription_count() > 0, 10.0, "the trajectory subscription")
    bad_trajs = []
    for task, quat_w, times in [("no_such_task", 1.0, [1]), ("right_tcp", 3.0, [1]), ("right_tcp", 1.0, [2, 1])]:
        tr = CartesianTrajectory(task=task)
        for sec in times:
            pt = CartesianTrajectoryPoint()
            pt.time_from_start.sec = sec
            pt.pose.position.x = 5.0
            pt.pose.orientation.w = quat_w
            tr.points.append(pt)
        bad_trajs.append(tr)
    nan_traj = CartesianTrajectory(task="right_tcp", points=[CartesianTrajectoryPoint()])
    nan_traj.points[0].pose.position.y = math.nan
    nan_traj.points[0].pose.orientation.w = 1.0
    for tr in [*bad_trajs, nan_traj, CartesianTrajectory(task="right_tcp")]:
        pub.publish(tr)
    n0 = len(states)
    graph.spin_until(lambda: len(states) > n0 + 20, 30.0, "the controller to keep running")
    assert {s.name for s in states} == {"justin_default"}
    assert all(s.transition_progress == 1.0 for s in states)
    p_after = poses[-1].pose.position
    moved = math.dist((p_before.x, p_before.y, p_before.z), (p_after.x, p_after.y, p_after.z))
    assert moved < 0.005, f"the TCP moved {moved * 1e3:.1f} mm"


def test_push_and_release_of_the_tcp_with_the_base_compensating(launch, graph):
    """Sec. 6.2 experiment #3 (Fig. 6.7): the TCP is pushed away and released; the base compensates."""
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from nav_msgs.msg import Odometry

    truth: list = []
    odom: list = []
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", truth.append, 100)
    graph.node.create_subscription(Odometry, "/odom", odom.append, 100)
    push = graph.node.create_publisher(WrenchStamped, "/sim/external_wrench", 10)
    start_controller(launch, graph)
    lockstep_sim(launch, graph)
    graph.spin_until(lambda: len(truth) > 60 and push.get_subscription_count(), 60.0, "0.3 s of closed loop")

    def now() -> float:
        return stamp_s(truth[-1].header.stamp)

    def position(m) -> np.ndarray:
        return np.array([m.pose.position.x, m.pose.position.y, m.pose.position.z])

    goal, t_push, x0 = position(truth[-1]), now(), odom[-1].pose.pose.position.x
    w = WrenchStamped()
    w.header.frame_id = "right_hand"
    w.wrench.force.x = 30.0  # [N] forward, for 1 s
    push.publish(w)
    graph.spin_until(lambda: now() > t_push + 1.0, 60.0, "1 s of pushing")
    pushed = np.linalg.norm(position(truth[-1]) - goal)
    base_shift = odom[-1].pose.pose.position.x - x0
    push.publish(WrenchStamped(header=w.header))  # release
    t_release = now()
    graph.spin_until(lambda: now() > t_release + 1.5, 60.0, "1.5 s after the release")
    after = np.linalg.norm(position(truth[-1]) - goal)
    base_speed = abs(odom[-1].twist.twist.linear.x)
    print(f"push: TCP displaced {pushed * 1e3:.1f} mm, base moved {base_shift * 1e3:.1f} mm; "
          f"1.5 s after release: TCP error {after * 1e3:.1f} mm, base speed {base_speed * 1e3:.1f} mm/s")
    assert pushed > 0.01  # the 30 N push displaces the compliant TCP
    # the base compensates the TCP error (Fig. 6.7): the impedance's reaction to the displacement drives
    # the admittance, and the base moves the arm back toward the goal, i.e. against the push
    assert base_shift < -0.005
    assert after < 0.5 * pushed  # released: the impedance pulls the TCP back
    assert base_speed < 0.05  # and the base comes to rest


def test_forward_and_back_ends_in_another_null_space_configuration(launch, graph):
    """Sec. 6.2 experiment #2 (Fig. 6.5, 6.6), shortened: the right TCP goes 0.5 m forward and back;
    the robot returns to the TCP pose in a different configuration, with the subtasks' contributions
    published all along."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from wbc_msgs.msg import CartesianTrajectory, CartesianTrajectoryPoint, HierarchyState

    truth: list = []
    joints: list = []
    odom: list = []
    hier: list = []
    commanded: list = []
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", truth.append, 100)
    graph.node.create_subscription(JointState, "/joint_states", joints.append, 100)
    graph.node.create_subscription(Odometry, "/odom", odom.append, 100)
    graph.node.create_subscription(HierarchyState, "/hierarchy_state", hier.append, 100)
    graph.node.create_subscription(PoseStamped, "/wbc/tcp_pose/right_tcp", commanded.append, 100)
    pub = graph.node.create_publisher(CartesianTrajectory, "/cartesian_trajectory", 10)
    start_controller(launch, graph)
    lockstep_sim(launch, graph)
    graph.spin_until(lambda: len(truth) > 60 and commanded and pub.get_subscription_count(), 60.0, "the loop")
    q_start = dict(zip(joints[-1].name, joints[-1].position))
    base_start = (odom[-1].pose.pose.position.x, odom[-1].pose.pose.position.y)
    p0 = commanded[-1].pose
    start = np.array([p0.position.x, p0.position.y, p0.position.z])
    traj = CartesianTrajectory(task="right_tcp")
    for sec, dx in ((0, 0.0), (2, 0.5), (4, 0.0)):
        pt = CartesianTrajectoryPoint()
        pt.time_from_start.sec = sec
        pt.pose.position.x, pt.pose.position.y, pt.pose.position.z = start[0] + dx, start[1], start[2]
        pt.pose.orientation = p0.orientation
        traj.points.append(pt)
    t0 = stamp_s(truth[-1].header.stamp)
    pub.publish(traj)
    graph.spin_until(lambda: stamp_s(truth[-1].header.stamp) > t0 + 5.0, 150.0, "5 s of sim time")

    p_end = truth[-1].pose.position
    tcp_err = math.dist((p_end.x, p_end.y, p_end.z), tuple(start))
    xs = [m.pose.position.x for m in truth]
    q_end = dict(zip(joints[-1].name, joints[-1].position))
    dq = max(abs(q_end[n] - q_start[n]) for n in q_start if n.startswith(("torso_", "left_arm", "right_arm")))
    base_end = (odom[-1].pose.pose.position.x, odom[-1].pose.pose.position.y)
    moved = math.dist(base_end, base_start)
    lower = [t for h in hier for t in h.tasks if t.level == 2]
    print(f"forward-back: reached x +{max(xs) - start[0]:.3f} m, final TCP error {tcp_err * 1e3:.1f} mm, "
          f"max joint change {dq:.3f} rad, base moved {moved * 1e3:.0f} mm in total")
    assert max(xs) - start[0] > 0.4  # the TCP went forward (the base helps: the arm alone cannot reach)
    assert tcp_err < 0.03  # and came back
    assert dq > 0.02 or moved > 0.01  # in another configuration of the whole body (Fig. 6.6)
    names = {t.name for t in hier[-1].tasks}
    assert {"right_tcp", "self_collision_soft", "end_stops", "torso_impedance"} <= names
    assert lower and all(t.projected_torque_ratio >= 0.0 for t in lower)
    assert any(t.projected_torque_ratio < 0.99 for t in lower)  # the null-space projection bit
