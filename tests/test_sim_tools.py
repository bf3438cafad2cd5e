"""Tools held rigidly at a defined grasp, tool frames, and contact wrenches in the tool frame."""

from __future__ import annotations

import numpy as np
import pytest
from justin_sim import (
    TOOL_NAMES,
    TORQUE_JOINT_NAMES,
    CommandError,
    SimConfig,
    Simulator,
)


@pytest.fixture()
def sim() -> Simulator:
    return Simulator(SimConfig(scene="scene"))


def hold(sim: Simulator, steps: int) -> None:
    for _ in range(steps):
        sim.set_joint_torques(sim.safe_torques())
        sim.step()


@pytest.mark.parametrize("tool", TOOL_NAMES)
def test_tool_is_held_rigidly_at_its_grasp(sim, tool):
    side = "left" if tool != "broom" else "right"
    sim.attach_tool(tool, side)
    assert sim.tool_frame(side) == f"{tool}_tcp"
    sim.set_base_twist((0.1, 0.0, 0.2))  # move the base: the tool must follow the hand
    for _ in range(500):
        sim.set_base_twist((0.1, 0.0, 0.2))
        hold(sim, 1)
    hand = sim.site_pose(f"{side}_grasp").matrix()
    tcp = sim.tool_pose(side).matrix()
    expected = hand @ sim.transform_grasp_tcp(tool)
    pos_err = np.linalg.norm(tcp[:3, 3] - expected[:3, 3])
    rot_err = np.linalg.norm(tcp[:3, :3] - expected[:3, :3])
    print(
        f"{tool}: grasp position error {pos_err * 1e3:.3f} mm, rotation {rot_err:.2e}"
    )
    assert pos_err < 5e-4 and rot_err < 5e-3
    assert sim.warnings() == {}


def test_detach_releases_the_tool(sim):
    sim.attach_tool("sponge", "left")
    hold(sim, 200)
    with pytest.raises(CommandError, match="already holds"):
        sim.attach_tool("wiper", "left")
    with pytest.raises(CommandError, match="other hand"):
        sim.attach_tool("sponge", "right")
    z0 = sim.site_pose("sponge_grasp").position[2]
    assert sim.detach_tool("left") == "sponge"
    assert sim.tool_frame("left") == "left_tcp"
    hold(sim, 200)
    z1 = sim.site_pose("sponge_grasp").position[2]
    assert z0 - z1 > 0.1  # it fell (0.2 s free fall ~ 0.2 m before hitting anything)
    assert sim.detach_tool("left") is None


def test_contact_wrench_of_the_floor_on_the_broom(sim):
    """The right hand holds the broom; a wrist PD (right_arm_6 -> 0.6 rad, i.e. below the floor) presses the broom head onto the floor.
    The floor pushes back: positive world z force, negative along the tool x axis (the pressing direction of
    Table 7.1's tool frames), expressed in the broom's tool frame."""
    sim.set_configuration(
        {"right_arm_6": 0.4}
    )  # broom head just above the floor once attached
    sim.attach_tool("broom", "right")
    j6 = sim.joint_names.index("right_arm_6")
    slot = list(TORQUE_JOINT_NAMES).index("right_arm_6")
    for _ in range(1500):
        tau = sim.safe_torques()
        st = sim.state(include_tools=False)
        tau[slot] += 60.0 * (0.6 - st.position[j6]) - 5.0 * st.velocity[j6]
        sim.set_joint_torques(tau)
        sim.step()
    w = sim.tool_wrench("right")
    assert w.frame == "broom_tcp" and w.contacts >= 1
    R = sim.tool_pose("right").matrix()[:3, :3]
    f_world = R @ w.force
    print(
        f"floor force on broom (world): {f_world}, tool frame: {w.force}, torque {w.torque}"
    )
    assert (
        sim.tool_pose("right").position[2] < 0.2
    )  # the broom head (0.36 m wide) is on the floor
    assert f_world[2] > 3.0  # [N]
    assert w.force[0] < -2.0  # the floor resists along the pressing direction (tool x)
    # the left hand touches nothing
    assert sim.tool_wrench("left").contacts == 0
    np.testing.assert_array_equal(sim.tool_wrench("left").force, 0.0)


def test_the_mug_is_a_hollow_cup_the_sponge_fits_in(sim):
    """A ray down the mug's axis meets the inside of the bottom 10 cm below the rim (not a solid top);
    rays 4 cm off the axis (the sponge pad's reach: circle radius 1.5 cm + half-diagonal 2.5 cm) do too."""
    import mujoco

    rim = sim.site_pose("mug_rim").position
    geom = np.array([-1], dtype=np.int32)
    for dx, dy in ((0.0, 0.0), (0.04, 0.0), (0.0, -0.04), (-0.028, 0.028)):
        start = rim + np.array([dx, dy, 0.05])
        dist = mujoco.mj_ray(sim.model, sim.data, start, np.array([0.0, 0.0, -1.0]), None, 1, -1, geom)
        assert sim.model.geom(int(geom[0])).name == "mug_bottom"
        assert dist - 0.05 == pytest.approx(0.10, abs=1e-6)


def test_the_mug_held_in_the_left_hand_at_home_stands_upright(sim):
    sim.attach_tool("mug", "left")
    x_into_cup = sim.tool_pose("left").matrix()[:3, 0]
    np.testing.assert_allclose(x_into_cup, [0.0, 0.0, -1.0], atol=1e-6)
