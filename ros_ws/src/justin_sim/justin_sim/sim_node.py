"""ROS 2 node around :class:`justin_sim.Simulator`: a thin adapter (messages <-> arrays).

Topics (see the package README for QoS and rates):
  published   /clock (rosgraph_msgs/Clock), /joint_states (sensor_msgs/JointState, every non-base
              joint: torso, arms, head, legs, steering, drive), /odom (nav_msgs/Odometry),
              /tool_wrenches/{left,right} (WrenchStamped, contact wrench in the tool frame),
              /tool_poses/{left,right} (PoseStamped, ground-truth tool frame in the world),
              /object_poses/{name} (PoseStamped, ground-truth {name}_grasp frame of every graspable
              object; sponge, wiper, broom, mug in the default scene), /diagnostics
              (diagnostic_msgs/DiagnosticArray, with held_left/held_right)
  subscribed  /joint_effort_command (sensor_msgs/JointState: name + effort [N m]),
              /cmd_vel (geometry_msgs/TwistStamped, base frame), /leg_length_command
              (sensor_msgs/JointState: leg joint names + position [m]), /head_command
              (sensor_msgs/JointState: head_pan/head_tilt + position [rad]), /sim/external_wrench
              (geometry_msgs/WrenchStamped: world-frame push on body header.frame_id; zeros clear it)
Services (std_srvs/Trigger): /{left,right}_hand/grasp (weld the object nearest to the hand where it is,
if within ``grasp_distance``; the failure message says why not), /{left,right}_hand/release.

Modes: ``realtime`` paces physics by the wall clock; ``lockstep`` publishes the state of step k
and waits (at most ``lockstep_timeout`` of wall time) for the effort command stamped with that
state's time before it steps, so a controller node in the loop makes runs deterministic. Until the
first command arrives, physics waits and the first state is published again every 0.1 s (DDS
discovery may not be complete when the first one goes out). In both modes all callbacks (commands, services) run in the
one thread that steps, between two physics steps.

With ``render.output_dir`` set, the scene is rendered offscreen to PNG frames and an animated GIF
(see :mod:`justin_sim.render`; parameters ``render.*``).
"""

from __future__ import annotations

import array
import math
import signal
import threading
import time
from dataclasses import fields
from functools import partial
from pathlib import Path

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from .config import SimConfig
from .errors import SimError
from .render import FrameRecorder, RenderConfig
from .simulator import HAND_SIDES, HEAD_JOINT_NAMES, LEG_JOINT_NAMES, Pose, Simulator
from .steering import WHEEL_NAMES

MODES = ("realtime", "lockstep")
LOCKSTEP_REPUBLISH_PERIOD = 0.1  # [s wall] repeat the waiting state until a controller answers
WORLD_FRAME = "world"  # frame_id of the ground-truth tool and object poses

# Node-only parameters: name -> (default, description). The simulator's own parameters come
# from SimConfig, declared from its fields below, so each parameter is declared exactly once.
NODE_PARAMETERS: dict[str, tuple[object, str]] = {
    "mode": ("realtime", f"one of {list(MODES)}"),
    "publish_rate": (1000.0, "state publish rate in realtime mode [Hz of sim time]; lockstep publishes every step"),
    "real_time_factor": (1.0, "realtime mode: target sim time / wall time [-]; <= 0 runs as fast as possible"),
    "aux_decimation": (10, "publish tool poses and wrenches every N-th state [-]"),
    "lockstep_timeout": (0.5, "lockstep: wall time to wait for a step's command before stepping anyway [s]"),
    "diagnostics_period": (0.25, "wall-clock period of /diagnostics [s]"),
    "odom_frame": ("odom", "frame of /odom's pose"),
    "base_frame": ("base_link", "child frame of /odom; /cmd_vel must be in it (or empty)"),
    "initial_positions": ([""], "joint positions set before the first step (and before attach_tools), as "
                          "'joint:value' [rad | m], e.g. 'right_arm_6:0.4'; the rest stay at the home keyframe"),
    "attach_tools": ([""], "tools to attach at start, as 'side:tool' (e.g. 'right:wiper')"),
    "grasp_distance": (0.05, "/{side}_hand/grasp: max distance between the hand's and the object's grasp sites [m]"),
}


