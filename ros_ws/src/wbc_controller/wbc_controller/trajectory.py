"""Time-parameterized tool-frame trajectories, interpolated inside the controller. ROS-free.

Between two points the position follows a cubic Hermite spline through the points' positions and
linear velocities, the orientation a geodesic (slerp) on SO(3); before the first point the
trajectory holds the first pose, after the last one the last pose. So a planner that sends
points at a few Hz, with jitter, produces a smooth reference at the control rate.

The acceleration that :meth:`CartesianTrajectory.sample` reports (for the tracking feed-forward of
the Cartesian impedance) is not the cubic's own second derivative, which jumps at every point (by
40 % of the peak for a minimum-jerk stroke sampled at 20 Hz): it is the central difference of the
points' velocities at each point (zero at the first and the last point, where the trajectory
comes from and goes to rest), linear in between -- continuous, and within 2 % of the peak for
that stroke.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


class TrajectoryError(ValueError):
    """A trajectory is invalid; the message says which point and why."""


@dataclass(frozen=True)
class TrajectoryPoint:
    time: float  # absolute time [s] (controller clock)
    position: np.ndarray  # (3,) [m]
    quaternion: np.ndarray  # (4,) x, y, z, w (ROS order), unit
    linear_velocity: np.ndarray  # (3,) [m/s]


class CartesianTrajectory:
    """Validated points in strictly increasing time; :meth:`pose` interpolates."""

    def __init__(self, points: Sequence[TrajectoryPoint]) -> None:
        if not points:
            raise TrajectoryError("a trajectory needs at least one point")
        for k, p in enumerate(points):
            arrays = (p.position, p.quaternion, p.linear_velocity)
            if not math.isfinite(p.time) or not all(np.all(np.isfinite(a)) for a in arrays):
                raise TrajectoryError(f"points[{k}]: non-finite time, position, orientation or velocity")
            if np.shape(p.position) != (3,) or np.shape(p.quaternion) != (4,) or np.shape(p.linear_velocity) != (3,):
                raise TrajectoryError(f"points[{k}]: position (3,), quaternion (4,), velocity (3,) expected")
            norm = float(np.linalg.norm(p.quaternion))
            if abs(norm - 1.0) > 1e-3:
                raise TrajectoryError(f"points[{k}]: quaternion norm {norm:.6f} is not 1")
            if k and not p.time > points[k - 1].time:
                raise TrajectoryError(f"points[{k}]: time {p.time} does not increase (previous {points[k - 1].time})")
        self.times = np.array([p.time for p in points])
        self.positions = np.array([p.position for p in points], dtype=float)
        self.velocities = np.array([p.linear_velocity for p in points], dtype=float)
        self.accelerations = np.zeros_like(self.velocities)  # at the points; see the module doc
        if len(points) > 2:
            self.accelerations[1:-1] = np.gradient(self.velocities, self.times, axis=0)[1:-1]
        self.rotations = [pin.Quaternion(p.quaternion[3], *p.quaternion[:3]).normalized().matrix() for p in points]

    def pose(self, t: float) -> pin.SE3:
        """Desired pose at time ``t`` [s]."""
        return self.sample(t)[0]

    def sample(self, t: float) -> tuple[pin.SE3, np.ndarray, np.ndarray]:
        """Desired pose at time ``t`` [s], its velocity and its acceleration: (6,) world-frame linear
        [m/s] and angular [rad/s] velocity and (6,) linear [m/s^2] and angular [rad/s^2] acceleration,
        the time derivatives of the spline and the slerp (zero outside the points), the linear
        acceleration the interpolated central differences of the points' velocities (module doc).
        The slerp turns at a constant rate between two points: its angular acceleration is zero."""
        times = self.times
        if t <= times[0]:
            return pin.SE3(self.rotations[0], self.positions[0]), np.zeros(6), np.zeros(6)
        if t >= times[-1]:
            return pin.SE3(self.rotations[-1], self.positions[-1]), np.zeros(6), np.zeros(6)
        k = int(np.searchsorted(times, t, side="right")) - 1
        h = times[k + 1] - times[k]
        s = (t - times[k]) / h
        p0, p1, v0, v1 = self.positions[k], self.positions[k + 1], self.velocities[k], self.velocities[k + 1]
        h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
        p = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1
        d00, d10, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, 3 * s**2 - 2 * s  # d/ds; d01 = -d00
        v = (d00 * (p0 - p1) + d10 * h * v0 + d11 * h * v1) / h
        a = (1.0 - s) * self.accelerations[k] + s * self.accelerations[k + 1]
        R0, R1 = self.rotations[k], self.rotations[k + 1]
        phi = pin.log3(R0.T @ R1)  # R(s) = R0 exp(s phi): body rate phi / h, world rate R(s) phi / h = R0 phi / h
        R = R0 @ pin.exp3(s * phi)
        return pin.SE3(R, p), np.concatenate([v, R0 @ phi / h]), np.concatenate([a, np.zeros(3)])
