"""Small adapter from :class:`wbc_controller.model.RobotState` to :class:`LevelInput` (swap it freely).

Provides frame Jacobian derivatives (Pinocchio ``computeJointJacobiansTimeVariation``; constant
coupling map S, so dJ_y/dt = dJ_pin/dt S), an exact orientation potential and the 4-level Justin
hierarchy used by the tests, the benchmark and the examples.

Orientation potential: V = k (1 - cos theta) = k/2 (3 - tr(R_des^T R)), theta the angle of R R_des^T.
Along R_dot = [omega] R, V_dot = k e . omega with e = vee((E - E^T)/2), E = R R_des^T, so the
gradient w.r.t. the (LOCAL_WORLD_ALIGNED) angular velocity rows is exactly k e (isotropic k).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .multi_level import LevelInput

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def frame_jacobian_dots(state, frames: Sequence[str]) -> list[np.ndarray]:
    """dJ/dt (6, n) of ``frames`` at the state's (y, y_dot), LOCAL_WORLD_ALIGNED, w.r.t. y_dot."""
    robot = state.robot
    pin.computeJointJacobiansTimeVariation(robot.model, state.data, state.q_pin, state.v_pin)
    return [pin.getFrameJacobianTimeVariation(robot.model, state.data, robot.frame_id(f), LWA) @ robot.S for f in frames]


def orientation_gradient(R: np.ndarray, R_des: np.ndarray, k: float) -> tuple[np.ndarray, float]:
    """(dV/d omega (3,) [Nm], V [J]) of V = k (1 - cos theta) between R and R_des (3, 3)."""
    E = R @ R_des.T
    e = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    return k * e, 0.5 * k * (3.0 - np.trace(E))


def frame_level(
    state,
    frame: str,
    J: np.ndarray,
    J_dot: np.ndarray | None,
    p_des: np.ndarray,
    R_des: np.ndarray | None,
    K_tra: np.ndarray,
    k_rot: float,
    D: np.ndarray,
) -> LevelInput:
    """Cartesian compliance of ``frame``: 6-D if ``R_des`` is given, else 3-D position.

    ``K_tra`` (3, 3) [N/m], ``k_rot`` [Nm/rad] isotropic, ``D`` (6, 6) or (3, 3) [Ns/m, Nms/rad].
    """
    pose = state.frame_pose(frame)
    x_err = pose.translation - np.asarray(p_des, dtype=float)
    grad = K_tra @ x_err
    V = 0.5 * x_err @ grad
    if R_des is None:
        return LevelInput(J[:3], grad, V, D, None if J_dot is None else J_dot[:3], name=frame)
    g_rot, V_rot = orientation_gradient(pose.rotation, R_des, k_rot)
    return LevelInput(J, np.concatenate([grad, g_rot]), V + V_rot, D, J_dot, name=frame)


def justin_four_levels(
    state,
    targets: dict[str, tuple[np.ndarray, np.ndarray | None]],
    y_des: np.ndarray,
    with_dots: bool = True,
) -> list[LevelInput]:
    """The benchmark hierarchy on Justin (n = 20): right TCP 6-D, left TCP 6-D, torso_center position
    3-D, joint compliance 20-D (its velocity v_4 has the remaining 5 dimensions).

    ``targets`` maps the three frames to (p_des (3,), R_des (3, 3) | None). Gains: 1000 N/m, 100 Nm/rad,
    Cartesian damping 50 Ns/m / 5 Nms/rad, joint stiffness 10 Nm/rad, damping 3 Nms/rad (Table 5.6-like).
    """
    frames = ["right_tcp", "left_tcp", "torso_center"]
    Js = [state.frame_jacobian(f) for f in frames]
    Jds = frame_jacobian_dots(state, frames) if with_dots else [None] * 3
    K_tra = 1000.0 * np.eye(3)
    D6 = np.diag([50.0] * 3 + [5.0] * 3)
    levels = []
    for f, J, Jd in zip(frames, Js, Jds):
        p_des, R_des = targets[f]
        D = D6 if R_des is not None else D6[:3, :3]
        levels.append(frame_level(state, f, J, Jd, p_des, R_des, K_tra, 100.0, D))
    n = state.robot.nv
    levels.append(
        LevelInput.quadratic(
            np.eye(n),
            state.y - y_des,
            10.0 * np.eye(n),
            3.0 * np.eye(n),
            np.zeros((n, n)) if with_dots else None,
            name="joints",
        )
    )
    return levels


def targets_at(state, offset: float = 0.0) -> dict[str, tuple[np.ndarray, np.ndarray | None]]:
    """Current poses of the three frames (positions shifted by ``offset`` [m] along x)."""
    out = {}
    for f, full in (("right_tcp", True), ("left_tcp", True), ("torso_center", False)):
        pose = state.frame_pose(f)
        out[f] = (pose.translation + np.array([offset, 0.0, 0.0]), pose.rotation.copy() if full else None)
    return out
