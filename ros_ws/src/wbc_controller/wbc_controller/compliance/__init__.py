"""Provably stable whole-body compliance (thesis Chapter 5), ROS-free.

* :mod:`.base_admittance` -- admittance-controlled base (5.1)-(5.5), coupling compensation (5.14) with
  r_ddot from (5.15), storage (5.21) and its rate (5.22).
* :mod:`.multi_level` -- multi-level compliance control (5.40)-(5.67): Z_i, J_bar_i, Lambda, mu,
  tau_mu, control law (5.58)-(5.59), storages S_i (5.64) and rates (5.65); a by-name factory
  choosing between this formulation and the Chapter 4 projector stacks.
* :mod:`.linear_mobile` -- the linear 3-DOF system of Fig. 5.2 (stability map of Fig. 5.3).
* :mod:`.planar_dynamics` -- Coriolis matrix and dJ/dt of the planar arm of Fig. 4.1.
* :mod:`.planar_sims` -- the Sec. 5.2.5 simulations #1-#3 (Tables 5.4, 5.5).
* :mod:`.robot_levels` -- small adapter RobotState -> LevelInput (frame J_dot, orientation potential,
  the 4-level Justin benchmark hierarchy).
* :mod:`.storage` -- frozen result types; :mod:`.errors` -- typed errors.
"""

from .base_admittance import (
    CRITICAL_ADMITTANCE,
    N_BASE,
    TABLE_5_2_ADMITTANCE,
    AdmittanceImpedanceController,
    AdmittanceParams,
    BaseAdmittance,
    admittance_storage,
    admittance_storage_rate,
    compensation_torque,
    impedance_torque,
)
from .errors import ComplianceError, HierarchyDimensionError, InvalidParameter, UnknownFormulation
from .linear_mobile import LinearMobileSystem
from .multi_level import (
    FORMULATIONS,
    HierarchicalDecomposition,
    LevelInput,
    MultiLevelComplianceController,
    ProjectorStackController,
    coriolis_mu,
    decompose,
    level_storages,
    make_formulation,
    off_block_diagonal,
    tau_mu,
    tau_mu_from_terms,
)
from .storage import AdmittanceControlOutput, AdmittanceStep, LevelStorage, MultiLevelOutput

__all__ = [
    "CRITICAL_ADMITTANCE",
    "FORMULATIONS",
    "N_BASE",
    "TABLE_5_2_ADMITTANCE",
    "AdmittanceControlOutput",
    "AdmittanceImpedanceController",
    "AdmittanceParams",
    "AdmittanceStep",
    "BaseAdmittance",
    "ComplianceError",
    "HierarchicalDecomposition",
    "HierarchyDimensionError",
    "InvalidParameter",
    "LevelInput",
    "LevelStorage",
    "LinearMobileSystem",
    "MultiLevelComplianceController",
    "MultiLevelOutput",
    "ProjectorStackController",
    "UnknownFormulation",
    "admittance_storage",
    "admittance_storage_rate",
    "compensation_torque",
    "coriolis_mu",
    "decompose",
    "impedance_torque",
    "level_storages",
    "make_formulation",
    "off_block_diagonal",
    "tau_mu",
    "tau_mu_from_terms",
]
