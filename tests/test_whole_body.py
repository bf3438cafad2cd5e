"""The ROS-free whole-body controller: hierarchy specifications, trajectories, smooth switches."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from wbc_controller.hierarchy_spec import HierarchySpecError, load_hierarchy, spec_from_mapping
from wbc_controller.model import ConfigError
from wbc_controller.trajectory import CartesianTrajectory, TrajectoryError, TrajectoryPoint
from wbc_controller.whole_body import ControllerConfig, WholeBodyController

pytestmark = pytest.mark.timeout(120)

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "config" / "hierarchies" / "justin_default.yaml"


def test_default_hierarchy_loads_and_bad_files_name_the_key(tmp_path):
    spec = load_hierarchy(DEFAULT)
    assert spec.levels[0].name == "safety_and_task_execution"
    assert "right_tcp" in spec.task_names()
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nlevels:\n  - name: l1\n    tasks:\n      - {name: a, type: cartesian_impedance, "
                   "frame: right_tcp, stifness: [1]}\n")
    with pytest.raises(HierarchySpecError, match=r"bad.yaml: levels\[0\].tasks\[0\].stifness: unknown key"):
        load_hierarchy(bad)
    with pytest.raises(HierarchySpecError, match="unknown parameter for self_collision"):
        spec_from_mapping({"levels": [{"tasks": [{"name": "c", "type": "self_collision",
                                                  "parameters": {"d_zero": 0.1}}]}]})
    with pytest.raises(HierarchySpecError, match="valid types"):
        spec_from_mapping({"levels": [{"tasks": [{"name": "c", "type": "hover"}]}]})


def _point(t, x, v=(0.0, 0.0, 0.0), quat=(0.0, 0.0, 0.0, 1.0)):
    return TrajectoryPoint(t, np.array([x, 0.0, 1.0]), np.array(quat, dtype=float), np.array(v, dtype=float))


def test_trajectory_interpolates_through_its_points_smoothly():
    q90 = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))  # 90 deg about z
    traj = CartesianTrajectory([_point(1.0, 0.0), _point(2.0, 1.0, quat=q90), _point(3.0, 1.0)])
    assert traj.pose(0.0).translation[0] == pytest.approx(0.0)  # holds before the start
    assert traj.pose(2.0).translation[0] == pytest.approx(1.0)
    assert traj.pose(1.5).translation[0] == pytest.approx(0.5)  # zero knot velocities: smoothstep midpoint
    angle = np.linalg.norm(pin.log3(traj.pose(1.5).rotation))
    assert angle == pytest.approx(math.pi / 4, abs=1e-9)  # geodesic halfway
    xs = np.array([traj.pose(t).translation[0] for t in np.linspace(0.9, 3.1, 2201)])
    assert np.max(np.abs(np.diff(xs))) < 2e-3  # continuous; at most 1.5 m/s * 1 ms
    with pytest.raises(TrajectoryError, match="does not increase"):
        CartesianTrajectory([_point(1.0, 0.0), _point(1.0, 1.0)])
    with pytest.raises(TrajectoryError, match="quaternion norm"):
        CartesianTrajectory([_point(1.0, 0.0, quat=(0, 0, 0, 2))])
    with pytest.raises(TrajectoryError, match="non-finite"):
        CartesianTrajectory([_point(math.nan, 0.0)])


def test_trajectory_velocity_is_the_derivative_of_its_pose():
    """sample(t) gives the pose and its world-frame (v, w): central differences of the spline and
    the slerp agree; zero before the first and after the last point."""
    q = (0.1, -0.3, 0.4, 0.86)
    q = tuple(np.array(q) / np.linalg.norm(q))
    traj = CartesianTrajectory([_point(1.0, 0.0, v=(0.2, -0.1, 0.3)), _point(1.7, 0.4, v=(0.5, 0.0, 0.0), quat=q),
                                _point(2.5, 0.1)])
    h, worst = 1e-6, 0.0
    for t in np.linspace(1.01, 2.49, 40):
        pose, vel, _ = traj.sample(t)
        assert np.allclose(pose.homogeneous, traj.pose(t).homogeneous, atol=0.0)
        a, b = traj.pose(t - h), traj.pose(t + h)
        v_fd = (b.translation - a.translation) / (2 * h)
        w_fd = pin.log3(b.rotation @ a.rotation.T) / (2 * h)  # world frame: R(t+h) = exp(w 2h) R(t-h)
        worst = max(worst, np.max(np.abs(np.concatenate([v_fd, w_fd]) - vel)))
    assert worst < 1e-6
    for t in (0.5, 1.0, 2.5, 3.0):
        assert np.all(traj.sample(t)[1] == 0.0) and np.all(traj.sample(t)[2] == 0.0)


def _min_jerk_points(t0: float, start: np.ndarray, delta: np.ndarray, T: float, quat: np.ndarray):
    """A minimum-jerk move sent as the planner sends it: points every 50 ms, central-difference velocities."""
    t = np.linspace(0.0, T, int(np.ceil(T / 0.05)) + 1)
    s = t / T
    p = start + np.outer(10 * s**3 - 15 * s**4 + 6 * s**5, delta)
    v = np.gradient(p, t, axis=0)
    v[0] = v[-1] = 0.0
    return [TrajectoryPoint(t0 + float(tk), pk, quat, vk) for tk, pk, vk in zip(t, p, v)]


def test_trajectory_acceleration_is_continuous_and_close_to_the_sampled_motion():
    """A minimum-jerk move of 0.2 m in 1.67 s sent as the planner sends it (points every 50 ms,
    velocities by central differences): the acceleration sample() reports has no jump at the
    points and stays within 3 % of the peak of the true 5.77 L / T^2 profile; the cubic's own second
    derivative would jump by 40 % of it. No angular acceleration (the slerp turns at a constant rate)."""
    T, L = 1.6667, 0.2
    points = _min_jerk_points(0.0, np.zeros(3), np.array([0.0, 0.0, L]), T, np.array([0.0, 0.0, 0.0, 1.0]))
    traj = CartesianTrajectory(points)
    ts = np.linspace(1e-3, T - 1e-3, 2000)
    acc = np.array([traj.sample(tk)[2] for tk in ts])
    u = ts / T
    true = L / T**2 * (60 * u - 180 * u**2 + 120 * u**3)
    peak = float(np.max(np.abs(true)))
    print(f"acceleration error {np.max(np.abs(acc[:, 2] - true)) / peak * 100:.1f} % of the peak {peak:.3f} m/s^2")
    assert np.max(np.abs(acc[:, 2] - true)) < 0.03 * peak
    assert np.all(acc[:, :2] == 0.0) and np.all(acc[:, 3:] == 0.0)
    jumps = [np.max(np.abs(traj.sample(p.time - 1e-9)[2] - traj.sample(p.time + 1e-9)[2])) for p in points[1:-1]]
    assert max(jumps) < 1e-6


def test_hierarchy_switch_has_no_torque_jump():
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml", coupling_compensation=False)
    ctl = WholeBodyController(config, load_hierarchy(DEFAULT))
    y = ctl.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "left_arm_2": 0.4, "right_arm_2": -0.4,
                                    "left_arm_4": 1.0, "right_arm_4": -1.0})
    y_dot = np.zeros_like(y)
    dt = 0.001
    ctl.compute(y, y_dot, 0.0, dt)
    task = ctl.cartesian_tasks()["right_tcp"]
    target = task.target
    task.set_target(pin.SE3(target.rotation, target.translation + np.array([0.05, 0.0, 0.0])))
    tau_a = np.array(list(ctl.compute(y, y_dot, 0.001, dt).torques.values()))
    # the new hierarchy: the right TCP task only, much stiffer
    other = spec_from_mapping({"name": "stiff", "projector_type": "augmented_static", "levels": [{"tasks": [
        {"name": "right_tcp", "type": "cartesian_impedance", "frame": "right_tcp",
         "stiffness": [2000, 2000, 2000, 100, 100, 100]}]}]})
    T = 0.2
    ctl.set_hierarchy(other, 0.002, T)
    taus = [np.array(list(ctl.compute(y, y_dot, 0.002 + k * dt, dt).torques.values())) for k in range(400)]
    tau_b = taus[-1]
    jump = np.linalg.norm(tau_b - tau_a)
    steps = np.linalg.norm(np.diff(np.vstack([tau_a, *taus]), axis=0), axis=1)
    print(f"hierarchy switch: |tau_b - tau_a| = {jump:.2f} Nm, largest step per cycle {steps.max():.4f} Nm")
    assert jump > 1.0  # the two hierarchies really command different torques
    assert steps.max() <= 1.5 * jump * dt / T * 1.05  # the cubic (4.68): peak rate 1.5 / T
    assert ctl.spec.name == "stiff"


def _closed_loop(ctl, sim, steps: int, record=None) -> None:
    for _ in range(steps):
        s = sim.state(include_tools=False)
        y, y_dot = ctl.generalized(dict(zip(s.joint_names, s.position)), dict(zip(s.joint_names, s.velocity)),
                                   tuple(s.base_pose), tuple(s.base_twist))
        out = ctl.compute(y, y_dot, s.time, 0.001)
        sim.set_joint_torques(out.torques)
        sim.set_base_twist(out.base_twist)
        sim.step()
        if record is not None:
            record.append(out)


@pytest.mark.timeout(240)
def test_multi_level_formulation_in_the_simulator_converges_with_its_storages():
    """Sec. 5.2 on Justin: after a 5 cm step of the right TCP, S_1 (5.64) decays and the TCP arrives."""
    from justin_sim import SimConfig, Simulator

    spec = load_hierarchy(ROOT / "config" / "hierarchies" / "justin_multi_level.yaml")
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml", formulation="multi_level")
    ctl = WholeBodyController(config, spec)
    sim = Simulator(SimConfig(scene="empty"))
    _closed_loop(ctl, sim, 200)
    task = ctl.cartesian_tasks()["right_tcp"]
    goal = task.target.translation + np.array([0.05, 0.0, 0.0])
    task.set_target(pin.SE3(task.target.rotation, goal))
    outs: list = []
    _closed_loop(ctl, sim, 1500, outs)
    S = np.array([[lvl.storage for lvl in o.levels] for o in outs])  # (steps, 3)
    assert [lvl.name for lvl in outs[0].levels] == ["right_tcp", "left_tcp", "posture"]
    err = np.linalg.norm(sim.site_pose("right_tcp").position - goal)
    print(f"multi_level: S_1 {S[0, 0]:.4f} -> {S[-1, 0]:.2e} J, S_2 {S[0, 1]:.2e} -> {S[-1, 1]:.2e} J, "
          f"TCP error {err * 1e3:.2f} mm")
    assert S[0, 0] > 0.3  # 1/2 * 500 N/m * (0.05 m)^2 = 0.625 J at the step
    assert S[-1, 0] < 0.02 * S[0, 0]
    assert np.diff(S[:, 0]).max() <= 1e-6 * S[0, 0]  # S_1 never increases beyond integration error
    assert err < 0.01
    assert np.all(np.isfinite(S))
    with pytest.raises(HierarchySpecError, match="changes its rows at run time"):
        WholeBodyController(config, load_hierarchy(DEFAULT))  # self-collision above the last level


def test_a_switch_before_the_first_cycle_starts_both_hierarchies_relaxed():
    """Both the new and the blended-out hierarchy's springs start at the measured state: no lurch."""
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml",
                              torque_limit={"torso_1": 300.0, "torso_2": 600.0, "torso_3": 400.0})
    ctl = WholeBodyController(config, load_hierarchy(DEFAULT))
    other = spec_from_mapping({"name": "one_tcp", "levels": [{"tasks": [
        {"name": "right_tcp", "type": "cartesian_impedance", "frame": "right_tcp"}]}]})
    ctl.set_hierarchy(other, 0.0, 0.5)  # before any cycle ran
    y = ctl.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "left_arm_4": 1.0, "right_arm_4": -1.0})
    state = ctl.robot.state(y, np.zeros_like(y))
    gravity = np.array(state.g[3:])
    for k in range(5):
        out = ctl.compute(y, np.zeros_like(y), 0.001 * k, 0.001)
        tau = np.array(list(out.torques.values()))
        assert np.max(np.abs(tau - gravity)) < 1.0, f"cycle {k}: springs were not relaxed"
        assert max(abs(v) for v in out.base_twist) < 1e-6


