"""justin_sim node over a real DDS graph: the sim runs as its own process from its entry script;
this test process plays the controller."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_helpers import GravityController, stamp_s, start_sim

pytestmark = [pytest.mark.node, pytest.mark.timeout(150)]

STEERING_RATE_LIMIT = 2.0  # [rad/s], passed to the node explicitly


def sim_args(mode: str, **params) -> list[str]:
    args = ["--ros-args", "-p", f"mode:={mode}", "-p", f"steering_rate_limit:={STEERING_RATE_LIMIT}"]
    for key, value in params.items():
        args += ["-p", f"{key}:={value}"]
    return args


def test_lockstep_gravity_compensation_holds_the_tools(launch, graph):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState

    ctrl = GravityController(graph, answering=False)
    poses = {"left": [], "right": []}
    for side in poses:
        graph.node.create_subscription(PoseStamped, f"/tool_poses/{side}", poses[side].append, 50)
    waiting, diags = [], []
    graph.node.create_subscription(JointState, "/joint_states", waiting.append, 100)
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)
    proc = start_sim(launch, graph, *sim_args("lockstep", aux_decimation=10, lockstep_timeout=0.2,
                                              diagnostics_period=0.1))
    # no controller yet: far beyond lockstep_timeout, physics waits at the first state (published again)
    graph.spin_until(lambda: len(waiting) >= 10 and diags, 30.0, "the first state, repeated")
    assert {stamp_s(m.header.stamp) for m in waiting} == {0.0}
    assert {(d.status[0].level, d.status[0].message) for d in diags} == {
        (DiagnosticStatus.WARN, "lockstep: waiting for the first joint effort command")}
    ctrl.start()
    graph.spin_until(lambda: len(ctrl.states) >= 5001, 120.0, "5 s of lockstep sim time")

    times = np.array([stamp_s(m.header.stamp) for m in ctrl.states])
    # lockstep: every step answered in time, so consecutive states are exactly one step apart
    np.testing.assert_allclose(np.diff(times[:5001]), 0.001, atol=1e-9)
    assert "waiting" not in diags[-1].status[0].message  # running (this stand-in sends no /cmd_vel: ERROR)
    for side, msgs in poses.items():
        p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in msgs
                      if stamp_s(m.header.stamp) <= 5.0 + 1e-9])
        assert len(p) >= 450, side
        drift = np.linalg.norm(p - p[0], axis=1).max()
        print(f"{side} tool drift over 5 s: {drift * 1e3:.3f} mm")
        assert drift < 1e-3, f"{side} tool drifted {drift * 1e3:.2f} mm"
    assert proc.running


def test_base_twist_is_tracked_within_steering_rate_limit(launch, graph):
    from nav_msgs.msg import Odometry

    twist = (0.3, 0.1, 0.6)  # vx [m/s], vy [m/s], wz [rad/s]
    ctrl = GravityController(graph, twist=twist)
    odom: list = []
    graph.node.create_subscription(Odometry, "/odom", odom.append, 50)
    start_sim(launch, graph, *sim_args("lockstep", aux_decimation=1000))
    graph.spin_until(lambda: len(ctrl.states) >= 3001, 100.0, "3 s of lockstep sim time")

    steer = [i for i, n in enumerate(ctrl.states[0].name) if n.endswith("_steer")]
    assert len(steer) == 4
    rates = np.array([[m.velocity[i] for i in steer] for m in ctrl.states])
    peak = np.abs(rates).max()
    print(f"peak steering rate {peak:.3f} rad/s (limit {STEERING_RATE_LIMIT})")
    assert peak <= STEERING_RATE_LIMIT * (1 + 1e-6)
    assert peak > 0.1  # the wheels did steer

    late = [m for m in odom if stamp_s(m.header.stamp) > 2.0]
    assert len(late) > 500
    tw = np.array([[m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z] for m in late])
    err = np.abs(tw - np.array(twist)).max(axis=0)
    print(f"steady-state twist error (vx, vy, wz): {err}")
    np.testing.assert_array_less(err, [0.01, 0.01, 0.01])
    yaw = [2 * math.atan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w) for m in odom[-2:]]
    assert abs(yaw[-1]) > 0.5  # the base really turned (about 1.5 rad after 3 s)


def _diag_values(msg) -> dict[str, str]:
    return {kv.key: kv.value for kv in msg.status[0].values}


def test_malformed_commands_are_rejected_with_diagnostics(launch, graph):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import TwistStamped
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    diags: list = []
    clock: list = []
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 10)
    graph.node.create_subscription(Clock, "/clock", clock.append, 10)
    pub_effort = graph.node.create_publisher(JointState, "/joint_effort_command", 10)
    pub_twist = graph.node.create_publisher(TwistStamped, "/cmd_vel", 10)
    pub_legs = graph.node.create_publisher(JointState, "/leg_length_command", 10)
    proc = start_sim(launch, graph, *sim_args("realtime", publish_rate=100.0, diagnostics_period=0.1))
    graph.spin_until(
        lambda: pub_effort.get_subscription_count() and pub_twist.get_subscription_count()
        and pub_legs.get_subscription_count() and diags,
        20.0, "the sim's subscriptions and diagnostics",
    )
    # with no command at all the sim holds the arms with its safe policy and says so
    graph.spin_until(lambda: diags[-1].status[0].level == DiagnosticStatus.ERROR, 10.0, "the timeout ERROR")
    assert "safe torque policy" in diags[-1].status[0].message

    bad_efforts = [
        JointState(name=["left_arm_1", "no_such_joint"], effort=[0.0, 0.0]),   # unknown name
        JointState(name=["left_arm_1", "left_arm_2"], effort=[1.0]),            # wrong length
        JointState(name=["left_arm_1"], effort=[math.nan]),                      # NaN
        JointState(name=["right_arm_3"], effort=[math.inf]),                     # Inf
        JointState(name=["left_arm_1", "left_arm_1"], effort=[1.0, 2.0]),       # duplicate
        JointState(name=["head_pan"], effort=[1.0]),                             # not torque-controlled
    ]
    bad_twists = [TwistStamped(), TwistStamped(), TwistStamped()]
    bad_twists[0].twist.linear.x = math.nan
    bad_twists[1].header.frame_id = "map"
    bad_twists[2].twist.angular.x = 0.3
    bad_legs = [JointState(name=["leg_xx_length"], position=[0.1]), JointState(name=["leg_fl_length"], position=[])]
    for msg in bad_efforts:
        pub_effort.publish(msg)
    for msg in bad_twists:
        pub_twist.publish(msg)
    for msg in bad_legs:
        pub_legs.publish(msg)
    # an over-limit torque is clipped (applied, counted), not rejected
    pub_effort.publish(JointState(name=["left_arm_1"], effort=[1e4]))

    def counted() -> bool:
        v = _diag_values(diags[-1])
        return (
            v.get("rejected_joint_effort_command") == str(len(bad_efforts))
            and v.get("rejected_cmd_vel") == str(len(bad_twists))
            and v.get("rejected_leg_length_command") == str(len(bad_legs))
            and v.get("torques_clipped") == "1"
        )

    graph.spin_until(counted, 10.0, f"the rejections in /diagnostics (last: {_diag_values(diags[-1])})")
    assert diags[-1].status[0].level in (DiagnosticStatus.WARN, DiagnosticStatus.ERROR)
    # the sim keeps running and is still alive
    t0 = stamp_s(clock[-1].clock)
    graph.spin_for(1.0)
    assert stamp_s(clock[-1].clock) > t0 + 0.2
    assert proc.running
    assert _diag_values(diags[-1])["mujoco_warnings"] == "0"


def test_initial_positions_set_the_start_pose_before_the_tools_attach(launch, graph):
    """config/sim_broom.yaml: torso and arms start in the sweeping pose (joint states = the file's values), the broom
    is welded there to both hands (its head 12 cm above the floor, 1.17 m in front, 0.33 m to the right; both hands
    report it as their tool), and a bad entry ends the node naming it."""
    from geometry_msgs.msg import PoseStamped
    from ros_graph import REPO_ROOT, entry_script
    from sensor_msgs.msg import JointState
    from sim_helpers import sim_broom_start

    expected, _ = sim_broom_start()
    states, tools, left = [], [], []
    graph.node.create_subscription(JointState, "/joint_states", states.append, 10)
    graph.node.create_subscription(PoseStamped, "/tool_poses/right", tools.append, 10)
    graph.node.create_subscription(PoseStamped, "/tool_poses/left", left.append, 10)
    proc = start_sim(launch, graph, "--ros-args", "--params-file", str(REPO_ROOT / "config" / "sim.yaml"),
                     "--params-file", str(REPO_ROOT / "config" / "sim_broom.yaml"), "-p", "mode:=lockstep")
    graph.spin_until(lambda: states and tools and left, 30.0, "the first state and tool poses")
    position = dict(zip(states[0].name, states[0].position))
    for name, value in expected.items():
        assert position[name] == pytest.approx(value, abs=1e-9), name
    p = tools[0].pose.position
    np.testing.assert_allclose([p.x, p.y, p.z], [1.170, -0.330, 0.120], atol=2e-3)  # the broom head, held
    pl = left[0].pose.position
    np.testing.assert_allclose([pl.x, pl.y, pl.z], [p.x, p.y, p.z], atol=1e-9)  # the left hand holds it too
    proc.stop()

    bad = launch(entry_script("justin_sim", "sim_node"), "--ros-args", "-p", "initial_positions:=['right_arm_9:0.1']")
    graph.spin_until(lambda: not bad.running, 60.0, "the simulator to exit")
    assert bad.proc.returncode == 2
    assert "unknown joint(s) ['right_arm_9']" in bad.output()
