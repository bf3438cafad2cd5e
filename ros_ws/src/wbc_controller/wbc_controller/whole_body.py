"""The whole-body controller of Chapter 6 (Fig. 6.3), one call per control cycle. ROS-free.

Composition:
- the task hierarchy (Ch. 3 tasks in Ch. 4 null-space levels, :mod:`.hierarchy`) gives the
  whole-body torque tau_h (n,) in y = (r, q), with the closed-loop inertia (5.16)
  M_bar = diag(M_adm, M_qq) (Sec. 5.3; ``RobotState`` ``base_inertia``) in every reflected inertia;
  the projectors see the base standing (see ``STANDING_BASE``), and the joint damping is part of
  the lowest level (Fig. 6.3), projected like it;
- its base part drives the admittance (5.1) whose velocity is the base command; the upper-body
  torque adds gravity, the coupling compensation (5.14) with r_ddot from (5.15) and, with
  ``multi_level``, the joint damping (:class:`.compliance.AdmittanceImpedanceController`), and the
  model's viscous joint friction (``friction_compensation``);
- safety: per-joint torque saturation, base speed and acceleration limits, non-finite results are
  never returned (:class:`NonFiniteOutput`), a hold command (gravity + damping, base at rest);
- a hierarchy switch blends the old and the new hierarchy's torque with the cubic (4.68) over
  the transition time, so the command has no jump (C^1 in time).

Two formulations of the hierarchy (``ControllerConfig.formulation``):
- ``projector_stack``: the Ch. 4 projectors; per-level storage S_i = T_i + V_i with V_i the level's
  task potentials and T_i = 1/2 x_dot_i^T Lambda_i x_dot_i, Lambda_i = (J_i M^-1 J_i^T)^+ the level's
  own task-space inertia, S_i_dot by a backward difference;
- ``multi_level``: the controller of Sec. 5.2 (5.58)-(5.60) with tau_mu, J_dot from a backward
  difference of the level Jacobians, and the storages S_i (5.64) with their rates (5.65); above the
  last level it takes tasks with fixed rows only (Cartesian and joint impedances).
The mobile-base storage is (5.21) in both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

import numpy as np
import pinocchio as pin

from .compliance import AdmittanceImpedanceController, AdmittanceParams, LevelInput, MultiLevelComplianceController
from .environment import Obstacle, load_environment
from .hierarchy import HierarchyLevel, TaskHierarchy, projected_torque_ratios
from .hierarchy.pseudoinverse import rows_kinetic_form
from .hierarchy.transition import TimedTransition
from .hierarchy_spec import HierarchySpecData, HierarchySpecError, TaskSpecData
from .model import ConfigError, RobotModel
from .platform_motion import PlatformMotion, PlatformShaper
from .readonly_arrays import ones
from .tasks import (
    CartesianImpedance,
    EndStops,
    JointImpedance,
    Manipulability,
    PlatformCollisionAvoidance,
    PlatformSingularityAvoidance,
    SelfCollisionAvoidance,
    TorsoWorkspace,
)
from .trajectory import CartesianTrajectory

N_BASE = 3
_new = object.__new__
# stiffness-consistent projectors need a joint stiffness the hierarchy does not define (yet)
NODE_PROJECTORS = ("successive_static", "successive_dynamic", "successive_acceleration",
                   "augmented_static", "augmented_dynamic", "augmented_acceleration")


FORMULATIONS = ("projector_stack", "multi_level")
# tasks whose rows and potentials are fixed: the only ones the multi-level decomposition (5.41)
# accepts above its last level (unilateral tasks change their rows at run time)
MULTI_LEVEL_UPPER_TASKS = ("cartesian_impedance", "joint_impedance")


class NonFiniteOutput(RuntimeError):
    """The cycle produced NaN/Inf; the caller must hold its last safe command."""


@dataclass(frozen=True)
class ControllerConfig:
    """Parameters of :class:`WholeBodyController` (declared once, validated here).

    Attributes:
        robot_yaml: robot description for :class:`RobotModel`.
        admittance_mass: M_adm diagonal (x [kg], y [kg], yaw [kg m^2]) (5.1).
        admittance_damping: D_adm diagonal ([kg/s], [kg/s], [kg m^2/s]) (5.1).
        coupling_compensation: add M_qr r_ddot + C_qr r_dot (5.14).
        joint_damping: upper-body joint damping D_qq [N m s/rad] (5.11); with ``projector_stack`` on
            the lowest level of the hierarchy (Fig. 6.3), so that it cannot pull a tool off its
            force (a single-level hierarchy gets it unprojected, as in (5.11)).
        friction_compensation: add the model's viscous joint friction D_f q_dot (``RobotModel.viscous_friction``)
            to the upper-body torque, as gravity is: the hierarchy and the storage functions assume the
            frictionless plant (2.6). (A torque-controlled joint cancels its friction in the inner torque
            loop; this is the model-based feed-forward for one that does not, like the simulator's.)
        torque_limit: per-joint torque saturation [N m] by joint name; missing joints use default_torque_limit.
        default_torque_limit: [N m].
        max_base_speed: (linear [m/s], angular [rad/s]) limits of the base command.
        max_base_accel: (linear [m/s^2], angular [rad/s^2]) limits of the base command.
        transition_time: hierarchy switch duration when a request gives none [s].
        base_force_threshold: (translational [N], yaw [N m]) dead band on the base part of the
            whole-body torque before the admittance: the base moves only when the force exceeds it
            (Sec. 6.2, experiment #3). Without it, a task force held at its limit in contact (the
            window wiper's +10 N) drives the admittance for ever and the base creeps into the surface.
        formulation: ``projector_stack`` (Ch. 4 projectors, :data:`NODE_PROJECTORS`) or
            ``multi_level`` (the provably stable controller of Sec. 5.2, (5.58)-(5.60)).
        platform_singularity: shape the admittance's base command with the platform singularity
            avoidance (Sec. 3.2, Fig. 3.10: the ICR is kept off the steering axes, the legs give
            way); needs the robot YAML's ``platform`` section and locked ``leg_<wheel>_length`` joints.
        platform_field: (d0 [m], F_max [N]) of the ICR repulsion field (3.8)-(3.10).
        obstacles: the world model of the ``platform_collision`` tasks (:mod:`.environment`).
    """

    robot_yaml: Path
    admittance_mass: tuple[float, float, float] = (150.0, 150.0, 30.0)
    admittance_damping: tuple[float, float, float] = (600.0, 600.0, 120.0)
    coupling_compensation: bool = True
    joint_damping: float = 2.0
    friction_compensation: bool = False
    torque_limit: dict[str, float] = field(default_factory=dict)
    default_torque_limit: float = 100.0
    max_base_speed: tuple[float, float] = (0.6, 0.8)
    max_base_accel: tuple[float, float] = (1.0, 2.0)
    transition_time: float = 0.5
    base_force_threshold: tuple[float, float] = (0.0, 0.0)
    formulation: str = "projector_stack"
    platform_singularity: bool = False
    platform_field: tuple[float, float] = (0.2, 2.0)
    obstacles: tuple[Obstacle, ...] = ()

    @classmethod
    def from_parameters(cls, p, resolve=Path) -> ControllerConfig:
        """From the controller node's parameters (``config/controller.yaml``'s keys, a mapping);
        ``resolve`` turns the file parameters into paths."""
        joints, values = [j for j in p["torque_limit_joints"] if j], list(p["torque_limit_values"])
        if joints and len(joints) != len(values):
            raise ConfigError("torque_limit_values", f"{len(values)} values for {len(joints)} torque_limit_joints")
        return cls(
            robot_yaml=resolve(p["robot_yaml"]),
            admittance_mass=tuple(p["admittance_mass"]),
            admittance_damping=tuple(p["admittance_damping"]),
            coupling_compensation=bool(p["coupling_compensation"]),
            joint_damping=float(p["joint_damping"]),
            friction_compensation=bool(p["friction_compensation"]),
            torque_limit=dict(zip(joints, (float(v) for v in values))),
            default_torque_limit=float(p["default_torque_limit"]),
            max_base_speed=tuple(p["max_base_speed"]),
            max_base_accel=tuple(p["max_base_accel"]),
            transition_time=float(p["transition_time"]),
            base_force_threshold=tuple(float(v) for v in p["base_force_threshold"]),
            formulation=str(p["formulation"]),
            platform_singularity=bool(p["platform_singularity"]),
            platform_field=tuple(float(v) for v in p["platform_field"]),
            obstacles=load_environment(resolve(p["environment_file"])) if p["environment_file"] else (),
        )

    def __post_init__(self) -> None:
        if self.formulation not in FORMULATIONS:
            raise ConfigError("formulation", f"{self.formulation!r}; valid: {list(FORMULATIONS)}")
        for key in ("admittance_mass", "admittance_damping", "max_base_speed", "max_base_accel", "platform_field"):
            vals = getattr(self, key)
            if not all(isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in vals):
                raise ConfigError(key, f"all values must be finite and > 0, got {vals}")
        if len(self.base_force_threshold) != 2 or not all(
            isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in self.base_force_threshold
        ):
            raise ConfigError("base_force_threshold", f"(translational [N], yaw [N m]) >= 0, got {self.base_force_threshold}")
        for key in ("joint_damping", "default_torque_limit", "transition_time"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ConfigError(key, f"must be finite and >= 0, got {v!r}")
        for name, v in self.torque_limit.items():
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"torque_limit.{name}", f"must be finite and > 0, got {v!r}")


def _tcp_parameter(p: dict, name: str) -> pin.SE3 | None:
    """The held tool's frame in the task frame from ``tcp_x, tcp_y, tcp_z`` [m] and the unit quaternion
    ``tcp_qx, tcp_qy, tcp_qz, tcp_qw`` of a cartesian_impedance task (None without them)."""
    if not any(k.startswith("tcp_") for k in p):
        return None
    q = np.array([p.get("tcp_qx", 0.0), p.get("tcp_qy", 0.0), p.get("tcp_qz", 0.0), p.get("tcp_qw", 1.0)])
    if abs(np.linalg.norm(q) - 1.0) > 1e-6:
        raise ConfigError(f"{name}.parameters.tcp_q*", f"(qx, qy, qz, qw) = {q.tolist()} is not a unit quaternion")
    q /= np.linalg.norm(q)  # rounding in the message (YAML, KeyValue strings) must not skew the rotation
    return pin.XYZQUATToSE3(np.array([p.get("tcp_x", 0.0), p.get("tcp_y", 0.0), p.get("tcp_z", 0.0), *q]))


@dataclass(frozen=True)
class TaskReport:
    name: str
    type: str
    level: int
    activation: float
    error_norm: float
    potential: float
    projected_torque_ratio: float


@dataclass(frozen=True)
class LevelStorageReport:
    name: str
    storage: float
    storage_rate: float
    kinetic: float
    potential: float


@dataclass(frozen=True)
class ControlOutput:
    """One cycle's result. Torques by motor joint [N m]; base twist in the base frame."""

    torques: dict[str, float]
    base_twist: tuple[float, float, float]  # (vx [m/s], vy [m/s], wz [rad/s]) in the base frame
    tasks: tuple[TaskReport, ...]
    levels: tuple[LevelStorageReport, ...]
    mobile_base: LevelStorageReport | None  # None from a cycle without reports
    tool_poses: dict[str, pin.SE3]  # Cartesian task name -> world pose of its frame
    tool_wrenches: dict[str, np.ndarray]  # Cartesian task name -> commanded (6,) in the tool frame
    transition_progress: float
    saturated: int  # number of saturated torques
    leg_lengths: dict[str, float] = field(default_factory=dict)  # leg joint -> length command [m] (platform_singularity)


@dataclass
class _Active:
    spec: HierarchySpecData
    hierarchy: TaskHierarchy
    levels: list[list[tuple[TaskSpecData, object]]]  # per level: (spec, task object)
    relaxed: set[str] = field(default_factory=set)  # tasks whose spring targets were set from a measured state
    cartesian: dict[str, CartesianImpedance] = field(default_factory=dict)  # the Cartesian tasks by name
    n_tasks: int = field(default=0, init=False)  # number of distinct task names
    payloads: tuple = field(default=(), init=False)  # (frame, mass, com) of the held tools (payload_* parameters)
    # per level, the tasks' evaluate for the torques (every cycle's command): the manipulability tasks skip
    # their gradient row where they are inactive (no force, activation 0: no level uses that row); a
    # report evaluates those in full after the command (cycle_report)
    torque_evaluators: list = field(default_factory=list, init=False)

    def __post_init__(self) -> None:
        self.cartesian = {t.name: o for lvl in self.levels for t, o in lvl if isinstance(o, CartesianImpedance)}
        self.torque_evaluators = [[partial(o.evaluate, jacobian_if_inactive=False) if isinstance(o, Manipulability)
                                   else o.evaluate for _, o in lvl] for lvl in self.levels]
        payloads = []
        for lvl in self.levels:
            for t, _ in lvl:
                p = dict(t.parameters)
                if p.get("payload_mass", 0.0) > 0.0:
                    com = (p.get("payload_com_x", 0.0), p.get("payload_com_y", 0.0), p.get("payload_com_z", 0.0))
                    payloads.append((t.frame, float(p["payload_mass"]), tuple(float(v) for v in com)))
        self.payloads = tuple(payloads)
        self.n_tasks = len({t.name for lvl in self.levels for t, _ in lvl})


#: How the null-space projectors see the velocity-controlled base: standing, i.e. with 100 times its
#: admittance inertia. A change of the base force only changes the base's *velocity* (the admittance
#: (5.1) settles within M_adm / D_adm, and the dead band swallows small forces), while an upper-body
#: torque acts on the tool for as long as it lasts. Projected with M_bar's M_adm, the base part of a
#: lower level's torque -- the part that would have held the tool still by accelerating the base --
#: never does so in steady state, and the upper-body part then pushes on the tool: on the window
#: 2.5 N along the blade and 1.2 N m about it in static contact. With the base standing, the
#: projectors are those of the upper body on a fixed base to 1 %, and in static contact lower levels
#: add nothing to the tool's force (measured: < 0.1 N). Not more than 100: rows on the base alone
#: (platform collision) would then look singular next to the arm's rows in the same level (4.59).
STANDING_BASE = 100.0


class WholeBodyController:
    """Fig. 6.3 controller over a :class:`RobotModel`; see the module docstring."""

    def __init__(self, config: ControllerConfig, spec: HierarchySpecData) -> None:
        self.config = config
        self.robot = RobotModel.from_yaml(config.robot_yaml)
        self.motor_joints = tuple(self.robot.joint_names[N_BASE:])
        self._base_map = self.robot.y_index_map(("base_x", "base_y", "base_yaw"))  # of _set_base
        self._names_map = None  # (names, k, i) of generalized_from_arrays
        self.tau_max = np.array([config.torque_limit.get(j, config.default_torque_limit) for j in self.motor_joints])
        self._neg_tau_max = -self.tau_max
        self.admittance = AdmittanceImpedanceController(
            AdmittanceParams(mass=config.admittance_mass, damping=config.admittance_damping),
            compensate=config.coupling_compensation,
        )
        # D_qq of (5.11) in the admittance law only for the multi-level formulation; the projector
        # stack puts the joint damping on its lowest level
        d_law = config.joint_damping if config.formulation == "multi_level" else 0.0
        self._D_qq_law = np.eye(len(self.motor_joints)) * d_law
        D_f = self.robot.viscous_friction[N_BASE:, N_BASE:]
        self._D_friction = D_f if config.friction_compensation and np.any(D_f) else None
        m = STANDING_BASE * np.array(config.admittance_mass)
        self._base_block = (np.diag(m), np.diag(1.0 / m))  # M and M^-1 of the standing base
        self._no_rows = np.zeros((0, self.robot.nv))  # the lowest level of a torque-only cycle
        self._no_rows.setflags(False)
        # gravity is added with the admittance's upper-body law, so the hierarchy gives none
        self._multi_level = MultiLevelComplianceController(coriolis_compensation=True, gravity_compensation=False)
        self._J_prev: dict[tuple[int, int], np.ndarray] = {}
        self.last_state = None  # the RobotState of the last cycle (for visualization)
        self._active = self.build(spec)
        self._previous: _Active | None = None
        self._blend: TimedTransition | None = None
        self._trajectories: dict[str, CartesianTrajectory] = {}
        self._last_storage: dict[str, tuple[float, float]] = {}  # name -> (t, S) of the last report
        self._last_cmd = (0.0, 0.0, 0.0)
        self._pending = None  # what cycle_report() needs of the last command(..., report=True)
        self._payloads: tuple = ()  # the payloads in the robot model now
        self.platform = self._platform_shaper() if config.platform_singularity else None
        self.platform_motion: PlatformMotion | None = None  # the last cycle's (ICR, field, legs)

    # ------------------------------------------------------------------ hierarchy
    @property
    def spec(self) -> HierarchySpecData:
        return self._active.spec

    def build(self, spec: HierarchySpecData) -> _Active:
        """Build the task objects of ``spec``; raises HierarchySpecError naming the key path."""
        if spec.projector_type not in NODE_PROJECTORS:
            raise HierarchySpecError("projector_type", f"{spec.projector_type!r} is not supported by the "
                                     f"whole-body controller; valid: {list(NODE_PROJECTORS)}")
        if self.config.formulation == "multi_level":
            self._check_multi_level(spec)
        levels = []
        for i, lvl in enumerate(spec.levels):
            tasks = []
            for j, t in enumerate(lvl.tasks):
                try:
                    tasks.append((t, self._make_task(t)))
                except ConfigError as err:
                    raise HierarchySpecError(f"levels[{i}].tasks[{j}]", str(err)) from None
            levels.append(tasks)
        return _Active(spec, TaskHierarchy(spec.projector_type), levels)

    def _check_multi_level(self, spec: HierarchySpecData) -> None:
        """The decomposition (5.41)-(5.52) needs fixed, full-rank rows above the last level."""
        rows = 0
        for i, lvl in enumerate(spec.levels):
            for j, t in enumerate(lvl.tasks):
                if t.parameters.get("feedforward", 0.0) == 1.0:  # (5.58)-(5.60) take the potentials' gradients
                    raise HierarchySpecError(f"levels[{i}].tasks[{j}].parameters.feedforward", "the multi_level "
                                             "formulation has no tracking feed-forward; use projector_stack")
        for i, lvl in enumerate(spec.levels[:-1]):
            for j, t in enumerate(lvl.tasks):
                if t.type not in MULTI_LEVEL_UPPER_TASKS:
                    raise HierarchySpecError(f"levels[{i}].tasks[{j}].type", f"{t.type} changes its rows at run "
                                             f"time; above the last level the multi_level formulation takes only "
                                             f"{list(MULTI_LEVEL_UPPER_TASKS)}")
                rows += 6 if t.type == "cartesian_impedance" else len(t.joints) or self.robot.nv
        if rows >= self.robot.nv:
            raise HierarchySpecError("levels", f"the levels above the last have {rows} rows; the multi_level "
                                     f"formulation needs fewer than the {self.robot.nv} coordinates")

    def _make_task(self, t: TaskSpecData):
        r, p = self.robot, dict(t.parameters)
        xi = t.damping_ratio[0] if t.damping_ratio else 0.7
        joints = list(t.joints) if t.joints else None
        if t.type == "cartesian_impedance":
            k = t.stiffness or (500.0, 500.0, 500.0, 30.0, 30.0, 30.0)
            limits = (None, None)
            if t.force_min:
                lo, hi = np.array(t.force_min), np.array(t.force_max)
                limits = (np.stack([lo[:3], hi[:3]], axis=1), np.stack([lo[3:], hi[3:]], axis=1))
            return CartesianImpedance(r, t.frame, k[:3], k[3:], xi, limits[0], limits[1], name=t.name,
                                      tcp=_tcp_parameter(p, t.name), feedforward=p.get("feedforward", 0.0) == 1.0)
        if t.type == "joint_impedance":
            k = t.stiffness[0] if len(t.stiffness) == 1 else (np.array(t.stiffness) if t.stiffness else 50.0)
            return JointImpedance(r, joints or "all", k, xi, name=t.name)
        if t.type == "end_stops":
            return EndStops(r, joints, t.stiffness[0] if t.stiffness else 100.0, p.get("margin", 0.1), xi, name=t.name)
        if t.type == "manipulability":
            return Manipulability(r, t.frame, joints or "all", p.get("threshold", 0.05), p.get("gain", 50.0), xi,
                                  name=t.name)
        if t.type == "self_collision":
            return SelfCollisionAvoidance(r, p.get("d0", 0.15), p.get("f_max", 25.0), xi if t.damping_ratio else 1.0,
                                          name=t.name)
        if t.type == "platform_collision":
            return PlatformCollisionAvoidance(r, self.config.obstacles, p.get("d0", 0.2), p.get("f_max", 100.0),
                                              xi if t.damping_ratio else 1.0, name=t.name)
        if t.type == "torso_workspace":
            lim2, lim3 = p.get("tau2_limit", 140.0), p.get("tau3_limit", 140.0)
            return TorsoWorkspace(r, p.get("d0", 0.1), p.get("f_max", 50.0), xi if t.damping_ratio else 0.3,
                                  p.get("load_force", 470.0), p.get("load_angle", math.pi / 2), (-lim2, lim2),
                                  (-lim3, lim3), name=t.name)
        raise HierarchySpecError("type", f"unknown task type {t.type!r}")  # validate() prevents this

    def set_hierarchy(self, spec: HierarchySpecData, now: float, transition_time: float | None = None) -> str:
        """Switch to ``spec`` (validated) blending over ``transition_time`` [s]; returns a summary."""
        new = self.build(spec)
        T = self.config.transition_time if transition_time is None or transition_time <= 0 else transition_time
        self._previous, self._active = self._active, new
        self._blend = TimedTransition(now, T, 0.0, 1.0)
        n_tasks = len(spec.task_names())
        return f"switching to {spec.name!r} ({len(spec.levels)} levels, {n_tasks} tasks) over {T:.3f} s"

    def cartesian_tasks(self) -> dict[str, CartesianImpedance]:
        return self._active.cartesian

    def set_trajectory(self, task: str, trajectory: CartesianTrajectory) -> None:
        """Drive the target of Cartesian task ``task`` by ``trajectory`` (interpolated every cycle)."""
        if task not in self.cartesian_tasks():
            raise HierarchySpecError("task", f"{task!r} is not a Cartesian task of the running hierarchy; "
                                     f"valid: {sorted(self.cartesian_tasks())}")
        self._trajectories[task] = trajectory

    def _platform_shaper(self) -> PlatformShaper:
        """The platform singularity avoidance on the robot YAML's wheels, legs at their locked length."""
        wheels = self.robot.config.platform.wheels if self.robot.config.platform else ()
        if not wheels:
            raise ConfigError("platform_singularity", "the robot YAML has no platform wheels")
        self._leg_joints = tuple(f"leg_{w.name}_length" for w in wheels)
        lengths = {self.robot.config.locked_joints.get(j) for j in self._leg_joints}
        if None in lengths or len(lengths) != 1:
            raise ConfigError("platform_singularity", f"locked_joints must give one length for {list(self._leg_joints)}")
        d0, f_max = self.config.platform_field
        sap = PlatformSingularityAvoidance.from_robot(self.robot, d0=d0, f_max=f_max)
        return PlatformShaper(sap, lengths.pop())

    # ------------------------------------------------------------------ cycle
    def generalized(self, positions: dict[str, float], velocities: dict[str, float],
                    base_pose: tuple[float, float, float], base_twist: tuple[float, float, float]):
        """y, y_dot from joint states and odometry (base twist in the base frame)."""
        y, y_dot = self.robot.y_from_positions(positions), self.robot.y_from_positions(velocities)
        self._set_base(y, y_dot, base_pose, base_twist)
        return y, y_dot

    def generalized_from_arrays(self, names: tuple[str, ...], position: np.ndarray, velocity: np.ndarray,
                                base_pose: tuple[float, float, float], base_twist: tuple[float, float, float]):
        """``generalized`` from joint-state arrays in the order of ``names`` (e.g. views into the message
        bytes). The index map of a names tuple is kept while the same tuple object comes again (the
        node's CDR reader hands out the same one while the names do not change)."""
        if self._names_map is None or self._names_map[0] is not names:
            self._names_map = (names, *self.robot.y_index_map(names))
        _, src, dst = self._names_map
        y, y_dot = np.zeros(self.robot.nv), np.zeros(self.robot.nv)
        y[dst], y_dot[dst] = position[src], velocity[src]
        self._set_base(y, y_dot, base_pose, base_twist)
        return y, y_dot

    def _set_base(self, y: np.ndarray, y_dot: np.ndarray, base_pose, base_twist) -> None:
        """The base's coordinates (x, y, yaw) and their rates, the twist turned from the base frame into the world."""
        x, yy, yaw = base_pose
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy, wz = base_twist
        k, i = self._base_map
        y[i] = np.array((x, yy, yaw))[k]
        y_dot[i] = np.array((c * vx - s * vy, s * vx + c * vy, wz))[k]

    @staticmethod
    def _level(evals, name: str, no_rows: np.ndarray | None = None) -> HierarchyLevel:
        """One hierarchy level from its tasks' evaluations (stacked rows, summed torques); the task
        library hands out validated read-only arrays, so no second validation (non-finite results
        are caught at the end of the cycle).  The last level is never projected and claims no null
        space: it is given ``no_rows`` ((0, n)) in place of its rows, which the hierarchy does not
        need (the report stacks them for the level's kinetic energy, ``_level_storages``)."""
        if len(evals) == 1:
            tau = evals[0].tau
        else:
            tau = evals[0].tau + evals[1].tau
            for e in evals[2:]:
                tau += e.tau
        if no_rows is not None:
            return HierarchyLevel.trusted(no_rows, tau, None, name)
        Js, acts, faded = [], [], False
        for e in evals:
            m = e.J.shape[0]
            if m:  # a task without rows (no pair inside d0, no obstacle near) adds tau = J^T F = 0 and nothing else
                x = e.activation
                # None: every row fully active (no activation, or the shared read-only ones() of the tasks)
                faded = faded or (x is not None and x is not ones(m))
                Js.append(e.J)
                acts.append(x)
        if not Js:
            return HierarchyLevel.trusted(evals[0].J, tau, ones(0), name)
        a = None
        if faded:
            a = acts[0] if len(acts) == 1 else np.concatenate([ones(J.shape[0]) if x is None else x for J, x in zip(Js, acts)])
        return HierarchyLevel.trusted(Js[0] if len(Js) == 1 else np.concatenate(Js), tau, a, name)

    def _evaluate(self, active: _Active, state, dt: float):
        """Evaluate every task and combine the levels; returns (tau_h, ratios, storages, evals,
        levels, tau_projected).

        The projector stack evaluates only what the torques need (``_Active.torque_evaluators``),
        also in a reporting cycle: ratios is None, storages are (None, V, None) per level, and the
        report derives the rest after the command (``cycle_report``) from the levels and their
        projected torques.  The multi-level formulation needs every row (it differentiates J) and
        gives its storages (kinetic, potential, rate) and ratios here (levels, tau_projected: None).
        """
        if self.config.formulation == "multi_level":
            evals = [[obj.evaluate(state) for _, obj in tasks] for tasks in active.levels]
            return (*self._combine_multi_level(active, state, evals, dt), evals, None, None)
        evals = [[evaluate(state) for evaluate in tasks] for tasks in active.torque_evaluators]
        last = len(evals) - 1
        names = active.spec.levels
        levels = [self._level(level, names[i].name, self._no_rows if i == last else None) for i, level in enumerate(evals)]
        if self.config.joint_damping > 0.0:  # Fig. 6.3: the joint damping on the lowest level
            lowest = levels[last]
            tau = lowest.tau.copy()
            tau[N_BASE:] -= self.config.joint_damping * state.y_dot[N_BASE:]
            levels[last] = HierarchyLevel.trusted(lowest.J, tau, lowest.activation, lowest.name)
        # the projectors see the base standing (STANDING_BASE); the tasks' damping sees M_bar
        M, M_inv = state.M.copy(), state.M_inv.copy()  # (L only where the hierarchy needs it: from M)
        M[:N_BASE, :N_BASE], M_inv[:N_BASE, :N_BASE] = self._base_block
        result = active.hierarchy.evaluate(levels, M, M_factor=(None, M_inv), ratios=False)
        storages = [(None, sum(e.potential for e in level), None) for level in evals]
        return np.array(result.tau), None, storages, evals, levels, result.tau_projected

    def _combine_multi_level(self, active: _Active, state, evals, dt: float):
        """(5.58)-(5.60) with the storages (5.64)/(5.65); J_dot by a backward difference over the cycle."""
        inputs = []
        for i, level in enumerate(evals):
            J = np.vstack([e.J for e in level])
            m = J.shape[0]
            D = np.zeros((m, m))
            grad = np.empty(m)
            o = 0
            for e in level:  # F = -dV/dx - D x_dot  =>  dV/dx = -(F + D x_dot)
                k = e.dim
                D[o:o + k, o:o + k] = e.D
                grad[o:o + k] = -(e.F + e.D @ e.x_dot)
                o += k
            key = (id(active), i)
            J_prev = self._J_prev.get(key)
            J_dot = np.zeros_like(J) if J_prev is None or J_prev.shape != J.shape else (J - J_prev) / dt
            self._J_prev[key] = J.copy()
            inputs.append(LevelInput(J, grad, sum(e.potential for e in level), D, J_dot, active.spec.levels[i].name))
        out = self._multi_level.compute(state.M, state.C, state.g, state.y_dot, inputs, M_inv=state.M_inv)
        ratios = []
        for lvl, tau_p in zip(inputs, out.tau_p):
            tau_u = -lvl.J.T @ (lvl.gradient + lvl.D @ (lvl.J @ state.y_dot))
            nu = float(np.linalg.norm(tau_u))
            ratios.append(float(np.linalg.norm(tau_p)) / nu if nu > 0.0 else 1.0)
        storages = [(st.kinetic, st.potential, st.rate) for st in out.storages]
        return np.array(out.tau), np.array(ratios), storages

    def compute(self, y: np.ndarray, y_dot: np.ndarray, t: float, dt: float, report: bool = True) -> ControlOutput:
        """One control cycle at time ``t`` [s] with period ``dt`` [s]. Raises NonFiniteOutput.

        ``report=False`` skips what only a publisher needs -- per-level storages, task reports, TCP
        poses and wrenches (empty then), the mobile-base storage (None then) and the rows of inactive
        manipulability tasks: a node that publishes them at a decimated rate computes them only in
        the cycles it publishes.  ``command`` then ``cycle_report`` is the same cycle in two steps,
        with the command sent in between (what the node does).
        """
        out = self.command(y, y_dot, t, dt, report)
        return self.cycle_report() if report else out

    def command(self, y: np.ndarray, y_dot: np.ndarray, t: float, dt: float, report: bool = True) -> ControlOutput:
        """The cycle up to its command: the output of ``compute(..., report=False)`` (torques, base
        twist, progress, saturation, legs), by the same work. With ``report`` it keeps that work
        (the tasks' evaluations, the levels and their projected torques) for ``cycle_report()``,
        called after the command is sent and before the next cycle, which adds the storages, the
        projected-torque ratios, task reports and tool poses: a reporting cycle's command costs
        what any other cycle's does (with ``formulation: multi_level`` it also carries that
        controller's storages (5.64) and ratios, which come out of its torque computation).
        """
        self._pending = None
        blending = self._blend is not None and self._previous is not None
        progress = self._blend.value(t) if blending else 1.0
        self._apply_payloads(progress)
        state = self.last_state = self.robot.state(y, y_dot, base_inertia=self.config.admittance_mass)
        # springs of tasks that have not run yet start relaxed at the current state -- also those of a
        # hierarchy that is being blended out before it ever ran (a switch before the first cycle)
        for active in (self._active, self._previous):
            if active is not None:
                self._relax_new_tasks(active, state, y)
        for name, traj in self._trajectories.items():
            task = self._active.cartesian.get(name)
            if task is not None:
                task.set_target(*traj.sample(t))
        tau_h, ratios, level_storages, evals, levels, tau_projected = self._evaluate(self._active, state, dt)
        if blending:
            if progress >= 1.0:
                self._previous = self._blend = None
            else:
                old = self._evaluate(self._previous, state, dt)[0]
                tau_h = (1.0 - progress) * old + progress * tau_h
        V_total = float(sum(V for _, V, _ in level_storages))
        tau_h[:N_BASE] = self._dead_band(tau_h[:N_BASE])
        C_r_dot = None  # C_qr r_dot of (5.14) from two RNEA passes instead of the (n, n) Coriolis matrix
        if self.admittance.compensate:
            u = np.zeros(self.robot.nv)
            u[:N_BASE] = state.y_dot[:N_BASE]
            C_r_dot = state.coriolis_product(u, physical=True)
        out = self.admittance.update(state.M_physical, None, state.g, y_dot, tau_h, V_total, self._D_qq_law, dt,
                                     storage=report, C_r_dot=C_r_dot)
        tau_q = out.tau_q
        if self._D_friction is not None:  # the joints' viscous friction, compensated like gravity
            tau_q = tau_q + self._D_friction.dot(state.y_dot[N_BASE:])
        saturated = int(np.count_nonzero(np.abs(tau_q) > self.tau_max))
        tau_l = np.minimum(np.maximum(tau_q, self._neg_tau_max), self.tau_max).tolist()  # = np.clip
        v_base = out.base_velocity_command.tolist()
        legs = {}
        if self.platform is not None:  # Fig. 3.10: keep the ICR off the steering axes
            self.platform_motion = self.platform.step(v_base, y[:N_BASE], dt)
            v_base = self.platform_motion.twist_world
            legs = dict(zip(self._leg_joints, self.platform_motion.leg_lengths.tolist()))
        twist = self._limit_base(v_base, float(y[2]), dt)
        # the clipped torques and the limited twist are bounded: their sum is finite unless one is NaN/Inf
        if not math.isfinite(sum(tau_l) + sum(twist)):
            raise NonFiniteOutput("the control cycle produced NaN/Inf torques or base velocities")
        torques = dict(zip(self.motor_joints, tau_l))
        cmd = _new(ControlOutput)  # = ControlOutput(torques, twist, (), (), None, {}, {}, progress, saturated), cheaper
        cmd.__dict__.update(torques=torques, base_twist=twist, tasks=(), levels=(), mobile_base=None, tool_poses={},
                            tool_wrenches={}, transition_progress=progress, saturated=saturated, leg_lengths=legs)
        if report:
            mobile = (out.kinetic, out.potential, out.storage_rate)
            self._pending = (self._active, state, ratios, level_storages, evals, levels, tau_projected, mobile, t, cmd)
        return cmd

    def cycle_report(self) -> ControlOutput:
        """The full output of the last ``command(..., report=True)``: its command plus the per-level
        storages, the mobile-base storage, task reports, tool poses and wrenches. Once per such
        cycle, before the next one: it reads that cycle's robot state (StateError once a newer state
        reused the robot's Data)."""
        pending, self._pending = self._pending, None
        if pending is None:
            raise RuntimeError("cycle_report: no reporting cycle to finish (call command(..., report=True) first)")
        active, state, ratios, storages, evals, levels, tau_projected, mobile, t, cmd = pending
        state.check_fresh()  # the manipulability rows and the tool poses read its Data
        if levels is not None:  # the projector stack: what the command's lean evaluation left out
            evals = [[obj.evaluate(state) if isinstance(obj, Manipulability) and not e.activation[0] else e
                      for (_, obj), e in zip(tasks, level)] for tasks, level in zip(active.levels, evals)]
            ratios = projected_torque_ratios(np.array([lv.tau for lv in levels]), tau_projected)
            storages = self._level_storages(state, evals, storages)
        mobile = self._storage_report("mobile_base", *mobile[:2], t, rate=mobile[2])
        return self._report(active, state, ratios, storages, evals, cmd, mobile, t)

    @staticmethod
    def _level_storages(state, evals, storages):
        """(kinetic, potential, None) per level of the projector stack: T_i = 1/2 x_dot_i^T Lambda_i
        x_dot_i with Lambda_i = (J_i M^-1 J_i^T)^+ the level's own task-space inertia, J_i the rows
        of all its tasks (the inactive manipulability rows evaluated in full); S_i_dot comes from a
        backward difference of the reports (``_storage_report``)."""
        out = []
        for level, (_, V, _) in zip(evals, storages):
            J = level[0].J if len(level) == 1 else np.concatenate([e.J for e in level])
            T = 0.5 * rows_kinetic_form(J, state.M, state.M_inv, state.y_dot, rcond=1e-8) if J.shape[0] else 0.0
            out.append((T, V, None))
        return out

    def _apply_payloads(self, s: float) -> None:
        """The held tools' masses in the model; while a switch blends (progress ``s`` < 1), the old ones
        weigh (1 - s) and the new ones s (gravity is linear in the masses, so g blends like the torques)."""
        payloads = self._active.payloads
        if s < 1.0:
            payloads = tuple((f, (1.0 - s) * m, c) for f, m, c in self._previous.payloads) + \
                tuple((f, s * m, c) for f, m, c in payloads)
        if payloads != self._payloads:
            self.robot.set_payloads(payloads)
            self._payloads = payloads

    @staticmethod
    def _relax_new_tasks(active: _Active, state, y: np.ndarray) -> None:
        if len(active.relaxed) == active.n_tasks:  # every task relaxed already (the usual cycle)
            return
        for lvl in active.levels:
            for spec, task in lvl:
                if spec.name in active.relaxed:
                    continue
                if isinstance(task, CartesianImpedance):
                    task.set_target_from_state(state)
                elif isinstance(task, JointImpedance):
                    task.set_target(np.asarray(y)[task.idx])
                active.relaxed.add(spec.name)

    def _dead_band(self, tau_r: np.ndarray) -> tuple[float, float, float]:
        """Continuous dead band on the base force (x, y in the world, yaw): |f| <= threshold gives 0,
        above it the excess, in the same direction (a passive, sector-bounded map)."""
        f_th, m_th = self.config.base_force_threshold
        fx, fy, m = tau_r.tolist()
        f = math.hypot(fx, fy)
        if f <= f_th:
            fx = fy = 0.0
        else:
            fx, fy = fx * (1.0 - f_th / f), fy * (1.0 - f_th / f)
        return fx, fy, math.copysign(max(abs(m) - m_th, 0.0), m)

    def _limit_base(self, v_world, yaw: float, dt: float) -> tuple[float, float, float]:
        """Base-frame twist of the world-frame command ``v_world`` (3 floats), limited in speed and in
        the change since the last command (acceleration); scalar float arithmetic."""
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy, wz = v_world
        v0, v1 = c * vx + s * vy, -s * vx + c * vy
        lin, ang = self.config.max_base_speed
        speed = math.hypot(v0, v1)
        if speed > lin:
            v0, v1 = v0 * (lin / speed), v1 * (lin / speed)
        v2 = min(max(wz, -ang), ang)
        a_lin, a_ang = self.config.max_base_accel
        l0, l1, l2 = self._last_cmd
        d0, d1 = v0 - l0, v1 - l1
        dv_lin = math.hypot(d0, d1)
        if dv_lin > a_lin * dt:
            d0, d1 = d0 * (a_lin * dt / dv_lin), d1 * (a_lin * dt / dv_lin)
        d2 = min(max(v2 - l2, -a_ang * dt), a_ang * dt)
        self._last_cmd = (l0 + d0, l1 + d1, l2 + d2)
        return self._last_cmd

    def _report(self, active, state, ratios, storages, evals, cmd: ControlOutput, mobile, t) -> ControlOutput:
        """The command ``cmd`` with the cycle's task reports, storages, tool poses and wrenches."""
        tasks, tool_poses, tool_wrenches = [], {}, {}
        for i, (specs_objs, level_evals) in enumerate(zip(active.levels, evals)):
            for (spec, obj), e in zip(specs_objs, level_evals):
                act = 1.0 if e.activation is None else (float(np.max(e.activation)) if e.activation.size else 0.0)
                tasks.append(TaskReport(spec.name, spec.type, i, act, float(e.error_norm), float(e.potential),
                                        float(ratios[i])))
                if isinstance(obj, CartesianImpedance):
                    tool_poses[spec.name] = obj.pose(state)
                    tool_wrenches[spec.name] = np.array(e.F)
        reports = [self._storage_report(active.spec.levels[i].name, T, V, t, rate)
                   for i, (T, V, rate) in enumerate(storages)]
        return replace(cmd, tasks=tuple(tasks), levels=tuple(reports), mobile_base=mobile, tool_poses=tool_poses,
                       tool_wrenches=tool_wrenches, leg_lengths=dict(cmd.leg_lengths))

    def _storage_report(self, name, kinetic, potential, t, rate=None) -> LevelStorageReport:
        """S = kinetic + potential; without a given rate, the backward difference since the last report."""
        S = kinetic + potential
        if rate is None:
            last = self._last_storage.get(name)
            rate = 0.0 if last is None or t <= last[0] else (S - last[1]) / (t - last[0])
        self._last_storage[name] = (t, S)
        rep = _new(LevelStorageReport)  # = LevelStorageReport(name, S, rate, kinetic, potential), without the frozen setattr
        rep.__dict__.update(name=name, storage=float(S), storage_rate=float(rate), kinetic=float(kinetic),
                            potential=float(potential))
        return rep

    def hold(self, y: np.ndarray, y_dot: np.ndarray, damping: float) -> dict[str, float]:
        """Safe command: gravity compensation and joint damping [N m s/rad]; the base stops."""
        state = self.robot.state(y, y_dot)
        tau = np.array(state.g[N_BASE:]) - damping * np.asarray(y_dot)[N_BASE:]
        tau = np.clip(tau, -self.tau_max, self.tau_max)
        self.admittance.admittance.reset()
        self._last_cmd = (0.0, 0.0, 0.0)
        if self.platform is not None:  # restart from the pose where the base stopped
            self.platform.reset(y[:N_BASE])
        for active in (self._active, self._previous):  # on recovery, targets restart at the then current poses
            if active is not None:
                active.relaxed.clear()
        return dict(zip(self.motor_joints, (float(v) for v in tau)))
