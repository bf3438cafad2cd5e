"""Run-time grasps: a hand reaches the mug on the table, welds it where it is, carries it and lets it go;
the library (Simulator.grasp) and the node's /{side}_hand/grasp, /{side}_hand/release and /object_poses/*."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest
from justin_sim import ARM_JOINT_NAMES, TORQUE_JOINT_NAMES, CommandError, SimConfig, Simulator, UnknownNameError

pytestmark = pytest.mark.timeout(60)

MUG_ON_TABLE = (0.3175963, -0.9625804, 0.8155)  # mug_grasp in scene.xml
ABOVE = np.array([0.0, 0.0, 0.035])  # the hand reaches 3.5 cm above mug_grasp: in reach, clear of the table
HAND_AXIS = np.array([0.0, -1.0, 0.0])  # the hand's z axis points away from the robot, over the table


@pytest.fixture()
def sim() -> Simulator:
    return Simulator(SimConfig(scene="scene"))


def reach(sim: Simulator, side: str, target: np.ndarray) -> dict[str, float]:
    """Joint positions (torso_1 + the arm) that put ``{side}_grasp`` at ``target`` with its z axis along HAND_AXIS
    (damped least squares on a scratch copy of the state; test set-up only)."""
    m = sim.model
    names = ("torso_1", *ARM_JOINT_NAMES[side])
    jnt = [m.joint(n).id for n in names]
    qadr, dadr, limits = m.jnt_qposadr[jnt], m.jnt_dofadr[jnt], 0.95 * m.jnt_range[jnt]
    site = m.site(f"{side}_grasp").id
    d = mujoco.MjData(m)
    d.qpos[:] = sim.data.qpos
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for _ in range(300):
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        err = np.concatenate([target - d.site_xpos[site], np.cross(d.site_xmat[site].reshape(3, 3)[:, 2], HAND_AXIS)])
        if np.linalg.norm(err) < 1e-8:
            break
        mujoco.mj_jacSite(m, d, jp, jr, site)
        J = np.vstack([jp, jr])[:, dadr]
        d.qpos[qadr] = np.clip(d.qpos[qadr] + J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), err), *limits.T)
    assert np.linalg.norm(err) < 1e-6, f"no {side}-hand configuration reaches {target}"
    return {n: float(d.qpos[a]) for n, a in zip(names, qadr)}


def track(sim: Simulator, q_ref: dict[str, float], kp: float = 300.0) -> None:
    """One step of the safe policy (gravity + damping) plus a joint PD toward ``q_ref``."""
    names = list(q_ref)
    idx = [sim.joint_names.index(n) for n in names]
    tau = sim.safe_torques()
    tau[[TORQUE_JOINT_NAMES.index(n) for n in names]] += kp * (np.array(list(q_ref.values())) - sim.state(False).position[idx])
    sim.set_joint_torques(tau)
    sim.step()


def relative(sim: Simulator, side: str) -> np.ndarray:
    """Pose (4, 4) of mug_grasp in the hand's grasp frame."""
    return np.linalg.inv(sim.site_pose(f"{side}_grasp").matrix()) @ sim.site_pose("mug_grasp").matrix()


@pytest.mark.parametrize("side", ["right", "left"])
def test_the_hand_grasps_the_mug_where_it_stands_and_carries_it(sim, side):
    mug0 = sim.site_pose("mug_grasp").position.copy()
    np.testing.assert_allclose(mug0, MUG_ON_TABLE, atol=1e-6)
    q_grasp = reach(sim, side, mug0 + ABOVE)
    sim.set_configuration(q_grasp)
    q_lift = reach(sim, side, mug0 + ABOVE + [0.0, 0.0, 0.2])
    for _ in range(300):  # the arm settles at the mug (held by the PD), the mug on the table
        track(sim, q_grasp)
    before = sim.site_pose("mug_grasp").position.copy()
    mug_qpos = sim.data.qpos[sim.tools["mug"].qpos_adr :][:7].copy()

    assert sim.grasp(side) == "mug"
    assert sim.attached[side] == "mug" and sim.tool_frame(side) == "mug_tcp"
    np.testing.assert_array_equal(sim.data.qpos[sim.tools["mug"].qpos_adr :][:7], mug_qpos)  # no teleport
    rel0 = relative(sim, side)
    np.testing.assert_allclose(rel0[:3, 3], -ABOVE @ sim.site_pose(f"{side}_grasp").matrix()[:3, :3], atol=2e-3)
    track(sim, q_grasp)
    jump = np.linalg.norm(sim.site_pose("mug_grasp").position - before)
    for _ in range(100):
        track(sim, q_grasp)
    still = np.linalg.norm(sim.site_pose("mug_grasp").position - before)

    qa, qb = (np.array(list(q.values())) for q in (q_grasp, q_lift))
    drift = 0.0
    for k in range(1500):  # toward 20 cm higher in 1 s (smoothstep), hold 0.5 s
        s = min(1.0, k / 1000)
        track(sim, dict(zip(q_grasp, qa + (qb - qa) * (3 * s * s - 2 * s**3))))
        rel = relative(sim, side)
        drift = max(drift, np.linalg.norm(rel[:3, 3] - rel0[:3, 3]))
    rot_drift = np.linalg.norm(relative(sim, side)[:3, :3] - rel0[:3, :3])
    lifted = sim.site_pose("mug_grasp").position[2] - before[2]
    print(f"{side}: jump at the grasp step {jump * 1e3:.2e} mm, after 0.1 s {still * 1e3:.2e} mm; carried {lifted:.3f} m up, "
          f"relative-pose drift {drift * 1e3:.2e} mm, rotation {rot_drift:.1e}")
    assert jump < 1e-3 and still < 1e-3
    assert lifted > 0.15
    assert drift < 1e-3 and rot_drift < 1e-3
    assert sim.warnings() == {}

    assert sim.detach_tool(side) == "mug"
    assert sim.attached[side] is None and sim.tool_frame(side) == f"{side}_tcp"
    for _ in range(300):
        track(sim, q_lift)
    fell = before[2] + lifted - sim.site_pose("mug_grasp").position[2]
    print(f"{side}: released, the mug fell {fell:.3f} m")
    assert fell == pytest.approx(lifted, abs=0.01)  # back onto the table


