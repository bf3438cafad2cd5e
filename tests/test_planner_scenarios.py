"""Chapter 7 scenarios with sim, controller and planner as separate processes (lockstep; slow:
tens of seconds of sim time, minutes of wall time on the shared 2 cores)."""

from __future__ import annotations

import numpy as np
import pytest
from ros_graph import REPO_ROOT, entry_script
from sim_helpers import stamp_s, start_sim

pytestmark = [pytest.mark.node, pytest.mark.long, pytest.mark.timeout(1200)]

DATA = REPO_ROOT / "tests" / "data" / "planner"


class Scenario:
    """sim (scene + a tool in the right hand, or the tools ``sim_params`` attach) + controller + planner; records
    decisions, tool poses and wrenches (of the right hand's tool)."""

    def __init__(self, launch, graph, tool: str | None = "wiper", sim_params: tuple[str, ...] = ()) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped, WrenchStamped
        from rclpy.action import ActionClient
        from wbc_msgs.action import ExecuteTask

        self.graph, self.ExecuteTask = graph, ExecuteTask
        self.decisions: list[tuple[str, float, str]] = []  # (decision, controller time [s], text)
        self.poses, self.wrenches = [], []
        graph.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 100)
        graph.node.create_subscription(PoseStamped, "/tool_poses/right", self.poses.append, 10000)
        graph.node.create_subscription(WrenchStamped, "/tool_wrenches/right", self.wrenches.append, 10000)
        self.client = ActionClient(graph.node, ExecuteTask, "/execute_task")
        ctl = launch(entry_script("wbc_controller", "controller_node"), "--ros-args", "--params-file",
                     str(REPO_ROOT / "config" / "controller.yaml"), "-p", "state_timeout:=0.5")
        graph.wait_for_node("/wbc_controller", timeout=40.0, process=ctl)
        planner = launch(entry_script("task_planner", "planner_node"), "--ros-args", "--params-file",
                         str(REPO_ROOT / "config" / "planner.yaml"))
        graph.wait_for_node("/task_planner", timeout=30.0, process=planner)
        attach = () if tool is None else ("-p", f"attach_tools:=['right:{tool}']")
        start_sim(launch, graph, "--ros-args", *sim_params, "-p", "mode:=lockstep", "-p", "lockstep_timeout:=2.0",
                  "-p", "scene:=scene", *attach, "-p", "aux_decimation:=10")
        assert self.client.wait_for_server(timeout_sec=20.0)

    def _on_diag(self, msg) -> None:
        for s in msg.status:
            kv = {v.key: v.value for v in s.values}
            if s.name == "task_planner" and kv.get("decision") not in (None, "status"):
                self.decisions.append((kv["decision"], float(kv.get("time", "0") or 0.0), s.message))

    def run(self, **goal):
        fut = self.client.send_goal_async(self.ExecuteTask.Goal(**goal))
        self.graph.spin_until(fut.done, 20.0, "goal accepted")
        res = fut.result().get_result_async()
        self.graph.spin_until(res.done, 1100.0, "the ExecuteTask result")
        self.graph.spin_for(0.5)
        return res.result().result

    def phase_window(self, phase: str) -> tuple[float, float]:
        """Controller-time interval [s] of a phase: its 'phase' decision to the next decision."""
        k = next(i for i, d in enumerate(self.decisions) if d[0] == "phase" and d[2].startswith(f"phase {phase}:"))
        return self.decisions[k][1], self.decisions[k + 1][1]


