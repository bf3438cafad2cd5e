"""Frozen robot configuration built from YAML (declare once, validate once).

The robot is *model file + YAML*; nothing robot-specific lives in code. Schema (all lengths [m],
angles [rad]; see ``config/robots/justin.yaml`` for a complete example)::

    robot:
      name: justin                       # free text
      model_file: path/to/robot.xml      # MJCF (.xml) or URDF (.urdf); relative to the YAML file
      base:
        type: planar                     # planar | fixed
        joints: [base_x, base_y, base_yaw]   # planar only: slide x, slide y, hinge z (Sec. 5.1.1)
      locked_joints: {steer_1: 0.0, ...} # joint -> value; removed from y (wheels, legs, head)
      couplings:                         # exact kinematic couplings, e.g. the tendon torso (3.41)
        - joint: torso_4                 # dependent (passive) joint
          terms: {torso_2: -1.0, torso_3: -1.0}
          offset: 0.0                    # q_dep = sum(c_k q_k) + offset
      joint_groups: {left_arm: [...], torso: [...]}   # named subsets of y (for tasks)
      tool_frames: {left_tcp: left_tcp}  # alias -> model frame (site/body name)
      joint_limits: {torso_1: [-2.44, 3.49]}          # optional overrides of the model's ranges
      collision:
        geom_prefix: col_                # collision volumes = geoms whose name starts with this
        exclude_pairs: [[col_a*, col_b*], ...]       # fnmatch patterns, both orders excluded
        platform_volumes: [col_base*]    # the mobile base (platform collision avoidance), optional
      torso:                             # optional: tendon-coupled torso workspace (Sec. 3.3)
        joints: [torso_2, torso_3]       # q_t2, q_t3
        lengths: [0.3, 0.3]              # l_t2, l_t3 (3.42)
      platform:                          # optional: wheeled platform (Sec. 3.2)
        wheels:
          - {name: w1, position: [0.3, 0.3], leg_direction: [0.707, 0.707]}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .errors import ConfigError

BASE_TYPES = ("planar", "fixed")
_TOP_KEYS = (
    "name",
    "model_file",
    "base",
    "locked_joints",
    "couplings",
    "joint_groups",
    "tool_frames",
    "joint_limits",
    "collision",
    "torso",
    "platform",
)


@dataclass(frozen=True)
class BaseConfig:
    """Mobile base: ``planar`` = generalized coordinates r = (x [m], y [m], yaw [rad])."""

    type: str = "fixed"
    joints: tuple[str, ...] = ()


@dataclass(frozen=True)
class CouplingConfig:
    """Exact linear coupling q_joint = sum_k terms[k] q_k + offset (e.g. (3.41))."""

    joint: str
    terms: Mapping[str, float]
    offset: float = 0.0


@dataclass(frozen=True)
class CollisionConfig:
    """Collision volumes, the excluded pairs and the platform's volumes (fnmatch patterns on geometry names)."""

    geom_prefix: str = "col_"
    exclude_pairs: tuple[tuple[str, str], ...] = ()
    platform_volumes: tuple[str, ...] = ()  # the mobile base's volumes, for the platform collision avoidance


@dataclass(frozen=True)
class TorsoConfig:
    """Planar tendon-coupled torso (3.42): pitch joints (q_t2, q_t3) and link lengths [m]."""

    joints: tuple[str, str]
    lengths: tuple[float, float]


@dataclass(frozen=True)
class WheelConfig:
    """One steered wheel: contact point in the base frame [m] and unit leg direction l (3.39)."""

    name: str
    position: tuple[float, float]
    leg_direction: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class PlatformConfig:
    wheels: tuple[WheelConfig, ...] = ()


