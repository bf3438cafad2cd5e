"""Time-parameterized tool-frame trajectories from the strokes of a task file (Sec. 7.3). ROS-free.

A task executes in four phases, each sent to the controller as one trajectory per Cartesian task:

- ``approach``: from the current pose through the via points of the chosen approach alternative to
  the pre-contact pose, ``standoff`` in front of the surface above the first stroke point; the
  orientation turns along the geodesic to the stroke orientation;
- ``contact``: along the surface normal, to rest at the surface, then to ``depth`` behind it (the
  deliberate reference offset of Sec. 7.3: with a force-limited stiffness the tool then presses with
  the limit force);
- ``execute``: the strokes, at depth, joined by straight connectors at depth;
- ``retreat``: back along the normal to the standoff.

Every straight segment follows a minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero
velocity and acceleration at both ends); a stroke is one profile over its arc length, so its mean
speed is ``speed`` and its peak speed 1.875 ``speed``. The samples are tool-frame poses in the
world, which is what the controller acts on (a held tool is the ``tcp`` of its Cartesian task);
velocities are differentiated from the sampled positions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from itertools import pairwise

import numpy as np

from .errors import PlanningError
from .geometry import exp3, inverse, log3, matrix_to_quat, rotation_angle, transform
from .task_spec import PHASES, Motion, TaskDefinition

MIN_SEGMENT_TIME = 0.3  # [s] shortest segment (very short moves would need huge accelerations)
SAMPLE_PERIOD = 0.05  # [s] spacing of the trajectory points (the controller interpolates, Hermite)
MAX_APPROACH_ROT_SPEED = 0.5  # [rad/s] mean angular speed of the approach


def min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk profile s(tau) and ds/dtau for tau in [0, 1]."""
    t = np.clip(tau, 0.0, 1.0)
    return 10 * t**3 - 15 * t**4 + 6 * t**5, 30 * t**2 - 60 * t**3 + 30 * t**4


@dataclass(frozen=True)
class ToolPath:
    """Tool-frame poses in the world at ``times`` (relative to the phase start) [s]."""

    times: np.ndarray  # (n,)
    positions: np.ndarray  # (n, 3) [m]
    rotations: np.ndarray  # (n, 3, 3)


@dataclass(frozen=True)
class FrameTrajectory:
    """What the controller receives for one Cartesian task: its controlled frame's poses."""

    task: str
    times: np.ndarray  # (n,) [s] relative to the phase start
    positions: np.ndarray  # (n, 3) [m] controlled frame in the world
    quaternions: np.ndarray  # (n, 4) x, y, z, w
    velocities: np.ndarray  # (n, 3) [m/s]
    tool_positions: np.ndarray  # (n, 3) [m] the tool frame (for coverage and plots)

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def final_pose(self) -> np.ndarray:
        from .geometry import quat_to_matrix

        return transform(quat_to_matrix(self.quaternions[-1]), self.positions[-1])


@dataclass(frozen=True)
class PhasePlan:
    name: str
    duration: float  # [s]
    trajectories: Mapping[str, FrameTrajectory]


# ---------------------------------------------------------------------------------------- tool paths
def _segments_to_path(waypoints: Sequence[np.ndarray], rotations: Sequence[np.ndarray], durations) -> ToolPath:
    """Concatenate min-jerk segments between consecutive waypoints (positions + rotations)."""
    times, pos, rot = [0.0], [waypoints[0]], [rotations[0]]
    t0 = 0.0
    for k, T in enumerate(durations):
        n = max(2, int(np.ceil(T / SAMPLE_PERIOD)))
        tau = np.linspace(0.0, 1.0, n + 1)[1:]
        s, _ = min_jerk(tau)
        w = log3(rotations[k].T @ rotations[k + 1])
        for tk, sk in zip(tau, s):
            times.append(t0 + tk * T)
            pos.append(waypoints[k] + sk * (waypoints[k + 1] - waypoints[k]))
            rot.append(rotations[k] @ exp3(sk * w))
        t0 += T
    return ToolPath(np.array(times), np.array(pos), np.array(rot))


