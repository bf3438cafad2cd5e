"""Typed errors of the simulator library."""

from __future__ import annotations


class SimError(Exception):
    """Base class of every error raised by justin_sim."""


class ModelError(SimError):
    """The MJCF model does not contain what the simulator needs (a joint, site, actuator, keyframe)."""


class CommandError(SimError, ValueError):
    """A command was rejected: wrong length, non-finite value, unknown name or out-of-domain value.

    The message names the offending item and the valid choices.
    """


class UnknownNameError(CommandError, KeyError):
    """A joint, tool, hand or scene name is not known; the message lists the valid names."""

    def __str__(self) -> str:  # KeyError would otherwise repr() the message
        return str(self.args[0]) if self.args else ""


class ConfigError(SimError, ValueError):
    """A simulator configuration value is out of its documented bounds."""
