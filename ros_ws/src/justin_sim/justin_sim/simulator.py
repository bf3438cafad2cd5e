"""ROS-free simulator of the Justin-like wheeled humanoid (MuJoCo, 1 kHz).

Interfaces (Sec. 2.3, Table 2.1):
- upper body: joint torques for torso_1..torso_3 and the 14 arm joints (``<motor>`` actuators),
  held until the next command (zero-order hold over each step);
- mobile base: a twist (vx, vy, wz) in the base frame, realized by a high-gain velocity loop on the
  planar joints base_x, base_y, base_yaw (Sec. 5.1.1, r_dot ~ r_dot_des), which rejects external
  forces; the wheels steer toward the ICR under a rate limit (Sec. 3.2.1, see :mod:`.steering`);
- leg lengths lambda_i: position references, rate limited;
- head pan/tilt: position references.

Each :meth:`Simulator.step` is: apply controls -> ``mj_step2`` -> read contact wrenches ->
``mj_step1`` for the new state, so that between steps every MuJoCo quantity (kinematics, sites,
``qfrc_bias``) belongs to the reported ``qpos``/``qvel``, and ``qfrc_actuator`` and the contact
wrenches are those applied during the last step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np

from . import tools as _tools
from .config import SimConfig
from .errors import CommandError, ModelError, UnknownNameError
from .model_paths import scene_xml
from .safety import safe_torques
from .steering import WHEEL_NAMES, BaseGeometry, SteeringCommand, SteeringController

BASE_JOINT_NAMES: tuple[str, ...] = ("base_x", "base_y", "base_yaw")
"""Planar base joints (world x [m], world y [m], yaw [rad]); reported as odometry, not joint states."""
TORSO_JOINT_NAMES: tuple[str, ...] = ("torso_1", "torso_2", "torso_3", "torso_4")
ARM_JOINT_NAMES: dict[str, tuple[str, ...]] = {
    side: tuple(f"{side}_arm_{i}" for i in range(1, 8)) for side in ("left", "right")
}
HEAD_JOINT_NAMES: tuple[str, ...] = ("head_pan", "head_tilt")
LEG_JOINT_NAMES: tuple[str, ...] = tuple(f"leg_{w}_length" for w in WHEEL_NAMES)
STEER_JOINT_NAMES: tuple[str, ...] = tuple(f"wheel_{w}_steer" for w in WHEEL_NAMES)
DRIVE_JOINT_NAMES: tuple[str, ...] = tuple(f"wheel_{w}_drive" for w in WHEEL_NAMES)
TORQUE_JOINT_NAMES: tuple[str, ...] = (
    ("torso_1", "torso_2", "torso_3")
    + ARM_JOINT_NAMES["left"]
    + ARM_JOINT_NAMES["right"]
)
"""The 17 torque-controlled joints, in the order of array commands; each has a ``<motor>`` of the same name."""
HAND_SIDES = _tools.HAND_SIDES
_BOTH_HANDS = len(HAND_SIDES)  # body owner of a tool both hands hold (see Simulator._update_body_owner)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-vector cross product (np.cross costs ~10x more for single vectors)."""
    return np.array(
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    )


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(False)
    return a


_NO_WRENCH = (_readonly(np.zeros(3)), _readonly(np.zeros(3)), 0)  # (force, moment, contacts) of no contact


@dataclass(frozen=True)
class Pose:
    """A pose in the world frame: position [m] (3,) and unit quaternion (w, x, y, z) (4,)."""

    position: np.ndarray
    quaternion: np.ndarray

    def matrix(self) -> np.ndarray:
        """Homogeneous transform (4, 4) of the frame in the world."""
        T = np.eye(4)
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, self.quaternion)
        T[:3, :3] = mat.reshape(3, 3)
        T[:3, 3] = self.position
        return T


@dataclass(frozen=True)
class Wrench:
    """Contact wrench exerted BY the environment ON the hand + held tool, expressed in ``frame``.

    Attributes:
        force: [N] (3,), in the tool frame's axes.
        torque: [N m] (3,), about the tool frame's origin, in its axes.
        frame: the site the wrench is expressed in (``{tool}_tcp`` when a tool is held, else ``{side}_tcp``).
        contacts: number of contacts summed.
    """

    force: np.ndarray
    torque: np.ndarray
    frame: str
    contacts: int


@dataclass(frozen=True)
class SimStats:
    """Counters since the last reset."""

    steps: int = 0
    torque_commands: int = 0
    torques_clipped: int = 0  # number of joint-torque elements clipped to their limit
    twist_commands: int = 0
    twist_clipped: int = 0  # number of twist components clipped to the speed limits
    rejected_commands: int = 0  # commands that raised CommandError
    torque_timeouts: int = 0  # transitions into the safe torque policy
    twist_timeouts: int = 0  # transitions into zero base velocity
    max_steering_rate: float = 0.0  # max |measured steering rate| [rad/s]
    max_steering_rate_desired: float = (
        0.0  # max |ICR steering rate| before limiting [rad/s]
    )
    mujoco_warnings: int = 0  # sum of data.warning counters


