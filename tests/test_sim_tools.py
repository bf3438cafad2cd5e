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


def _sim_broom_start(sim: Simulator) -> None:
    """config/sim_broom.yaml's start: torso and both arms in the sweeping pose, no tool yet."""
    from sim_helpers import sim_broom_start

    positions, attachments = sim_broom_start()
    sim.set_configuration(positions)
    assert attachments == [("right", "broom"), ("left", "broom")]


def test_a_second_hand_is_welded_to_a_held_tool_where_it_is(sim):
    """Two-handed broom (Table 7.1): the right hand takes it at its grasp, the left hand, on the stick, is
    welded where it is -- the broom does not move -- and both keep their grip while the base drives and
    the arms hang in the safe policy; releasing one hand leaves the broom in the other."""
    _sim_broom_start(sim)
    sim.attach_tool("broom", "right")
    before = sim.site_pose("broom_tcp").matrix()
    sim.attach_tool("broom", "left")
    np.testing.assert_array_equal(sim.site_pose("broom_tcp").matrix(), before)
    assert sim.attached == {"left": "broom", "right": "broom"}
    assert sim.tool_frame("left") == sim.tool_frame("right") == "broom_tcp"

    def grip(side):
        return np.linalg.inv(sim.site_pose(f"{side}_grasp").matrix()) @ sim.site_pose("broom_grasp").matrix()

    start = {side: grip(side) for side in ("left", "right")}
    for _ in range(500):
        sim.set_base_twist((0.1, 0.0, 0.2))
        hold(sim, 1)
    for side in ("left", "right"):
        drift = np.linalg.norm(grip(side)[:3, 3] - start[side][:3, 3])
        turn = np.linalg.norm(grip(side)[:3, :3] - start[side][:3, :3])
        print(f"{side} hand: grip drift {drift * 1e3:.3f} mm, rotation {turn:.1e}")
        assert drift < 5e-4 and turn < 5e-3
    assert np.linalg.norm(sim.site_pose("broom_tcp").position - before[:3, 3]) > 0.05  # it went with the robot
    assert sim.warnings() == {}
    assert sim.detach_tool("left") == "broom"
    assert sim.attached == {"left": None, "right": "broom"} and sim.tool_frame("left") == "left_tcp"
    hold(sim, 200)
    drift = np.linalg.norm(grip("right")[:3, 3] - start["right"][:3, 3])
    assert drift < 5e-4  # still in the right hand


def test_a_second_hand_away_from_a_held_tool_is_rejected(sim):
    sim.attach_tool("broom", "right")  # at home the left hand is far from the broom
    gap = sim.site_pose("left_grasp").position - sim.site_pose("broom_grasp").position
    assert np.linalg.norm(gap) > 0.3
    with pytest.raises(CommandError, match=r"'broom' is held by the other hand and the left hand is 0\.\d{3} m from "
                                           r"it \(a second hand is welded where it is, within 0\.020 m\)"):
        sim.attach_tool("broom", "left")
    assert sim.attached == {"left": None, "right": "broom"}
    assert not sim.data.eq_active[sim.tools["broom"].welds["left"]]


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