def test_a_task_force_held_at_its_limit_does_not_drive_the_base_through_the_dead_band():
    """The window case: the Cartesian force saturates at +10 N against a surface; with the base dead
    band (15 N) the admittance gets nothing, without it the base would creep into the surface."""
    spec = spec_from_mapping({"name": "press", "levels": [{"tasks": [
        {"name": "right_tcp", "type": "cartesian_impedance", "frame": "right_tcp",
         "force_min": [-10, -10, -10, -5, -5, -5], "force_max": [10, 10, 10, 5, 5, 5]}]}]})
    twists = {}
    for threshold in (0.0, 15.0):
        config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml",
                                  base_force_threshold=(threshold, 0.8 * threshold), max_base_accel=(100.0, 100.0))
        ctl = WholeBodyController(config, spec)
        y = ctl.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "right_arm_4": -1.0})
        ctl.compute(y, np.zeros_like(y), 0.0, 0.001)
        task = ctl.cartesian_tasks()["right_tcp"]
        task.set_target(pin.SE3(task.target.rotation, task.target.translation + np.array([0.3, 0.0, 0.0])))
        for k in range(1, 200):  # the TCP is blocked (a surface): the state does not change
            out = ctl.compute(y, np.zeros_like(y), 0.001 * k, 0.001)
        twists[threshold] = out.base_twist
    print(f"base twist after 0.2 s pressing: no dead band {twists[0.0]}, 15 N dead band {twists[15.0]}")
    assert math.hypot(*twists[0.0][:2]) > 1e-3  # the saturated force keeps pushing the base
    assert max(abs(v) for v in twists[15.0]) == 0.0