@dataclass(frozen=True)
class SimState:
    """Snapshot of the simulated robot. Arrays are read-only copies.

    Attributes:
        time: simulation time [s].
        joint_names: names of ``position``/``velocity``/``effort`` entries (all non-base joints, wheels and legs included).
        position, velocity: [rad] or [m], [rad/s] or [m/s].
        effort: actuator force applied during the last step [N m] or [N] (``qfrc_actuator``; the passive
            torso_4 reads 0: its load is carried by the tendon coupling).
        base_pose: (x [m], y [m], yaw [rad]) in the world (odometry, exact).
        base_twist: (vx [m/s], vy [m/s], wz [rad/s]) in the base frame.
        base_twist_reference: the acceleration-limited twist the velocity loop is tracking.
        steering_angle, steering_rate, steering_rate_desired, steering_target: per wheel (fl, rl, rr, fr).
        wheel_speed: drive-joint spin [rad/s]; leg_length: lambda_i [m].
        torque_timed_out, twist_timed_out: whether the safe torque policy / zero base velocity is active.
    """

    time: float
    joint_names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray
    base_pose: np.ndarray
    base_twist: np.ndarray
    base_twist_reference: np.ndarray
    steering_angle: np.ndarray
    steering_rate: np.ndarray
    steering_rate_desired: np.ndarray
    steering_target: np.ndarray
    wheel_speed: np.ndarray
    leg_length: np.ndarray
    torque_timed_out: bool
    twist_timed_out: bool
    tool_pose: dict[str, Pose] = field(default_factory=dict)
    tool_wrench: dict[str, Wrench] = field(default_factory=dict)


