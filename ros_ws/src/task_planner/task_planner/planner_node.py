"""task_planner node: serves the Chapter 7 tasks as the ExecuteTask action; a thin adapter around
:class:`task_planner.executive.TaskExecution`.

Action server /execute_task (wbc_msgs/ExecuteTask): goal = task_name (looked up as
``<task_directory>/<name>.yaml``) or task_file; one goal at a time (others are rejected); cancel
supported (the robot then holds its current poses). Per goal: validate the file (a bad file ends the
goal with success=false and the error, the node keeps serving), call /set_hierarchy
(wbc_msgs/SetHierarchy), wait until /hierarchy_state reports the task's hierarchy with its transition
done and /wbc/tcp_pose/<task> has a pose for every Cartesian task, then run the phases: publish
/cartesian_trajectory (wbc_msgs/CartesianTrajectory) per Cartesian task, feed every
/storage_functions (wbc_msgs/StorageFunctions) sample to the supervisor, and react. Feedback (phase,
progress, latest storage functions) at ``feedback_rate``. Every decision is logged and published on
/diagnostics (diagnostic_msgs/DiagnosticArray, status name ``task_planner``; OK for progress, WARN for
local minima/conflicts/reactions, ERROR for aborts), plus a status at 1 Hz.
"""

from __future__ import annotations

import math
import os
import threading
import time
from collections import deque
from pathlib import Path

import numpy as np
import rclpy
from builtin_interfaces.msg import Duration
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from wbc_controller.stop_signals import init_with_stop_event
from wbc_msgs.action import ExecuteTask
from wbc_msgs.msg import (
    CartesianTrajectory,
    CartesianTrajectoryPoint,
    HierarchySpec,
    HierarchyState,
    LevelSpec,
    StorageFunctions,
    TaskSpec,
)
from wbc_msgs.srv import SetHierarchy

from .errors import PlanningError, TaskSpecError
from .executive import Decision, Finish, SendHierarchy, SendTrajectories, TaskExecution
from .geometry import quat_to_matrix, transform
from .task_spec import RobotInfo, TaskDefinition, load_task

_ROOT = os.environ.get("WBC_ROOT", ".")

PARAMETERS: dict[str, tuple[object, str]] = {
    "robot_yaml": (f"{_ROOT}/config/robots/justin.yaml", "robot YAML: joint groups and frames tasks may name"),
    "task_directory": (f"{_ROOT}/config/tasks", "where task_name goals are looked up (<name>.yaml)"),
    "feedback_rate": (5.0, "action feedback rate [Hz, wall]"),
    "service_timeout": (10.0, "wait for /set_hierarchy and its answer [s, wall]"),
    "ready_timeout": (20.0, "wait for the hierarchy switch and the first TCP poses [s, wall]"),
    "storage_timeout": (10.0, "abort when no /storage_functions arrive for this long [s, wall]"),
}

_LEVEL = {"start": DiagnosticStatus.OK, "phase": DiagnosticStatus.OK, "converged": DiagnosticStatus.OK,
          "success": DiagnosticStatus.OK, "local_minimum": DiagnosticStatus.WARN, "conflict": DiagnosticStatus.WARN,
          "timeout": DiagnosticStatus.WARN, "retry_approach": DiagnosticStatus.WARN, "relax": DiagnosticStatus.WARN,
          "abort": DiagnosticStatus.ERROR, "rejected": DiagnosticStatus.ERROR}


def _resolve(path: str) -> Path:
    p = Path(path)
    if not p.is_absolute() and not p.exists() and (Path(_ROOT) / p).exists():
        return Path(_ROOT) / p
    return p


def _stamp_s(stamp) -> float:
    return stamp.sec + 1e-9 * stamp.nanosec


def _duration(t: float) -> Duration:
    sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
    return Duration(sec=int(sec), nanosec=int(nanosec))


def _floats(values) -> list[float]:
    if values is None:
        return []
    if isinstance(values, (int, float)):
        return [float(values)]
    return [float(v) for v in values]


def hierarchy_msg(mapping) -> HierarchySpec:
    """Resolved hierarchy mapping (wbc_controller schema) -> wbc_msgs/HierarchySpec."""
    msg = HierarchySpec(name=str(mapping.get("name", "")),
                        projector_type=str(mapping.get("projector_type", "augmented_dynamic")))
    for lvl in mapping["levels"]:
        level = LevelSpec(name=str(lvl["name"]))
        for t in lvl["tasks"]:
            params = t.get("parameters") or {}
            level.tasks.append(TaskSpec(
                name=str(t["name"]), type=str(t["type"]), frame=str(t.get("frame", "") or ""),
                reference_frame=str(t.get("reference_frame", "") or ""), stiffness=_floats(t.get("stiffness")),
                damping_ratio=_floats(t.get("damping_ratio")), force_min=_floats(t.get("force_min")),
                force_max=_floats(t.get("force_max")), joints=[str(j) for j in t.get("joints") or ()],
                parameters=[KeyValue(key=str(k), value=repr(float(v))) for k, v in params.items()],
            ))
        msg.levels.append(level)
    return msg