def test_a_grasp_out_of_reach_is_rejected_naming_the_nearest_object(sim):
    dist = np.linalg.norm(sim.site_pose("mug_grasp").position - sim.site_pose("right_grasp").position)
    assert dist == pytest.approx(0.696, abs=1e-3)  # at home the mug is the nearest object to the right hand
    message = f"nothing to grasp within 0.050 m of the right hand: nearest is 'mug' at {dist:.3f} m"
    with pytest.raises(CommandError, match=re.escape(message)):
        sim.grasp("right")
    with pytest.raises(CommandError, match=re.escape("within 0.500 m")):
        sim.grasp("right", max_distance=0.5)
    assert sim.attached == {"left": None, "right": None}
    assert not sim.data.eq_active[[w for t in sim.tools.values() for w in t.welds.values()]].any()
    assert sim.stats.rejected_commands == 2
    with pytest.raises(UnknownNameError, match="valid hands"):
        sim.grasp("middle")
    with pytest.raises(CommandError, match="non-finite"):
        sim.grasp("right", max_distance=float("nan"))


def test_a_held_object_cannot_be_grasped_again(sim):
    sim.attach_tool("mug", "left")
    with pytest.raises(CommandError, match="left hand already holds 'mug'; release it first"):
        sim.grasp("left")
    with pytest.raises(CommandError, match=r"'mug' \(0\.\d{3} m from the right hand\) is held by the left hand"):
        sim.grasp("right", max_distance=1.0)
    assert sim.detach_tool("left") == "mug"
    assert sim.grasp("left") == "mug"  # released but not moved yet: right at the hand's grasp site
    with pytest.raises(CommandError, match="already holds"):
        sim.attach_tool("sponge", "left")
    assert sim.attached == {"left": "mug", "right": None}


# ---------------------------------------------------------------------- node over DDS


def _call(graph, client, what: str):
    from std_srvs.srv import Trigger

    graph.spin_until(client.service_is_ready, 20.0, f"the service {what}")
    future = client.call_async(Trigger.Request())
    graph.spin_until(future.done, 10.0, f"the answer of {what}")
    return future.result()


def _position(msg) -> np.ndarray:
    p = msg.pose.position
    return np.array([p.x, p.y, p.z])


@pytest.mark.node
@pytest.mark.timeout(150)
def test_node_grasp_with_nothing_in_reach_fails_and_publishes_object_poses(launch, graph):
    from geometry_msgs.msg import PoseStamped
    from sim_helpers import start_sim
    from std_srvs.srv import Trigger

    mugs: list = []
    graph.node.create_subscription(PoseStamped, "/object_poses/mug", mugs.append, 10)
    grasp = graph.node.create_client(Trigger, "/right_hand/grasp")
    release = graph.node.create_client(Trigger, "/left_hand/release")
    proc = start_sim(launch, graph, "--ros-args", "-p", "mode:=realtime", "-p", "publish_rate:=100.0", "-p", "aux_decimation:=1")
    graph.spin_until(lambda: mugs, 20.0, "/object_poses/mug")
    answer = _call(graph, grasp, "/right_hand/grasp")
    print(f"/right_hand/grasp: {answer.success} {answer.message!r}")
    assert not answer.success
    found = re.fullmatch(r"nothing to grasp within 0\.050 m of the right hand: nearest is 'mug' at (\d\.\d{3}) m", answer.message)
    assert found and float(found[1]) == pytest.approx(0.696, abs=0.01)
    answer = _call(graph, release, "/left_hand/release")
    assert not answer.success and answer.message == "the left hand holds nothing"
    assert mugs[-1].header.frame_id == "world"
    np.testing.assert_allclose(_position(mugs[-1]), MUG_ON_TABLE, atol=2e-3)  # standing on the table
    assert proc.running


