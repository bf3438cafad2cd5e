"""wbc_controller node: the Chapter 6 whole-body controller over DDS; a thin adapter around
:class:`wbc_controller.whole_body.WholeBodyController`.

Subscribes /joint_states (sensor_msgs/JointState) and /odom (nav_msgs/Odometry) and answers every
state (joint states and odometry with the same stamp) with
  /cmd_vel (geometry_msgs/TwistStamped, base frame) and then /joint_effort_command
  (sensor_msgs/JointState, name + effort, stamped with the state's stamp: what a lockstep sim waits for).
Publishes every ``publish_decimation``-th cycle /storage_functions (wbc_msgs/StorageFunctions),
/hierarchy_state (wbc_msgs/HierarchyState), /wbc/tcp_pose/<task> (PoseStamped) and
/wbc/tcp_wrench/<task> (WrenchStamped, commanded, tool frame), /wbc/icr (PointStamped, ICR of the
commanded base twist in the base frame, when finite), with ``platform_singularity`` also
/leg_length_command (sensor_msgs/JointState: leg joint names + position [m], Sec. 3.2); every ``marker_decimation``-th cycle
/wbc/collision_markers (visualization_msgs/MarkerArray: volumes, close pairs, obstacles); /diagnostics at 4 Hz.
Subscribes /cartesian_trajectory (wbc_msgs/CartesianTrajectory). Services /set_hierarchy
(wbc_msgs/SetHierarchy) and /emergency_stop (std_srvs/SetBool: true holds, false releases).

Safety: torques saturated per joint, base speed/acceleration limited, non-finite results never
published (the hold command goes out instead), and a wall-clock watchdog: with no new state for
``state_timeout`` the node publishes the hold command (gravity compensation at the last state,
zero base velocity), reports ERROR, and resumes when states return.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, PoseStamped, TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool
from visualization_msgs.msg import MarkerArray
from wbc_msgs.msg import CartesianTrajectory, HierarchyState, LevelStorage, StorageFunctions, TaskState
from wbc_msgs.srv import SetHierarchy

from .collision_markers import CollisionMarkers
from .command_cdr import EffortCommandCdr, TwistStampedCdr
from .cycle_times import CycleTimes
from .hierarchy_spec import HierarchySpecError, load_hierarchy, spec_from_mapping
from .model import ConfigError
from .state_cdr import CdrError, JointStateView, OdometryView, read_joint_state, read_odometry
from .stop_signals import init_with_stop_event
from .tasks import icr
from .trajectory import CartesianTrajectory as Trajectory
from .trajectory import TrajectoryError, TrajectoryPoint
from .whole_body import ControllerConfig, NonFiniteOutput, WholeBodyController

_ROOT = os.environ.get("WBC_ROOT", ".")

PARAMETERS: dict[str, tuple[object, str]] = {
    "robot_yaml": (f"{_ROOT}/config/robots/justin.yaml", "robot description (model file + YAML)"),
    "hierarchy_file": (f"{_ROOT}/config/hierarchies/justin_default.yaml", "hierarchy at start-up"),
    "environment_file": (f"{_ROOT}/config/environment.yaml", "obstacles of the platform_collision tasks ('' = none)"),
    "admittance_mass": ([150.0, 150.0, 30.0], "M_adm diagonal (5.1) [kg, kg, kg m^2]"),
    "admittance_damping": ([600.0, 600.0, 120.0], "D_adm diagonal (5.1) [kg/s, kg/s, kg m^2/s]"),
    "coupling_compensation": (True, "add M_qr r_ddot + C_qr r_dot (5.14)"),
    "joint_damping": (2.0, "upper-body joint damping [N m s/rad], on the hierarchy's lowest level"),
    "friction_compensation": (False, "add the robot model's viscous joint friction D q_dot (its model file's damping)"),
    "torque_limit_joints": ([""], "joints with their own torque limit (pairs with torque_limit_values)"),
    "torque_limit_values": ([0.0], "torque limits of torque_limit_joints [N m]"),
    "default_torque_limit": (100.0, "torque limit of the other joints [N m]"),
    "max_base_speed": ([0.6, 0.8], "base command limits [m/s, rad/s]"),
    "max_base_accel": ([1.0, 2.0], "base command acceleration limits [m/s^2, rad/s^2]"),
    "transition_time": (0.5, "hierarchy switch duration when a request gives none [s]"),
    "base_force_threshold": ([0.0, 0.0], "dead band on the base force before the admittance [N, N m]"),
    "formulation": ("projector_stack", "projector_stack (Ch. 4) or multi_level (Sec. 5.2, storages (5.64))"),
    "platform_singularity": (False, "keep the ICR off the steering axes (Sec. 3.2, Fig. 3.10); legs on /leg_length_command"),
    "platform_field": ([0.2, 2.0], "ICR repulsion field (3.8)-(3.10): d0 [m], F_max [N]"),
    "control_period": (0.001, "cycle period used by the admittance and the rates [s]"),
    "state_timeout": (0.05, "watchdog: wall time without a new state before holding [s]"),
    "hold_damping": (5.0, "joint damping of the hold command [N m s/rad]"),
    "publish_decimation": (10, "publish storage functions, hierarchy state, TCP poses/wrenches, ICR every N cycles"),
    "marker_decimation": (100, "publish the collision-volume MarkerArray every N cycles (0 = never)"),
    "marker_distance": (0.15, "pairs closer than this are drawn as active [m]"),
    "base_frame": ("base_link", "frame of the base twist command"),
}


def _resolve(path: str) -> Path:
    """A relative path is taken relative to the repository ($WBC_ROOT) when it exists there."""
    p = Path(path)
    if not p.is_absolute() and not p.exists() and (Path(_ROOT) / p).exists():
        return Path(_ROOT) / p
    return p


def _stamp_s(stamp: Time) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def spec_from_msg(msg):
    """wbc_msgs/HierarchySpec -> validated HierarchySpecData (HierarchySpecError otherwise)."""
    return spec_from_mapping({
        "name": msg.name,
        "projector_type": msg.projector_type or "augmented_dynamic",
        "levels": [
            {"name": lvl.name, "tasks": [
                {"name": t.name, "type": t.type, "frame": t.frame, "reference_frame": t.reference_frame,
                 "stiffness": list(t.stiffness), "damping_ratio": list(t.damping_ratio),
                 "force_min": list(t.force_min), "force_max": list(t.force_max), "joints": list(t.joints),
                 "parameters": [{"key": kv.key, "value": kv.value} for kv in t.parameters]}
                for t in lvl.tasks]}
            for lvl in msg.levels
        ],
    }, source="hierarchy")


def trajectory_from_msg(msg: CartesianTrajectory, now: float) -> Trajectory:
    if msg.header.frame_id not in ("", "world"):
        raise TrajectoryError(f"header.frame_id {msg.header.frame_id!r}: only '' or 'world' is supported")
    start = _stamp_s(msg.header.stamp) or now
    points = []
    for p in msg.points:
        q = p.pose.orientation
        points.append(TrajectoryPoint(
            time=start + p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec,
            position=np.array([p.pose.position.x, p.pose.position.y, p.pose.position.z]),
            quaternion=np.array([q.x, q.y, q.z, q.w]),
            linear_velocity=np.array([p.twist.linear.x, p.twist.linear.y, p.twist.linear.z]),
        ))
    return Trajectory(points)


class ControllerNode(Node):
    def __init__(self, context=None) -> None:
        super().__init__("wbc_controller", context=context)
        for name, (default, text) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(description=text, read_only=True))
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        for key in ("control_period", "state_timeout"):
            if not float(p[key]) > 0.0:
                raise ConfigError(key, f"must be > 0, got {p[key]!r}")
        config = ControllerConfig.from_parameters(p, _resolve)
        self.ctl = WholeBodyController(config, load_hierarchy(_resolve(p["hierarchy_file"])))
        self.dt = float(p["control_period"])
        self.state_timeout = float(p["state_timeout"])
        self.hold_damping = float(p["hold_damping"])
        self.decimation = max(1, int(p["publish_decimation"]))
        self.marker_decimation = max(0, int(p["marker_decimation"]))
        self.marker_distance = float(p["marker_distance"])
        self.base_frame = p["base_frame"]

        self._js: JointStateView | None = None
        self._odom: OdometryView | None = None
        self._done_stamp: float | None = None
        self._cycle_task = None  # the queued cycle (rclpy Task), at most one
        self.failure: Exception | None = None  # an exception of a queued cycle, for main() to raise
        self._last_state_wall = None
        self._last_y = None
        self._holding_reason = ""
        self._estop = False
        self._cycles = 0
        self._cycle_time = 0.0
        self._cycle_times = CycleTimes()  # every cycle's compute, for /diagnostics
        self._counts = {"cycles": 0, "holds": 0, "non_finite": 0, "rejected_hierarchies": 0,
                        "rejected_trajectories": 0, "malformed_states": 0, "saturated_torques": 0}
        self._last_rejection = ""

        self.pub_cmd = self.create_publisher(JointState, "/joint_effort_command", 10)
        self.pub_twist = self.create_publisher(TwistStamped, "/cmd_vel", 10)
        self._effort_cdr = EffortCommandCdr(self.ctl.motor_joints)
        self._twist_cdr = TwistStampedCdr(self.base_frame)
        self.pub_storage = self.create_publisher(StorageFunctions, "/storage_functions", 10)
        self.pub_hier = self.create_publisher(HierarchyState, "/hierarchy_state", 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.pub_icr = self.create_publisher(PointStamped, "/wbc/icr", 10)
        self.pub_legs = self.create_publisher(JointState, "/leg_length_command", 10) if config.platform_singularity else None
        self.pub_markers = self.create_publisher(MarkerArray, "/wbc/collision_markers", 1)
        self._markers = CollisionMarkers(self.ctl.config.obstacles)
        self._tcp_pubs: dict[str, tuple] = {}
        # depth 1: a controller slower than the state stream computes on the newest state, not on a backlog
        # (realtime sim at 1 kHz: state-to-command latency 4-5 ms median instead of 11-15 ms with depth 10).
        # raw: the few fields needed are read from the CDR bytes (state_cdr), not converted field by field
        self.create_subscription(JointState, "/joint_states", self._on_joint_states, 1, raw=True)
        self.create_subscription(Odometry, "/odom", self._on_odom, 1, raw=True)
        self.create_subscription(CartesianTrajectory, "/cartesian_trajectory", self._on_trajectory, 10)
        self.create_service(SetHierarchy, "/set_hierarchy", self._on_set_hierarchy)
        self.create_service(SetBool, "/emergency_stop", self._on_estop)
        self._watchdog_period = min(0.005, self.state_timeout / 4)
        self._cycle_end = 0.0
        # steady clock, not the node's: with use_sim_time a dead simulator stops /clock, and timers on sim time
        # would stop with it (no watchdog hold, no diagnostics)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self._watchdog_period, self._watchdog, clock=steady)
        self.create_timer(0.25, self._publish_diagnostics, clock=steady)
        self.get_logger().info(f"wbc_controller: hierarchy {self.ctl.spec.name!r}, {len(self.ctl.motor_joints)} joints")

    # ------------------------------------------------------------------ state in, command out
    def _on_joint_states(self, raw: bytes) -> None:
        try:
            msg = read_joint_state(raw, self._js)
        except CdrError as err:
            self._malformed(f"joint_states: {err}")
            return
        if len(msg.position) != len(msg.name) or len(msg.velocity) != len(msg.name) or not (
            np.isfinite(msg.position).all() and np.isfinite(msg.velocity).all()
        ):
            self._malformed("joint_states: lengths differ or non-finite values")
            return
        self._js = msg
        self._schedule_cycle()

    def _on_odom(self, raw: bytes) -> None:
        try:
            msg = read_odometry(raw)
        except CdrError as err:
            self._malformed(f"odom: {err}")
            return
        if not all(map(math.isfinite, (*msg.orientation.tolist(), *msg.position.tolist(), *msg.linear.tolist(),
                                       *msg.angular.tolist()))):
            self._malformed("odom: non-finite values")
            return
        self._odom = msg
        self._schedule_cycle()

    def _malformed(self, reason: str) -> None:
        self._counts["malformed_states"] += 1
        self._last_rejection = reason

    def _schedule_cycle(self) -> None:
        """Queue one cycle behind the events already waiting, instead of computing in the callback.

        The events executor queues one event per message. A node slower than the state stream (the
        real-time simulator at 1 kHz) would otherwise compute once per pair of events while more
        arrive, and the queue would grow without bound, its timers (watchdog, diagnostics) waiting
        behind it. As a task at the queue's end, the cycle runs after the waiting events (each a
        cheap store of the newest bytes) and the timers, and computes on the newest state.
        """
        js, odom = self._js, self._odom
        if js is None or odom is None or (js.sec, js.nanosec) != (odom.sec, odom.nanosec):
            return
        if js.sec + 1e-9 * js.nanosec != self._done_stamp:
            # the watchdog times a new state's arrival, not its cycle: after a long cycle the next one
            # waits behind the events (the watchdog's among them) that came meanwhile
            self._last_state_wall = time.monotonic()
        if self._cycle_task is None or self._cycle_task.done():
            self._cycle_task = self.executor.create_task(self._queued_cycle)

    def _queued_cycle(self) -> None:
        """The cycle as the executor's task. It never raises: rclpy 7.1.5's events executor crashes the
        process (SIGSEGV) on a task that raised. The exception is kept for main(), which raises it."""
        try:
            self._try_cycle()
        except Exception as err:  # handed on to main(), not swallowed
            self.failure = err

    def _try_cycle(self) -> None:
        js, odom = self._js, self._odom
        if js is None or odom is None:
            return
        if (js.sec, js.nanosec) != (odom.sec, odom.nanosec):
            return
        t = js.sec + 1e-9 * js.nanosec
        if t == self._done_stamp:
            return
        self._done_stamp = t
        stamp = Time(sec=js.sec, nanosec=js.nanosec)
        _, _, qz, qw = odom.orientation.tolist()
        yaw = 2.0 * math.atan2(qz, qw)
        px, py, _ = odom.position.tolist()
        vx, vy, _ = odom.linear.tolist()
        y, y_dot = self.ctl.generalized_from_arrays(js.name, js.position, js.velocity, (px, py, yaw),
                                                    (vx, vy, float(odom.angular[2])))
        self._last_y = y
        if self._estop:
            self._send_hold(stamp, y, y_dot)
            return
        if self._holding_reason:
            self.get_logger().info(f"state is back after: {self._holding_reason}; resuming")
            self._holding_reason = ""
        start = time.perf_counter()
        try:
            publish = (self._cycles + 1) % self.decimation == 0
            out = self.ctl.command(y, y_dot, t, self.dt, report=publish)  # the report after the send
        except NonFiniteOutput as err:
            self._counts["non_finite"] += 1
            self._last_rejection = str(err)
            self._send_hold(stamp, y, y_dot)
            return
        self._cycle_time = time.perf_counter() - start
        self._cycle_times.add(self._cycle_time)
        self._counts["cycles"] += 1
        self._counts["saturated_torques"] += out.saturated
        self._send(stamp, out.torques, out.base_twist)
        self._cycles += 1
        if publish:  # storages, task reports, tool poses: computed once the command is out
            self._publish_state(stamp, self.ctl.cycle_report())
        if self.marker_decimation and self._cycles % self.marker_decimation == 0:
            self.pub_markers.publish(self._markers(self.ctl.last_state, self.marker_distance, stamp))
        self._cycle_end = time.monotonic()

    def _send(self, stamp: Time, torques: dict[str, float], twist) -> None:
        # serialized here (command_cdr): ~11 instead of ~80 us for rclpy's conversion of both messages
        vx, vy, wz = twist
        self.pub_twist.publish(self._twist_cdr(stamp.sec, stamp.nanosec, vx, vy, wz))
        # the efforts after the twist: they release a lockstep simulator's step
        self.pub_cmd.publish(self._effort_cdr(stamp.sec, stamp.nanosec, torques))

    def _send_hold(self, stamp: Time, y, y_dot) -> None:
        self._counts["holds"] += 1
        self._send(stamp, self.ctl.hold(y, y_dot, self.hold_damping), (0.0, 0.0, 0.0))

    def _watchdog(self) -> None:
        if self._last_state_wall is None or self._holding_reason:
            return
        now = time.monotonic()
        # right after a long cycle (the first takes ~20 ms, more on a loaded machine) the next states may be
        # queued behind this timer, not missing: they get one period to be taken first
        if now - self._cycle_end < self._watchdog_period:
            return
        age = now - self._last_state_wall
        if age > self.state_timeout:
            self._holding_reason = f"no state for {age * 1e3:.0f} ms (timeout {self.state_timeout * 1e3:.0f} ms)"
            self.get_logger().error(f"watchdog: {self._holding_reason}; holding")
            stamp = Time(sec=self._js.sec, nanosec=self._js.nanosec) if self._js is not None else Time()
            self._send_hold(stamp, self._last_y, np.zeros_like(self._last_y))
            self._publish_diagnostics()

    # ------------------------------------------------------------------ requests
    def _on_set_hierarchy(self, request, response):
        try:
            spec = spec_from_msg(request.hierarchy)
            now = self._done_stamp if self._done_stamp is not None else 0.0
            response.reason = self.ctl.set_hierarchy(spec, now, request.transition_time)
            response.accepted = True
        except HierarchySpecError as err:
            self._counts["rejected_hierarchies"] += 1
            self._last_rejection = f"set_hierarchy: {err}"
            response.accepted, response.reason = False, str(err)
        return response

    def _on_trajectory(self, msg: CartesianTrajectory) -> None:
        try:
            now = self._done_stamp if self._done_stamp is not None else 0.0
            self.ctl.set_trajectory(msg.task, trajectory_from_msg(msg, now))
        except (TrajectoryError, HierarchySpecError) as err:
            self._counts["rejected_trajectories"] += 1
            self._last_rejection = f"cartesian_trajectory for {msg.task!r}: {err}"
            self.get_logger().warn(self._last_rejection, throttle_duration_sec=1.0)

    def _on_estop(self, request, response):
        self._estop = bool(request.data)
        response.success = True
        response.message = "emergency stop engaged: holding" if self._estop else "emergency stop released"
        self.get_logger().warn(response.message)
        return response

    # ------------------------------------------------------------------ outputs
    def _tcp_publishers(self, task: str):
        if task not in self._tcp_pubs:
            self._tcp_pubs[task] = (
                self.create_publisher(PoseStamped, f"/wbc/tcp_pose/{task}", 10),
                self.create_publisher(WrenchStamped, f"/wbc/tcp_wrench/{task}", 10),
            )
        return self._tcp_pubs[task]

    def _publish_state(self, stamp: Time, out) -> None:
        if self.pub_legs is not None and out.leg_lengths:
            legs = JointState(name=list(out.leg_lengths), position=list(out.leg_lengths.values()))
            legs.header.stamp = stamp
            self.pub_legs.publish(legs)
        sf = StorageFunctions(hierarchy=self.ctl.spec.name)
        sf.header.stamp = stamp
        for lvl in out.levels:
            sf.levels.append(LevelStorage(name=lvl.name, storage=lvl.storage, storage_rate=lvl.storage_rate,
                                          kinetic=lvl.kinetic, potential=lvl.potential))
        m = out.mobile_base
        sf.mobile_base = LevelStorage(name=m.name, storage=m.storage, storage_rate=m.storage_rate,
                                      kinetic=m.kinetic, potential=m.potential)
        sf.total = sum(lvl.storage for lvl in out.levels) + m.storage
        self.pub_storage.publish(sf)
        hs = HierarchyState(name=self.ctl.spec.name, projector_type=self.ctl.spec.projector_type,
                            cycle_time=self._cycle_time, transition_progress=out.transition_progress)
        hs.header.stamp = stamp
        hs.tasks = [TaskState(name=r.name, type=r.type, level=r.level, activation=r.activation,
                              error_norm=r.error_norm, potential=r.potential,
                              projected_torque_ratio=min(r.projected_torque_ratio, 1e6)) for r in out.tasks]
        self.pub_hier.publish(hs)
        c = icr(*out.base_twist)  # (3.25)-(3.27) of the commanded base twist, base frame
        if np.all(np.isfinite(c.p)):
            pt = PointStamped()
            pt.header.stamp, pt.header.frame_id = stamp, self.base_frame
            pt.point.x, pt.point.y = float(c.p[0]), float(c.p[1])
            self.pub_icr.publish(pt)
        for task, pose in out.tool_poses.items():
            pub_pose, pub_wrench = self._tcp_publishers(task)
            ps = PoseStamped()
            ps.header.stamp, ps.header.frame_id = stamp, "world"
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (float(v) for v in pose.translation)
            qx, qy, qz, qw = (float(v) for v in _quat_xyzw(pose.rotation))
            ps.pose.orientation.x, ps.pose.orientation.y, ps.pose.orientation.z, ps.pose.orientation.w = qx, qy, qz, qw
            pub_pose.publish(ps)
            F = out.tool_wrenches[task]
            ws = WrenchStamped()
            ws.header.stamp, ws.header.frame_id = stamp, task
            ws.wrench.force.x, ws.wrench.force.y, ws.wrench.force.z = (float(v) for v in F[:3])
            ws.wrench.torque.x, ws.wrench.torque.y, ws.wrench.torque.z = (float(v) for v in F[3:])
            pub_wrench.publish(ws)

    def _publish_diagnostics(self) -> None:
        level, message = DiagnosticStatus.OK, "running"
        if self._estop:
            level, message = DiagnosticStatus.ERROR, "emergency stop engaged: holding"
        elif self._holding_reason:
            level, message = DiagnosticStatus.ERROR, f"watchdog: {self._holding_reason}; holding"
        elif self._last_state_wall is None:
            level, message = DiagnosticStatus.WARN, "waiting for /joint_states and /odom"
        elif self._last_rejection:
            level, message = DiagnosticStatus.WARN, f"last rejection: {self._last_rejection}"
        values = {**self._counts, "hierarchy": self.ctl.spec.name, "cycle_time_ms": f"{self._cycle_time * 1e3:.3f}"}
        # over the last 1000 cycles, publishing ones included (cycle_time_ms and HierarchyState's are the last)
        values.update({f"cycle_time_{k}_ms": f"{v * 1e3:.3f}" for k, v in self._cycle_times.summary().items()})
        diag = DiagnosticArray(status=[DiagnosticStatus(
            level=level, name="wbc_controller", hardware_id="wbc_controller", message=message,
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(diag)


def _quat_xyzw(R: np.ndarray) -> np.ndarray:
    q = pin.Quaternion(R)
    return np.array([q.x, q.y, q.z, q.w])


def main(args: list[str] | None = None) -> None:
    stop = init_with_stop_event(args)
    node = None
    try:
        node = ControllerNode()
        # rclpy's C++ events executor: no Python wait set rebuilt for every message (~0.5 ms a round with this
        # node's entities); the cycle is queued as a task (_schedule_cycle) so that its timers keep their period
        executor = EventsExecutor()
        executor.add_node(node)
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.1)
            if node.failure is not None:
                raise node.failure
    except ExternalShutdownException:
        pass
    except (ConfigError, HierarchySpecError) as err:
        print(f"wbc_controller: {err}", flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