def test_a_tool_given_as_tcp_parameters_is_the_controlled_and_reported_frame():
    """The planner sends a held tool as tcp_* parameters of its hand's task: the controller reports the
    tool frame's pose (/wbc/tcp_pose/*) and rejects a quaternion that is not unit, naming the key."""
    tool = {"tcp_x": 0.0, "tcp_y": 0.0, "tcp_z": 0.27, "tcp_qx": 0.0, "tcp_qy": -math.sqrt(0.5), "tcp_qz": 0.0,
            "tcp_qw": math.sqrt(0.5)}
    spec = spec_from_mapping({"name": "wiper", "levels": [{"tasks": [
        {"name": "wiper", "type": "cartesian_impedance", "frame": "right_grasp", "parameters": tool}]}]})
    ctl = WholeBodyController(ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml"), spec)
    y = ctl.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "right_arm_4": -1.0})
    out = ctl.compute(y, np.zeros_like(y), 0.0, 0.001)
    T = ctl.robot.state(y).frame_pose("right_grasp") * pin.XYZQUATToSE3(np.array([0, 0, 0.27, 0, -math.sqrt(0.5), 0,
                                                                                  math.sqrt(0.5)]))
    assert out.tool_poses["wiper"].isApprox(T, 1e-9)
    np.testing.assert_allclose(T.rotation[:, 0], ctl.robot.state(y).frame_pose("right_grasp").rotation[:, 2], atol=1e-9)
    rounded = {**tool, "tcp_qy": -0.7071068, "tcp_qw": 0.7071068}  # as written in a YAML file: |q| = 1 + 2e-8
    ctl.set_hierarchy(spec_from_mapping({"name": "rounded", "levels": [{"tasks": [
        {"name": "wiper", "type": "cartesian_impedance", "frame": "right_grasp", "parameters": rounded}]}]}), 0.0)
    bad = spec_from_mapping({"name": "bad", "levels": [{"tasks": [
        {"name": "wiper", "type": "cartesian_impedance", "frame": "right_grasp", "parameters": {**tool, "tcp_qw": 0.9}}]}]})
    with pytest.raises(HierarchySpecError, match=r"levels\[0\]\.tasks\[0\].*tcp_q.*not a unit quaternion"):
        ctl.set_hierarchy(bad, 0.0)