class HandKinematics:
    """Position of mug_grasp in the hand's grasp frame from a /joint_states and an /object_poses/mug message of one
    step (forward kinematics of the scene with the base at its start pose: it is commanded to rest)."""

    def __init__(self, side: str) -> None:
        from justin_sim import scene_xml

        self.model = mujoco.MjModel.from_xml_path(str(scene_xml("scene")))
        self.data = mujoco.MjData(self.model)
        self.site = self.model.site(f"{side}_grasp").id

    def mug_in_hand(self, joint_state, mug) -> np.ndarray:
        for name, value in zip(joint_state.name, joint_state.position):
            self.data.qpos[self.model.joint(name).qposadr[0]] = value
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xmat[self.site].reshape(3, 3).T @ (_position(mug) - self.data.site_xpos[self.site])


@pytest.mark.node
@pytest.mark.timeout(150)
def test_node_release_and_grasp_the_mug_over_dds_in_lockstep(launch, graph):
    """The right hand starts holding the mug; with the lockstep sim waiting at its first state, the mug is
    released and grasped again (it has not moved). Then the sim runs under gravity compensation (of the robot
    only: the arm sinks under the mug's weight) and the mug moves with the hand; released while the sim
    steps, it falls away from the hand."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from sim_helpers import GravityController, stamp_s, start_sim
    from std_srvs.srv import Trigger

    ctrl = GravityController(graph, answering=False)
    mugs: dict = {}
    diags: list = []
    graph.node.create_subscription(PoseStamped, "/object_poses/mug", lambda m: mugs.setdefault(stamp_s(m.header.stamp), m), 50)
    graph.node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 10)
    grasp = graph.node.create_client(Trigger, "/right_hand/grasp")
    release = graph.node.create_client(Trigger, "/right_hand/release")
    start_sim(launch, graph, "--ros-args", "-p", "mode:=lockstep", "-p", "lockstep_timeout:=60.0", "-p", "aux_decimation:=1",
              "-p", "diagnostics_period:=0.1", "-p", "attach_tools:=['right:mug']")
    graph.spin_until(lambda: mugs, 20.0, "/object_poses/mug")

    answer = _call(graph, release, "/right_hand/release")
    assert answer.success and answer.message == "right hand released 'mug'"
    answer = _call(graph, grasp, "/right_hand/grasp")
    assert answer.success and answer.message == "right hand grasped 'mug'"

    def held() -> dict[str, str]:
        return {kv.key: kv.value for kv in diags[-1].status[0].values} if diags else {}

    graph.spin_until(lambda: held().get("held_right") == "mug", 10.0, "held_right = mug in /diagnostics")
    assert held()["held_left"] == "none"

    ctrl.start()
    graph.spin_until(lambda: len(ctrl.states) >= 1000, 100.0, "1 s of lockstep sim time")
    answer = _call(graph, release, "/right_hand/release")  # served between the steps of a running lockstep sim
    assert answer.success and answer.message == "right hand released 'mug'"
    n = len(ctrl.states)
    graph.spin_until(lambda: len(ctrl.states) >= n + 300 and stamp_s(ctrl.states[n + 299].header.stamp) in mugs, 60.0,
                     "0.3 s more of lockstep sim time")

    fk = HandKinematics("right")
    rel = np.array([fk.mug_in_hand(js, mugs[stamp_s(js.header.stamp)]) for js in ctrl.states[: n + 300]])
    np.testing.assert_allclose(rel[0], 0.0, atol=1e-4)  # grasped right at the hand's grasp site
    sank = np.linalg.norm(_position(mugs[stamp_s(ctrl.states[n - 1].header.stamp)]) - _position(mugs[0.0]))
    drift = np.linalg.norm(rel[:n - 10] - rel[0], axis=1).max()  # up to 10 steps before the release was served
    away = np.linalg.norm(rel[-1])
    print(f"the mug moved {sank:.3f} m with the hand, {drift * 1e3:.3f} mm relative to it; "
          f"released at {stamp_s(ctrl.states[n].header.stamp):.3f} s, 0.3 s later {away:.3f} m from the hand")
    assert sank > 0.01 and drift < 1e-3
    assert away > 0.05  # free, it falls away from the hand (which sinks too)
