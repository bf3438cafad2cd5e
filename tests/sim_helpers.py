"""Helpers for tests that run the justin_sim node: a gravity-compensating stand-in controller."""

from __future__ import annotations

import pinocchio as pin
from ros_graph import REPO_ROOT, entry_script

STATE_TIMEOUT = 0.05  # [s] the controller's watchdog in the node tests


class GravityController:
    """Answers every /joint_states with Pinocchio gravity torques stamped with the state's time
    (what lockstep waits for); optionally sends a base twist with each answer.

    With ``answering=False`` it holds a lockstep sim at its first state until `start()`; after
    ``max_answers`` answers it stops answering, which freezes a lockstep sim. ``on_answer(msg)``
    runs after each answer (e.g. to publish more topics for the same step).
    """

    def __init__(
        self,
        graph,
        twist: tuple[float, float, float] | None = None,
        *,
        answering: bool = True,
        max_answers: int | None = None,
        on_answer=None,
    ) -> None:
        from geometry_msgs.msg import TwistStamped
        from justin_sim import TORQUE_JOINT_NAMES, coupled_torso_torques, robot_xml
        from sensor_msgs.msg import JointState

        self._JointState, self._TwistStamped = JointState, TwistStamped
        self._coupled = coupled_torso_torques
        self.names = list(TORQUE_JOINT_NAMES)
        self.model = pin.buildModelFromMJCF(str(robot_xml()))
        self.data = self.model.createData()
        self.twist = twist
        self.states: list = []  # the states answered
        self.answering = answering
        self.max_answers = max_answers
        self.on_answer = on_answer
        self._pending = None
        self.pub_effort = graph.node.create_publisher(JointState, "/joint_effort_command", 10)
        self.pub_twist = graph.node.create_publisher(TwistStamped, "/cmd_vel", 10)
        graph.node.create_subscription(JointState, "/joint_states", self._on_state, 10)
        self._q_slot = None

    def start(self) -> None:
        """Start answering, beginning with the state the sim is waiting on."""
        self.answering = True
        if self._pending is not None:
            self._on_state(self._pending)

    def _on_state(self, msg) -> None:
        if not self.answering or (self.max_answers is not None and len(self.states) >= self.max_answers):
            self._pending = msg
            return
        self._pending = None
        if self._q_slot is None:
            self._q_slot = {
                n: self.model.idx_qs[self.model.getJointId(n)] for n in msg.name if self.model.existJointName(n)
            }
            self._v_slot = {n: self.model.idx_vs[self.model.getJointId(n)] for n in self._q_slot}
        self.states.append(msg)
        q = pin.neutral(self.model)
        for name, value in zip(msg.name, msg.position):
            if name in self._q_slot:
                q[self._q_slot[name]] = value
        g = pin.computeGeneralizedGravity(self.model, self.data, q)
        tau = [float(g[self._v_slot[n]]) for n in self.names]
        tau[1], tau[2] = self._coupled(*(g[self._v_slot[n]] for n in ("torso_2", "torso_3", "torso_4")))
        if self.twist is not None:
            tw = self._TwistStamped()
            tw.header.stamp = msg.header.stamp
            tw.twist.linear.x, tw.twist.linear.y, tw.twist.angular.z = self.twist
            self.pub_twist.publish(tw)
        cmd = self._JointState(name=self.names, effort=tau)
        cmd.header.stamp = msg.header.stamp
        self.pub_effort.publish(cmd)
        if self.on_answer is not None:
            self.on_answer(msg)


def start_sim(launch, graph, *args):
    proc = launch(entry_script("justin_sim", "sim_node"), *args)
    graph.wait_for_node("/justin_sim", timeout=30.0, process=proc)
    return proc


def stamp_s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def start_controller(launch, graph, *params: str, state_timeout: float = STATE_TIMEOUT):
    """The wbc_controller node with config/controller.yaml (publishing every 5th cycle), discovered."""
    args = ["--ros-args", "--params-file", str(REPO_ROOT / "config" / "controller.yaml"), "-p", f"state_timeout:={state_timeout}",
            "-p", "publish_decimation:=5", *params]
    proc = launch(entry_script("wbc_controller", "controller_node"), *args)
    graph.wait_for_node("/wbc_controller", timeout=40.0, process=proc)
    return proc


def sim_broom_start() -> tuple[dict[str, float], list[tuple[str, str]]]:
    """config/sim_broom.yaml's start: joint positions and the (side, tool) attachments, in the file's order."""
    import yaml

    params = yaml.safe_load((REPO_ROOT / "config" / "sim_broom.yaml").read_text())["/justin_sim"]["ros__parameters"]
    positions = {n: float(v) for n, _, v in (item.partition(":") for item in params["initial_positions"])}
    return positions, [tuple(item.split(":")) for item in params["attach_tools"]]
