"""Simulator library: scenes, gravity compensation hold, torso coupling, torque clipping, validation, timeouts."""

from __future__ import annotations

import ast
from pathlib import Path

import justin_sim
import mujoco
import numpy as np
import pinocchio as pin
import pytest
from justin_sim import (
    SCENES,
    TORQUE_JOINT_NAMES,
    CommandError,
    ConfigError,
    SimConfig,
    Simulator,
    UnknownNameError,
    coupled_torso_torques,
    robot_xml,
)


class PinGravity:
    """Gravity-compensation torques for the 17 motors from Pinocchio, joints mapped by name."""

    def __init__(self, sim: Simulator) -> None:
        self.pm = pin.buildModelFromMJCF(str(robot_xml()))
        self.pd = self.pm.createData()
        m = sim.model
        names = [
            n
            for n in (m.joint(j).name for j in range(m.njnt))
            if self.pm.existJointName(n)
        ]
        self.mj_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in names])
        self.pin_q = np.array([self.pm.idx_qs[self.pm.getJointId(n)] for n in names])
        self.v = {n: self.pm.idx_vs[self.pm.getJointId(n)] for n in names}
        self.sim = sim

    def torques(self) -> np.ndarray:
        q = np.zeros(self.pm.nq)
        q[self.pin_q] = self.sim.data.qpos[self.mj_q]
        g = pin.computeGeneralizedGravity(self.pm, self.pd, q)
        tau = np.array([g[self.v[n]] for n in TORQUE_JOINT_NAMES])
        # torso_4 is passive: its gravity torque is carried by the motors through the coupling (3.41)
        tau[1], tau[2] = coupled_torso_torques(
            g[self.v["torso_2"]], g[self.v["torso_3"]], g[self.v["torso_4"]]
        )
        return tau


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_every_scene_steps_without_warnings(scene):
    sim = Simulator(SimConfig(scene=scene))
    sim.step(1000)
    assert sim.warnings() == {}
    assert sim.time == pytest.approx(1.0, abs=1e-9)
    assert np.all(np.isfinite(sim.data.qpos))


def test_model_inventory_and_masses():
    sim = Simulator(SimConfig(scene="robot"))
    m = sim.model
    assert len(sim.joint_names) == 32 and len(TORQUE_JOINT_NAMES) == 17
    base = m.body("base_link").id
    upper = m.body("torso_1_link").id
    assert m.body_subtreemass[base] - m.body_subtreemass[upper] == pytest.approx(
        150.0, abs=1e-6
    )
    assert m.body_subtreemass[upper] == pytest.approx(45.0, abs=1e-6)
    for side in ("left", "right"):
        arm = (
            m.body_subtreemass[m.body(f"{side}_link_1").id]
            - m.body_subtreemass[m.body(f"{side}_hand").id]
        )
        assert arm == pytest.approx(14.0, abs=1e-6)
    cols = [m.geom(i).name for i in range(m.ngeom) if m.geom(i).name.startswith("col_")]
    assert len(cols) == 27
    np.testing.assert_array_equal(
        sim.torque_limits[3:10], [176, 176, 100, 100, 100, 38, 38]
    )
    for s in ("left_tcp", "right_tcp", "left_grasp", "right_grasp"):
        assert m.site(s).id >= 0


def test_gravity_compensation_from_pinocchio_holds_tools_still():
    sim = Simulator(SimConfig(scene="scene"))
    grav = PinGravity(sim)
    p0 = {s: sim.tool_pose(s).position.copy() for s in ("left", "right")}
    drift = 0.0
    for _ in range(5000):  # 5 s of sim time at 1 kHz
        sim.set_joint_torques(grav.torques())
        sim.step()
    for s in ("left", "right"):
        drift = max(drift, float(np.linalg.norm(sim.tool_pose(s).position - p0[s])))
    print(f"tool drift over 5 s: {drift * 1e3:.4f} mm")
    assert drift < 1e-3
    assert sim.stats.torques_clipped == 0 and sim.warnings() == {}