def _stamp(t: float) -> Time:
    sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def _seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _pose_stamped(pose: Pose, stamp: Time) -> PoseStamped:
    ps = PoseStamped()
    ps.header.stamp, ps.header.frame_id = stamp, WORLD_FRAME
    pp, q = ps.pose.position, ps.pose.orientation
    pp.x, pp.y, pp.z = (float(v) for v in pose.position)
    q.w, q.x, q.y, q.z = (float(v) for v in pose.quaternion)
    return ps


def _doubles(values: np.ndarray) -> array.array:
    return array.array("d", np.ascontiguousarray(values, dtype=float).tobytes())


def _joint_values(items: list[str], parameter: str) -> dict[str, float]:
    """'joint:value' strings -> {joint: value}; empty strings are skipped (ROS has no empty string arrays)."""
    values: dict[str, float] = {}
    for item in items:
        if not item:
            continue
        name, sep, text = item.partition(":")
        try:
            value = float(text) if sep else math.nan
        except ValueError:
            value = math.nan
        if not name or not math.isfinite(value):
            raise SimError(f"parameter {parameter}: {item!r} is not 'joint:value' with a finite value")
        if name in values:
            raise SimError(f"parameter {parameter}: joint {name!r} is given twice")
        values[name] = value
    return values


def _field_docs(cls: type) -> dict[str, str]:
    """Field descriptions from a dataclass's 'Attributes:' docstring section."""
    docs: dict[str, str] = {}
    for line in (cls.__doc__ or "").splitlines():
        name, sep, text = line.strip().partition(": ")
        if sep and name.isidentifier():
            docs[name] = text
    return docs