def _slide(sim: Simulator, tool: str, surface: str, quat, tcp_start, normal, direction, speed: float,
           seconds: float, tangential: float | None = None, press: float = 10.0, mass: float = 3.0):
    """Press the free ``tool`` with ``press`` [N] onto ``surface`` (world ``normal`` into it) and drive it along
    ``direction`` at ``speed`` [m/s] (a velocity servo), or push it along ``direction`` with the constant
    force ``tangential`` [N]; orientation held by a spatial PD.  The tool body weighs ``mass`` [kg]
    and 0.5 kg m^2 about every axis (about the reflected inertia of the arm at the tool: a hand-held
    tool is this heavy to the contact).
    Returns (normal force [N], friction force along ``direction`` [N], tool-frame velocity along it [m/s])
    for every step after the first 0.2 s of motion (the speed ramp)."""
    import mujoco

    m, d = sim.model, sim.data
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, tool)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{tool}_tcp")
    geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] == body}
    surf = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, surface)
    m.body_mass[body] = mass
    m.body_inertia[body] = 0.5  # [kg m^2] about every axis
    # (no mj_setConst: the contact solver keeps the constants the scene compiled for the tool alone, as for a
    # tool welded to the hand)
    normal, direction = np.asarray(normal, float), np.asarray(direction, float)
    lateral = np.cross(normal, direction)
    q_ref = np.asarray(quat, float)
    R_ref = np.zeros(9)
    mujoco.mju_quat2Mat(R_ref, q_ref)
    R_ref = R_ref.reshape(3, 3)
    adr = m.jnt_qposadr[m.body_jntadr[body]]
    d.qpos[adr:adr + 3] = np.asarray(tcp_start, float) - 0.002 * normal - R_ref @ m.site_pos[site]
    d.qpos[adr + 3:adr + 7] = q_ref
    d.qvel[m.jnt_dofadr[m.body_jntadr[body]]:][:6] = 0.0
    mujoco.mj_forward(m, d)
    p0 = d.site_xpos[site].copy()
    out, vel6, f6 = [], np.zeros(6), np.zeros(6)
    settle = 300
    n_steps = settle + int(seconds / m.opt.timestep)
    for k in range(n_steps):
        p = d.site_xpos[site]
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel6, 0)  # (w, v) world
        w, v = vel6[:3], vel6[3:]
        moving = k >= settle
        if tangential is not None:
            f_dir = tangential if moving else 0.0
        else:
            ramp = min(max((k - settle) / 200.0, 0.0), 1.0)  # the speed rises smoothly over 0.2 s
            f_dir = 1000.0 * (speed * ramp * ramp * (3.0 - 2.0 * ramp) - v @ direction)
        f_lat = 2000.0 * (p0 - p) @ lateral - 100.0 * (v @ lateral)
        F = press * normal + f_dir * direction + f_lat * lateral + np.array([0.0, 0.0, mass * 9.81])
        R = d.xmat[body].reshape(3, 3)
        e_rot = 0.5 * sum(np.cross(R[:, i], R_ref[:, i]) for i in range(3))  # small-angle rotation error
        torque = 300.0 * e_rot - 20.0 * w  # F acts at the centre of mass, on the tool frame's normal line
        sim.apply_external_wrench(tool, F, torque)
        sim.set_joint_torques(sim.safe_torques())
        sim.step()
        if k >= settle + 200:
            # the simulator steps as mj_step2 + mj_step1: the contacts are already the next step's, the
            # constraint forces not yet; mj_forward computes those of the contacts (what mj_step2 will use)
            mujoco.mj_forward(m, d)
            fn, ft = 0.0, np.zeros(3)
            for i in range(d.ncon):
                c = d.contact[i]
                if {int(c.geom[0]), int(c.geom[1])} & geoms:
                    assert surf in (c.geom[0], c.geom[1]), "the tool touches something other than the surface"
                    mujoco.mj_contactForce(m, d, i, f6)
                    sign = 1.0 if c.geom[0] == surf else -1.0  # force of geom 0 on geom 1
                    f_world = sign * c.frame.reshape(3, 3).T @ f6[:3]
                    fn += -f_world @ normal
                    ft += f_world
            out.append((fn, ft @ direction, v @ direction))
    sim.clear_external_wrenches()
    return np.array(out).T


WIPER_ON_PANE = dict(tool="wiper", surface="window_pane", quat=(0.7071068, 0, 0.7071068, 0),
                     tcp_start=(1.29, -0.3, 1.35), normal=(1, 0, 0))
BROOM_ON_FLOOR = dict(tool="broom", surface="floor", quat=(0, 1, 0, 0), tcp_start=(0.85, 0.3, 0.0),
                      normal=(0, 0, -1))