class Simulator:
    """MuJoCo simulation of the robot in a scene, stepped at ``config.timestep`` (1 kHz).

    Example::

        sim = Simulator(SimConfig(scene="scene"))
        sim.set_base_twist((0.2, 0.0, 0.1))
        sim.set_joint_torques(sim.safe_torques())
        sim.step(10)
        state = sim.state()
    """

    def __init__(self, config: SimConfig | None = None) -> None:
        self.config = config if config is not None else SimConfig()
        path = scene_xml(self.config.scene)
        self.model = mujoco.MjModel.from_xml_path(str(path))
        self.model.opt.timestep = self.config.timestep
        self.data = mujoco.MjData(self.model)
        self._index_model()
        self._set_base_gains()
        self.geometry = BaseGeometry()
        self.steering = SteeringController(
            self.geometry,
            rate_limit=self.config.steering_rate_limit,
            gain=self.config.steering_gain,
            margin=self.config.steering_margin,
            min_speed=self.config.steering_min_speed,
        )
        self.tools = _tools.find_tools(self.model)
        self.reset()

    # ------------------------------------------------------------------ model indexing
    def _id(self, kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(self.model, kind, name)
        if i < 0:
            raise ModelError(
                f"model {self.config.scene!r} has no {kind.name[6:].lower()} named {name!r}"
            )
        return i

    def _index_model(self) -> None:
        m = self.model
        J = mujoco.mjtObj.mjOBJ_JOINT
        A = mujoco.mjtObj.mjOBJ_ACTUATOR
        root = self._id(mujoco.mjtObj.mjOBJ_BODY, "base_x_link")
        robot_joints = []
        for j in range(m.njnt):
            b = m.jnt_bodyid[j]
            while b not in (0, root):
                b = m.body_parentid[b]
            if b == root and int(m.jnt_type[j]) in (
                int(mujoco.mjtJoint.mjJNT_HINGE),
                int(mujoco.mjtJoint.mjJNT_SLIDE),
            ):
                robot_joints.append(j)
        names = tuple(m.joint(j).name for j in robot_joints)
        self.joint_names: tuple[str, ...] = tuple(
            n for n in names if n not in BASE_JOINT_NAMES
        )
        jid = {n: self._id(J, n) for n in names}
        self._qadr = {n: int(m.jnt_qposadr[jid[n]]) for n in names}
        self._dadr = {n: int(m.jnt_dofadr[jid[n]]) for n in names}
        self._q_idx = np.array([self._qadr[n] for n in self.joint_names])
        self._v_idx = np.array([self._dadr[n] for n in self.joint_names])
        self._base_q = np.array([self._qadr[n] for n in BASE_JOINT_NAMES])
        self._base_v = np.array([self._dadr[n] for n in BASE_JOINT_NAMES])
        self._leg_q = np.array([self._qadr[n] for n in LEG_JOINT_NAMES])
        self._leg_v = np.array([self._dadr[n] for n in LEG_JOINT_NAMES])
        self._steer_q = np.array([self._qadr[n] for n in STEER_JOINT_NAMES])
        self._steer_v = np.array([self._dadr[n] for n in STEER_JOINT_NAMES])
        self._steer_v_list = self._steer_v.tolist()  # python ints: scalar indexing in the step
        self._base_v_list = self._base_v.tolist()
        self._drive_v = np.array([self._dadr[n] for n in DRIVE_JOINT_NAMES])
        self._torso_v = tuple(self._dadr[n] for n in TORSO_JOINT_NAMES[1:])
        self._torque_v = np.array([self._dadr[n] for n in TORQUE_JOINT_NAMES])
        self._torque_act = np.array([self._id(A, n) for n in TORQUE_JOINT_NAMES])
        self._torque_slot = {n: i for i, n in enumerate(TORQUE_JOINT_NAMES)}
        self._base_act = np.array([self._id(A, f"{n}_vel") for n in BASE_JOINT_NAMES])
        self._base_act_list = self._base_act.tolist()
        self._leg_act = np.array([self._id(A, f"{n}_pos") for n in LEG_JOINT_NAMES])
        self._steer_act = np.array([self._id(A, f"{n}_vel") for n in STEER_JOINT_NAMES])
        self._drive_act = np.array([self._id(A, f"{n}_vel") for n in DRIVE_JOINT_NAMES])
        self._head_act = np.array([self._id(A, f"{n}_pos") for n in HEAD_JOINT_NAMES])
        lim = m.actuator_ctrlrange[self._torque_act]
        self.torque_limits: np.ndarray = _readonly(lim[:, 1])
        """Torque limit [N m] of each joint in :data:`TORQUE_JOINT_NAMES` (symmetric)."""
        self.leg_range: np.ndarray = _readonly(
            m.jnt_range[[jid[n] for n in LEG_JOINT_NAMES]]
        )
        self.head_range: np.ndarray = _readonly(m.actuator_ctrlrange[self._head_act])
        self._hand_site = {
            s: self._id(mujoco.mjtObj.mjOBJ_SITE, f"{s}_tcp") for s in HAND_SIDES
        }
        self._grasp_site = {
            s: self._id(mujoco.mjtObj.mjOBJ_SITE, f"{s}_grasp") for s in HAND_SIDES
        }
        self._hand_body = {
            s: self._id(mujoco.mjtObj.mjOBJ_BODY, f"{s}_hand") for s in HAND_SIDES
        }
        self._home_key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")

    def _set_base_gains(self) -> None:
        """Velocity actuator: force = kv * (ctrl - qvel): gainprm[0] = kv, biasprm[2] = -kv."""
        for act, kv in zip(
            self._base_act,
            (self.config.base_kv_linear,) * 2 + (self.config.base_kv_angular,),
        ):
            self.model.actuator_gainprm[act, 0] = kv
            self.model.actuator_biasprm[act, 2] = -kv

    # ------------------------------------------------------------------ lifecycle
    def reset(self, keyframe: str = "home") -> None:
        """Reset to a keyframe (``home``), detach all tools, zero commands; the safe policy is active until
        the first torque command, the base is commanded to rest until the first twist."""
        m, d = self.model, self.data
        if keyframe == "home" and self._home_key >= 0:
            mujoco.mj_resetDataKeyframe(m, d, self._home_key)
        else:
            key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, keyframe)
            if key < 0:
                names = [m.key(i).name for i in range(m.nkey)]
                raise UnknownNameError(
                    f"unknown keyframe {keyframe!r}; valid keyframes: {names}"
                )
            mujoco.mj_resetDataKeyframe(m, d, key)
        d.eq_active[:] = m.eq_active0
        self.attached: dict[str, str | None] = {s: None for s in HAND_SIDES}
        self._update_body_owner()
        self._tau_cmd = np.zeros(len(TORQUE_JOINT_NAMES))
        self._twist_cmd = np.zeros(3)
        self._twist_ref = [0.0, 0.0, 0.0]
        self._base_integral = [0.0, 0.0, 0.0]
        self._leg_cmd = d.qpos[self._leg_q].copy()
        self._leg_ref = self._leg_cmd.copy()
        self._legs_settled = True  # _leg_ref == _leg_cmd: the step skips the legs' rate limiter
        self._head_cmd = d.ctrl[self._head_act].copy()
        self._last_torque_time = -math.inf
        self._last_twist_time = -math.inf
        self._torque_timed_out = True
        self._twist_timed_out = True
        self._counts = dict(SimStats().__dict__)
        self.steering.reset(d.qpos[self._steer_q])
        self._steer_cmd: SteeringCommand | None = None
        self._ext_wrench_bodies: set[int] = set()
        mujoco.mj_forward(m, d)
        self._wrench_raw = dict.fromkeys(HAND_SIDES, _NO_WRENCH)

    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    @property
    def stats(self) -> SimStats:
        """Counters since the last reset."""
        counts = dict(self._counts)
        counts["mujoco_warnings"] = int(sum(w.number for w in self.data.warning))
        return SimStats(**counts)

    # ------------------------------------------------------------------ commands
    def _reject(self, message: str, exc: type[CommandError] = CommandError) -> None:
        self._counts["rejected_commands"] += 1
        raise exc(message)

    def _vector(
        self,
        values: Sequence[float] | np.ndarray,
        size: int,
        what: str,
        names: Sequence[str],
    ) -> np.ndarray:
        try:
            arr = np.array(values, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            self._reject(f"{what}: values must be numbers, got {values!r}")
        if arr.size != size:
            self._reject(
                f"{what}: expected {size} values ({', '.join(names)}), got {arr.size}"
            )
        bad = ~np.isfinite(arr)
        if bad.any():
            self._reject(
                f"{what}: non-finite value for {[names[i] for i in np.flatnonzero(bad)]}"
            )
        return arr

    def set_joint_torques(
        self,
        torques: Mapping[str, float] | Sequence[float] | np.ndarray,
        names: Sequence[str] | None = None,
    ) -> int:
        """Command upper-body joint torques [N m], held until the next command.

        Args:
            torques: a mapping joint name -> torque, or values in the order of ``names``, or (names None) the
                17 values in :data:`TORQUE_JOINT_NAMES` order. With names, joints not named keep their previous
                command.
            names: joint names for the values in ``torques``.

        Returns:
            the number of values clipped to the torque limits (also counted in :attr:`stats`).

        Raises:
            UnknownNameError: a name is not a torque-controlled joint (the message lists them).
            CommandError: wrong length, duplicate names or a non-finite value. Nothing is applied then.
        """
        if isinstance(torques, Mapping):
            names, torques = list(torques.keys()), list(torques.values())
        if names is None:
            names = TORQUE_JOINT_NAMES
            slots = np.arange(len(names))
        else:
            names = list(names)
            unknown = [n for n in names if n not in self._torque_slot]
            if unknown:
                self._reject(
                    f"unknown torque joint(s) {unknown}; valid joints: {list(TORQUE_JOINT_NAMES)}",
                    UnknownNameError,
                )
            if len(set(names)) != len(names):
                self._reject(f"duplicate joint names in torque command: {names}")
            slots = np.array([self._torque_slot[n] for n in names], dtype=int)
        tau = self._vector(torques, len(names), "joint torques", names)
        lim = self.torque_limits[slots]
        clipped = np.clip(tau, -lim, lim)
        n_clipped = int(np.count_nonzero(clipped != tau))
        self._tau_cmd[slots] = clipped
        self._counts["torque_commands"] += 1
        self._counts["torques_clipped"] += n_clipped
        self._last_torque_time = self.time
        self._torque_timed_out = False
        return n_clipped

    def set_base_twist(self, twist: Sequence[float] | np.ndarray) -> int:
        """Command the base twist (vx [m/s], vy [m/s], wz [rad/s]) in the base frame, held until the next command.

        Speeds beyond ``max_linear_speed`` (norm of vx, vy) / ``max_angular_speed`` are clipped; returns the
        number of clipped components. Raises CommandError on wrong length or non-finite values.
        """
        v = self._vector(twist, 3, "base twist", ("vx", "vy", "wz"))
        n = 0
        speed = math.hypot(v[0], v[1])
        if speed > self.config.max_linear_speed:
            v[:2] *= self.config.max_linear_speed / speed
            n += 1
        if abs(v[2]) > self.config.max_angular_speed:
            v[2] = math.copysign(self.config.max_angular_speed, v[2])
            n += 1
        self._twist_cmd = v
        self._counts["twist_commands"] += 1
        self._counts["twist_clipped"] += n
        self._last_twist_time = self.time
        self._twist_timed_out = False
        return n

    def set_leg_lengths(
        self, lengths: Mapping[str, float] | Sequence[float] | np.ndarray
    ) -> int:
        """Command leg lengths lambda_i [m] (mapping wheel name fl/rl/rr/fr -> length, or 4 values in that order).

        Values outside the leg range are clipped (returned count). The legs move at most ``leg_speed_limit``.
        """
        cmd = self._leg_cmd.copy()
        if isinstance(lengths, Mapping):
            unknown = [k for k in lengths if k not in WHEEL_NAMES]
            if unknown:
                self._reject(
                    f"unknown leg(s) {unknown}; valid legs: {list(WHEEL_NAMES)}",
                    UnknownNameError,
                )
            keys = list(lengths)
            vals = self._vector(list(lengths.values()), len(keys), "leg lengths", keys)
            for k, val in zip(keys, vals):
                cmd[WHEEL_NAMES.index(k)] = val
        else:
            cmd = self._vector(lengths, 4, "leg lengths", WHEEL_NAMES)
        lo, hi = self.leg_range[:, 0], self.leg_range[:, 1]
        out = np.clip(cmd, lo, hi)
        self._leg_cmd = out
        self._legs_settled = False
        return int(np.count_nonzero(out != cmd))

    def set_head(self, pan: float, tilt: float) -> int:
        """Command the head pan and tilt angles [rad] (position controlled); clipped to range, returns the count."""
        cmd = self._vector([pan, tilt], 2, "head", HEAD_JOINT_NAMES)
        out = np.clip(cmd, self.head_range[:, 0], self.head_range[:, 1])
        self._head_cmd = out
        return int(np.count_nonzero(out != cmd))

    def apply_external_wrench(
        self, body: str, force: Sequence[float], torque: Sequence[float] = (0, 0, 0)
    ) -> None:
        """Apply a constant external force [N] and torque [N m] (world frame, at the body's COM) until cleared."""
        b = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if b < 0:
            self._reject(f"unknown body {body!r}", UnknownNameError)
        w = self._vector(
            list(force) + list(torque),
            6,
            "external wrench",
            ("fx", "fy", "fz", "tx", "ty", "tz"),
        )
        self.data.xfrc_applied[b] = w
        self._ext_wrench_bodies.add(b)

    def clear_external_wrenches(self) -> None:
        """Remove every wrench set by :meth:`apply_external_wrench`."""
        self.data.xfrc_applied[:] = 0.0
        self._ext_wrench_bodies.clear()

    def set_configuration(self, positions: Mapping[str, float]) -> None:
        """Teleport joints to positions [rad] or [m] (zero velocity for them), e.g. to set up an initial pose.

        Not a control input: it bypasses the dynamics. Torso values must keep q_t2 + q_t3 + q_t4 = 0 (3.41).
        Raises UnknownNameError / CommandError (non-finite, coupling violated); nothing is changed then.
        """
        names = list(positions)
        unknown = [n for n in names if n not in self._qadr or n in BASE_JOINT_NAMES]
        if unknown:
            self._reject(
                f"unknown joint(s) {unknown}; valid joints: {list(self.joint_names)}",
                UnknownNameError,
            )
        vals = self._vector(
            list(positions.values()), len(names), "configuration", names
        )
        q = self.data.qpos.copy()
        for n, v in zip(names, vals):
            q[self._qadr[n]] = v
        coupling = sum(q[self._qadr[n]] for n in TORSO_JOINT_NAMES[1:])
        if abs(coupling) > 1e-9:
            self._reject(
                f"torso coupling q_t2 + q_t3 + q_t4 = {coupling:.3g} != 0 (3.41)"
            )
        self.data.qpos[:] = q
        for n in names:
            self.data.qvel[self._dadr[n]] = 0.0
        if any(n in LEG_JOINT_NAMES for n in names):
            self._leg_ref = self.data.qpos[self._leg_q].copy()
            self._leg_cmd = self._leg_ref.copy()
            self._legs_settled = True
        if any(n in STEER_JOINT_NAMES for n in names):
            self.steering.reset(self.data.qpos[self._steer_q])
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ tools
    def attach_tool(self, tool: str, side: str, max_distance: float = 0.02) -> None:
        """Rigidly attach ``tool`` (sponge, wiper, broom) to hand ``side`` at its grasp frame.

        A tool the other hand holds is not moved: the second hand is welded to it where both are (a
        two-handed grip, e.g. the broom of Table 7.1), if the hand's geometry is within ``max_distance``
        [m] of the tool's. The two welds then close a kinematic loop through the arms.

        Raises UnknownNameError for an unknown tool or hand, CommandError if the hand already holds a tool or
        the second hand is not at the held tool.
        """
        if tool not in self.tools:
            self._reject(
                f"unknown tool {tool!r}; tools in this scene: {sorted(self.tools)}",
                UnknownNameError,
            )
        if side not in HAND_SIDES:
            self._reject(
                f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}",
                UnknownNameError,
            )
        if self.attached[side] is not None:
            self._reject(
                f"{side} hand already holds {self.attached[side]!r}; detach it first"
            )
        if tool in self.attached.values():
            limit = self._vector([max_distance], 1, "attach_tool", ("max_distance",))[0]
            mujoco.mj_kinematics(self.model, self.data)
            gap = _tools.hand_distance(self.model, self.data, self.tools[tool], self._hand_body[side], limit + 1.0)
            if gap > limit:
                self._reject(
                    f"{tool!r} is held by the other hand and the {side} hand is {gap:.3f} m from it "
                    f"(a second hand is welded where it is, within {limit:.3f} m)"
                )
            _tools.grasp(self.model, self.data, self.tools[tool], side)
        else:
            _tools.attach(self.model, self.data, self.tools[tool], side)
        self.attached[side] = tool
        self._update_body_owner()
        mujoco.mj_forward(self.model, self.data)

    def grasp(self, side: str, max_distance: float = 0.05) -> str:
        """Grasp the object (tool or mug) whose ``{name}_grasp`` site is nearest to the hand's ``{side}_grasp``.

        The object is welded where it is (no teleport, no velocity change) if it is within ``max_distance`` [m]
        and not held by the other hand; release it with :meth:`detach_tool`. Returns the object's name.
        Raises UnknownNameError for an unknown hand, CommandError if the hand is not empty or nothing is in reach.
        """
        if side not in HAND_SIDES:
            self._reject(
                f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}",
                UnknownNameError,
            )
        limit = self._vector([max_distance], 1, "grasp", ("max_distance",))[0]
        if limit < 0.0:
            self._reject(f"grasp: max_distance must be >= 0, got {limit}")
        if self.attached[side] is not None:
            self._reject(
                f"{side} hand already holds {self.attached[side]!r}; release it first"
            )
        if not self.tools:
            self._reject(f"nothing to grasp: scene {self.config.scene!r} has no graspable objects")
        hand = self.data.site_xpos[self._grasp_site[side]]
        dist = {
            name: float(np.linalg.norm(self.data.site_xpos[t.grasp_site] - hand))
            for name, t in self.tools.items()
        }
        name = min(dist, key=dist.__getitem__)
        if dist[name] > limit:
            self._reject(
                f"nothing to grasp within {limit:.3f} m of the {side} hand: "
                f"nearest is {name!r} at {dist[name]:.3f} m"
            )
        holder = next((s for s in HAND_SIDES if self.attached[s] == name), None)
        if holder is not None:
            self._reject(
                f"{name!r} ({dist[name]:.3f} m from the {side} hand) is held by the {holder} hand"
            )
        _tools.grasp(self.model, self.data, self.tools[name], side)
        self.attached[side] = name
        self._update_body_owner()
        mujoco.mj_forward(self.model, self.data)
        return name

    def detach_tool(self, side: str) -> str | None:
        """Release whatever hand ``side`` holds; returns the tool name (None if the hand was empty)."""
        if side not in HAND_SIDES:
            self._reject(
                f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}",
                UnknownNameError,
            )
        tool = self.attached[side]
        if tool is not None:
            _tools.detach(self.data, self.tools[tool], side)
            self.attached[side] = None
            self._update_body_owner()
        return tool

    def transform_grasp_tcp(self, tool: str) -> np.ndarray:
        """Constant transform (4, 4) of ``{tool}_tcp`` in the hand's ``{side}_grasp`` frame while held after
        :meth:`attach_tool` (:meth:`grasp` keeps the relative pose it finds instead)."""
        if tool not in self.tools:
            raise UnknownNameError(
                f"unknown tool {tool!r}; tools in this scene: {sorted(self.tools)}"
            )
        return _tools.transform_grasp_tcp(self.model, self.tools[tool])

    # ------------------------------------------------------------------ safe policy
    def safe_torques(self) -> np.ndarray:
        """Safe motor torques [N m] (17,) for the current state, policy ``config.safe_policy`` (see :mod:`.safety`)."""
        return safe_torques(
            self.config.safe_policy,
            self.data.qfrc_bias,
            self.data.qvel,
            self.config.safe_damping,
            self._torque_v,
            self._torso_v,
            (1, 2),
        )

    # ------------------------------------------------------------------ stepping
    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of ``config.timestep`` each, with the held commands."""
        for _ in range(int(n)):
            self._step_once()

    def _step_once(self) -> None:
        m, d, cfg = self.model, self.data, self.config
        dt = cfg.timestep  # = m.opt.timestep (set from it at construction)
        t = d.time
        # command timeouts (sim time)
        if (
            not self._torque_timed_out
            and t - self._last_torque_time > cfg.command_timeout
        ):
            self._torque_timed_out = True
            self._counts["torque_timeouts"] += 1
        if (
            not self._twist_timed_out
            and t - self._last_twist_time > cfg.command_timeout
        ):
            self._twist_timed_out = True
            self._twist_cmd = np.zeros(3)
            self._counts["twist_timeouts"] += 1
        # upper body
        tau = self.safe_torques() if self._torque_timed_out else self._tau_cmd
        d.ctrl[self._torque_act] = tau
        d.ctrl[self._head_act] = self._head_cmd
        # base: acceleration-limited twist reference, then the PI velocity loop in world coordinates
        tc = (0.0, 0.0, 0.0) if self._twist_timed_out else self._twist_cmd
        ref = self._twist_ref
        a_lin, a_ang = cfg.max_linear_accel * dt, cfg.max_angular_accel * dt
        for i, amax in ((0, a_lin), (1, a_lin), (2, a_ang)):
            ref[i] += min(max(float(tc[i]) - ref[i], -amax), amax)
        yaw = d.qpos[self._base_q[2]]
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy, wz = ref
        v_ref_world = (c * vx - s * vy, s * vx + c * vy, wz)
        # the actuator is kv * (ctrl - v); the integral removes the steady error F / kv
        lim, ki = cfg.base_integral_limit, cfg.base_ki * dt
        integ = self._base_integral
        qvel, ctrl = d.qvel, d.ctrl
        for i, (v_i, a_i) in enumerate(zip(self._base_v_list, self._base_act_list)):
            e = v_ref_world[i] - qvel[v_i]
            integ[i] = min(max(integ[i] + ki * e, -lim), lim)
            ctrl[a_i] = v_ref_world[i] + integ[i]
        # legs: the reference follows the command at most leg_speed_limit
        if not self._legs_settled:
            step = np.clip(
                self._leg_cmd - self._leg_ref,
                -cfg.leg_speed_limit * dt,
                cfg.leg_speed_limit * dt,
            )
            self._leg_ref = self._leg_ref + step
            self._legs_settled = not step.any()
        ctrl[self._leg_act] = self._leg_ref
        # wheels: ICR steering (Fig. 3.7) under the rate limit, spin from the ground velocity
        cmd = self.steering.update(
            self._twist_ref,
            d.qpos[self._leg_q],
            qvel[self._leg_v],
            d.qpos[self._steer_q],
            dt,
        )
        self._steer_cmd = cmd
        ctrl[self._steer_act] = cmd.rate_command
        ctrl[self._drive_act] = cmd.wheel_speed
        mujoco.mj_step2(m, d)
        self._collect_contact_wrenches()
        mujoco.mj_step1(m, d)
        counts = self._counts
        counts["steps"] += 1
        # scalar peaks (np.max(np.abs(.)) costs ~10x more on 4 values); qvel views d.qvel's buffer, now stepped
        rate = max(abs(float(qvel[i])) for i in self._steer_v_list)
        counts["max_steering_rate"] = max(counts["max_steering_rate"], rate)
        counts["max_steering_rate_desired"] = max(
            counts["max_steering_rate_desired"], max(map(abs, cmd.rate_desired.tolist()))
        )

    def _collect_contact_wrenches(self) -> None:
        """Sum the contact forces on each hand and its held tool (world frame, moments about the world origin)."""
        m, d = self.model, self.data
        raw = self._wrench_raw
        for side in HAND_SIDES:
            raw[side] = _NO_WRENCH
        ncon = d.ncon
        if ncon == 0:
            return
        g = d.contact.geom[:ncon]  # (ncon, 2) geom ids
        hits = np.flatnonzero(self._geoms_owned[g[:, 0], g[:, 1]])
        if hits.size == 0:
            return
        sides = self._geom_owner[g]  # (ncon, 2): 0 (left), 1 (right), 2 (both), -1 (other)
        f6 = np.zeros(6)
        acc = {s: [np.zeros(3), np.zeros(3), 0] for s in HAND_SIDES}
        for i in hits:
            mujoco.mj_contactForce(m, d, int(i), f6)
            f_world = (
                d.contact.frame[i].reshape(3, 3).T @ f6[:3]
            )  # force of geom1 on geom2, world frame
            p = d.contact.pos[i]
            for k in (0, 1):
                side_idx = sides[i, k]
                if side_idx < 0:
                    continue
                f_on = -f_world if k == 0 else f_world
                m_on = _cross(p, f_on)
                for a in (acc.values() if side_idx == _BOTH_HANDS else (acc[HAND_SIDES[side_idx]],)):
                    a[0] += f_on  # a tool in both hands: each hand reports the wrench on it
                    a[1] += m_on
                    a[2] += 1
        for side, (force, torque, n) in acc.items():
            raw[side] = (force, torque, n)

    def _update_body_owner(self) -> None:
        """Owner of each geom's body: 0 (left hand or its tool), 1 (right), 2 (a tool both hands hold), -1 (other)."""
        owner = np.full(self.model.nbody, -1, dtype=int)
        for k, side in enumerate(HAND_SIDES):
            owner[self._hand_body[side]] = k
            tool = self.attached[side]
            if tool is not None:
                b = self.tools[tool].body
                owner[b] = _BOTH_HANDS if owner[b] >= 0 else k
        g = owner[self.model.geom_bodyid]
        self._geom_owner = g
        # (ngeom, ngeom): a contact between these geoms acts on a hand or its tool from something else
        self._geoms_owned = (g[:, None] != g[None, :]) & ((g[:, None] >= 0) | (g[None, :] >= 0))

    # ------------------------------------------------------------------ state
    def site_pose(self, name: str) -> Pose:
        """World pose of a site (e.g. ``left_tcp``, ``left_grasp``, ``wiper_tcp``)."""
        i = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, name)
        if i < 0:
            names = [self.model.site(k).name for k in range(self.model.nsite)]
            raise UnknownNameError(f"unknown site {name!r}; valid sites: {names}")
        return self._site_pose(i)

    def _site_pose(self, i: int) -> Pose:
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, self.data.site_xmat[i])
        return Pose(_readonly(self.data.site_xpos[i]), _readonly(quat))

    def tool_frame(self, side: str) -> str:
        """Name of the tool-frame site of hand ``side``: ``{tool}_tcp`` when holding a tool, else ``{side}_tcp``."""
        if side not in HAND_SIDES:
            raise UnknownNameError(
                f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}"
            )
        tool = self.attached[side]
        return f"{tool}_tcp" if tool is not None else f"{side}_tcp"

    def _tool_site(self, side: str) -> int:
        tool = self.attached[side]
        return self.tools[tool].tcp_site if tool is not None else self._hand_site[side]

    def tool_pose(self, side: str) -> Pose:
        """World pose of the tool frame of hand ``side`` (see :meth:`tool_frame`)."""
        return (
            self._site_pose(self._tool_site(side))
            if side in HAND_SIDES
            else self.site_pose(self.tool_frame(side))
        )

    def tool_wrench(self, side: str) -> Wrench:
        """Contact wrench of the environment on hand ``side`` + its tool during the last step, in the tool frame."""
        frame = self.tool_frame(side)
        i = self._tool_site(side)
        force, torque_o, n = self._wrench_raw[side]
        R = self.data.site_xmat[i].reshape(3, 3)
        p = self.data.site_xpos[i]
        torque_p = torque_o - _cross(
            p, force
        )  # shift the moment from the world origin to the tool origin
        return Wrench(_readonly(R.T @ force), _readonly(R.T @ torque_p), frame, n)

    def state(self, include_tools: bool = True) -> SimState:
        """Snapshot of the robot state (read-only copies)."""
        d = self.data
        yaw = d.qpos[self._base_q[2]]
        c, s = math.cos(yaw), math.sin(yaw)
        vw = d.qvel[self._base_v]
        twist = np.array([c * vw[0] + s * vw[1], -s * vw[0] + c * vw[1], vw[2]])
        cmd = self._steer_cmd
        zeros = np.zeros(4)
        tools_pose = (
            {side: self.tool_pose(side) for side in HAND_SIDES} if include_tools else {}
        )
        tools_wrench = (
            {side: self.tool_wrench(side) for side in HAND_SIDES}
            if include_tools
            else {}
        )
        return SimState(
            time=float(d.time),
            joint_names=self.joint_names,
            position=_readonly(d.qpos[self._q_idx]),
            velocity=_readonly(d.qvel[self._v_idx]),
            effort=_readonly(d.qfrc_actuator[self._v_idx]),
            base_pose=_readonly(d.qpos[self._base_q]),
            base_twist=_readonly(twist),
            base_twist_reference=_readonly(self._twist_ref),
            steering_angle=_readonly(d.qpos[self._steer_q]),
            steering_rate=_readonly(d.qvel[self._steer_v]),
            steering_rate_desired=_readonly(
                cmd.rate_desired if cmd is not None else zeros
            ),
            steering_target=_readonly(
                cmd.target if cmd is not None else d.qpos[self._steer_q]
            ),
            wheel_speed=_readonly(d.qvel[self._drive_v]),
            leg_length=_readonly(d.qpos[self._leg_q]),
            torque_timed_out=self._torque_timed_out,
            twist_timed_out=self._twist_timed_out,
            tool_pose=tools_pose,
            tool_wrench=tools_wrench,
        )

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised since the last reset, by warning name (empty when all is well)."""
        out = {}
        for i, w in enumerate(self.data.warning):
            if w.number:
                out[mujoco.mjtWarning(i).name] = int(w.number)
        return out