def test_window_wiping_completes_in_contact_and_covers_the_strokes(launch, graph):
    """Table 7.1 window: force limit +10 N along tool x, reference 15 cm behind the pane (Sec. 7.3).

    The issue's "contact force within 10 % of +10 N once in contact" is asserted for every execute sample
    (100 Hz). Until 2026-12-21 the force reached 11.2-11.3 N at the end of the first stroke: the posture's
    null-space reaction pushed the base toward the pane (window.yaml's posture comment)."""
    sc = Scenario(launch, graph)
    result = sc.run(task_name="window")
    print(f"window: success={result.success} reason={result.reason!r} duration={result.duration:.1f} s")
    assert result.success, result.reason
    t0, t1 = sc.phase_window("execute")
    tw = np.array([stamp_s(m.header.stamp) for m in sc.wrenches])
    f_press = -np.array([m.wrench.force.x for m in sc.wrenches])  # the pane pushes back along -x_tool
    during = (tw > t0 + 0.5) & (tw < t1)
    f = f_press[during]
    print(f"execute {t0:.2f}..{t1:.2f} s: pressing force mean {f.mean():.2f} N, min {f.min():.2f} N, "
          f"max {f.max():.2f} N over {f.size} samples")
    in_contact = f > 1.0
    within = np.abs(f - 10.0) <= 1.0
    print(f"in contact {in_contact.mean() * 100:.0f} % of the execute samples; force within 10 % of 10 N "
          f"{within.mean() * 100:.1f} %; median in contact {np.median(f[in_contact]):.2f} N; "
          f"percentiles 5/95 {np.percentile(f[in_contact], 5):.2f}/{np.percentile(f[in_contact], 95):.2f} N")
    # measured 2026-12-21, posture 10 Nm/rad: in contact 100 %, within 10 % of 10 N 100 %, p5/p95 9.78/10.25 N,
    # min 9.53 N, max 10.72 N. 2026-12-18 with the wiper's tracking feed-forward (Sec. 2.2.1), posture 20 Nm/rad,
    # four runs: within 10 % of 10 N 99.5-100 %, p5/p95 9.52-9.61/10.41-10.42 N, min 8.96-9.37 N, max 11.24-11.28 N;
    # without it (joint friction compensated) 97 %, 9.28/10.70 N, 8.94/11.19 N; with the scene's default
    # contact the sliding blade was pushed off the glass: 92 % in contact, 58 % within, p95 15.6 N
    assert f.size > 50
    assert in_contact.mean() > 0.99
    assert within.all()
    p5, p95 = np.percentile(f[in_contact], [5, 95])
    assert p5 > 9.5 and p95 < 10.5
    assert 9.5 < np.median(f[in_contact]) < 10.5  # the commanded (saturated) force is +10 N
    tp = np.array([stamp_s(m.header.stamp) for m in sc.poses])
    p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in sc.poses])
    on = (tp > t0) & (tp < t1)
    pts = p[on]
    print(f"tool x during execute {pts[:, 0].min():.4f}..{pts[:, 0].max():.4f} m (pane at 1.29 m)")
    # at the pane (front face 1.29 m): the tool frame is the blade's centre. With the default contact the
    # blade turned about it (10 Nm/rad about the vertical, Table 7.1) until one end carried the force
    # (1.252..1.290 m); with the scene's wiper-pane pair it lies flat: 1.2910..1.2920 m (2 mm of rubber
    # compression), 2026-12-18
    assert np.all(np.abs(pts[:, 0] - 1.29) < 0.01)
    # the wiped area: the blade (justin_sim's wiper_blade, 0.30 m along the tool y axis) swept over the pane
    from task_planner.geometry import quat_to_matrix

    axis = np.array([quat_to_matrix([m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                                     m.pose.orientation.w])[:, 1] for m in sc.poses])[on]
    ends = np.concatenate([pts + 0.15 * axis, pts - 0.15 * axis])
    for z in (1.5, 1.3, 1.1):  # each commanded stroke, y from 0.05 to -0.35, was wiped
        centre = pts[np.abs(pts[:, 2] - z) < 0.03]
        row = ends[np.abs(ends[:, 2] - z) < 0.03]
        print(f"stroke z={z}: blade centre y {centre[:, 1].min():.3f}..{centre[:, 1].max():.3f} m, "
              f"blade swept y {row[:, 1].min():.3f}..{row[:, 1].max():.3f} m")
        assert row[:, 1].min() <= -0.35 and row[:, 1].max() >= 0.05
        # the blade travelled the stroke, not just its width (0.40 m commanded; 0.39-0.40 m on 2026-12-18 with
        # the damping on the error rate, 0.28 m when the damping dragged the blade behind its reference)
        assert centre[:, 1].max() - centre[:, 1].min() > 0.35


