"""Stroke trajectories of the task planner (Sec. 7.3): geometry, timing, followers of a held tool."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ros_graph import REPO_ROOT
from task_planner import RobotInfo, load_task, min_jerk, plan_phase
from task_planner.geometry import inverse, matrix_to_quat, quat_to_matrix, rot_y, rot_z, transform

TASKS = REPO_ROOT / "config" / "tasks"
DATA = REPO_ROOT / "tests" / "data" / "planner"


@pytest.fixture(scope="module")
def window():
    return load_task(TASKS / "window.yaml", RobotInfo.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml"))


@pytest.fixture(scope="module")
def robot():
    return RobotInfo.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml")


START = transform(rot_z(0.3) @ rot_y(1.2), [0.6, -0.3, 0.9])  # a tool frame somewhere near home


def test_min_jerk_profile():
    tau = np.linspace(0.0, 1.0, 1001)
    s, ds = min_jerk(tau)
    assert s[0] == 0.0 and s[-1] == 1.0 and ds[0] == 0.0 and ds[-1] == 0.0
    assert ds.max() == pytest.approx(1.875)  # peak speed = 1.875 x mean
    assert np.all(np.diff(s) >= 0.0)


def test_quaternion_roundtrip_seeded():
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[3] >= 0 else -q
        np.testing.assert_allclose(matrix_to_quat(quat_to_matrix(q)), q, atol=1e-12)


def test_window_phases_follow_the_pane(window):
    """Approach ends 8 cm in front of the pane, contact goes 15 cm behind it (Sec. 7.3), strokes stay
    at that depth, the retreat returns to the standoff; the controller gets the tool frame itself."""
    x_pane = 1.29
    approach = plan_phase(window, "approach", {"wiper": START}).trajectories["wiper"]
    np.testing.assert_allclose(approach.positions[0], START[:3, 3], atol=1e-9)  # starts where the hand is
    np.testing.assert_allclose(approach.tool_positions[-1], [x_pane - 0.08, 0.05, 1.5], atol=1e-9)
    contact = plan_phase(window, "contact", {}).trajectories["wiper"]
    np.testing.assert_allclose(contact.tool_positions[-1], [x_pane + 0.15, 0.05, 1.5], atol=1e-9)
    assert contact.duration == pytest.approx((0.08 + 0.15) / 0.05, abs=1e-9)
    # the reference comes to rest at the pane after 0.08 m / 0.05 m/s (the blade touches it slowly), then
    # goes on behind it: one profile through the pane hit it at 0.09 m/s (19.5 N for a few ms)
    at_pane = np.flatnonzero(np.isclose(contact.times, 0.08 / 0.05, atol=1e-9))
    assert at_pane.size == 1
    np.testing.assert_allclose(contact.tool_positions[at_pane[0]], [x_pane, 0.05, 1.5], atol=1e-9)
    np.testing.assert_allclose(contact.velocities[at_pane[0]], 0.0, atol=1e-3)  # differentiated samples
    assert np.all(np.diff(contact.tool_positions[:, 0]) >= 0.0)  # always toward the pane
    assert np.abs(contact.velocities[:, 0]).max() < 1.9 * 0.05
    execute = plan_phase(window, "execute", {}).trajectories["wiper"]
    np.testing.assert_allclose(execute.tool_positions[:, 0], x_pane + 0.15, atol=1e-12)
    # the strokes' endpoints are visited: three horizontal passes at z = 1.5, 1.3, 1.1
    for y, z in ((-0.35, 1.5), (-0.35, 1.3), (0.05, 1.3), (0.05, 1.1), (-0.35, 1.1)):
        d = np.linalg.norm(execute.tool_positions[:, 1:] - [y, z], axis=1).min()
        assert d < 1e-9
    # the tool frame: x axis (pressing) along world x, into the pane
    for q, p, pt in zip(execute.quaternions, execute.positions, execute.tool_positions):
        np.testing.assert_allclose(quat_to_matrix(q)[:, 0], [1.0, 0.0, 0.0], atol=1e-9)
        np.testing.assert_allclose(p, pt, atol=1e-12)
    retreat = plan_phase(window, "retreat", {}).trajectories["wiper"]
    np.testing.assert_allclose(retreat.tool_positions[-1], [x_pane - 0.08, -0.35, 1.1], atol=1e-9)


def test_stroke_timing_and_speed(window):
    """Each stroke is one min-jerk profile over its length at mean speed 0.12 m/s (peak 1.875 x)."""
    execute = plan_phase(window, "execute", {}).trajectories["wiper"]
    # 3 strokes of 0.4 m + 2 connectors of 0.2 m, each at 0.12 m/s mean
    assert execute.duration == pytest.approx((3 * 0.4 + 2 * 0.2) / 0.12, abs=1e-9)
    speed = np.linalg.norm(np.diff(execute.tool_positions, axis=0), axis=1) / np.diff(execute.times)
    print(f"window strokes: duration {execute.duration:.2f} s, peak speed {speed.max():.4f} m/s")
    assert speed.max() == pytest.approx(1.875 * 0.12, rel=0.02)
    assert np.all(np.diff(execute.times) > 0.0) and np.diff(execute.times).max() <= 0.05 + 1e-9
    np.testing.assert_allclose(execute.velocities[[0, -1]], 0.0)
    v_fd = np.linalg.norm(execute.velocities, axis=1)
    assert v_fd.max() == pytest.approx(1.875 * 0.12, rel=0.03)


def test_approach_alternative_passes_its_via_point(window):
    plan = plan_phase(window, "approach", {"wiper": START}, alternative=1).trajectories["wiper"]
    via = np.array([1.29 - 0.35, -0.3, 1.3 - 0.3])  # surface (x, y, z) = (-0.35, -0.3, -0.3)
    assert np.linalg.norm(plan.tool_positions - via, axis=1).min() < 1e-9
    direct = plan_phase(window, "approach", {"wiper": START}, alternative=0).trajectories["wiper"]
    assert np.linalg.norm(direct.tool_positions - via, axis=1).min() > 0.1


def test_approach_turns_to_the_stroke_orientation(window):
    plan = plan_phase(window, "approach", {"wiper": START}).trajectories["wiper"]
    np.testing.assert_allclose(quat_to_matrix(plan.quaternions[0]), START[:3, :3], atol=1e-9)
    np.testing.assert_allclose(quat_to_matrix(plan.quaternions[-1])[:, 0], [1, 0, 0], atol=1e-9)
    dq = np.einsum("ij,ij->i", plan.quaternions[1:], plan.quaternions[:-1])
    assert dq.min() > 0.99  # continuous sign, small steps


def test_mug_circles_on_the_bottom_of_the_mug(robot):
    mug = load_task(TASKS / "mug.yaml", robot)
    ex = plan_phase(mug, "execute", {}).trajectories["sponge"]
    rim = np.array([0.45, -0.95, 0.8305])  # the sim's mug_rim site with the mug resting on the table
    r = np.linalg.norm(ex.tool_positions[:, :2] - rim[:2], axis=1)
    # the bottom plate's top 10 cm below the rim, the reference 2 cm behind it
    np.testing.assert_allclose(ex.tool_positions[:, 2], rim[2] - 0.10 - 0.02, atol=1e-12)
    assert r.max() == pytest.approx(0.015, abs=1e-9)
    assert r.min() > 0.015 * math.cos(math.pi / 48) - 1e-9  # chords of a 48-gon
    angle = np.unwrap(np.arctan2(ex.tool_positions[:, 1] - rim[1], ex.tool_positions[:, 0] - rim[0]))
    assert abs(angle[-1] - angle[0]) / (2 * math.pi) == pytest.approx(3.0, abs=1e-6)  # 3 turns


def _grasp_poses(traj, T_grasp_tool):
    """World poses of the leader's grasp frame along a tool-frame trajectory."""
    T_tool_grasp = inverse(T_grasp_tool)
    return [transform(quat_to_matrix(q), p) @ T_tool_grasp for q, p in zip(traj.quaternions, traj.positions)]


