"""Task files of Chapter 7 (config/tasks/*.yaml): Table 7.1 values, tool-frame handling, validation."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from ros_graph import REPO_ROOT
from task_planner import RobotInfo, TaskSpecError, load_task
from task_planner.geometry import rot_y, rot_z, rpy_to_matrix

TASKS = REPO_ROOT / "config" / "tasks"
DATA = Path(__file__).parent / "data" / "planner"
INF = math.inf


@pytest.fixture(scope="module")
def robot() -> RobotInfo:
    return RobotInfo.from_yaml(REPO_ROOT / "config" / "robots" / "justin.yaml")


def _task(spec, name):
    return next(t for lvl in spec.levels for t in lvl.tasks if t.name == name)


# Table 7.1 in tool axes (x, y, z): translational [N/m], rotational [Nm/rad], force limits [N]; the tools
# whose Cartesian tasks share the Table 7.1 frame (the broom: one task per hand)
TABLE_7_1 = {
    "mug": (("sponge",), (400, 400, 800), (30, 30, 60), [(-20, 20)] * 3, ["left_arm", "right_arm", "torso"]),
    "window": (("wiper",), (100, 500, 1000), (500, 10, 10), [(-INF, 10), (-INF, INF), (-INF, INF)],
               ["right_arm", "torso", "base"]),
    "broom": (("broom", "broom_left"), (1000, 500, 300), (200, 10, 500), [(-INF, INF), (-INF, INF), (-10, INF)],
              ["left_arm", "right_arm", "torso", "base"]),
}


@pytest.mark.parametrize("name", sorted(TABLE_7_1))
def test_table_7_1_values_reach_the_controller_on_the_tool_frame(robot, name):
    """Sent on the hand's grasp frame with the tool frame as tcp_* parameters; the stiffness and the
    limits are Table 7.1's along the tool axes: unchanged for a one-handed tool, split between the hands
    that hold the broom so that their sum on the head is Table 7.1's."""
    from wbc_controller.whole_body import _tcp_parameter

    tools, k_t, k_r, limits, actuators = TABLE_7_1[name]
    task = load_task(TASKS / f"{name}.yaml", robot)
    assert sorted(task.actuators) == sorted(actuators)
    sent = [_task(task.hierarchy, tool) for tool in tools]
    assert [s.frame for s in sent] == [f"{task.tools[tool].hand}_grasp" for tool in tools]
    assert tuple(sum(k) for k in zip(*(s.stiffness for s in sent))) == (*k_t, *k_r)
    assert [(sum(lo), sum(hi)) for lo, hi in zip(zip(*(s.force_min[:3] for s in sent)),
                                                   zip(*(s.force_max[:3] for s in sent)))] == limits
    assert len({(s.stiffness, s.force_min, s.force_max) for s in sent}) == 1  # an equal share per hand
    for s, tool in zip(sent, tools):
        tcp = _tcp_parameter(dict(s.parameters), s.name)
        np.testing.assert_allclose(tcp.homogeneous, task.tools[tool].T_grasp_tool, atol=1e-12)
        assert dict(s.parameters)["feedforward"] == 1  # the tracking feed-forward (Sec. 2.2.1) reaches it too
    assert sum(task.tools[t].mass for t in tools) == pytest.approx({"mug": 0.07, "window": 0.23, "broom": 0.7}[name])


def test_window_presses_along_the_tool_x_axis_with_10_N(robot):
    sent = _task(load_task(TASKS / "window.yaml", robot).hierarchy, "wiper")
    assert sent.stiffness == (100.0, 500.0, 1000.0, 500.0, 10.0, 10.0)
    assert sent.force_max == (10.0, INF, INF, INF, INF, INF)
    assert sent.force_min == (-INF,) * 6


def test_a_follower_offset_in_the_leaders_grasp_frame_moves_with_its_tool_frame(robot):
    """Two-handed broom (test data): the left hand 25 cm down the stick from the right grasp, its x axis down
    the stick; the leader is controlled at the broom's tool frame, so the offset is re-expressed there:
    T_grasp_follower = T_grasp_tool T_tool_follower."""
    task = load_task(DATA / "broom_two_hands.yaml", robot)
    f = task.followers["left_hand"]
    T = task.tools["broom"].T_grasp_tool @ f.T_leader_follower
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 0.25], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], rot_z(2 * np.pi / 3) @ rot_y(-np.pi / 2), atol=1e-12)
    np.testing.assert_allclose(T[:3, 0], [0.0, 0.0, 1.0], atol=1e-12)  # left x = down the stick (grasp z)


