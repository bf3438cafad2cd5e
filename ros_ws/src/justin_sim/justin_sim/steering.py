"""Steering kinematics of the four-wheeled, variable-footprint base (Sec. 3.2.1, Fig. 3.7).

Pure numpy, no MuJoCo: the simulator feeds it the base twist reference and the leg lengths and
gets steering-rate commands (rate limited) and wheel spin speeds back.

Frames: everything is in the platform body frame (x forward, y left, z up). Wheel ``i`` sits on
its leg at angle ``phi_i`` from the x axis; its steering axis is at radius
``radius_at_zero + lambda_i`` from the platform centre (the steering axis passes through the
wheel's contact point: no caster offset). A steering angle ``theta_i`` is the angle of the
wheel's rolling direction from the platform x axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

WHEEL_NAMES: tuple[str, ...] = ("fl", "rl", "rr", "fr")
"""Wheel (leg) names in model order: front-left, rear-left, rear-right, front-right."""


@dataclass(frozen=True)
class BaseGeometry:
    """Geometry of the wheeled base.

    Attributes:
        leg_angles: angle phi_i of each leg from the platform x axis [rad], order :data:`WHEEL_NAMES`.
        radius_at_zero: distance platform centre -> steering axis at leg length 0 [m].
        wheel_radius: wheel radius [m].
    """

    leg_angles: tuple[float, ...] = (
        np.pi / 4,
        3 * np.pi / 4,
        -3 * np.pi / 4,
        -np.pi / 4,
    )
    radius_at_zero: float = 0.38
    wheel_radius: float = 0.08

    def wheel_positions(self, leg_lengths: np.ndarray) -> np.ndarray:
        """Steering-axis positions in the platform frame [m], shape (4, 2), for leg lengths lambda_i [m]."""
        phi = np.asarray(self.leg_angles)
        rho = self.radius_at_zero + np.asarray(leg_lengths, dtype=float)
        return np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=1)

    def leg_directions(self) -> np.ndarray:
        """Unit vectors of leg extension in the platform frame, shape (4, 2)."""
        phi = np.asarray(self.leg_angles)
        return np.stack([np.cos(phi), np.sin(phi)], axis=1)


def wheel_velocities(twist: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Ground velocity of each steering axis [m/s], shape (4, 2), for a base twist (vx, vy, wz).

    Rigid-body motion: v_i = v + wz x p_i (the leg-rate term lambda_dot_i only adds a radial
    component, Sec. 3.2.1, and is added by the caller when legs move).
    """
    vx, vy, wz = float(twist[0]), float(twist[1]), float(twist[2])
    return np.stack([vx - wz * positions[:, 1], vy + wz * positions[:, 0]], axis=1)


def icr(twist: np.ndarray, eps: float = 1e-9) -> np.ndarray | None:
    """Instantaneous centre of rotation in the platform frame [m] (3.25)-(3.27), None for pure translation.

    p_icr = v / |wz| * (cos gamma, sin gamma), gamma = atan2(sgn(wz) vx, -sgn(wz) vy).
    """
    vx, vy, wz = float(twist[0]), float(twist[1]), float(twist[2])
    if abs(wz) < eps:
        return None
    v = np.hypot(vx, vy)  # (3.26)
    s = np.sign(wz)
    gamma = np.arctan2(s * vx, -s * vy)  # (3.27)
    return v / abs(wz) * np.array([np.cos(gamma), np.sin(gamma)])  # (3.25)


def wrap_angle(a: np.ndarray | float) -> np.ndarray:
    """Wrap an angle [rad] to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def wrap_half(a: np.ndarray | float) -> np.ndarray:
    """Wrap an axis angle [rad] to [-pi/2, pi/2): a wheel rolling backwards has the same axis."""
    return (np.asarray(a) + np.pi / 2) % np.pi - np.pi / 2


def steering_targets(
    velocities: np.ndarray,
    current: np.ndarray,
    previous_target: np.ndarray,
    min_speed: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Steering angles that align each wheel with its ground velocity (perpendicular to the ICR line, Fig. 3.7).

    Of the two solutions theta and theta + pi (rolling backwards), the one nearer the current
    steering angle is taken. Below ``min_speed`` [m/s] the direction is undefined and the previous
    target is held.

    Returns:
        (targets [rad] (4,), speeds [m/s] (4,)): the chosen angle and the signed rolling speed.
    """
    speed = np.hypot(velocities[:, 0], velocities[:, 1])
    direction = np.arctan2(velocities[:, 1], velocities[:, 0])
    target = current + wrap_half(direction - current)
    moving = speed >= min_speed
    target = np.where(moving, target, previous_target)
    signed = speed * np.sign(np.cos(target - direction))
    return target, np.where(moving, signed, 0.0)