def test_broom_follower_keeps_its_offset(robot):
    """The left hand stays 25 cm down the stick from the right grasp frame (broom_two_hands.yaml's offset)."""
    broom = load_task(DATA / "broom_two_hands.yaml", robot)
    plan = plan_phase(broom, "execute", {})
    lead, left = plan.trajectories["broom"], plan.trajectories["left_hand"]
    np.testing.assert_array_equal(left.tool_positions, left.positions)  # no tool: its own frame (logs, plots)
    grasps = _grasp_poses(lead, broom.tools["broom"].T_grasp_tool)
    for T_g, qf, pf in zip(grasps, left.quaternions, left.positions):
        np.testing.assert_allclose(pf, T_g[:3, 3] + T_g[:3, :3] @ [0.0, 0.0, 0.25], atol=1e-9)
        np.testing.assert_allclose(quat_to_matrix(qf), T_g[:3, :3] @ rot_z(2 * np.pi / 3) @ rot_y(-np.pi / 2), atol=1e-9)
    # broom head 5 cm below the floor (pressing reference), stick 50 deg from the vertical: grasp cos(50 deg) above
    np.testing.assert_allclose(lead.tool_positions[:, 2], -0.05, atol=1e-12)
    np.testing.assert_allclose([T[2, 3] for T in grasps], -0.05 + np.cos(np.radians(50.0)), atol=1e-9)