def trajectory_msg(traj) -> CartesianTrajectory:
    """FrameTrajectory -> wbc_msgs/CartesianTrajectory (stamp 0 = start on receipt, world frame)."""
    msg = CartesianTrajectory(task=traj.task)
    msg.header.frame_id = "world"
    for t, p, q, v in zip(traj.times, traj.positions, traj.quaternions, traj.velocities):
        pt = CartesianTrajectoryPoint(time_from_start=_duration(float(t)))
        pt.pose.position.x, pt.pose.position.y, pt.pose.position.z = (float(x) for x in p)
        o = pt.pose.orientation
        o.x, o.y, o.z, o.w = (float(x) for x in q)
        pt.twist.linear.x, pt.twist.linear.y, pt.twist.linear.z = (float(x) for x in v)
        msg.points.append(pt)
    return msg


class _Abort(Exception):
    """End the goal with success=false and this reason."""


class PlannerNode(Node):
    def __init__(self) -> None:
        super().__init__("task_planner")
        for name, (default, text) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(description=text, read_only=True))
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        for key in ("feedback_rate", "service_timeout", "ready_timeout", "storage_timeout"):
            if not (isinstance(p[key], (int, float)) and math.isfinite(p[key]) and p[key] > 0.0):
                raise ValueError(f"parameter {key}: must be a finite number > 0, got {p[key]!r}")
        self.robot = RobotInfo.from_yaml(_resolve(p["robot_yaml"]))
        self.task_directory = _resolve(p["task_directory"])
        self.feedback_period = 1.0 / float(p["feedback_rate"])
        self.service_timeout = float(p["service_timeout"])
        self.ready_timeout = float(p["ready_timeout"])
        self.storage_timeout = float(p["storage_timeout"])

        self._lock = threading.Lock()
        self._busy = False
        self._storage: deque = deque(maxlen=10000)
        self._last_storage: StorageFunctions | None = None
        self._last_storage_wall = 0.0
        self._hier_state: HierarchyState | None = None
        self._poses: dict[str, tuple[float, np.ndarray]] = {}
        self._pose_subs: dict[str, object] = {}
        self._status = "idle"
        self._phase = ""
        self._t_switch = 0.0  # controller time [s] of the last hierarchy switch
        self._counts = {"goals": 0, "succeeded": 0, "aborted": 0, "canceled": 0, "rejected_files": 0}

        self._io = MutuallyExclusiveCallbackGroup()
        self._reentrant = ReentrantCallbackGroup()
        self.create_subscription(StorageFunctions, "/storage_functions", self._on_storage, 100,
                                 callback_group=self._io)
        self.create_subscription(HierarchyState, "/hierarchy_state", self._on_hierarchy_state, 10,
                                 callback_group=self._io)
        self.pub_traj = self.create_publisher(CartesianTrajectory, "/cartesian_trajectory", 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.cli_hier = self.create_client(SetHierarchy, "/set_hierarchy", callback_group=self._reentrant)
        self.server = ActionServer(self, ExecuteTask, "/execute_task", execute_callback=self._execute,
                                   goal_callback=self._on_goal, cancel_callback=lambda _: CancelResponse.ACCEPT,
                                   callback_group=self._reentrant)
        self.create_timer(1.0, self._publish_status, callback_group=self._io)
        self.get_logger().info(f"task_planner: tasks from {self.task_directory}")

    # ------------------------------------------------------------------ inputs
    def _on_storage(self, msg: StorageFunctions) -> None:
        with self._lock:
            self._last_storage = msg
            self._last_storage_wall = time.monotonic()
            self._storage.append(msg)

    def _on_hierarchy_state(self, msg: HierarchyState) -> None:
        with self._lock:
            self._hier_state = msg

    def _pose_callback(self, task: str):
        def on_pose(msg: PoseStamped) -> None:
            q, p = msg.pose.orientation, msg.pose.position
            T = transform(quat_to_matrix([q.x, q.y, q.z, q.w]), [p.x, p.y, p.z])
            with self._lock:
                self._poses[task] = (_stamp_s(msg.header.stamp), T)
        return on_pose

    def _on_goal(self, goal) -> GoalResponse:
        with self._lock:
            if self._busy:
                self.get_logger().warn("goal rejected: a task is executing")
                return GoalResponse.REJECT
            self._busy = True
        return GoalResponse.ACCEPT

    # ------------------------------------------------------------------ outputs
    def _decision(self, kind: str, text: str, task: str = "", phase: str = "", t: float = 0.0) -> None:
        level = _LEVEL.get(kind, DiagnosticStatus.OK)
        log = self.get_logger()
        if level == DiagnosticStatus.ERROR:  # one call site per severity (rclpy requires it)
            log.error(f"[{kind}] {text}")
        elif level == DiagnosticStatus.WARN:
            log.warn(f"[{kind}] {text}")
        else:
            log.info(f"[{kind}] {text}")
        diag = DiagnosticArray(status=[DiagnosticStatus(
            level=level, name="task_planner", hardware_id="task_planner", message=text,
            values=[KeyValue(key="decision", value=kind), KeyValue(key="task", value=task),
                    KeyValue(key="phase", value=phase), KeyValue(key="time", value=f"{t:.3f}")])])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(diag)

    def _publish_status(self) -> None:
        diag = DiagnosticArray(status=[DiagnosticStatus(
            level=DiagnosticStatus.OK, name="task_planner", hardware_id="task_planner", message=self._status,
            values=[KeyValue(key="decision", value="status")]
            + [KeyValue(key=k, value=str(v)) for k, v in self._counts.items()])])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(diag)

    # ------------------------------------------------------------------ goal execution
    def _load(self, goal) -> TaskDefinition:
        if goal.task_name:
            if "/" in goal.task_name or goal.task_name.startswith("."):
                raise TaskSpecError(goal.task_name, "task_name", "must be a plain name; use task_file for paths")
            path = self.task_directory / f"{goal.task_name}.yaml"
            if not path.exists():
                known = sorted(p.stem for p in self.task_directory.glob("*.yaml"))
                raise TaskSpecError(str(path), "task_name", f"unknown task {goal.task_name!r}; known: {known}")
        elif goal.task_file:
            path = _resolve(goal.task_file)
        else:
            raise TaskSpecError("<goal>", "task_name", "give task_name or task_file")
        return load_task(path, self.robot)

    def _execute(self, goal_handle):
        self._counts["goals"] += 1
        result = ExecuteTask.Result()
        t_start_ctrl = None
        try:
            try:
                task = self._load(goal_handle.request)
            except TaskSpecError as err:
                self._counts["rejected_files"] += 1
                raise _Abort(f"invalid task file: {err}") from None
            self._status = f"executing {task.name}"
            self._wait_controller_running()
            self._switch_hierarchy(task.hierarchy_mapping, task.transition_time)
            t0, poses = self._wait_ready(task)
            t_start_ctrl = t0
            execution = TaskExecution(task)
            with self._lock:
                self._storage.clear()
            self._run(goal_handle, task, execution, execution.start(t0, poses))
            fin = execution.finished
            result.success, result.reason = fin.success, fin.reason
            if goal_handle.is_cancel_requested:
                self._counts["canceled"] += 1
                goal_handle.canceled()
            elif fin.success:
                self._counts["succeeded"] += 1
                goal_handle.succeed()
            else:
                self._counts["aborted"] += 1
                goal_handle.abort()
            if self._last_storage is not None:
                result.duration = _stamp_s(self._last_storage.header.stamp) - t_start_ctrl
        except (_Abort, PlanningError, Exception) as err:  # a goal must always end with a reason
            if not isinstance(err, (_Abort, PlanningError)):
                self.get_logger().error(f"internal error: {err!r}")
                err = f"internal error: {err!r}"
            result.success, result.reason = False, str(err)
            self._decision("abort", result.reason)
            self._counts["aborted"] += 1
            goal_handle.abort()
        finally:
            self._status = "idle"
            with self._lock:
                self._busy = False
        return result

    def _wait_controller_running(self) -> None:
        """Switch only once the controller has run cycles (it publishes /hierarchy_state then): a switch
        before its first cycle would blend out a hierarchy whose Cartesian targets were never set."""
        end = time.monotonic() + self.ready_timeout
        while time.monotonic() < end:
            with self._lock:
                if self._hier_state is not None and time.monotonic() - self._last_storage_wall < 1.0:
                    return
            time.sleep(0.02)
        raise _Abort(f"the controller is not running (no /hierarchy_state and /storage_functions within "
                     f"{self.ready_timeout:.1f} s)")

    def _switch_hierarchy(self, mapping, transition_time: float) -> None:
        if not self.cli_hier.wait_for_service(timeout_sec=self.service_timeout):
            raise _Abort("/set_hierarchy is not available")
        req = SetHierarchy.Request(hierarchy=hierarchy_msg(mapping), transition_time=float(transition_time))
        done = threading.Event()
        future = self.cli_hier.call_async(req)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(self.service_timeout) or future.result() is None:
            raise _Abort(f"/set_hierarchy gave no answer within {self.service_timeout:.1f} s")
        res = future.result()
        with self._lock:
            self._t_switch = _stamp_s(self._last_storage.header.stamp) if self._last_storage is not None else 0.0
        if not res.accepted:
            raise _Abort(f"controller rejected the hierarchy: {res.reason}")
        self._decision("hierarchy", f"controller accepted {mapping.get('name')!r}: {res.reason}")

    def _wait_ready(self, task: TaskDefinition) -> tuple[float, dict[str, np.ndarray]]:
        """Wait for the switch to finish and a fresh pose of every Cartesian task; (t [s], poses)."""
        for name in task.task_frames:
            if name not in self._pose_subs:
                self._pose_subs[name] = self.create_subscription(
                    PoseStamped, f"/wbc/tcp_pose/{name}", self._pose_callback(name), 10, callback_group=self._io)
        end = time.monotonic() + self.ready_timeout
        with self._lock:
            for name in task.task_frames:
                self._poses.pop(name, None)
        while time.monotonic() < end:
            with self._lock:
                hs = self._hier_state
                ready = (hs is not None and hs.name == task.hierarchy.name and hs.transition_progress >= 1.0
                         and _stamp_s(hs.header.stamp) > self._t_switch
                         and all(n in self._poses for n in task.task_frames))
                if ready:
                    t_hs = _stamp_s(hs.header.stamp)
                    if all(self._poses[n][0] >= t_hs for n in task.task_frames):
                        return t_hs, {n: self._poses[n][1] for n in task.task_frames}
            time.sleep(0.02)
        raise _Abort(f"the controller did not run {task.hierarchy.name!r} with TCP poses for "
                     f"{sorted(task.task_frames)} within {self.ready_timeout:.1f} s")

    def _carry_out(self, task: TaskDefinition, commands: list) -> None:
        for cmd in commands:
            if isinstance(cmd, SendTrajectories):
                for traj in cmd.trajectories:
                    self.pub_traj.publish(trajectory_msg(traj))
            elif isinstance(cmd, SendHierarchy):
                self._switch_hierarchy(cmd.hierarchy, cmd.transition_time)
            elif isinstance(cmd, Decision):
                self._decision(cmd.kind, cmd.text, task.name, self._phase, cmd.time)
            elif isinstance(cmd, Finish):
                pass

    def _run(self, goal_handle, task: TaskDefinition, execution: TaskExecution, commands: list) -> None:
        self._phase = execution.phase
        self._carry_out(task, commands)
        next_feedback = 0.0
        levels = [lvl.name for lvl in task.hierarchy.levels]
        while execution.finished is None:
            if goal_handle.is_cancel_requested:
                self._refresh_poses(execution)
                self._carry_out(task, execution.cancel("canceled by the client"))
                break
            with self._lock:
                samples = list(self._storage)
                self._storage.clear()
                age = time.monotonic() - self._last_storage_wall
            if age > self.storage_timeout:
                self._refresh_poses(execution)
                self._carry_out(task, execution.cancel(f"no /storage_functions for {age:.1f} s"))
                break
            for msg in samples:
                if msg.hierarchy != task.hierarchy.name:
                    continue
                storage = {lvl.name: lvl.storage for lvl in msg.levels}
                if not all(n in storage for n in levels):
                    continue
                self._refresh_poses(execution)
                self._phase = execution.phase
                cmds = execution.on_storage(_stamp_s(msg.header.stamp), storage)
                self._carry_out(task, cmds)
                if execution.finished is not None:
                    break
            now = time.monotonic()
            if now >= next_feedback:
                next_feedback = now + self.feedback_period
                fb = ExecuteTask.Feedback(phase=execution.phase, progress=float(execution.progress))
                if self._last_storage is not None:
                    fb.storage_functions = self._last_storage
                goal_handle.publish_feedback(fb)
            time.sleep(0.01)

    def _refresh_poses(self, execution: TaskExecution) -> None:
        with self._lock:
            execution.update_poses({n: T for n, (_, T) in self._poses.items()})


def main(args: list[str] | None = None) -> None:
    stop = init_with_stop_event(args)
    node = None
    try:
        node = PlannerNode()
        executor = MultiThreadedExecutor(num_threads=3)
        executor.add_node(node)
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        pass
    except (ValueError, OSError, KeyError) as err:
        print(f"task_planner: {err}", flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