def test_tool_transforms_match_the_simulator(robot):
    """grasp_tcp of the YAML = justin_sim's transform_grasp_tcp (sponge, wiper); the broom's Table 7.1
    frame is the sim's broom_tcp turned by -35 deg about its y axis (the head's long axis): with the stick
    55 deg from the vertical its z axis (pressing limit -10 N) is the floor normal, and its origin is on
    the head's lowest edge; the tool masses and centres of mass are the sim's (the broom's shared by its
    two hands)."""
    import mujoco
    from justin_sim import SimConfig, Simulator

    sim = Simulator(SimConfig(scene="scene"))
    for name, tool in (("mug", "sponge"), ("window", "wiper")):
        T = load_task(TASKS / f"{name}.yaml", robot).tools[tool].T_grasp_tool
        np.testing.assert_allclose(T, sim.transform_grasp_tcp(tool), atol=1e-7)
    T_sim = sim.transform_grasp_tcp("broom")
    T = load_task(TASKS / "broom.yaml", robot).tools["broom"].T_grasp_tool
    np.testing.assert_allclose(T[:3, :3], T_sim[:3, :3] @ rot_y(np.radians(-35.0)), atol=1e-9)
    # its origin: the middle of the head's lower edge, on which the inclined head rests (broom.yaml)
    head = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, "broom_head")
    assert sim.model.geom_bodyid[head] == mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, "broom")
    np.testing.assert_allclose(sim.model.geom_quat[head], [1, 0, 0, 0])  # box axes = the grasp frame's
    corners = sim.model.geom_pos[head] + sim.model.geom_size[head] * np.array(
        [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    in_tool = (corners - T[:3, 3]) @ T[:3, :3]  # corners in the tool frame
    lowest = np.argsort(in_tool[:, 2])
    edge = in_tool[lowest[:2]]
    np.testing.assert_allclose(edge[np.argsort(edge[:, 1])], [[0.0, -0.18, 0.0], [0.0, 0.18, 0.0]], atol=1e-9)
    assert in_tool[lowest[2:], 2].min() > 0.02  # the other six corners lie 2.9 cm and more above the floor
    np.testing.assert_allclose(np.linalg.norm(T[:3, 3] - T_sim[:3, 3]), 0.03, atol=1e-12)  # 3 cm from broom_tcp
    for name, tool_name in (("mug", "sponge"), ("window", "wiper")):
        body = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, tool_name)
        tool = load_task(TASKS / f"{name}.yaml", robot).tools[tool_name]
        assert tool.mass == pytest.approx(sim.model.body_mass[body], abs=1e-9), tool_name
        np.testing.assert_allclose(tool.com, sim.model.body_ipos[body], atol=1e-7)
    broom = load_task(TASKS / "broom.yaml", robot).tools
    body = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, "broom")
    assert broom["broom"].mass + broom["broom_left"].mass == pytest.approx(sim.model.body_mass[body], abs=1e-9)
    np.testing.assert_allclose(broom["broom"].com, sim.model.body_ipos[body], atol=1e-7)


def test_the_left_hands_broom_frame_is_the_head_where_sim_broom_yaml_grips_it(robot):
    """config/sim_broom.yaml welds the left hand to the broom where it is; broom_left's grasp_tcp is the
    right hand's broom frame seen from the left grasp there, and its com the broom's centre of mass."""
    import mujoco
    from justin_sim import SimConfig, Simulator
    from sim_helpers import sim_broom_start

    positions, attachments = sim_broom_start()
    sim = Simulator(SimConfig(scene="scene"))
    sim.set_configuration(positions)
    for side, tool in attachments:
        sim.attach_tool(tool, side)
    assert sim.attached == {"left": "broom", "right": "broom"}

    tools = load_task(TASKS / "broom.yaml", robot).tools
    T_head = sim.site_pose("right_grasp").matrix() @ tools["broom"].T_grasp_tool
    np.testing.assert_allclose(sim.site_pose("left_grasp").matrix() @ tools["broom_left"].T_grasp_tool, T_head, atol=2e-5)
    body = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, "broom")
    com = sim.site_pose("left_grasp").matrix() @ np.r_[tools["broom_left"].com, 1.0]
    np.testing.assert_allclose(com[:3], sim.data.xipos[body], atol=2e-5)
    np.testing.assert_allclose(T_head[:3, 2], [0.0, 0.0, 1.0], atol=np.sin(np.radians(1.7)))  # z ~ the floor normal


