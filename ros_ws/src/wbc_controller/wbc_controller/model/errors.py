"""Typed errors of the robot model layer.

Every error raised for bad user input names the offending key and, where there is a finite set,
the valid choices (STYLE.md, practice 6).
"""

from __future__ import annotations

from collections.abc import Iterable


class ModelError(Exception):
    """Base class of all wbc_controller model/task errors."""


class ConfigError(ModelError, ValueError):
    """A robot or task configuration value is missing, has the wrong type or an invalid value.

    Attributes:
        key: dotted path of the offending key, e.g. ``"robot.base.type"``.
        problem: the message without the key path.
        choices: the valid alternatives, if the set is finite.
    """

    def __init__(self, key: str, message: str, choices: Iterable[str] | None = None) -> None:
        self.key = key
        self.problem = message
        self.choices = tuple(choices) if choices is not None else None
        text = f"{key}: {message}"
        if self.choices is not None:
            shown = list(self.choices)
            more = "" if len(shown) <= 40 else f" ... ({len(shown) - 40} more)"
            text += f" (valid: {', '.join(map(str, shown[:40]))}{more})"
        super().__init__(text)


class JointNotFound(ConfigError):
    """A joint name does not exist in the model (or not in the reduced model)."""


class FrameNotFound(ConfigError):
    """A frame (body, site, joint frame) name does not exist in the model."""


class GeometryNotFound(ConfigError):
    """A collision geometry name or pattern matches no geometry of the collision model."""


class UnsupportedModel(ModelError):
    """The model file uses a joint type the generalized coordinates cannot represent."""


class StateError(ModelError, ValueError):
    """A robot state vector has the wrong size or non-finite entries."""