def test_torso_coupling_holds_under_load():
    sim = Simulator(SimConfig(scene="empty"))
    grav = PinGravity(sim)
    worst = 0.0
    sim.apply_external_wrench("chest", (150.0, 0.0, -200.0))
    for k in range(1500):
        tau = grav.torques()
        tau[1] += 150.0 * np.sin(2 * np.pi * k / 500)  # torso_2 loaded and moving
        sim.set_joint_torques(tau)
        sim.step()
        q = dict(zip(sim.joint_names, sim.data.qpos[sim._q_idx]))
        worst = max(worst, abs(q["torso_2"] + q["torso_3"] + q["torso_4"]))
    print(f"max |q_t2 + q_t3 + q_t4| under load: {worst:.2e} rad")
    assert worst < 1e-3
    # the load really moved the torso
    assert (
        abs(
            sim.state().position[sim.joint_names.index("torso_2")]
            - sim.model.key("home").qpos[sim.model.joint("torso_2").id]
        )
        > 1e-3
    )


def test_torque_clipping_is_counted_and_applied():
    sim = Simulator(SimConfig(scene="empty"))
    n = sim.set_joint_torques(
        {"left_arm_1": 1000.0, "right_arm_7": -50.0, "torso_2": 10.0}
    )
    assert n == 2 and sim.stats.torques_clipped == 2
    sim.step()
    eff = dict(zip(sim.joint_names, sim.state().effort))
    assert eff["left_arm_1"] == pytest.approx(176.0)
    assert eff["right_arm_7"] == pytest.approx(-38.0)
    assert eff["torso_2"] == pytest.approx(10.0)


def test_command_validation_raises_typed_errors():
    sim = Simulator(SimConfig(scene="empty"))
    sim.set_joint_torques(np.ones(17))
    with pytest.raises(UnknownNameError, match=r"valid joints: .*left_arm_1"):
        sim.set_joint_torques({"left_arm_9": 1.0})
    with pytest.raises(CommandError, match="expected 17 values"):
        sim.set_joint_torques(np.zeros(16))
    with pytest.raises(CommandError, match="non-finite value for \\['left_arm_2'\\]"):
        sim.set_joint_torques([0.0, np.nan], names=["left_arm_1", "left_arm_2"])
    with pytest.raises(CommandError, match="non-finite"):
        sim.set_base_twist((0.0, np.inf, 0.0))
    with pytest.raises(CommandError, match="expected 3 values"):
        sim.set_base_twist((0.0, 0.0))
    with pytest.raises(CommandError, match="duplicate"):
        sim.set_joint_torques([1.0, 2.0], names=["torso_1", "torso_1"])
    with pytest.raises(UnknownNameError, match="valid legs"):
        sim.set_leg_lengths({"xx": 0.1})
    with pytest.raises(UnknownNameError, match="tools in this scene"):
        Simulator(SimConfig(scene="scene")).attach_tool("hammer", "left")
    assert isinstance(CommandError("x"), ValueError)
    assert sim.stats.rejected_commands == 7
    # rejected commands changed nothing
    np.testing.assert_array_equal(sim._tau_cmd, np.ones(17))
    assert sim.set_base_twist((5.0, 0.0, -3.0)) == 2  # clipped to max speeds
    np.testing.assert_allclose(sim._twist_cmd, (1.0, 0.0, -1.0))


def test_config_validation():
    with pytest.raises(ConfigError, match="timestep"):
        SimConfig(timestep=0.5)
    with pytest.raises(ConfigError, match="valid choices"):
        SimConfig(safe_policy="hold")
    with pytest.raises(ConfigError, match="finite"):
        SimConfig(steering_rate_limit=float("nan"))
    cfg = SimConfig.from_mapping(
        {"timestep": 0.001, "steering_rate_limit": 3, "mode": "lockstep"}
    )
    assert cfg.steering_rate_limit == 3.0