@pytest.mark.parametrize("direction", [(0, 1, 0), (0, 0, -1)], ids=["along_the_blade", "across_the_blade"])
def test_the_wiper_pressed_with_10_N_slides_on_the_pane_without_losing_contact(sim, direction):
    """MuJoCo's convex contact model lets a sliding contact push the bodies apart (the friction rows' reference
    velocity adds normal force). With pyramidal cones and the scene's default contact the wiper, pressed with
    10 N and sliding at 0.2 m/s here, felt no force in 45 % (along the blade) and 40 % (across) of the steps
    and up to 22 N in between (2026-12-18), and the window's pressing force chattered between 0 and 20 N.
    The scene's wiper-pane pair (elliptic cones, impratio 10, a soft friction reference; a wet pane, mu = 0.3)
    keeps the sliding contact closed: the normal force is the applied 10 N within 10 % at every step, and
    Coulomb friction mu F_n = 3 N opposes the motion."""
    fn, ft, v = _slide(sim, **WIPER_ON_PANE, direction=direction, speed=0.2, seconds=1.0)
    print(f"wiper along {direction}: normal force {fn.min():.2f}..{fn.max():.2f} N, friction "
          f"{ft.min():.2f}..{ft.max():.2f} N, speed {v.mean():.3f} m/s")
    assert np.all((fn > 9.0) & (fn < 11.0))  # within 10 % of the 10 N press at every step
    assert abs(v.mean() - 0.2) < 0.01
    np.testing.assert_allclose(ft, -3.0, atol=0.3)  # kinetic friction mu F_n


@pytest.mark.parametrize("case", ["wiper", "broom"])
def test_a_tool_pressed_with_10_N_sticks_under_a_small_tangential_push(sim, case):
    """Pushed along the surface with half the friction bound mu F_n (wiper on the wet pane mu = 0.3, broom on the
    floor mu = 0.8) the tool sticks up to a slow creep, as MuJoCo's soft contacts do. The soft friction
    reference of the tool-surface pairs needs impratio 10 for this: measured 4.0 mm/s (wiper) and 1.8 mm/s
    (broom); with impratio 1, 39 and 18 mm/s."""
    geometry = WIPER_ON_PANE if case == "wiper" else BROOM_ON_FLOOR
    direction, mu = ((0, 1, 0), 0.3) if case == "wiper" else ((1, 0, 0), 0.8)
    push = 0.5 * mu * 10.0
    fn, ft, v = _slide(sim, **geometry, direction=direction, speed=0.0, seconds=1.0, tangential=push)
    print(f"{case}: {push:.1f} N push at 10 N press: creep {np.abs(v).max() * 1e3:.2f} mm/s, friction {ft.mean():.2f} N")
    assert np.all(np.abs(v) < 0.005)
    np.testing.assert_allclose(ft, -push, atol=0.1 * push)
    np.testing.assert_allclose(fn, 10.0, atol=0.3)


SPONGE_ON_MUG_BOTTOM = dict(tool="sponge", surface="mug_bottom", quat=(0, 1, 0, 0),  # sponge x down
                            tcp_start=(0.43, -0.95, 0.7305), normal=(0, 0, -1))  # 2 cm off the cup's axis


def test_the_sponge_pressed_on_the_mug_bottom_slides_and_the_mug_stays(sim):
    """The mug task's contact: the sponge pressed with 8 N onto the inside of the bottom of the mug standing
    on the table, sliding 4 cm across it at 0.08 m/s (config/tasks/mug.yaml). The sponge-bottom pair (a wet
    sponge, mu = 0.5) keeps the contact closed with Coulomb friction, and the table holds the free mug: its
    friction there (0.8 x (8 N + its weight)) exceeds the sponge's 4 N."""
    mug0 = sim.site_pose("mug_rim").position.copy()
    fn, ft, v = _slide(sim, **SPONGE_ON_MUG_BOTTOM, direction=(1, 0, 0), speed=0.08, seconds=0.5, press=8.0)
    moved = np.linalg.norm((sim.site_pose("mug_rim").position - mug0)[:2])  # (it settles 0.5 mm into the table)
    print(f"sponge: normal force {fn.min():.2f}..{fn.max():.2f} N, friction {ft.min():.2f}..{ft.max():.2f} N, "
          f"speed {v.mean():.3f} m/s; the mug moved {moved * 1e3:.3f} mm along the table")
    assert np.all((fn > 7.2) & (fn < 8.8))  # within 10 % of the 8 N press at every step
    assert abs(v.mean() - 0.08) < 0.008  # the velocity servo lags by 4 N / (1000 N s/m)
    np.testing.assert_allclose(ft, -4.0, atol=0.4)  # kinetic friction mu F_n
    assert moved < 5e-4  # a soft contact creeps: measured 0.19 mm (2026-12-24)