@dataclass(frozen=True)
class RobotConfig:
    """Validated, immutable robot description (what the YAML says, nothing computed)."""

    name: str
    model_file: Path
    base: BaseConfig
    locked_joints: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    couplings: tuple[CouplingConfig, ...] = ()
    joint_groups: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: MappingProxyType({}))
    tool_frames: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    joint_limits: Mapping[str, tuple[float, float]] = field(default_factory=lambda: MappingProxyType({}))
    collision: CollisionConfig = CollisionConfig()
    torso: TorsoConfig | None = None
    platform: PlatformConfig | None = None

    @classmethod
    def from_yaml(cls, path: str | Path) -> RobotConfig:
        """Load ``path`` (a YAML file with a top-level ``robot:`` mapping)."""
        import yaml

        path = Path(path)
        if not path.is_file():
            raise ConfigError("robot config", f"file not found: {path}")
        with path.open() as f:
            raw = yaml.safe_load(f)
        if not isinstance(raw, Mapping) or "robot" not in raw:
            raise ConfigError("robot", f"{path} has no top-level 'robot' mapping")
        return cls.from_dict(raw["robot"], base_dir=path.parent)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], base_dir: str | Path = ".") -> RobotConfig:
        """Validate a plain mapping (the content under ``robot:``)."""
        _check_keys("robot", d, _TOP_KEYS)
        model_file = Path(_req(d, "model_file", str, "robot"))
        if not model_file.is_absolute():
            model_file = (Path(base_dir) / model_file).resolve()
        if model_file.suffix.lower() not in (".xml", ".urdf"):
            raise ConfigError("robot.model_file", f"unknown format {model_file.suffix!r}", (".xml", ".urdf"))
        return cls(
            name=str(d.get("name", model_file.stem)),
            model_file=model_file,
            base=_parse_base(d.get("base", {"type": "fixed"})),
            locked_joints=MappingProxyType({str(k): _float(v, f"robot.locked_joints.{k}") for k, v in _map(d, "locked_joints").items()}),
            couplings=tuple(_parse_coupling(c, i) for i, c in enumerate(d.get("couplings", []) or [])),
            joint_groups=MappingProxyType({str(k): _names(v, f"robot.joint_groups.{k}") for k, v in _map(d, "joint_groups").items()}),
            tool_frames=MappingProxyType({str(k): str(v) for k, v in _map(d, "tool_frames").items()}),
            joint_limits=MappingProxyType({str(k): _interval(v, f"robot.joint_limits.{k}") for k, v in _map(d, "joint_limits").items()}),
            collision=_parse_collision(d.get("collision", {}) or {}),
            torso=_parse_torso(d["torso"]) if d.get("torso") else None,
            platform=_parse_platform(d["platform"]) if d.get("platform") else None,
        )


# --------------------------------------------------------------------------- parsing helpers


def _check_keys(prefix: str, d: Any, valid: tuple[str, ...]) -> None:
    if not isinstance(d, Mapping):
        raise ConfigError(prefix, f"expected a mapping, got {type(d).__name__}")
    for k in d:
        if k not in valid:
            raise ConfigError(f"{prefix}.{k}", "unknown key", valid)


def _req(d: Mapping[str, Any], key: str, typ: type, prefix: str) -> Any:
    if key not in d:
        raise ConfigError(f"{prefix}.{key}", "required key missing")
    if not isinstance(d[key], typ):
        raise ConfigError(f"{prefix}.{key}", f"expected {typ.__name__}, got {type(d[key]).__name__}")
    return d[key]