def test_command_timeout_applies_safe_policy_and_stops_base():
    cfg = SimConfig(scene="empty", command_timeout=0.05)
    sim = Simulator(cfg)
    assert sim.state().torque_timed_out  # safe policy until the first command
    sim.set_joint_torques(np.zeros(17))
    sim.set_base_twist((0.3, 0.0, 0.0))
    sim.step(40)
    assert not sim.state().torque_timed_out
    sim.step(1000)  # commands stopped
    st = sim.state()
    assert st.torque_timed_out and st.twist_timed_out
    assert sim.stats.torque_timeouts == 1 and sim.stats.twist_timeouts == 1
    assert np.max(np.abs(st.base_twist)) < 1e-3  # base brought to rest
    # the safe policy (gravity + damping) holds the arms: after the timeout they move slowly
    assert (
        np.max(
            np.abs(st.velocity[[sim.joint_names.index(n) for n in TORQUE_JOINT_NAMES]])
        )
        < 0.05
    )
    expected = sim.safe_torques()
    sim.step()
    eff = dict(zip(sim.joint_names, sim.state().effort))
    assert eff["left_arm_2"] == pytest.approx(expected[4], rel=1e-2, abs=0.05)


def test_state_arrays_are_read_only_copies():
    sim = Simulator(SimConfig(scene="empty"))
    st = sim.state()
    with pytest.raises(ValueError):
        st.position[0] = 1.0
    q_before = st.position.copy()
    sim.step(10)
    np.testing.assert_array_equal(st.position, q_before)
    caller = np.zeros(17)
    sim.set_joint_torques(caller)
    caller[:] = 100.0
    assert np.all(sim._tau_cmd == 0.0)


def test_leg_lengths_follow_commands_at_limited_speed():
    sim = Simulator(SimConfig(scene="empty", leg_speed_limit=0.05))
    start = sim.state().leg_length.copy()
    sim.set_leg_lengths({"fl": 0.15, "rr": 0.0})
    sim.step(1000)
    st = sim.state()
    assert st.leg_length[0] == pytest.approx(min(0.15, start[0] + 0.05), abs=2e-3)
    sim.step(2000)
    st = sim.state()
    assert st.leg_length[0] == pytest.approx(0.15, abs=1e-3)
    assert st.leg_length[2] == pytest.approx(0.0, abs=1e-3)
    assert st.leg_length[1] == pytest.approx(start[1], abs=1e-3)
    assert (
        sim.set_leg_lengths([0.3, 0.1, 0.1, 0.1]) == 1
    )  # clipped to the range [0, 0.15]


def test_library_does_not_import_ros():
    pkg = Path(justin_sim.__file__).resolve().parent
    for path in pkg.glob("*.py"):
        if path.name.endswith(
            "_node.py"
        ):  # the ROS adapters (written on top of the library) may import rclpy
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            mods = []
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                mods = [node.module]
            assert not any(
                m.split(".")[0] in ("rclpy", "rosidl_runtime_py") or m.endswith("_msgs")
                for m in mods
            ), path


def test_home_keyframe_reset_restores_state():
    sim = Simulator(SimConfig(scene="scene"))
    q0 = sim.data.qpos.copy()
    sim.set_base_twist((0.2, 0.0, 0.0))
    sim.step(200)
    assert np.max(np.abs(sim.data.qpos - q0)) > 1e-3
    sim.reset()
    np.testing.assert_array_equal(
        sim.data.qpos, mujoco.MjData(sim.model).qpos * 0 + sim.model.key("home").qpos
    )
    assert sim.stats.steps == 0


def test_set_configuration_validates_and_teleports():
    sim = Simulator(SimConfig(scene="empty"))
    sim.set_configuration(
        {"left_arm_4": -1.0, "torso_2": 0.1, "torso_3": 0.2, "torso_4": -0.3}
    )
    st = sim.state()
    assert st.position[sim.joint_names.index("left_arm_4")] == -1.0
    with pytest.raises(CommandError, match="coupling"):
        sim.set_configuration({"torso_2": 0.5})
    with pytest.raises(UnknownNameError, match="valid joints"):
        sim.set_configuration({"base_x": 1.0})
    assert sim.state().position[sim.joint_names.index("torso_2")] == 0.1


def test_sim_yaml_mirrors_the_config_defaults():
    import dataclasses

    import yaml

    path = Path(__file__).resolve().parents[1] / "config" / "sim.yaml"
    params = yaml.safe_load(path.read_text())["justin_sim"]["ros__parameters"]
    cfg = SimConfig.from_mapping(params)
    defaults = SimConfig()
    for f in dataclasses.fields(SimConfig):
        assert f.name in params, f"config/sim.yaml lacks {f.name}"
        assert getattr(cfg, f.name) == getattr(defaults, f.name), f.name
