"""Typed errors of the null-space hierarchy library (Chapter 4)."""

from __future__ import annotations


class HierarchyError(ValueError):
    """Base class of every input error raised by :mod:`wbc_controller.hierarchy`."""


class UnknownProjectorType(HierarchyError):
    """A projector type name that is not one of the valid names (the message lists them)."""

    def __init__(self, name: str, valid: tuple[str, ...]) -> None:
        super().__init__(f"unknown projector type {name!r}; valid names are: {', '.join(valid)}")
        self.name = name
        self.valid = valid


class LevelSpecError(HierarchyError):
    """A hierarchy level with wrong shapes, non-finite entries or activations outside [0, 1]."""


class MissingMatrixError(HierarchyError):
    """A projector type needs a matrix (inertia M or joint stiffness K) that was not given."""


class NotPositiveDefinite(HierarchyError):
    """A weighting matrix (M, K or W) that must be symmetric positive definite is not."""