def test_every_task_type_builds_from_the_defaults_of_the_schema():
    """A task given only its type (and a frame where it needs one) gets the schema's documented parameter
    defaults, and those are values the task accepts (torso_workspace's load_force once defaulted to 0 N,
    which the load-dependent boundaries (3.44) reject)."""
    from wbc_controller.hierarchy_spec import TASK_TYPES

    tasks = [{"name": f"t_{kind}", "type": kind, **({"frame": "right_tcp"} if rule["frame"] else {})}
             for kind, rule in TASK_TYPES.items()]
    spec = spec_from_mapping({"name": "defaults", "levels": [{"tasks": [t]} for t in tasks]})
    ctl = WholeBodyController(ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml"), spec)
    built = {spec.name: task for level in ctl._active.levels for spec, task in level}
    assert built.keys() == {t["name"] for t in tasks}
    assert built["t_torso_workspace"].f_load == TASK_TYPES["torso_workspace"]["params"]["load_force"] == 470.0


def test_platform_singularity_shaping_passes_a_translation_through_and_commands_the_legs():
    """With platform_singularity the base command goes through the Fig. 3.10 shaper: a base driven
    straight by a Cartesian step (ICR at infinity) gets exactly the unshaped command; the four legs
    get their locked length."""
    robot_yaml = ROOT / "config" / "robots" / "justin.yaml"
    spec = load_hierarchy(DEFAULT)
    plain = WholeBodyController(ControllerConfig(robot_yaml=robot_yaml), spec)
    shaped = WholeBodyController(ControllerConfig(robot_yaml=robot_yaml, platform_singularity=True), spec)
    y = plain.robot.neutral()
    y_dot = np.zeros_like(y)
    for ctl in (plain, shaped):
        ctl.compute(y, y_dot, 0.0, 0.001)
        task = ctl.cartesian_tasks()["right_tcp"]
        task.set_target(pin.SE3(task.target.rotation, task.target.translation + np.array([0.3, 0.0, 0.0])))
    moved = 0.0
    for k in range(1, 300):
        a, b = plain.compute(y, y_dot, 0.001 * k, 0.001), shaped.compute(y, y_dot, 0.001 * k, 0.001)
        assert b.base_twist == pytest.approx(a.base_twist, abs=1e-12)
        moved = max(moved, abs(a.base_twist[0]))
    assert moved > 1e-3  # the step really drives the base
    assert b.leg_lengths == {f"leg_{w}_length": 0.075 for w in ("fl", "rl", "rr", "fr")}
    assert a.leg_lengths == {} and not shaped.platform_motion.command.active
    with pytest.raises(ConfigError, match="platform_field"):
        ControllerConfig(robot_yaml=robot_yaml, platform_field=(0.0, 2.0))


def test_a_held_tools_payload_blends_in_with_the_switch_and_is_compensated():
    """payload_mass / payload_com_* of a Cartesian task: over the switch the model's hand mass grows
    linearly in the blend s from 0 to the tool's 0.7 kg, the gravity torques follow, and after it the
    controller's gravity is the loaded model's; a negative mass is rejected naming the key."""
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml", coupling_compensation=False)
    ctl = WholeBodyController(config, load_hierarchy(DEFAULT))
    y = ctl.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "right_arm_4": -1.0})
    y_dot = np.zeros_like(y)
    joint = ctl.robot.model.frames[ctl.robot.frame_id("right_grasp")].parentJoint
    m0 = ctl.robot.model.inertias[joint].mass
    ctl.compute(y, y_dot, 0.0, 0.001)
    g0 = ctl.robot.state(y).g.copy()
    broom = {"payload_mass": 0.7, "payload_com_x": 0.0, "payload_com_y": 0.0, "payload_com_z": 0.675}
    spec = spec_from_mapping({"name": "broom", "levels": [{"tasks": [
        {"name": "broom", "type": "cartesian_impedance", "frame": "right_grasp", "parameters": broom}]}]})
    ctl.set_hierarchy(spec, 0.001, 0.2)
    masses, blends = [], []
    for k in range(1, 301):
        out = ctl.compute(y, y_dot, 0.001 + k * 0.001, 0.001)
        masses.append(ctl.robot.model.inertias[joint].mass - m0)
        blends.append(out.transition_progress)
    np.testing.assert_allclose(masses, 0.7 * np.array(blends), atol=1e-12)
    assert masses[0] < 0.01 and masses[-1] == pytest.approx(0.7, abs=1e-12)
    g1 = ctl.robot.state(y).g
    T = ctl.robot.state(y).frame_pose("right_grasp")
    J = ctl.robot.state(y).point_jacobian(joint, T.act(np.array([0.0, 0.0, 0.675])))
    np.testing.assert_allclose(g1 - g0, 0.7 * 9.81 * J[2], atol=1e-9)  # J_c^T m g0 of the point mass
    with pytest.raises(HierarchySpecError, match=r"levels\[0\]\.tasks\[0\]\.parameters\.payload_mass: -0.1 kg must be >= 0"):
        spec_from_mapping({"name": "bad", "levels": [{"tasks": [
            {"name": "broom", "type": "cartesian_impedance", "frame": "right_grasp",
             "parameters": {**broom, "payload_mass": -0.1}}]}]})
    assert ctl.spec.name == "broom"