def test_blocked_approach_is_a_local_minimum_answered_by_a_retry_then_abort(launch, graph):
    """window_blocked.yaml: the surface estimate lies 6 cm behind the real pane; the stiff approach
    ends 4 cm inside the glass -> S_e stalls above 0.1 J -> local minimum -> re-planned approach
    (alternative 1) -> stalls again -> abort with the reason, robot held."""
    sc = Scenario(launch, graph)
    result = sc.run(task_file=str(DATA / "window_blocked.yaml"))
    kinds = [d[0] for d in sc.decisions]
    print(f"blocked: success={result.success} reason={result.reason!r}; decisions {kinds}")
    assert not result.success
    assert kinds == ["hierarchy", "start", "phase", "local_minimum", "retry_approach", "phase", "local_minimum",
                     "abort"]
    assert result.reason.startswith("local_minimum: local minimum in phase approach")
    assert "retry_approach tried 1 time(s), max_attempts 1" in result.reason
    # detected once the storage rate has settled below stall_rate (the blade against the glass keeps
    # turning on its soft rotational spring for ~1 s after the reference stops) plus stall_time (0.8 s)
    t_phase, t_detect = sc.decisions[2][1], sc.decisions[3][1]
    duration = float(sc.decisions[2][2].split(": ")[1].split(" s")[0])
    print(f"approach {duration:.2f} s from {t_phase:.2f} s, local minimum at {t_detect:.2f} s "
          f"({t_detect - t_phase - duration:.2f} s after the reference stopped)")
    # >= stall_time by construction (the supervisor counts the stall from the reference's end); the phase's
    # decision stamp may lag its start by a storage sample: 0.05 s of slack
    assert 0.75 <= t_detect - (t_phase + duration) < 1.2 + 0.8  # measured 0.81-0.92 s (1.40 s, default contact)



def test_mug_cleaning_completes_with_the_sponge_pressed_on_the_bottom(launch, graph):
    """Table 7.1 mug (both arms, torso; +-20 N): the sponge goes down the axis of the hollow mug on the table,
    is pressed onto its bottom (reference 2 cm behind it at 400 N/m: 8 N) and circles there (r = 1.5 cm,
    3 turns)."""
    sc = Scenario(launch, graph, tool="sponge")
    rim = np.array([0.45, -0.95, 0.8305])  # the sim's mug_rim site, resting mug; the bottom 10 cm below
    result = sc.run(task_name="mug")
    print(f"mug: success={result.success} reason={result.reason!r} duration={result.duration:.1f} s")
    assert result.success, result.reason
    t0, t1 = sc.phase_window("execute")
    p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in sc.poses
                  if t0 + 0.5 < stamp_s(m.header.stamp) < t1])
    # the contact wrench on the sponge in its tool frame, x down into the bottom: the push back is -x
    press = np.array([-m.wrench.force.x for m in sc.wrenches if t0 + 0.5 < stamp_s(m.header.stamp) < t1])
    depth = rim[2] - p[:, 2]
    radial = np.linalg.norm(p[:, :2] - rim[:2], axis=1)
    print(f"execute: sponge tip {depth.min() * 100:.1f}..{depth.max() * 100:.1f} cm below the rim, "
          f"{radial.min() * 100:.1f}..{radial.max() * 100:.1f} cm from the axis over {len(p)} samples; pressing "
          f"force min {press.min():.2f}, median {np.median(press):.2f}, max {press.max():.2f} N over {press.size}")
    assert len(p) > 100 and press.size > 100
    assert np.all(np.abs(depth - 0.10) < 0.01)  # on the bottom (measured 2026-12-24 in the demo: 6.7 N median)
    assert radial.max() < 0.025  # around the axis (commanded 1.5 cm; the inner wall is at 4.5 cm)
    assert press.min() > 1.0  # in contact the whole time
    assert 4.0 < np.median(press) < 10.0  # the spring's 8 N less what the circling's friction takes
    assert press.max() < 22.0  # Table 7.1's 20 N limit plus 10 %