@dataclass(frozen=True)
class SteeringCommand:
    """Output of :meth:`SteeringController.update` for one control step.

    Attributes:
        target: ICR-consistent steering angles [rad] (4,).
        rate_desired: rate of the ICR-consistent steering axis [rad/s] (4,), NOT limited: this is
            what explodes when the ICR passes a wheel (Sec. 3.2.1).
        rate_command: steering-rate command to the steering servos [rad/s] (4,), |.| <= servo limit.
        wheel_speed: drive-joint spin command [rad/s] (4,): ground velocity projected on the
            actual wheel heading, divided by the wheel radius.
        alignment_error: wrap_half(target - current) [rad] (4,).
    """

    target: np.ndarray
    rate_desired: np.ndarray
    rate_command: np.ndarray
    wheel_speed: np.ndarray
    alignment_error: np.ndarray


class SteeringController:
    """Steers each wheel toward the ICR-consistent angle under a steering-rate limit.

    rate_command_i = clip(gain * wrap_half(target_i - theta_i), -limit_servo, limit_servo), a
    first-order steering loop whose rate saturates; ``limit_servo = margin * rate_limit`` leaves
    room for the servo's tracking error so the measured steering rate stays within ``rate_limit``.
    """

    def __init__(
        self,
        geometry: BaseGeometry,
        rate_limit: float,
        gain: float,
        margin: float,
        min_speed: float,
    ) -> None:
        self.geometry = geometry
        self.rate_limit = float(rate_limit)
        self.gain = float(gain)
        self.servo_limit = float(margin) * float(rate_limit)
        self.min_speed = float(min_speed)
        self._target: np.ndarray | None = None
        self._moving = np.zeros(len(geometry.leg_angles), dtype=bool)

    def reset(self, steering_angles: np.ndarray) -> None:
        """Forget the previous target; the next update starts from ``steering_angles`` [rad]."""
        self._target = np.array(steering_angles, dtype=float)
        self._moving = np.zeros(len(self._target), dtype=bool)

    def update(
        self,
        twist: np.ndarray,
        leg_lengths: np.ndarray,
        leg_rates: np.ndarray,
        steering_angles: np.ndarray,
        dt: float,
    ) -> SteeringCommand:
        """One steering step for a base twist reference (vx [m/s], vy [m/s], wz [rad/s]) in the base frame."""
        # scalar loop over the 4 wheels: ~10x cheaper than numpy on length-4 arrays at 1 kHz
        theta = [float(a) for a in steering_angles]
        if self._target is None:
            self._target = np.array(theta)
        cphi, sphi = self._leg_dirs()
        r0, wr = self.geometry.radius_at_zero, self.geometry.wheel_radius
        vx, vy, wz = float(twist[0]), float(twist[1]), float(twist[2])
        prev, prev_moving = self._target, self._moving
        n = len(theta)
        target, rate_des, rate_cmd, spin, error, moving = (
            [0.0] * n,
            [0.0] * n,
            [0.0] * n,
            [0.0] * n,
            [0.0] * n,
            [False] * n,
        )
        lim, gain, half, pi = self.servo_limit, self.gain, 0.5 * math.pi, math.pi
        for i in range(n):
            rho = r0 + float(leg_lengths[i])
            lr = float(leg_rates[i])
            # v_i = v + wz x p_i + lambda_dot_i e_i (Sec. 3.2.1)
            ex = vx - wz * rho * sphi[i] + lr * cphi[i]
            ey = vy + wz * rho * cphi[i] + lr * sphi[i]
            th = theta[i]
            if math.hypot(ex, ey) >= self.min_speed:
                direction = math.atan2(ey, ex)
                tgt = th + (
                    (direction - th + half) % pi - half
                )  # nearer of direction, direction + pi
                moving[i] = True
            else:
                tgt = float(prev[i])
            target[i] = tgt
            if moving[i] and prev_moving[i]:
                rate_des[i] = ((tgt - float(prev[i]) + half) % pi - half) / dt
            err = (tgt - th + half) % pi - half
            error[i] = err
            rate_cmd[i] = min(max(gain * err, -lim), lim)
            spin[i] = (ex * math.cos(th) + ey * math.sin(th)) / wr
        self._target = np.array(target)
        self._moving = np.array(moving)
        return SteeringCommand(
            self._target,
            np.array(rate_des),
            np.array(rate_cmd),
            np.array(spin),
            np.array(error),
        )

    def _leg_dirs(self) -> tuple[list[float], list[float]]:
        if not hasattr(self, "_dirs"):
            phi = self.geometry.leg_angles
            self._dirs = ([math.cos(p) for p in phi], [math.sin(p) for p in phi])
        return self._dirs
