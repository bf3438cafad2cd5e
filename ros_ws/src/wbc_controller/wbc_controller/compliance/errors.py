"""Typed errors of the compliance package; messages name the offending key and the valid choices."""

from __future__ import annotations


class ComplianceError(ValueError):
    """Base class of all errors raised by :mod:`wbc_controller.compliance`."""


class InvalidParameter(ComplianceError):
    """A gain or parameter is non-finite, non-positive or of the wrong shape."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"{key}: {message}")
        self.key = key


class HierarchyDimensionError(ComplianceError):
    """Task dimensions do not partition the joint space (sum of level dimensions != n)."""


class UnknownFormulation(ComplianceError):
    """The requested hierarchical formulation does not exist."""

    def __init__(self, name: str, valid: tuple[str, ...]) -> None:
        super().__init__(f"unknown formulation {name!r}; valid formulations: {list(valid)}")
        self.name = name
        self.valid = valid
