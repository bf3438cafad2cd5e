"""Manipulator singularity avoidance (Sec. 3.4.2, (3.55)-(3.57)).

m_kin(y) = sqrt(det(J J^T)) (3.55) of the (6, k) Jacobian of a tool/joint frame restricted to the
columns of a joint group (e.g. one arm), V = k_msa (m_kin - m_kin,0)^2 for m_kin <= m_kin,0 and 0
above (3.56), tau = -(dV/dy)^T - D y_dot (3.57).

For a 6-row Jacobian, m_kin is invariant to the reference point and to the orientation of the
expression frame (the change of reference is a unit-determinant map), so the parent joint's WORLD
Jacobian J and its exact derivative H = dJ/dy are used.  Task coordinate x = m_kin (scalar), with
the exact gradient (d det A = det A tr(A^-1 dA))

    dm/dy_b = m_kin * sum_ij [(J J^T)^-1 J]_ij H_ij,b,

evaluated without forming H (see ``Manipulability.gradient``; ``RobotState.kinematic_hessian``
gives H itself).  Valid for 6-row Jacobians (m = 6 <= k columns).
"""

from __future__ import annotations

import eigenpy
import numpy as np
import pinocchio as pin

from ..damping import check_damping_ratio, mobility_damping
from ..model.robot_model import RobotModel
from ..model.state import LEVI_CIVITA, WORLD, RobotState
from .base import Task, TaskEvaluation, check_positive, make_evaluation


class Manipulability(Task):
    """Keep the kinematic manipulability of ``frame`` w.r.t. ``joints`` above ``threshold``.

    Args:
        frame: tool or joint frame; its parent joint's Jacobian is used (same m_kin for 6 rows).
        joints: group name or list (the columns of J); typically one arm.
        threshold: m_kin,0 [m^3 for 6x7 revolute chains; unit depends on the chain].
        gain: k_msa [J / unit(m_kin)^2].
    """

    def __init__(
        self,
        robot: RobotModel,
        frame: str,
        joints,
        threshold: float,
        gain: float,
        damping_ratio: float = 0.7,
        name: str | None = None,
    ) -> None:
        self.name = name or f"manipulability_{frame}"
        self.robot = robot
        fid = robot.frame_id(frame, key=f"{self.name}.frame")
        self.joint_id = robot.model.frames[fid].parentJoint
        self.cols = robot.joint_indices(joints, key=f"{self.name}.joints")
        self.m0 = check_positive(threshold, f"{self.name}.threshold")
        self.k = check_positive(gain, f"{self.name}.gain")
        self.xi = check_damping_ratio(damping_ratio, f"{self.name}.damping_ratio")
        self._S_cols = np.ascontiguousarray(robot.S[:, self.cols])  # (n_pin, k)

    def measure(self, state: RobotState) -> float:
        """m_kin (3.55)."""
        Jc = state.joint_jacobian_world(self.joint_id)[:, self.cols]
        return float(np.sqrt(max(np.linalg.det(Jc @ Jc.T), 0.0)))

    def gradient(self, state: RobotState) -> tuple[float, np.ndarray]:
        """(m_kin, dm_kin/dy (n,)) without forming the kinematic Hessian.

        dm/dq_b = m sum_j Bp_j . (ad(J_b) J_j) over the chain columns j > b (pin coordinates),
        Bp = (J J^T)^-1 J S_cols^T; with triple products this is
        w_b . sum_{j>b} (v_j x Bv_j + w_j x Bw_j) + v_b . sum_{j>b} (w_j x Bv_j) (suffix sums).
        """
        Jp = pin.getJointJacobian(self.robot.model, state.data, self.joint_id, WORLD)  # (6, n_pin)
        Jc = Jp @ self._S_cols  # (6, k)
        A = Jc @ Jc.T
        llt = eigenpy.LLT(A)
        if llt.info() != eigenpy.ComputationInfo.Success:
            return 0.0, np.zeros(self.robot.nv)  # singular: m_kin = 0
        m = float(np.prod(np.diag(llt.matrixL())))  # sqrt(det A) = prod(diag(L))
        if m <= 0.0:
            return 0.0, np.zeros(self.robot.nv)
        Bp = llt.solve(Jc) @ self._S_cols.T  # (J J^T)^-1 J S_cols^T, (6, n_pin)
        X = Jp.reshape(2, 3, -1)  # (v, w) x (xyz) x n_pin
        Y = Bp.reshape(2, 3, -1)
        P = np.einsum("ijk,pjn,pkn->ni", LEVI_CIVITA, X, Y)  # v_j x Bv_j + w_j x Bw_j
        Q = np.einsum("ijk,jn,kn->ni", LEVI_CIVITA, X[1], Y[0])  # w_j x Bv_j
        Pc = np.cumsum(P[::-1], axis=0)[::-1] - P  # sum over j > b
        Qc = np.cumsum(Q[::-1], axis=0)[::-1] - Q
        g_pin = np.einsum("in,ni->n", X[1], Pc) + np.einsum("in,ni->n", X[0], Qc)
        return m, m * (g_pin @ self.robot.S)

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        m, grad_m = self.gradient(state)
        x = np.array([m])
        active = m < self.m0
        Jm = grad_m[None, :]  # (1, n), reported also when inactive (for the hierarchy)
        e = min(m - self.m0, 0.0)
        grad = np.array([2.0 * self.k * e])  # dV/dm (3.56)
        k_loc = 2.0 * self.k if active else 0.0
        d = float(mobility_damping(grad_m @ state.M_inv @ grad_m, k_loc, self.xi))
        return make_evaluation(
            self.name,
            x,
            Jm,
            state,
            grad,
            self.k * e * e,
            np.array([[k_loc]]),
            np.array([[d]]),
            abs(e),
            activation=np.array([1.0 if active else 0.0]),
        )