def test_a_follower_without_offset_moves_the_leaders_own_frame(robot):
    """config/tasks/broom.yaml: the left hand's task controls the same broom head as the right hand's (no
    offset), so in every phase its trajectory is the leader's, point for point."""
    broom = load_task(TASKS / "broom.yaml", robot)
    np.testing.assert_array_equal(broom.followers["broom_left"].T_leader_follower, np.eye(4))
    for phase in ("approach", "contact", "execute", "retreat"):
        plan = plan_phase(broom, phase, {"broom": START, "broom_left": START})
        lead, left = plan.trajectories["broom"], plan.trajectories["broom_left"]
        np.testing.assert_allclose(left.times, lead.times, atol=0.0)
        np.testing.assert_allclose(left.positions, lead.positions, atol=1e-12)
        np.testing.assert_allclose(left.quaternions, lead.quaternions, atol=1e-12)
        np.testing.assert_allclose(left.tool_positions, lead.tool_positions, atol=1e-12)
    assert len(plan_phase(broom, "execute", {}).trajectories["broom_left"].times) > 10


def test_broom_follower_blends_in_from_its_own_pose(robot):
    """In the approach the follower starts where its hand is and ends on the leader's offset pose."""
    broom = load_task(DATA / "broom_two_hands.yaml", robot)
    left_start = transform(rot_y(2.0), [0.55, 0.3, 0.85])
    plan = plan_phase(broom, "approach", {"broom": START, "left_hand": left_start})
    lead, left = plan.trajectories["broom"], plan.trajectories["left_hand"]
    np.testing.assert_allclose(left.positions[0], left_start[:3, 3], atol=1e-9)
    np.testing.assert_allclose(quat_to_matrix(left.quaternions[0]), left_start[:3, :3], atol=1e-9)
    T_end = _grasp_poses(lead, broom.tools["broom"].T_grasp_tool)[-1]
    np.testing.assert_allclose(left.positions[-1], T_end[:3, 3] + T_end[:3, :3] @ [0.0, 0.0, 0.25], atol=1e-9)
    step = np.linalg.norm(np.diff(left.positions, axis=0), axis=1).max()
    assert step < 0.05  # no jump of the target