def _polyline_path(points: np.ndarray, R: np.ndarray, speed: float) -> ToolPath:
    """One min-jerk profile over the arc length of a polyline (n, 3), constant orientation."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    L = float(arc[-1])
    T = max(MIN_SEGMENT_TIME, L / speed)
    n = max(2, int(np.ceil(T / SAMPLE_PERIOD)))
    t = np.linspace(0.0, T, n + 1)
    s, _ = min_jerk(t / T)
    pos = np.stack([np.interp(s * L, arc, points[:, i]) for i in range(3)], axis=1)
    return ToolPath(t, pos, np.repeat(R[None], len(t), axis=0))


def _concat(paths: Sequence[ToolPath]) -> ToolPath:
    times, pos, rot = [paths[0].times], [paths[0].positions], [paths[0].rotations]
    t_end = paths[0].times[-1]
    for p in paths[1:]:
        times.append(p.times[1:] + t_end)
        pos.append(p.positions[1:])
        rot.append(p.rotations[1:])
        t_end += p.times[-1]
    return ToolPath(np.concatenate(times), np.concatenate(pos), np.concatenate(rot))


def _move_time(a: np.ndarray, b: np.ndarray, Ra: np.ndarray, Rb: np.ndarray, speed: float) -> float:
    return max(MIN_SEGMENT_TIME, float(np.linalg.norm(b - a)) / speed,
               rotation_angle(Ra.T @ Rb) / MAX_APPROACH_ROT_SPEED)


class StrokePlanner:
    """Phase-by-phase tool paths of one :class:`Motion` over its surface."""

    def __init__(self, task: TaskDefinition, motion: Motion) -> None:
        self.motion = motion
        self.T_world_surface = task.surfaces[motion.surface].T_world_surface
        self.R_world_tool = self.T_world_surface[:3, :3] @ motion.R_surface_tool

    def surface_point(self, yz, x: float) -> np.ndarray:
        """World position of surface coordinates (x along the normal into the surface, y, z)."""
        return self.T_world_surface[:3, :3] @ np.array([x, yz[0], yz[1]]) + self.T_world_surface[:3, 3]

    def approach(self, T_world_tool_start: np.ndarray, alternative: int) -> ToolPath:
        m = self.motion
        vias = m.approach_alternatives[min(alternative, len(m.approach_alternatives) - 1)]
        first = m.strokes[0].points[0]
        goal = self.surface_point(first, -m.standoff)
        pts = [T_world_tool_start[:3, 3]] + [self.surface_point(v[1:], v[0]) for v in vias] + [goal]
        R0 = T_world_tool_start[:3, :3]
        Rs = [R0] + [self.R_world_tool] * (len(pts) - 1)  # turn during the first leg, then hold
        durations = [_move_time(pts[k], pts[k + 1], Rs[k], Rs[k + 1], m.approach_speed) for k in range(len(pts) - 1)]
        return _segments_to_path(pts, Rs, durations)

    def contact(self) -> ToolPath:
        m = self.motion
        first = m.strokes[0].points[0]
        # two profiles: the reference comes to rest at the surface (the tool touches it slowly), then
        # goes on to depth (the force builds up with the spring); one profile through the surface hit
        # the window at its peak speed (1.8 contact_speed): 19.5 N for a few ms on the 10 N limit
        depths = [-m.standoff]  # along the normal, into the surface [m]
        for d in (0.0, m.depth):
            if d > depths[-1]:
                depths.append(d)
        if len(depths) == 1:  # no standoff, no depth: one segment that stays at the surface
            depths.append(0.0)
        pts = [self.surface_point(first, d) for d in depths]
        durations = [max(MIN_SEGMENT_TIME, (d1 - d0) / m.contact_speed) for d0, d1 in pairwise(depths)]
        return _segments_to_path(pts, [self.R_world_tool] * len(pts), durations)

    def execute(self) -> ToolPath:
        m = self.motion
        paths, last = [], None
        for stroke in m.strokes:
            pts = np.array([self.surface_point(p, m.depth) for p in stroke.points])
            if last is not None and np.linalg.norm(pts[0] - last) > 1e-9:
                paths.append(_polyline_path(np.stack([last, pts[0]]), self.R_world_tool, m.speed))
            paths.append(_polyline_path(pts, self.R_world_tool, m.speed))
            last = pts[-1]
        return _concat(paths)

    def retreat(self) -> ToolPath:
        m = self.motion
        end = m.strokes[-1].points[-1]
        a, b = self.surface_point(end, m.depth), self.surface_point(end, -m.standoff)
        R = self.R_world_tool
        return _segments_to_path([a, b], [R, R], [max(MIN_SEGMENT_TIME, (m.standoff + m.depth) / m.contact_speed)])

    def stroke_length(self) -> float:
        """Total length of the strokes on the surface [m] (without connectors)."""
        return float(sum(np.linalg.norm(np.diff(s.points, axis=0), axis=1).sum() for s in self.motion.strokes))


# ---------------------------------------------------------------------------------------- frame conversion
def frame_trajectory(task: str, path: ToolPath, T_frame_tool: np.ndarray) -> FrameTrajectory:
    """Tool-frame path -> controlled-frame trajectory: T_world_frame = T_world_tool T_frame_tool^-1."""
    T_tool_frame = inverse(T_frame_tool)
    R_rel, p_rel = T_tool_frame[:3, :3], T_tool_frame[:3, 3]
    pos = path.positions + np.einsum("nij,j->ni", path.rotations, p_rel)
    quats = np.array([matrix_to_quat(R @ R_rel) for R in path.rotations])
    for k in range(1, len(quats)):  # keep the sign continuous (q and -q are the same rotation)
        if float(quats[k] @ quats[k - 1]) < 0.0:
            quats[k] = -quats[k]
    vel = np.gradient(pos, path.times, axis=0) if len(path.times) > 1 else np.zeros_like(pos)
    vel[0] = vel[-1] = 0.0  # min-jerk: at rest at both ends of a phase
    return FrameTrajectory(task, path.times.copy(), pos, quats, vel, path.positions.copy())


def follow(task: str, leader: FrameTrajectory, T_leader_follower: np.ndarray) -> FrameTrajectory:
    """A follower's trajectory: T_world_follower = T_world_leader T_leader_follower."""
    from .geometry import quat_to_matrix

    R_l = np.array([quat_to_matrix(q) for q in leader.quaternions])
    path = ToolPath(leader.times, leader.positions, R_l)
    traj = frame_trajectory(task, path, inverse(T_leader_follower))
    return replace(traj, tool_positions=traj.positions.copy())  # a follower holds no tool: its own frame