@pytest.mark.parametrize("lower", ["posture level", "joint damping"])
def test_lower_levels_and_the_joint_damping_do_not_reach_the_tool_while_the_base_stands(lower):
    """The projectors see the base standing (STANDING_BASE): with the base in its dead band, a lower
    level -- and the joint damping on the lowest level (Fig. 6.3) -- changes the tool's acceleration
    by nothing, so in contact it changes the tool's force by nothing. The plant is the physical one:
    the base at rest (its admittance gets nothing), the upper body under the physical M, C, g and the
    commanded torques (with the coupling compensation (5.14))."""
    joints = [f"torso_{i}" for i in (1, 2, 3)] + [f"{side}_arm_{i}" for side in ("left", "right") for i in range(1, 8)]
    posture = {"name": "posture", "type": "joint_impedance", "joints": joints, "stiffness": [200.0]}
    tool = {"name": "right_tcp", "type": "cartesian_impedance", "frame": "right_tcp"}
    if lower == "posture level":  # (levels, joint damping) without and with the lower part
        cases = [([{"tasks": [tool]}], 0.0), ([{"tasks": [tool]}, {"tasks": [posture]}], 0.0)]
    else:
        cases = [([{"tasks": [tool]}, {"tasks": [posture]}], 0.0), ([{"tasks": [tool]}, {"tasks": [posture]}], 5.0)]
    accelerations = []
    for levels, joint_damping in cases:
        config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml", base_force_threshold=(100.0, 100.0),
                                  platform_singularity=False, default_torque_limit=1e4, joint_damping=joint_damping)
        ctl = WholeBodyController(config, spec_from_mapping({"name": "closed_loop", "projector_type": "augmented_dynamic",
                                                              "levels": levels}))
        robot = ctl.robot
        y0 = robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "right_arm_2": -0.4, "right_arm_4": -1.2})
        ctl.compute(y0, np.zeros_like(y0), 0.0, 0.001)  # springs relax at y0
        rng = np.random.default_rng(5)
        y = y0 + 0.02 * rng.normal(size=y0.size)
        y_dot = np.r_[np.zeros(3), 0.2 * rng.normal(size=y0.size - 3)]
        out = ctl.compute(y, y_dot, 0.001, 0.001)
        assert out.saturated == 0
        assert max(abs(v) for v in out.base_twist) == 0.0  # the base stands
        st = robot.state(y, y_dot)
        tau_q = np.array([out.torques[j] for j in ctl.motor_joints])
        q_ddot = np.linalg.solve(st.M[3:, 3:], tau_q - st.g[3:] - (st.C @ y_dot)[3:])  # r_ddot = 0
        accelerations.append(st.frame_jacobian(robot.frame_id("right_tcp")) @ np.r_[np.zeros(3), q_ddot])
    a_without, a_with = accelerations
    print(f"{lower}: tool acceleration without {np.round(a_without, 3)}, with {np.round(a_with, 3)}")
    assert np.linalg.norm(a_without) > 0.1  # the tool task does act
    # exact but for the standing base's finite inertia (100 M_adm): 1.5e-5 and 2.3e-5 relative measured
    assert np.max(np.abs(a_with - a_without)) < 1e-4 * max(1.0, np.max(np.abs(a_without)))


