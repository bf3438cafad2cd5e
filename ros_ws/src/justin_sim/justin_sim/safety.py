"""Torso coupling map and the safe joint-torque policy used when commands stop coming.

The torso joints torso_2, torso_3 (actuated) and torso_4 (passive) are tendon-coupled,
q_t2 + q_t3 + q_t4 = 0 (3.41), i.e. q_t4 = -(q_t2 + q_t3). With the coupling map
S = d(q_t2, q_t3, q_t4)/d(q_t2, q_t3) = [[1, 0], [0, 1], [-1, -1]], a generalized force tau on the
three coupled joints is realized by the two motors as S^T tau = (tau_2 - tau_4, tau_3 - tau_4).
"""

from __future__ import annotations

import numpy as np

TORSO_COUPLING_S: np.ndarray = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])
"""Coupling map (3, 2) from (q_t2, q_t3) to (q_t2, q_t3, q_t4), from (3.41) with constant 0."""
TORSO_COUPLING_S.setflags(False)


def coupled_torso_torques(
    tau_t2: float, tau_t3: float, tau_t4: float
) -> tuple[float, float]:
    """Motor torques [N m] on torso_2, torso_3 that realize the generalized torques (tau_t2, tau_t3, tau_t4)."""
    return tau_t2 - tau_t4, tau_t3 - tau_t4


def actuated_from_full(
    tau_full: np.ndarray,
    motor_dofs: np.ndarray,
    torso_dofs: tuple[int, int, int],
    motor_torso_slots: tuple[int, int],
) -> np.ndarray:
    """Map a generalized force over all dofs (nv,) to the motor torques (n_motor,).

    Args:
        tau_full: generalized forces [N m] indexed by MuJoCo dof.
        motor_dofs: dof index of each torque motor, shape (n_motor,).
        torso_dofs: dof indices of torso_2, torso_3, torso_4.
        motor_torso_slots: positions of torso_2, torso_3 in the motor vector.
    """
    tau = np.asarray(tau_full)[motor_dofs].copy()
    t2, t3 = coupled_torso_torques(*(tau_full[i] for i in torso_dofs))
    tau[motor_torso_slots[0]] = t2
    tau[motor_torso_slots[1]] = t3
    return tau


def safe_torques(
    policy: str,
    qfrc_bias: np.ndarray,
    qvel: np.ndarray,
    damping: float,
    motor_dofs: np.ndarray,
    torso_dofs: tuple[int, int, int],
    motor_torso_slots: tuple[int, int],
) -> np.ndarray:
    """Safe motor torques [N m] for when commands stop.

    ``gravity_damping``: tau = S^T (c(q, q_dot) + g(q)) - d * q_dot, with MuJoCo's own ``qfrc_bias``
    (gravity and Coriolis/centrifugal terms of the simulated plant, so the arms neither fall nor
    are pushed around by the base motion) plus joint damping ``d`` [N m s/rad] that brings them to rest.
    ``damping``: tau = -d * q_dot only (the arms sink under gravity, slowly).
    """
    damp = -damping * np.asarray(qvel)
    full = np.asarray(qfrc_bias) + damp if policy == "gravity_damping" else damp
    return actuated_from_full(full, motor_dofs, torso_dofs, motor_torso_slots)