def _blend_from(traj: FrameTrajectory, T_world_start: np.ndarray) -> FrameTrajectory:
    """Start ``traj`` at ``T_world_start``: its points plus the start's offset from its first point, which
    fades out by its end (weight: min-jerk over the phase). A follower that starts on its path (a second
    hand on the leader's tool) follows it exactly."""
    from .geometry import quat_to_matrix

    w, _ = min_jerk(traj.times / traj.duration) if traj.duration > 0.0 else (np.ones(1), None)
    rots = [quat_to_matrix(q) for q in traj.quaternions]
    dp = T_world_start[:3, 3] - traj.positions[0]
    dR = log3(T_world_start[:3, :3] @ rots[0].T)  # world-frame rotation from the path's start to the pose
    pos = traj.positions + (1.0 - w)[:, None] * dp
    rots = np.array([exp3((1.0 - wk) * dR) @ R for wk, R in zip(w, rots)])
    return frame_trajectory(traj.task, ToolPath(traj.times, pos, rots), np.eye(4))


def hold(task: str, T_world_frame: np.ndarray) -> FrameTrajectory:
    """A one-point trajectory that holds a pose (used on abort and cancel)."""
    p = T_world_frame[:3, 3][None].copy()
    return FrameTrajectory(task, np.zeros(1), p, matrix_to_quat(T_world_frame[:3, :3])[None], np.zeros((1, 3)), p)


def plan_phase(task: TaskDefinition, phase: str, start_poses: Mapping[str, np.ndarray], alternative: int = 0
               ) -> PhasePlan:
    """Trajectories of every moving (and following) Cartesian task for ``phase``.

    Args:
        start_poses: tool-frame poses T_world_tool (4, 4) of the motion tasks at the phase
            start (only the approach uses them; the other phases start where the previous ended).
        alternative: index of the approach alternative (re-planned approach after a local minimum).
    """
    if phase not in PHASES:
        raise PlanningError(f"unknown phase {phase!r}; valid: {list(PHASES)}")
    trajs: dict[str, FrameTrajectory] = {}
    for name, motion in task.motions.items():
        planner = StrokePlanner(task, motion)
        if phase == "approach":
            if name not in start_poses:
                raise PlanningError(f"no start pose for Cartesian task {name!r}")
            path = planner.approach(start_poses[name], alternative)
        else:
            path = getattr(planner, phase)()
        trajs[name] = frame_trajectory(name, path, np.eye(4))
    for name, f in task.followers.items():
        trajs[name] = follow(name, trajs[f.leader], f.T_leader_follower)
        if phase == "approach" and name in start_poses:  # blend in from where the follower is
            trajs[name] = _blend_from(trajs[name], start_poses[name])
    duration = max((t.duration for t in trajs.values()), default=0.0)
    return PhasePlan(phase, duration, trajs)