def test_surfaces_point_into_the_objects(robot):
    """Surface x = normal into the surface: +world x for the pane, -world z for the floor and the mug."""
    expected = {("window", "window_pane"): (1, 0, 0), ("broom", "floor_patch"): (0, 0, -1),
                ("mug", "mug_bottom"): (0, 0, -1)}
    for (name, surface), normal in expected.items():
        T = load_task(TASKS / f"{name}.yaml", robot).surfaces[surface].T_world_surface
        np.testing.assert_allclose(T[:3, 0], normal, atol=1e-9)
    np.testing.assert_allclose(rpy_to_matrix([math.pi / 2, math.pi / 2, 0])[:, 1], [1, 0, 0], atol=1e-12)


# file -> (key path, words of the problem)
BAD = {
    "syntax": ("line 61, column 30", "not valid YAML"),
    "not_mapping": ("<top level>", "must be a mapping"),
    "unknown_key": ("speeed", "unknown key; valid keys"),
    "unknown_nested_key": ("motion.wiper.depht", "unknown key; valid keys"),
    "missing_field": ("supervision", "missing required field"),
    "wrong_type": ("motion.wiper.speed", "must be a number, got 'fast'"),
    "negative_stiffness": ("hierarchy.levels[0].tasks[0].stiffness[2]", "must be finite and > 0"),
    "nonfinite_stiffness": ("hierarchy.levels[0].tasks[0].stiffness[0]", "inf must be finite"),
    "empty_hierarchy": ("hierarchy.levels", "at least one level"),
    "empty_level": ("hierarchy.levels[1]", "has no tasks"),
    "unknown_task_type": ("hierarchy.levels[1].tasks[0].type", "unknown task type 'teleport'; valid types"),
    "unknown_frame": ("hierarchy.levels[0].tasks[0].frame", "unknown frame 'mop'; valid"),
    "unknown_joint": ("hierarchy.levels[3].tasks[0].joints[0]", "unknown joint 'torso_9'"),
    "unknown_surface": ("motion.wiper.surface", "unknown surface 'door'; valid: ['window_pane']"),
    "inconsistent_actuators": ("tools.wiper.hand", "'right_arm' is not in actuators"),
    "unknown_actuator": ("actuators[1]", "unknown joint group 'legs'; valid"),
    "stroke_outside_surface": ("motion.wiper.strokes[0]", "outside the surface"),
    "unknown_reaction": ("reactions.local_minimum.action", "'pray' is not valid; valid"),
    "conflict_above_execution": ("supervision.conflict_levels.task_execution", "not below the execution level"),
    "negative_depth": ("motion.wiper.depth", "must be >= 0"),
    "unknown_execution_level": ("supervision.execution_level", "'cleaning' is not valid; valid"),
}


def test_every_bad_fixture_is_listed():
    assert sorted(p.stem[4:] for p in DATA.glob("bad_*.yaml")) == sorted(BAD)
    assert len(BAD) >= 10


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_task_file_is_rejected_naming_file_key_path_and_problem(robot, kind):
    path = DATA / f"bad_{kind}.yaml"
    key_path, problem = BAD[kind]
    with pytest.raises(TaskSpecError) as info:
        load_task(path, robot)
    err = info.value
    assert err.file == str(path)
    assert err.path == key_path
    assert problem in err.problem
    assert str(err) == f"{path}: {key_path}: {err.problem}"


def test_missing_file_is_a_task_spec_error(robot, tmp_path):
    with pytest.raises(TaskSpecError, match="cannot read"):
        load_task(tmp_path / "nope.yaml", robot)


def test_library_is_ros_free():
    """Only planner_node imports rclpy (STYLE: core math never imports ROS)."""
    import subprocess
    import sys

    code = ("import sys, task_planner, task_planner.trajectory, task_planner.supervisor, task_planner.executive; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('rclpy', 'wbc_msgs', 'mujoco', 'justin_sim')]; "
            "print(bad); sys.exit(1 if bad else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