def test_the_viscous_joint_friction_of_the_model_file_is_compensated():
    """``friction_compensation`` adds D_f q_dot with D_f = S^T diag(d) S from the model file's joint damping:
    for the Justin MJCF that is the simulator's own dof_damping (torso 2.0, arm joints 0.5 / 0.3 N m s/rad)."""
    import mujoco

    robot_yaml = ROOT / "config" / "robots" / "justin.yaml"
    spec = load_hierarchy(DEFAULT)
    plain = WholeBodyController(ControllerConfig(robot_yaml=robot_yaml), spec)
    comp = WholeBodyController(ControllerConfig(robot_yaml=robot_yaml, friction_compensation=True), spec)
    robot = comp.robot
    mj = mujoco.MjModel.from_xml_path(str(robot.config.model_file))
    d_sim = {mj.joint(j).name: float(mj.dof_damping[mj.jnt_dofadr[j]]) for j in range(mj.njnt)}
    D = robot.viscous_friction
    assert D.shape == (robot.nv, robot.nv) and np.allclose(D, D.T)
    for i, name in enumerate(robot.joint_names):
        if name in d_sim:
            assert D[i, i] == pytest.approx(d_sim[name]), name
    assert D[robot.joint_index("right_arm_1"), robot.joint_index("right_arm_1")] == 0.5
    assert D[robot.joint_index("torso_2"), robot.joint_index("torso_2")] == 2.0

    rng = np.random.default_rng(3)
    y = robot.neutral()
    y_dot = np.zeros(robot.nv)
    y_dot[3:] = rng.uniform(-0.3, 0.3, robot.nv - 3)
    for ctl in (plain, comp):
        ctl.compute(y, np.zeros(robot.nv), 0.0, 1e-3)  # relax the springs at y
    t_plain = np.array(list(plain.compute(y, y_dot, 1e-3, 1e-3).torques.values()))
    t_comp = np.array(list(comp.compute(y, y_dot, 1e-3, 1e-3).torques.values()))
    np.testing.assert_allclose(t_comp - t_plain, D[3:, 3:] @ y_dot[3:], atol=1e-9)
    assert np.abs(t_comp - t_plain).max() > 0.1  # it is not nothing: up to 0.6 N m at 0.3 rad/s
    np.testing.assert_allclose(np.array(list(comp.compute(y, np.zeros(robot.nv), 2e-3, 1e-3).torques.values())),
                               np.array(list(plain.compute(y, np.zeros(robot.nv), 2e-3, 1e-3).torques.values())),
                               atol=1e-9)


@pytest.mark.timeout(240)
def test_the_feedforward_shrinks_the_tracking_error_of_a_fast_move_in_the_simulator():
    """Sec. 2.2.1 in closed loop: the right TCP moves 0.2 m sideways in 1 s (peak acceleration
    1.15 m/s^2) on the default hierarchy. With the task's feedforward the TCP lags its reference by
    a fraction of the plain impedance's lag (500 N/m has to pull the arm's inertia along)."""
    import yaml
    from justin_sim import SimConfig, Simulator

    errors = {}
    for ff in (0, 1):
        data = yaml.safe_load(DEFAULT.read_text())
        task_spec = next(t for t in data["levels"][0]["tasks"] if t["name"] == "right_tcp")
        task_spec["parameters"] = {"feedforward": ff}
        ctl = WholeBodyController(ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml"),
                                  spec_from_mapping(data))
        sim = Simulator(SimConfig(scene="empty"))
        _closed_loop(ctl, sim, 300)
        task = ctl.cartesian_tasks()["right_tcp"]
        start, R = task.target.translation.copy(), task.target.rotation
        q = pin.Quaternion(R)
        t0 = sim.state(include_tools=False).time
        traj = CartesianTrajectory(_min_jerk_points(t0, start, np.array([0.0, 0.2, 0.0]), 1.0,
                                                    np.array([q.x, q.y, q.z, q.w])))
        ctl.set_trajectory("right_tcp", traj)
        worst = 0.0
        for _ in range(1200):
            _closed_loop(ctl, sim, 1)
            t = sim.state(include_tools=False).time
            worst = max(worst, float(np.linalg.norm(sim.site_pose("right_tcp").position - traj.pose(t).translation)))
        errors[ff] = worst
    print(f"largest TCP tracking error: plain impedance {errors[0] * 1e3:.1f} mm, with the feedforward "
          f"{errors[1] * 1e3:.1f} mm")
    assert errors[0] > 0.005  # the move is fast enough to need it
    assert errors[1] < 0.4 * errors[0]


def test_the_feedforward_parameter_is_validated():
    task = {"name": "tcp", "type": "cartesian_impedance", "frame": "right_tcp", "parameters": {"feedforward": 0.5}}
    with pytest.raises(HierarchySpecError, match=r"levels\[0\]\.tasks\[0\]\.parameters\.feedforward: 0.5 must be 0 "
                                                 r"\(off\) or 1 \(on\)"):
        spec_from_mapping({"name": "bad", "levels": [{"tasks": [task]}]})
    spec = spec_from_mapping({"name": "ml", "levels": [{"tasks": [dict(task, parameters={"feedforward": 1})]},
                                                       {"tasks": [{"name": "p", "type": "joint_impedance"}]}]})
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml", formulation="multi_level")
    with pytest.raises(HierarchySpecError, match=r"levels\[0\]\.tasks\[0\]\.parameters\.feedforward: the "
                                                 r"multi_level formulation has no tracking feed-forward"):
        WholeBodyController(config, spec)


