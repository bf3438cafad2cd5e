"""justin_sim: MuJoCo model and ROS-free simulator of a Rollin'-Justin-like wheeled humanoid.

The ROS node (``sim_node``) is a thin adapter over :class:`Simulator`; nothing here imports rclpy.
"""

from .config import SAFE_POLICIES, SimConfig
from .errors import CommandError, ConfigError, ModelError, SimError, UnknownNameError
from .model_paths import MODELS_DIR, SCENES, robot_xml, scene_xml
from .safety import (
    TORSO_COUPLING_S,
    actuated_from_full,
    coupled_torso_torques,
    safe_torques,
)
from .simulator import (
    ARM_JOINT_NAMES,
    BASE_JOINT_NAMES,
    DRIVE_JOINT_NAMES,
    HAND_SIDES,
    HEAD_JOINT_NAMES,
    LEG_JOINT_NAMES,
    STEER_JOINT_NAMES,
    TORQUE_JOINT_NAMES,
    TORSO_JOINT_NAMES,
    Pose,
    SimState,
    SimStats,
    Simulator,
    Wrench,
)
from .steering import (
    WHEEL_NAMES,
    BaseGeometry,
    SteeringCommand,
    SteeringController,
    icr,
    steering_targets,
    wheel_velocities,
    wrap_angle,
    wrap_half,
)
from .tools import TOOL_NAMES, ToolGrasp

__all__ = [
    "ARM_JOINT_NAMES",
    "BASE_JOINT_NAMES",
    "DRIVE_JOINT_NAMES",
    "HAND_SIDES",
    "HEAD_JOINT_NAMES",
    "LEG_JOINT_NAMES",
    "MODELS_DIR",
    "SAFE_POLICIES",
    "SCENES",
    "STEER_JOINT_NAMES",
    "TOOL_NAMES",
    "TORQUE_JOINT_NAMES",
    "TORSO_COUPLING_S",
    "TORSO_JOINT_NAMES",
    "WHEEL_NAMES",
    "BaseGeometry",
    "CommandError",
    "ConfigError",
    "ModelError",
    "Pose",
    "SimConfig",
    "SimError",
    "SimState",
    "SimStats",
    "Simulator",
    "SteeringCommand",
    "SteeringController",
    "ToolGrasp",
    "UnknownNameError",
    "Wrench",
    "actuated_from_full",
    "coupled_torso_torques",
    "icr",
    "robot_xml",
    "safe_torques",
    "scene_xml",
    "steering_targets",
    "wheel_velocities",
    "wrap_angle",
    "wrap_half",
]