def _map(d: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    v = d.get(key, {}) or {}
    if not isinstance(v, Mapping):
        raise ConfigError(f"robot.{key}", f"expected a mapping, got {type(v).__name__}")
    return v


def _float(v: Any, key: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise ConfigError(key, f"expected a finite number, got {v!r}")
    return float(v)


def _names(v: Any, key: str) -> tuple[str, ...]:
    if not isinstance(v, (list, tuple)) or not all(isinstance(s, str) for s in v):
        raise ConfigError(key, f"expected a list of names, got {v!r}")
    if len(set(v)) != len(v):
        raise ConfigError(key, f"duplicate names in {v!r}")
    return tuple(v)


def _interval(v: Any, key: str) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise ConfigError(key, f"expected [lower, upper], got {v!r}")
    lo, hi = _float(v[0], key), _float(v[1], key)
    if not lo < hi:
        raise ConfigError(key, f"lower {lo} must be < upper {hi}")
    return lo, hi


def _vec2(v: Any, key: str) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise ConfigError(key, f"expected [a, b], got {v!r}")
    return _float(v[0], key), _float(v[1], key)


def _parse_base(d: Any) -> BaseConfig:
    _check_keys("robot.base", d, ("type", "joints"))
    typ = d.get("type", "fixed")
    if typ not in BASE_TYPES:
        raise ConfigError("robot.base.type", f"unknown base type {typ!r}", BASE_TYPES)
    joints = _names(d.get("joints", []), "robot.base.joints")
    if typ == "planar" and len(joints) != 3:
        raise ConfigError("robot.base.joints", f"planar base needs 3 joints (x, y, yaw), got {joints!r}")
    if typ == "fixed" and joints:
        raise ConfigError("robot.base.joints", "a fixed base has no joints")
    return BaseConfig(type=typ, joints=joints)


def _parse_coupling(d: Any, i: int) -> CouplingConfig:
    prefix = f"robot.couplings[{i}]"
    _check_keys(prefix, d, ("joint", "terms", "offset"))
    terms = d.get("terms")
    if not isinstance(terms, Mapping) or not terms:
        raise ConfigError(f"{prefix}.terms", "expected a non-empty mapping joint -> coefficient")
    return CouplingConfig(
        joint=str(_req(d, "joint", str, prefix)),
        terms=MappingProxyType({str(k): _float(v, f"{prefix}.terms.{k}") for k, v in terms.items()}),
        offset=_float(d.get("offset", 0.0), f"{prefix}.offset"),
    )


def _parse_collision(d: Any) -> CollisionConfig:
    _check_keys("robot.collision", d, ("geom_prefix", "exclude_pairs", "platform_volumes"))
    pairs = []
    for i, p in enumerate(d.get("exclude_pairs", []) or []):
        if not isinstance(p, (list, tuple)) or len(p) != 2 or not all(isinstance(s, str) for s in p):
            raise ConfigError(f"robot.collision.exclude_pairs[{i}]", f"expected [pattern, pattern], got {p!r}")
        pairs.append((p[0], p[1]))
    volumes = d.get("platform_volumes", []) or []
    if not isinstance(volumes, (list, tuple)) or not all(isinstance(v, str) and v for v in volumes):
        raise ConfigError("robot.collision.platform_volumes", f"expected a list of patterns, got {volumes!r}")
    return CollisionConfig(geom_prefix=str(d.get("geom_prefix", "col_")), exclude_pairs=tuple(pairs),
                           platform_volumes=tuple(volumes))


def _parse_torso(d: Any) -> TorsoConfig:
    _check_keys("robot.torso", d, ("joints", "lengths"))
    joints = _names(d.get("joints"), "robot.torso.joints")
    if len(joints) != 2:
        raise ConfigError("robot.torso.joints", f"expected [q_t2, q_t3], got {joints!r}")
    lengths = _vec2(d.get("lengths"), "robot.torso.lengths")
    if min(lengths) <= 0.0:
        raise ConfigError("robot.torso.lengths", f"lengths must be > 0, got {lengths!r}")
    return TorsoConfig(joints=(joints[0], joints[1]), lengths=lengths)


def _parse_platform(d: Any) -> PlatformConfig:
    _check_keys("robot.platform", d, ("wheels",))
    wheels = []
    for i, w in enumerate(d.get("wheels", []) or []):
        prefix = f"robot.platform.wheels[{i}]"
        _check_keys(prefix, w, ("name", "position", "leg_direction"))
        ld = _vec2(w.get("leg_direction", [0.0, 0.0]), f"{prefix}.leg_direction")
        n = math.hypot(*ld)
        if n > 0.0:
            ld = (ld[0] / n, ld[1] / n)
        wheels.append(
            WheelConfig(
                name=str(w.get("name", f"wheel_{i + 1}")),
                position=_vec2(w.get("position"), f"{prefix}.position"),
                leg_direction=ld,
            )
        )
    if not wheels:
        raise ConfigError("robot.platform.wheels", "at least one wheel is required")
    return PlatformConfig(wheels=tuple(wheels))