def test_broom_sweeping_completes_with_the_head_on_the_floor(launch, graph):
    """Table 7.1 broom in both hands from config/sim_broom.yaml's sweeping pose: pressing limit -10 N along the
    tool z (the floor normal, -5 N per hand), reference 5 cm below the floor; three 44 cm strokes back and
    forth (Sec. 7.3), 8 cm apart, from the wall below the window toward the robot, which backs off.

    The head stays on the floor during the stroke phase (98 % of the samples asserted, 99.6-100 % measured)."""
    from nav_msgs.msg import Odometry
    from task_planner.geometry import quat_to_matrix

    odom = []
    graph.node.create_subscription(Odometry, "/odom", odom.append, 100000)
    sc = Scenario(launch, graph, tool=None, sim_params=("--params-file", str(REPO_ROOT / "config" / "sim.yaml"),
                                                        "--params-file", str(REPO_ROOT / "config" / "sim_broom.yaml")))
    result = sc.run(task_name="broom")
    print(f"broom: success={result.success} reason={result.reason!r} duration={result.duration:.1f} s")
    assert result.success, result.reason
    t0, t1 = sc.phase_window("execute")
    tw = np.array([stamp_s(m.header.stamp) for m in sc.wrenches])
    tp = np.array([stamp_s(m.header.stamp) for m in sc.poses])
    R = {round(t, 6): quat_to_matrix([m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                                      m.pose.orientation.w]) for t, m in zip(tp, sc.poses)}
    f_up = np.array([(R[round(t, 6)] @ [m.wrench.force.x, m.wrench.force.y, m.wrench.force.z])[2]
                     for t, m in zip(tw, sc.wrenches) if t0 < t < t1 and round(t, 6) in R])
    head = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z]
                     for t, m in zip(tp, sc.poses) if t0 < t < t1])
    in_contact = f_up > 1.0
    print(f"execute {t0:.2f}..{t1:.2f} s: head on the floor {in_contact.mean() * 100:.0f} % of {f_up.size} samples, "
          f"floor force median {np.median(f_up[in_contact]):.1f} N, p95 {np.percentile(f_up[in_contact], 95):.1f} N; "
          f"head x {head[:, 0].min():.3f}..{head[:, 0].max():.3f} m, y {head[:, 1].min():.3f}..{head[:, 1].max():.3f} m, "
          f"z {head[:, 2].min():.3f}..{head[:, 2].max():.3f} m")
    base = np.array([[m.pose.pose.position.x, m.pose.pose.position.y] for m in odom
                     if t0 < stamp_s(m.header.stamp) < t1])
    travel = np.linalg.norm(base - base[0], axis=1).max()
    print(f"base: {travel * 100:.1f} cm from where the strokes began")
    # measured 2026-12-21, two hands, 44 cm strokes at 0.1 m/s (the scene's broom-floor pair), demo and long
    # test: in contact 99.6-100 % of the samples, floor force median 9.8-9.9 N, p95 10.8-11.1 N, head z
    # 0.021..0.026 m (broom_tcp, 0.022 m above the floor = the head resting on its edge); the base moved 10-16 cm
    # (with the frame on the edge: 100 %, 9.8 N, p95 11.0 N, 10.2 cm). The excursions are the head's static friction
    # giving way where a stroke or a connector starts. 18 cm strokes in front (no base motion): 99 %, p95 12.1 N;
    # one hand (2026-12-18): 100 %, p95 10.9 N; two hands without the tracking feed-forward: p5/p95 4.5/13.1 N
    assert in_contact.mean() > 0.98
    assert travel > 0.05  # the base takes part (Table 7.1: "both arms, torso, base")
    assert head[:, 2].max() < 0.05
    assert head[:, 0].max() - head[:, 0].min() > 0.38  # strokes of 44 cm commanded (6.7 deg left of world x)
    assert head[:, 1].max() - head[:, 1].min() > 0.15  # three lanes 8 cm apart, 0.21 m wide with the strokes' yaw
    assert head[:, 2].min() < 0.03  # the head reaches the floor (the sim's broom_tcp, 2.46 cm above the lower edge)
    assert 9.0 < np.median(f_up[in_contact]) < 10.5  # pressing at the -10 N limit (2 x 5 N)
    assert np.percentile(f_up[in_contact], 95) < 12.0  # not chattering
