"""ROS-free robot model in generalized coordinates y = (r, q) (thesis Sec. 2.1, 5.1.1).

Usage::

    robot = RobotModel.from_yaml("config/robots/justin.yaml")   # model file + YAML, validated once
    state = robot.state(y, y_dot)        # once per cycle: M, C (Christoffel), g, M^-1, kinematics
    J = state.frame_jacobian("left_tcp")  # (6, n) w.r.t. y_dot, LOCAL_WORLD_ALIGNED
    close = state.collision_distances(0.15)  # pairs inside d0 with witness points

* :class:`RobotConfig` -- frozen, validated YAML description (schema in ``config.py``).
* :class:`RobotModel` -- reduced Pinocchio model (locked wheels/legs/head), exact coupling map S
  (q_pin = S y + s0) for tendon-coupled joints (3.41), collision model with the active pairs.
* :class:`RobotState` -- per-cycle kinematics/dynamics shared by all tasks.
"""

from .config import (
    BaseConfig,
    CollisionConfig,
    CouplingConfig,
    PlatformConfig,
    RobotConfig,
    TorsoConfig,
    WheelConfig,
)
from .errors import (
    ConfigError,
    FrameNotFound,
    GeometryNotFound,
    JointNotFound,
    ModelError,
    StateError,
    UnsupportedModel,
)
from .robot_model import RobotModel
from .state import CollisionDistances, RobotState, skew

__all__ = [
    "BaseConfig",
    "CollisionConfig",
    "CollisionDistances",
    "ConfigError",
    "CouplingConfig",
    "FrameNotFound",
    "GeometryNotFound",
    "JointNotFound",
    "ModelError",
    "PlatformConfig",
    "RobotConfig",
    "RobotModel",
    "RobotState",
    "StateError",
    "TorsoConfig",
    "UnsupportedModel",
    "WheelConfig",
    "skew",
]
