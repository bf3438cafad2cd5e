"""Shared helpers of the Chapter 3 experiments (Sec. 3.1.5, 3.2.6, 3.3.5) in the MuJoCo simulator.

* :func:`robot_model` / :func:`locked_robot_model`: the controller's Pinocchio model from
  ``config/robots/justin.yaml``, optionally with more joints locked (the self-collision experiment
  locks everything but the left arm, as the thesis does, so that the reflected masses (3.20) are
  those of the locked robot).
* :func:`sim_y`: the simulator's state as the controller's generalized coordinates y = (r, q).
* :func:`hold_torques`: stiff joint PD + gravity compensation for the joints an experiment "locks".
* :func:`count_minima`: local minima of a signal with a hysteresis (oscillation detection).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = Path(__file__).resolve().parent / "output"
CONFIG = ROOT / "config" / "robots" / "justin.yaml"
DT = 1e-3  # control and physics period [s] (torques held over each step: zero-order hold)
try:  # the colcon overlay (scripts/env.sh) provides the packages; fall back to the source tree
    import justin_sim  # noqa: F401
    import wbc_controller  # noqa: F401
except ImportError:  # pragma: no cover
    sys.path[:0] = [str(ROOT / "ros_ws/src/wbc_controller"), str(ROOT / "ros_ws/src/justin_sim")]

from justin_sim.simulator import TORQUE_JOINT_NAMES  # noqa: E402
from wbc_controller.model import RobotModel  # noqa: E402


def robot_model():
    """The controller's model of the robot, y = (base x, y, yaw, torso_1..3, left_arm_1..7, right_arm_1..7)."""
    return RobotModel.from_yaml(CONFIG)


def locked_robot_model(locked: dict[str, float]):
    """The controller's model with the planar base and every joint in ``locked`` [rad] removed (fixed base).

    The torso coupling (3.41) is dropped with the torso (torso_4 is locked at -(q_t2 + q_t3));
    joint groups, the torso and platform sections that name locked joints are left out.
    """
    import yaml
    from wbc_controller.model.config import RobotConfig

    raw = yaml.safe_load(CONFIG.read_text())["robot"]
    lk = dict(raw["locked_joints"])
    lk.update({"base_x": 0.0, "base_y": 0.0, "base_yaw": 0.0})
    lk.update({k: float(v) for k, v in locked.items()})
    if "torso_2" in lk and "torso_3" in lk:
        lk["torso_4"] = -(lk["torso_2"] + lk["torso_3"])
    raw["locked_joints"] = lk
    raw["base"] = {"type": "fixed"}
    raw["couplings"] = [c for c in raw.get("couplings", []) if c["joint"] not in lk]
    raw["joint_groups"] = {g: j for g, j in raw["joint_groups"].items() if not set(j) & set(lk)}
    raw["joint_limits"] = {j: v for j, v in raw.get("joint_limits", {}).items() if j not in lk}
    for key in ("torso", "platform"):
        raw.pop(key, None)
    return RobotModel(RobotConfig.from_dict(raw, base_dir=CONFIG.parent))


class SimIndex:
    """Index maps between the simulator's joint arrays and the controller's y."""

    def __init__(self, sim_state) -> None:
        names = list(sim_state.joint_names)
        self.torque = np.array([names.index(n) for n in TORQUE_JOINT_NAMES])  # (17,) into position/velocity


def sim_y(s, index: SimIndex) -> tuple[np.ndarray, np.ndarray]:
    """(y, y_dot) of the full model from a SimState: world base pose/velocity + the 17 torque joints."""
    yaw = s.base_pose[2]
    c, sn = np.cos(yaw), np.sin(yaw)
    tw = s.base_twist
    r_dot = np.array([c * tw[0] - sn * tw[1], sn * tw[0] + c * tw[1], tw[2]])
    y = np.concatenate([s.base_pose, s.position[index.torque]])
    y_dot = np.concatenate([r_dot, s.velocity[index.torque]])
    return y, y_dot


def hold_torques(g: np.ndarray, q: np.ndarray, q_dot: np.ndarray, q_hold: np.ndarray, kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """"Locked" joints: gravity compensation + stiff PD to ``q_hold`` [N m]."""
    return g + kp * (q_hold - q) - kd * q_dot


def count_minima(x: np.ndarray, hysteresis: float) -> int:
    """Number of local minima of ``x`` whose neighbouring maxima rise at least ``hysteresis`` above them.

    A minimum counts once x has fallen to it and then risen by ``hysteresis`` (or the signal ended
    below the last maximum minus ``hysteresis``), so noise smaller than ``hysteresis`` is ignored.
    """
    n, lo, hi, falling = 0, np.inf, -np.inf, True
    for v in np.asarray(x, dtype=float):
        if falling:
            lo = min(lo, v)
            if v > lo + hysteresis:
                n, falling, hi = n + 1, False, v
        else:
            hi = max(hi, v)
            if v < hi - hysteresis:
                falling, lo = True, v
    return n


def setup_matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
