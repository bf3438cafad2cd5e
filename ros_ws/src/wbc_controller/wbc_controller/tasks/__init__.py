"""Chapter 3 task library: potential-field tasks on the per-cycle robot state.

Contract (consumed by the Chapter 4 hierarchies and the controller node)::

    state = robot.state(y, y_dot)          # kinematics/dynamics computed once per cycle
    ev = task.evaluate(state)              # -> TaskEvaluation (frozen, read-only arrays)
    ev.x, ev.J (m, n), ev.x_dot, ev.F = -(dV/dx)^T - D x_dot, ev.tau = J^T F,
    ev.potential [J], ev.error_norm, ev.K, ev.D (m, m), ev.activation (m,) or None

n = robot.nv (generalized coordinates y = (r, q)).  Unilateral tasks (end stops, manipulability,
self-collision, platform collision, torso workspace) report an activation in [0, 1]; the collision tasks and
the torso workspace report only their active rows (m varies per cycle).  Tasks:

* :class:`CartesianImpedance` (3.54, Table 7.1) -- SO(3) error, tool-frame stiffness, exact limits.
* :class:`JointImpedance` -- joint springs.
* :class:`EndStops` (3.58, 3.59).
* :class:`Manipulability` (3.55-3.57).
* :class:`SelfCollisionAvoidance` (3.2-3.24).
* :class:`PlatformCollisionAvoidance` (Fig. 6.3; the field of Sec. 3.1 between base and obstacles).
* :class:`TorsoWorkspace` (3.41-3.53, App. A).
* :class:`PlatformSingularityAvoidance` (3.25-3.40, Fig. 3.10): base/leg acceleration commands.
"""

from .base import Task, TaskEvaluation, make_evaluation, repulsive_potential, task_damping
from .cartesian_impedance import CartesianImpedance, saturated_quadratic
from .end_stops import EndStops
from .joint_impedance import JointImpedance
from .manipulability import Manipulability
from .platform_collision import PlatformCollisionAvoidance
from .platform_singularity import (
    Icr,
    PlatformCommand,
    PlatformSingularityAvoidance,
    dp_icr_dv,
    gamma_rate,
    icr,
    j_sap,
)
from .self_collision import SelfCollisionAvoidance
from .torso_workspace import Arc, Line, TorsoWorkspace, kinematic_arcs, torque2_lines, torque3_arcs

__all__ = [
    "Arc",
    "CartesianImpedance",
    "EndStops",
    "Icr",
    "JointImpedance",
    "Line",
    "Manipulability",
    "PlatformCollisionAvoidance",
    "PlatformCommand",
    "PlatformSingularityAvoidance",
    "SelfCollisionAvoidance",
    "Task",
    "TaskEvaluation",
    "TorsoWorkspace",
    "dp_icr_dv",
    "gamma_rate",
    "icr",
    "j_sap",
    "kinematic_arcs",
    "make_evaluation",
    "repulsive_potential",
    "saturated_quadratic",
    "task_damping",
    "torque2_lines",
    "torque3_arcs",
]