class SimNode(Node):
    """The simulator node; see the module docstring for its interface."""

    def __init__(self) -> None:
        super().__init__("justin_sim")
        self._stop = threading.Event()  # run() takes the one SIGINT/SIGTERM set
        docs = _field_docs(SimConfig)
        defaults = SimConfig()
        for f in fields(SimConfig):
            self.declare_parameter(
                f.name, getattr(defaults, f.name), ParameterDescriptor(description=docs.get(f.name, ""))
            )
        render_docs, render_defaults = _field_docs(RenderConfig), RenderConfig(Path())
        for f in fields(RenderConfig):
            default = "" if f.name == "output_dir" else getattr(render_defaults, f.name)
            text = render_docs.get(f.name, "") + ("; empty: no rendering" if f.name == "output_dir" else "")
            self.declare_parameter(f"render.{f.name}", default, ParameterDescriptor(description=text, read_only=True))
        for name, (default, text) in NODE_PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(description=text, read_only=True))
        self.config = SimConfig.from_mapping(
            {f.name: self.get_parameter(f.name).value for f in fields(SimConfig)}
        )
        p = {name: self.get_parameter(name).value for name in NODE_PARAMETERS}
        if p["mode"] not in MODES:
            raise SimError(f"parameter mode={p['mode']!r}; valid choices: {list(MODES)}")
        for key in ("publish_rate", "lockstep_timeout", "diagnostics_period", "grasp_distance"):
            if not float(p[key]) > 0.0:
                raise SimError(f"parameter {key} must be > 0, got {p[key]!r}")
        if int(p["aux_decimation"]) < 1:
            raise SimError(f"parameter aux_decimation must be >= 1, got {p['aux_decimation']!r}")
        self.mode = p["mode"]
        self.lockstep_timeout = float(p["lockstep_timeout"])
        self.real_time_factor = float(p["real_time_factor"])
        self.aux_decimation = int(p["aux_decimation"])
        self.publish_every = max(1, round(1.0 / (float(p["publish_rate"]) * self.config.timestep)))
        self.odom_frame, self.base_frame = p["odom_frame"], p["base_frame"]
        self.grasp_distance = float(p["grasp_distance"])

        self.sim = Simulator(self.config)
        initial = _joint_values(p["initial_positions"], "initial_positions")
        if initial:
            self.sim.set_configuration(initial)
        for item in p["attach_tools"]:
            if item:
                side, _, tool = item.partition(":")
                self.sim.attach_tool(tool, side)

        self.frames: FrameRecorder | None = None
        render = {f.name: self.get_parameter(f"render.{f.name}").value for f in fields(RenderConfig)}
        if render["output_dir"]:
            render["output_dir"] = Path(render["output_dir"])
            self.frames = FrameRecorder(self.sim.model, RenderConfig(**render))

        self._rejected: dict[str, int] = {}
        self._last_rejection = ""
        self._lockstep_missed = 0
        self._waiting_for_controller = False  # lockstep, before the first command
        self._released_stamp: float | None = None
        self._publish_count = 0
        self._js = JointState(name=list(self.sim.joint_names))
        # reused every step (publish copies them): a new Odometry costs ~16 us of nested constructors
        self._odom = Odometry()
        self._odom.header.frame_id = self.odom_frame
        self._odom.child_frame_id = self.base_frame
        self._clock_msg = Clock()

        self.pub_clock = self.create_publisher(Clock, "/clock", 10)
        self.pub_joints = self.create_publisher(JointState, "/joint_states", 10)
        self.pub_odom = self.create_publisher(Odometry, "/odom", 10)
        self.pub_wrench = {
            s: self.create_publisher(WrenchStamped, f"/tool_wrenches/{s}", 10) for s in HAND_SIDES
        }
        self.pub_pose = {s: self.create_publisher(PoseStamped, f"/tool_poses/{s}", 10) for s in HAND_SIDES}
        self.pub_object = {
            name: self.create_publisher(PoseStamped, f"/object_poses/{name}", 10) for name in self.sim.tools
        }
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_subscription(JointState, "/joint_effort_command", self._on_efforts, 10)
        self.create_subscription(TwistStamped, "/cmd_vel", self._on_twist, 10)
        self.create_subscription(JointState, "/leg_length_command", self._on_legs, 10)
        self.create_subscription(JointState, "/head_command", self._on_head, 10)
        self.create_subscription(WrenchStamped, "/sim/external_wrench", self._on_external_wrench, 10)
        for side in HAND_SIDES:
            self.create_service(Trigger, f"/{side}_hand/grasp", partial(self._on_grasp, side))
            self.create_service(Trigger, f"/{side}_hand/release", partial(self._on_release, side))
        self.create_timer(float(p["diagnostics_period"]), self.publish_diagnostics)
        self.get_logger().info(
            f"justin_sim: scene {self.config.scene!r}, {self.mode}, dt {self.config.timestep} s, "
            f"{len(self.sim.joint_names)} joints"
        )

    # ------------------------------------------------------------------ commands
    def _reject(self, topic: str, reason: str) -> None:
        self._rejected[topic] = self._rejected.get(topic, 0) + 1
        self._last_rejection = f"{topic}: {reason}"
        self.get_logger().warn(f"rejected {topic} command: {reason}", throttle_duration_sec=1.0)

    def _on_efforts(self, msg: JointState) -> None:
        if len(msg.effort) != len(msg.name):
            self._reject("joint_effort_command", f"{len(msg.name)} names but {len(msg.effort)} efforts")
            return
        try:
            self.sim.set_joint_torques(np.asarray(msg.effort, dtype=float), names=list(msg.name))
        except SimError as err:
            self._reject("joint_effort_command", str(err))
            return
        self._released_stamp = _seconds(msg.header.stamp)

    def _on_twist(self, msg: TwistStamped) -> None:
        if msg.header.frame_id not in ("", self.base_frame):
            self._reject("cmd_vel", f"frame_id {msg.header.frame_id!r}; must be {self.base_frame!r} or empty")
            return
        t = msg.twist
        if any(abs(v) > 0.0 for v in (t.linear.z, t.angular.x, t.angular.y)):
            self._reject("cmd_vel", "the base moves in the plane: linear.z, angular.x, angular.y must be 0")
            return
        try:
            self.sim.set_base_twist((t.linear.x, t.linear.y, t.angular.z))
        except SimError as err:
            self._reject("cmd_vel", str(err))

    def _on_legs(self, msg: JointState) -> None:
        if len(msg.position) != len(msg.name):
            self._reject("leg_length_command", f"{len(msg.name)} names but {len(msg.position)} positions")
            return
        by_joint = dict(zip(LEG_JOINT_NAMES, WHEEL_NAMES))
        unknown = [n for n in msg.name if n not in by_joint]
        if unknown:
            self._reject("leg_length_command", f"unknown leg joint(s) {unknown}; valid: {list(LEG_JOINT_NAMES)}")
            return
        try:
            self.sim.set_leg_lengths({by_joint[n]: v for n, v in zip(msg.name, msg.position)})
        except SimError as err:
            self._reject("leg_length_command", str(err))

    def _on_head(self, msg: JointState) -> None:
        if sorted(msg.name) != sorted(HEAD_JOINT_NAMES) or len(msg.position) != len(msg.name):
            self._reject("head_command", f"needs positions for exactly {list(HEAD_JOINT_NAMES)}")
            return
        cmd = dict(zip(msg.name, msg.position))
        try:
            self.sim.set_head(cmd["head_pan"], cmd["head_tilt"])
        except SimError as err:
            self._reject("head_command", str(err))

    def _on_external_wrench(self, msg: WrenchStamped) -> None:
        """A scripted push (e.g. a human, Sec. 6.2 #3): force [N] and torque [N m] in the world frame
        at the COM of body ``header.frame_id``, held until the next message; all zeros clears it."""
        f, t = msg.wrench.force, msg.wrench.torque
        values = (f.x, f.y, f.z, t.x, t.y, t.z)
        try:
            if not any(values):
                self.sim.clear_external_wrenches()
            else:
                self.sim.apply_external_wrench(msg.header.frame_id, values[:3], values[3:])
        except SimError as err:
            self._reject("external_wrench", str(err))

    # ------------------------------------------------------------------ services
    def _on_grasp(self, side: str, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        try:
            name = self.sim.grasp(side, self.grasp_distance)
        except SimError as err:
            response.success, response.message = False, str(err)
        else:
            response.success, response.message = True, f"{side} hand grasped {name!r}"
        self.get_logger().info(f"/{side}_hand/grasp: {response.message}")
        return response

    def _on_release(self, side: str, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        name = self.sim.detach_tool(side)
        response.success = name is not None
        response.message = f"{side} hand released {name!r}" if name is not None else f"the {side} hand holds nothing"
        self.get_logger().info(f"/{side}_hand/release: {response.message}")
        return response

    # ------------------------------------------------------------------ state
    def publish_state(self) -> None:
        s = self.sim.state(include_tools=False)
        stamp = _stamp(s.time)
        self._clock_msg.clock = stamp
        self.pub_clock.publish(self._clock_msg)
        js = self._js
        js.header.stamp = stamp
        js.position = _doubles(s.position)
        js.velocity = _doubles(s.velocity)
        js.effort = _doubles(s.effort)
        self.pub_joints.publish(js)
        odom = self._odom
        odom.header.stamp = stamp
        x, y, yaw = s.base_pose.tolist()
        pose = odom.pose.pose
        pose.position.x, pose.position.y = x, y
        pose.orientation.z, pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        vx, vy, wz = s.base_twist.tolist()
        twist = odom.twist.twist
        twist.linear.x, twist.linear.y, twist.angular.z = vx, vy, wz
        self.pub_odom.publish(odom)
        self._publish_count += 1
        if self._publish_count % self.aux_decimation == 0:
            self._publish_tools(stamp)

    def _publish_tools(self, stamp: Time) -> None:
        for name, pub in self.pub_object.items():
            pub.publish(_pose_stamped(self.sim.site_pose(f"{name}_grasp"), stamp))
        for side in HAND_SIDES:
            wrench = self.sim.tool_wrench(side)
            self.pub_pose[side].publish(_pose_stamped(self.sim.tool_pose(side), stamp))
            ws = WrenchStamped()
            ws.header.stamp, ws.header.frame_id = stamp, wrench.frame
            f, tq = ws.wrench.force, ws.wrench.torque
            f.x, f.y, f.z = (float(v) for v in wrench.force)
            tq.x, tq.y, tq.z = (float(v) for v in wrench.torque)
            self.pub_wrench[side].publish(ws)

    def publish_diagnostics(self) -> None:
        st = self.sim.stats
        s = self.sim.state(include_tools=False)
        level, message = DiagnosticStatus.OK, "running"
        if self._waiting_for_controller:  # lockstep before the first command: physics waits, nothing moves
            level, message = DiagnosticStatus.WARN, "lockstep: waiting for the first joint effort command"
        elif s.torque_timed_out or s.twist_timed_out:
            level = DiagnosticStatus.ERROR
            parts = []
            if s.torque_timed_out:
                parts.append(f"no valid joint effort command for {self.config.command_timeout} s: "
                             f"safe torque policy '{self.config.safe_policy}' active")
            if s.twist_timed_out:
                parts.append("no valid /cmd_vel: base commanded to rest")
            message = "; ".join(parts)
        elif self._rejected:
            level, message = DiagnosticStatus.WARN, f"rejected commands; last: {self._last_rejection}"
        values = {f.name: getattr(st, f.name) for f in fields(st)}
        values.update({f"rejected_{k}": v for k, v in self._rejected.items()})
        values["lockstep_missed"] = self._lockstep_missed
        values.update({f"held_{side}": self.sim.attached[side] or "none" for side in HAND_SIDES})
        values["sim_time"] = s.time
        values["mujoco_warnings"] = sum(self.sim.warnings().values())
        status = DiagnosticStatus(
            level=level,
            name="justin_sim",
            hardware_id="justin_sim/mujoco",
            message=message,
            values=[KeyValue(key=k, value=f"{v}") for k, v in values.items()],
        )
        diag = DiagnosticArray(status=[status])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(diag)

    # ------------------------------------------------------------------ loops
    def step(self) -> None:
        self.sim.step()
        if self.frames is not None:  # lockstep waits for the renderer (all frames), realtime skips
            self.frames.capture(self.sim.data, wait=self.mode == "lockstep")

    def close(self) -> None:
        """Finish the offscreen frames (if rendering) and report where they are."""
        if self.frames is not None:
            print(f"justin_sim: rendered {self.frames.close()}", flush=True)
            self.frames = None

    def run(self, executor: Executor, stop: threading.Event) -> None:
        """Step and serve callbacks until ``stop`` is set (SIGINT/SIGTERM) or rclpy shuts down."""
        self._stop = stop
        if self.mode == "lockstep":
            self._run_lockstep(executor)
        else:
            self._run_realtime(executor)

    def _running(self) -> bool:
        return rclpy.ok(context=self.context) and not self._stop.is_set()

    def _run_lockstep(self, executor: Executor) -> None:
        # Until the first command arrives the first state is published again and again and physics
        # waits (a controller may be discovered seconds late: Fast DDS re-announces every 3 s); from
        # then on a missing command is waited for at most lockstep_timeout.
        self._waiting_for_controller = True
        while self._running():
            self.publish_state()
            t_state = self.sim.time
            now = time.monotonic()
            deadline, republish = now + self.lockstep_timeout, now + LOCKSTEP_REPUBLISH_PERIOD
            while self._running():
                if self._released_stamp is not None and abs(self._released_stamp - t_state) < 0.5e-6:
                    self._waiting_for_controller = False
                    break
                now = time.monotonic()
                waiting = self._waiting_for_controller
                if not waiting and now >= deadline:
                    self._lockstep_missed += 1
                    break
                if waiting and now >= republish:
                    self.publish_state()  # the same state again, for a controller that joined late
                    republish = now + LOCKSTEP_REPUBLISH_PERIOD
                executor.spin_once(timeout_sec=0.02 if waiting else min(deadline - now, 0.02))
            self.step()

    def _run_realtime(self, executor: Executor) -> None:
        paced = self.real_time_factor > 0.0
        dt_wall = self.config.timestep / self.real_time_factor if paced else 0.0
        next_step = time.monotonic()
        k = 0
        while self._running():
            executor.spin_once(timeout_sec=0.0)
            self.step()
            k += 1
            if k % self.publish_every == 0:
                self.publish_state()
            if not paced:
                continue
            next_step += dt_wall
            # Wait for the next step by serving callbacks (commands, timers) until it is due.
            while (remaining := next_step - time.monotonic()) > 0.0 and not self._stop.is_set():
                executor.spin_once(timeout_sec=remaining)
            if remaining < -0.1:  # far behind (e.g. the machine stalled): do not try to catch up
                next_step = time.monotonic()


def main(args: list[str] | None = None) -> None:
    # SIGINT/SIGTERM set a flag the loop polls. rclpy's handlers would raise KeyboardInterrupt
    # wherever the loop is; inside a take, rclpy turns it into "RuntimeError: Unable to convert
    # call argument '0'" and the node exits with 1 (wbc_controller.stop_signals does the same).
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _signum, _frame: stop.set())
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        node = SimNode()
        # rclpy's C++ events executor: no Python wait set rebuilt per spin_once. Paced at 1 kHz the node keeps
        # 0.96-1.00x real time (0.44-0.63x on the SingleThreadedExecutor, same hour), its CPU per lockstep step
        # halves, and its 4 Hz diagnostics keep their period
        executor = EventsExecutor()
        executor.add_node(node)
        node.run(executor, stop)
    except ExternalShutdownException:
        pass
    except SimError as err:
        print(f"justin_sim: {err}", flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
