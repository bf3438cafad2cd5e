"""Null-space projectors, task hierarchies and smooth unilateral constraints (thesis Ch. 4).

ROS-free: plain numpy arrays in, plain arrays out.
"""

from .activation import (
    CUBIC_PEAK_SLOPE,
    CubicTransition,
    max_slope_from_torque_rate,
    projector_1xn,
    projector_from_activation,
    self_collision_hierarchy,
    self_collision_projector,
    smooth_activation,
    svd_activation,
)
from .errors import (
    HierarchyError,
    LevelSpecError,
    MissingMatrixError,
    NotPositiveDefinite,
    UnknownProjectorType,
)
from .hierarchy import (
    CONSISTENCIES,
    PROJECTOR_TYPES,
    STRUCTURES,
    HierarchyLevel,
    HierarchyResult,
    ProjectorType,
    TaskHierarchy,
    evaluate_hierarchy,
    projected_torque_ratios,
)
from .projectors import (
    acceleration_projector,
    augmented_acceleration_projectors,
    augmented_projector_direct,
    augmented_projectors,
    dynamically_consistent_weight,
    null_space_projector,
    null_space_projector_from_null_basis,
    range_null_bases,
    successive_projectors,
)
from .pseudoinverse import damped_pinv, weighted_pinv
from .transition import (
    ActivationScheduler,
    ReorderBlend,
    TimedTransition,
    duration_from_torque_rate,
    faded_level,
)

__all__ = [
    "CONSISTENCIES",
    "CUBIC_PEAK_SLOPE",
    "PROJECTOR_TYPES",
    "STRUCTURES",
    "ActivationScheduler",
    "CubicTransition",
    "HierarchyError",
    "HierarchyLevel",
    "HierarchyResult",
    "LevelSpecError",
    "MissingMatrixError",
    "NotPositiveDefinite",
    "ProjectorType",
    "ReorderBlend",
    "TaskHierarchy",
    "TimedTransition",
    "UnknownProjectorType",
    "acceleration_projector",
    "augmented_acceleration_projectors",
    "augmented_projector_direct",
    "augmented_projectors",
    "damped_pinv",
    "duration_from_torque_rate",
    "dynamically_consistent_weight",
    "evaluate_hierarchy",
    "faded_level",
    "max_slope_from_torque_rate",
    "null_space_projector",
    "null_space_projector_from_null_basis",
    "projected_torque_ratios",
    "projector_1xn",
    "projector_from_activation",
    "range_null_bases",
    "self_collision_hierarchy",
    "self_collision_projector",
    "smooth_activation",
    "successive_projectors",
    "svd_activation",
    "weighted_pinv",
]