def test_keyvalue_parameters_are_read_as_numbers_in_every_float_notation():
    """SetHierarchy carries parameters as diagnostic_msgs/KeyValue strings, written by str(float): '-9e-05'
    (no dot) is a string to YAML 1.1 and was rejected; every float notation must arrive as that number."""
    values = {"tcp_x": "-9e-05", "tcp_y": "1.5E+2", "tcp_z": "0.25", "payload_mass": "1", "feedforward": "1.0"}
    task = {"name": "tcp", "type": "cartesian_impedance", "frame": "right_tcp",
            "parameters": [{"key": k, "value": v} for k, v in values.items()]}
    got = spec_from_mapping({"name": "kv", "levels": [{"tasks": [task]}]}).levels[0].tasks[0].parameters
    assert got == {k: float(v) for k, v in values.items()}
    for bad, problem in (("true", "True must be a finite number"), ("nan", "nan must be a finite number"),
                         ("x1", "'x1' must be a finite number")):
        task["parameters"] = [{"key": "tcp_x", "value": bad}]
        with pytest.raises(HierarchySpecError, match=re.escape(f"levels[0].tasks[0].parameters.tcp_x: {problem}")):
            spec_from_mapping({"name": "kv", "levels": [{"tasks": [task]}]})


def test_cycles_without_reports_command_the_same_torques():
    """report=False evaluates only what the torques need (no storages, not even the base's; the
    manipulability tasks skip their row where inactive): the commands equal those of reporting
    cycles, one arm's manipulability task active (threshold above its m_kin), the other's not; and
    the reports equal those of every task's full evaluation."""
    import yaml

    raw = yaml.safe_load(DEFAULT.read_text())
    for task in raw["levels"][-1]["tasks"]:
        if task["name"] == "left_arm_singularity":
            task["parameters"]["threshold"] = 0.5  # m_kin ~0.07 at this pose: active
    # the two singularity tasks on a level of their own (two rows, one inactive): unlike the lowest
    # level, whose other rows span every coordinate, its kinetic energy depends on the inactive row
    last = raw["levels"][-1]["tasks"]
    raw["levels"].insert(-1, {"name": "singularities", "tasks": [t for t in last if t["type"] == "manipulability"]})
    raw["levels"][-1]["tasks"] = [t for t in last if t["type"] != "manipulability"]
    spec = spec_from_mapping(raw)
    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml")
    ctls = [WholeBodyController(config, spec) for _ in range(2)]
    rng = np.random.default_rng(7)
    y0 = ctls[0].robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "left_arm_2": 0.4, "right_arm_2": -0.4,
                                         "left_arm_4": 1.0, "right_arm_4": -1.0})
    phase = rng.uniform(0.0, 2.0 * np.pi, y0.size)
    for k in range(40):
        if k == 5:
            for ctl in ctls:
                task = ctl.cartesian_tasks()["right_tcp"]
                task.set_target(pin.SE3(task.target.rotation, task.target.translation + np.array([0.05, 0.0, 0.02])))
        t = 0.001 * k
        y, y_dot = y0 + 0.02 * np.sin(3.0 * t + phase), 0.06 * np.cos(3.0 * t + phase)
        full, lean = ctls[0].compute(y, y_dot, t, 0.001, report=True), ctls[1].compute(y, y_dot, t, 0.001, report=False)
        assert np.allclose(list(lean.torques.values()), list(full.torques.values()), rtol=0.0, atol=1e-10)
        assert np.allclose(lean.base_twist, full.base_twist, rtol=0.0, atol=1e-12)
        assert lean.mobile_base is None and math.isfinite(full.mobile_base.storage)  # (5.21) only when reporting
    acts = {r.name: r.activation for r in full.tasks}
    assert acts["left_arm_singularity"] == 1.0 and acts["right_arm_singularity"] == 0.0
    assert max(abs(v) for v in full.torques.values()) > 1.0  # the step: real torques compared
    _assert_report_is_that_of_the_full_rows(ctls[0], full)


def _assert_report_is_that_of_the_full_rows(ctl, out):
    """The report of a cycle whose command evaluated only what the torques need equals the one of
    every task's full evaluation: the kinetic energy T_i = 1/2 (J_i v)^T (J_i M^-1 J_i^T)^+ (J_i v)
    of each level's full rows (the inactive manipulability row is the real gradient, not zero), and
    the projected-torque ratios of the hierarchy evaluated on the full rows."""
    from wbc_controller.hierarchy import HierarchyLevel
    from wbc_controller.whole_body import N_BASE, STANDING_BASE

    state, active = ctl.last_state, ctl._active
    evals = [[obj.evaluate(state) for _, obj in tasks] for tasks in active.levels]
    inactive_rows = [e.J for level in evals for e in level if e.name == "right_arm_singularity"]
    assert np.linalg.norm(inactive_rows[0]) > 1e-3  # a real row, which the command did not compute
    levels = []
    for i, (level, rep) in enumerate(zip(evals, out.levels)):
        J = np.concatenate([e.J for e in level])
        v = J @ state.y_dot
        T = 0.5 * v @ np.linalg.pinv(J @ state.M_inv @ J.T, rcond=1e-8, hermitian=True) @ v
        assert rep.kinetic == pytest.approx(T, rel=1e-6, abs=1e-12), rep.name
        tau = sum(e.tau for e in level)
        if i == len(evals) - 1:
            tau = tau.copy()
            tau[N_BASE:] -= ctl.config.joint_damping * state.y_dot[N_BASE:]
            levels.append(HierarchyLevel(np.zeros((0, J.shape[1])), tau))
        else:
            a = np.concatenate([np.ones(e.dim) if e.activation is None else e.activation for e in level])
            levels.append(HierarchyLevel(J, tau, activation=a))
    M, M_inv = state.M.copy(), state.M_inv.copy()
    m = STANDING_BASE * np.array(ctl.config.admittance_mass)
    M[:N_BASE, :N_BASE], M_inv[:N_BASE, :N_BASE] = np.diag(m), np.diag(1.0 / m)
    ratios = active.hierarchy.evaluate(levels, M, M_factor=(None, M_inv), ratios=True).ratios
    for r in out.tasks:
        assert r.projected_torque_ratio == pytest.approx(ratios[r.level], rel=1e-9, abs=1e-12), r.name


