"""The controller's world model: static obstacles the platform is kept away from (Fig. 6.3). ROS-free.

A YAML file (``config/environment.yaml``)::

    environment:
      obstacles:                       # in the odometry frame the base pose y_base = (x, y, yaw) lives in
        - {name: table, extents: [0.8, 0.6, 0.72], position: [0.35, -1.05, 0.36], yaw: 0.0}

``extents`` are the full side lengths of a box [m], ``position`` its centre [m], ``yaw`` its rotation
about the vertical [rad]. The robot is planar on the floor, so an obstacle the platform must not pass
under (a table) is given as the box of its footprint from the floor up. Errors name the file, the key
path and the problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from .model.errors import ConfigError


@dataclass(frozen=True)
class Obstacle:
    """A static box in the odometry frame (errors name the field; the loader adds the key path)."""

    name: str
    extents: tuple[float, float, float]  # full side lengths [m]
    position: tuple[float, float, float]  # centre [m]
    yaw: float = 0.0  # [rad]

    def __post_init__(self) -> None:
        if not self.name:
            raise ConfigError("name", "an obstacle needs a non-empty name")
        for key, n in (("extents", 3), ("position", 3)):
            v = getattr(self, key)
            if len(v) != n or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v):
                raise ConfigError(key, f"expected {n} finite numbers, got {list(v)!r}")
        if min(self.extents) <= 0.0:
            raise ConfigError("extents", f"side lengths must be > 0, got {list(self.extents)}")
        if not (isinstance(self.yaw, (int, float)) and math.isfinite(self.yaw)):
            raise ConfigError("yaw", f"expected a finite number, got {self.yaw!r}")


_OBSTACLE_KEYS = ("name", "extents", "position", "yaw")


def obstacles_from_mapping(data, source: str = "environment") -> tuple[Obstacle, ...]:
    """Obstacles of an ``environment`` mapping (the YAML file's content)."""
    if not isinstance(data, dict) or set(data) != {"environment"}:
        raise ConfigError(source, "expected a mapping with the single key 'environment'")
    env = data["environment"] or {}
    if not isinstance(env, dict) or set(env) - {"obstacles"}:
        raise ConfigError(f"{source}.environment", "expected a mapping with the key 'obstacles'")
    raw = env.get("obstacles") or []
    if not isinstance(raw, list):
        raise ConfigError(f"{source}.environment.obstacles", f"expected a list, got {type(raw).__name__}")
    out, names = [], set()
    for i, o in enumerate(raw):
        path = f"{source}.environment.obstacles[{i}]"
        if not isinstance(o, dict):
            raise ConfigError(path, f"expected a mapping, got {o!r}")
        bad = sorted(set(o) - set(_OBSTACLE_KEYS))
        if bad:
            raise ConfigError(f"{path}.{bad[0]}", "unknown key", _OBSTACLE_KEYS)
        for key in ("name", "extents", "position"):
            if key not in o:
                raise ConfigError(f"{path}.{key}", "missing")
        if not isinstance(o["extents"], list) or not isinstance(o["position"], list):
            raise ConfigError(path, "extents and position must be lists of 3 numbers")
        try:
            ob = Obstacle(str(o["name"]), tuple(o["extents"]), tuple(o["position"]), o.get("yaw", 0.0))
        except ConfigError as err:
            raise ConfigError(f"{path}.{err.key}", err.problem) from None
        if ob.name in names:
            raise ConfigError(f"{path}.name", f"duplicate obstacle name {ob.name!r}")
        names.add(ob.name)
        out.append(ob)
    return tuple(out)


def load_environment(path: str | Path) -> tuple[Obstacle, ...]:
    """Read and validate an environment YAML file; errors name the file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise ConfigError(str(path), f"cannot read: {err}") from None
    return obstacles_from_mapping(data, str(path))
