"""Frozen result types of the Chapter 5 compliance controllers.

All arrays are read-only copies: a caller cannot change a result behind the library's back.
Units: torques [N, Nm], storages (energies) [J], storage rates [W].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def readonly(a: np.ndarray) -> np.ndarray:
    """A read-only float copy of ``a``."""
    out = np.array(a, dtype=float)
    out.setflags(False)
    return out


@dataclass(frozen=True)
class AdmittanceStep:
    """One step of the base admittance (5.1).

    Attributes:
        base_velocity_command: r_dot_des after the step, (3,) [m/s, m/s, rad/s] -- the command to the
            velocity-controlled base (world-frame planar coordinates r = (x, y, yaw)).
        r_ddot: admittance acceleration (5.15) at the start of the step, (3,) [m/s^2, rad/s^2].
    """

    base_velocity_command: np.ndarray
    r_ddot: np.ndarray


@dataclass(frozen=True)
class AdmittanceControlOutput:
    """Whole-body impedance on an admittance-controlled base, eqs. (5.10)-(5.15), (5.21), (5.22).

    Attributes:
        tau_r_vir: virtual base forces/torque (3,) [N, N, Nm] fed to the admittance (5.1).
        tau_q: upper-body joint torques (n_q,) [Nm] to command.
        tau_comp: upper-body part of the compensation (5.14) (n_q,) [Nm] (zero when disabled,
            gravity included when enabled).
        r_ddot: admittance acceleration (5.15) used in (5.14), (3,).
        storage: V of (5.21) [J] = kinetic (admittance inertia) + potential.
        kinetic, potential: the two parts of ``storage`` [J].
        storage_rate: V_dot of (5.22) [W] for the ideal closed loop with tau_ext = 0.
        base_velocity_command: r_dot_des after the admittance step (3,) [m/s, m/s, rad/s] (world
            planar coordinates), the command to the velocity-controlled base.
    """

    tau_r_vir: np.ndarray
    tau_q: np.ndarray
    tau_comp: np.ndarray
    r_ddot: np.ndarray
    storage: float
    kinetic: float
    potential: float
    storage_rate: float
    base_velocity_command: np.ndarray


@dataclass(frozen=True)
class LevelStorage:
    """Storage function of one priority level, eqs. (5.64), (5.65).

    Attributes:
        level: 1-based priority (1 = top).
        storage: S_i = 1/2 v_i^T Lambda_i v_i + V_i [J].
        kinetic: 1/2 v_i^T Lambda_i v_i [J].
        potential: V_i(x_tilde_i) [J].
        rate: S_i_dot of (5.65) [W] (external forces as given, zero by default).
    """

    level: int
    storage: float
    kinetic: float
    potential: float
    rate: float


@dataclass(frozen=True)
class MultiLevelOutput:
    """Result of one cycle of a hierarchical compliance controller, eqs. (5.58)-(5.60), (5.64).

    Attributes:
        tau: commanded joint torques (n,) [Nm] = sum tau_p + tau_mu + g.
        tau_p: projected task torques per level, tuple of (n,) [Nm] (5.59).
        tau_mu: power-conserving Coriolis/centrifugal compensation (n,) [Nm] (5.60) (zero if disabled
            or for the projector-stack formulation).
        v: hierarchical velocities v = J_bar q_dot (n,) (5.41).
        storages: one :class:`LevelStorage` per level.
        formulation: name of the formulation that produced this output.
    """

    tau: np.ndarray
    tau_p: tuple[np.ndarray, ...]
    tau_mu: np.ndarray
    v: np.ndarray
    storages: tuple[LevelStorage, ...]
    formulation: str

    @property
    def storage_values(self) -> np.ndarray:
        """(r,) array of S_i [J]."""
        return np.array([s.storage for s in self.storages])

    @property
    def storage_rates(self) -> np.ndarray:
        """(r,) array of S_i_dot [W]."""
        return np.array([s.rate for s in self.storages])