def test_a_reporting_cycle_in_two_steps_equals_one_compute():
    """command() then, after the send, cycle_report(): the same torques, storages (with their
    rates), task reports and tool poses as compute(report=True); the report of a cycle is given
    once, and not once a newer state reused the robot's Data."""
    from wbc_controller.model import StateError

    config = ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml")
    one, two = (WholeBodyController(config, load_hierarchy(DEFAULT)) for _ in range(2))
    y0 = one.robot.y_from_positions({"torso_2": 0.3, "torso_3": 0.6, "left_arm_2": 0.4, "right_arm_2": -0.4,
                                     "left_arm_4": 1.0, "right_arm_4": -1.0})
    phase = np.random.default_rng(3).uniform(0.0, 2.0 * np.pi, y0.size)
    for k in range(30):
        if k == 3:
            for ctl in (one, two):
                task = ctl.cartesian_tasks()["right_tcp"]
                task.set_target(pin.SE3(task.target.rotation, task.target.translation + np.array([0.05, 0.0, 0.02])))
        t = 0.001 * k
        y, y_dot = y0 + 0.02 * np.sin(3.0 * t + phase), 0.06 * np.cos(3.0 * t + phase)
        report = k % 5 == 4
        full = one.compute(y, y_dot, t, 0.001, report=report)
        cmd = two.command(y, y_dot, t, 0.001, report=report)
        assert cmd.torques == full.torques and cmd.base_twist == full.base_twist
        assert cmd.levels == () and cmd.mobile_base is None  # the command alone carries no report
        if not report:
            continue
        rep = two.cycle_report()
        assert rep.torques == full.torques and rep.tasks == full.tasks
        assert rep.levels == full.levels and rep.mobile_base == full.mobile_base
        assert all(math.isfinite(lv.kinetic) for lv in rep.levels) and any(lv.kinetic > 0.0 for lv in rep.levels)
        assert rep.tool_poses.keys() == full.tool_poses.keys()
        for name, pose in rep.tool_poses.items():
            assert pose.isApprox(full.tool_poses[name], 1e-12)
            np.testing.assert_array_equal(rep.tool_wrenches[name], full.tool_wrenches[name])
    with pytest.raises(RuntimeError, match="no reporting cycle to finish"):
        two.cycle_report()  # given once
    two.command(y, y_dot, 0.03, 0.001, report=True)
    two.robot.state(y, y_dot)  # a newer state in the robot's scratch Data
    with pytest.raises(StateError, match="stale RobotState"):
        two.cycle_report()


def test_generalized_from_arrays_equals_the_named_form_for_any_name_order():
    """The node's path (arrays in the message's name order, an index map kept per names tuple) gives
    the y, y_dot of generalized(): shuffled names, unknown ones (skipped), missing ones (0), a
    repeated one (the last wins), and a new names tuple after the first."""
    ctl = WholeBodyController(ControllerConfig(robot_yaml=ROOT / "config" / "robots" / "justin.yaml"), load_hierarchy(DEFAULT))
    rng = np.random.default_rng(3)
    motors = list(ctl.motor_joints)
    base_pose, base_twist = (0.4, -0.2, 2.1), (0.3, 0.1, -0.5)
    for trial in range(4):
        names = [n for n in motors if rng.random() > 0.15] + ["head_pan", "not_a_joint"]
        names.append(names[0])  # repeated: the last value counts
        rng.shuffle(names)
        names = tuple(names)
        for _ in range(2):  # the second time with the kept map
            pos, vel = rng.normal(size=len(names)), rng.normal(size=len(names))
            y, y_dot = ctl.generalized_from_arrays(names, pos, vel, base_pose, base_twist)
            y_ref, y_dot_ref = ctl.generalized(dict(zip(names, pos.tolist())), dict(zip(names, vel.tolist())),
                                               base_pose, base_twist)
            assert np.array_equal(y, y_ref) and np.array_equal(y_dot, y_dot_ref), trial
    assert np.count_nonzero(y) < y.size  # some joints were missing: their 0 was compared too
