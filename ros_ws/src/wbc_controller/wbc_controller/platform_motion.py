"""The base command of the whole-body controller shaped by the platform singularity avoidance
(Sec. 3.2, Fig. 3.10). ROS-free.

The admittance (Ch. 5) asks for a world-frame base velocity r_dot_ref. The platform follows a
commanded motion r_cmd instead, integrated from the acceleration of Fig. 3.10:

    r_ddot = r_ddot_ref + R(yaw) r_ddot_sap + (k_p e + k_d e_dot, only outside the field)   (3.32), (3.36)

with e = r_ref - r_cmd. While the ICR of the commanded twist stays outside the field of every
wheel, r_cmd = r_ref exactly (the command passes through unchanged); inside, the ICR is pushed
away from the nearest steering axis and that wheel's leg gives way (3.37)-(3.40); once out, the
loop closes back onto the reference. The leg lengths are lambda_0 + the admittance deflection.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .tasks.platform_singularity import PlatformCommand, PlatformSingularityAvoidance


@dataclass(frozen=True)
class PlatformMotion:
    """One cycle of :class:`PlatformShaper`.

    Attributes:
        twist_world: (vx, vy, wz) commanded base velocity in the world frame [m/s, rad/s].
        leg_lengths: (w,) leg length commands lambda [m], in the order of the robot YAML's wheels.
        command: the singularity avoidance of this cycle (ICR, distance to the nearest wheel, ...).
    """

    twist_world: tuple[float, float, float]
    leg_lengths: np.ndarray
    command: PlatformCommand


class PlatformShaper:
    """Shape the admittance's base velocity with the platform singularity avoidance (Fig. 3.10).

    Args:
        sap: the singularity avoidance (wheel positions, field, leg admittance, loop gains).
        leg_length: lambda_0, the nominal leg length [m] the wheel positions refer to.
    """

    def __init__(self, sap: PlatformSingularityAvoidance, leg_length: float) -> None:
        self.sap = sap
        self.leg_length = float(leg_length)
        self._started = False

    def reset(self, pose_world) -> None:
        """Start at the measured base pose (x, y, yaw), at rest, legs at lambda_0."""
        self.r_ref = np.array(pose_world, dtype=float)
        self.r_cmd = self.r_ref.copy()
        self.v_ref = np.zeros(3)
        self.v_cmd = np.zeros(3)
        self.sap.leg_deflection[:] = 0.0
        self.sap.leg_rate[:] = 0.0
        self._started = True

    def step(self, twist_ref_world, pose_world, dt: float) -> PlatformMotion:
        """Advance by ``dt`` [s] with the reference velocity ``twist_ref_world`` (vx, vy, wz)."""
        if not self._started:
            self.reset(pose_world)
        v_ref = np.array(twist_ref_world, dtype=float)
        a_ref = (v_ref - self.v_ref) / dt
        acc, cmd = self.sap.base_acceleration(self.r_cmd, self.v_cmd, self.r_ref, self.v_ref, a_ref)  # Fig. 3.10
        self.v_cmd = self.v_cmd + dt * acc
        self.r_cmd = self.r_cmd + dt * self.v_cmd
        self.v_ref = v_ref
        self.r_ref = self.r_ref + dt * v_ref
        self.sap.step_legs(cmd.leg_acc, dt)  # (3.37)
        vx, vy, wz = self.v_cmd.tolist()
        return PlatformMotion((vx, vy, wz), self.leg_length + self.sap.leg_deflection, cmd)

    @property
    def tracking_error(self) -> float:
        """|r_ref - r_cmd| in the plane [m]: how far the avoidance has taken the platform off the reference."""
        return math.hypot(*(self.r_ref[:2] - self.r_cmd[:2]))
