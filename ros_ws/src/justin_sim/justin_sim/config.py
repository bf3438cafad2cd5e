"""Simulator configuration: every parameter declared once, with units and bounds, validated at construction."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from .errors import ConfigError

SAFE_POLICIES: tuple[str, ...] = ("gravity_damping", "damping")
"""Safe joint-torque policies applied when commands stop (see :mod:`justin_sim.safety`)."""

# name -> (lower bound, upper bound) for the numeric fields; inclusive.
_BOUNDS: dict[str, tuple[float, float]] = {
    "timestep": (1e-4, 0.01),
    "steering_rate_limit": (0.1, 50.0),
    "steering_gain": (1.0, 500.0),
    "steering_margin": (0.5, 1.0),
    "steering_min_speed": (1e-6, 0.1),
    "max_linear_speed": (0.0, 5.0),
    "max_angular_speed": (0.0, 5.0),
    "max_linear_accel": (0.01, 50.0),
    "max_angular_accel": (0.01, 50.0),
    "base_kv_linear": (1e2, 1e7),
    "base_kv_angular": (1e1, 1e7),
    "base_ki": (0.0, 200.0),
    "base_integral_limit": (0.0, 1.0),
    "leg_speed_limit": (1e-3, 1.0),
    "command_timeout": (1e-3, 60.0),
    "safe_damping": (0.0, 200.0),
}


@dataclass(frozen=True)
class SimConfig:
    """Parameters of :class:`justin_sim.Simulator` (mirrors ``config/sim.yaml``).

    Attributes:
        scene: scene name (``scene``, ``robot``) or a path to an MJCF file.
        timestep: physics step [s] (1 kHz by default).
        steering_rate_limit: maximum steering rate of every wheel [rad/s].
        steering_gain: steering loop gain [1/s] (rate = gain * angle error, then limited).
        steering_margin: fraction of the limit given to the steering servo, the rest absorbs its tracking error [-].
        steering_min_speed: below this wheel ground speed [m/s] the steering angle is held.
        max_linear_speed: commanded base speeds beyond this are clipped (and counted) [m/s].
        max_angular_speed: commanded base yaw rates beyond this are clipped (and counted) [rad/s].
        max_linear_accel: the base twist reference approaches the command at most this fast [m/s^2].
        max_angular_accel: same for the yaw rate [rad/s^2].
        base_kv_linear: gain of the base velocity loop in x, y [N s/m] (Sec. 5.1.1, r_dot ~ r_dot_des).
        base_kv_angular: gain of the base velocity loop in yaw [N m s/rad].
        leg_speed_limit: leg length references move at most this fast [m/s].
        command_timeout: with no valid command for this long [s, sim time] the safe policy takes over.
        safe_policy: ``gravity_damping`` or ``damping``.
        safe_damping: joint damping of the safe policy [N m s/rad].
    """

    scene: str = "scene"
    timestep: float = 0.001
    steering_rate_limit: float = 2.0
    steering_gain: float = 20.0
    steering_margin: float = 0.97
    steering_min_speed: float = 1e-3
    max_linear_speed: float = 1.0
    max_angular_speed: float = 1.0
    max_linear_accel: float = 1.0
    max_angular_accel: float = 2.0
    base_kv_linear: float = 2.0e5
    base_kv_angular: float = 5.0e4
    base_ki: float = 20.0
    base_integral_limit: float = 0.1
    leg_speed_limit: float = 0.05
    command_timeout: float = 0.1
    safe_policy: str = "gravity_damping"
    safe_damping: float = 20.0

    def __post_init__(self) -> None:
        for name, (lo, hi) in _BOUNDS.items():
            value = getattr(self, name)
            if (
                not isinstance(value, (int, float))
                or isinstance(value, bool)
                or not math.isfinite(value)
            ):
                raise ConfigError(f"{name} must be a finite number, got {value!r}")
            if not lo <= value <= hi:
                raise ConfigError(f"{name}={value} is outside [{lo}, {hi}]")
        if self.safe_policy not in SAFE_POLICIES:
            raise ConfigError(
                f"safe_policy={self.safe_policy!r}; valid choices: {list(SAFE_POLICIES)}"
            )

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> SimConfig:
        """Build from a mapping (e.g. the ``ros__parameters`` of ``config/sim.yaml``); unknown keys are ignored
        so that node-only parameters can share the file. Ints are accepted for float fields."""
        names = {f.name: f for f in fields(cls)}
        kwargs: dict[str, Any] = {}
        for key, value in values.items():
            if key not in names:
                continue
            kwargs[key] = (
                float(value) if key in _BOUNDS and isinstance(value, int) else value
            )
        return cls(**kwargs)
