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

import math

import eigenpy
import numpy as np
import pinocchio as pin

from ..damping import check_damping_ratio
from ..model.robot_model import RobotModel
from ..model.state import LEVI_CIVITA, WORLD, RobotState
from .base import Task, TaskEvaluation, check_positive, new_evaluation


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
        # constant (read-only) K and activation of the active / inactive case
        self._K_active, self._zero11 = np.array([[2.0 * self.k]]), np.zeros((1, 1))
        self._one, self._zero = np.ones(1), np.zeros(1)
        self._zero_row, self._zero_tau = np.zeros((1, robot.nv)), np.zeros(robot.nv)
        for a in (self._K_active, self._zero11, self._one, self._zero, self._zero_row, self._zero_tau):
            a.setflags(False)
        npin = robot.model.nv
        self._suffix = np.tril(np.ones((npin, npin)), -1)  # (R @ suffix)[:, b] = sum_{j > b} R[:, j]
        # Columns that are plain Pinocchio coordinates (the usual case: one arm): J S_cols is a
        # column slice and Bp vanishes outside it, so R is needed on those columns only.
        rows = np.flatnonzero(np.any(self._S_cols != 0.0, axis=1))
        self._pin_cols = None
        if rows.size == self.cols.size and np.array_equal(self._S_cols[rows], np.eye(rows.size)):
            r0 = int(rows[0])
            self._pin_cols = slice(r0, r0 + rows.size) if np.array_equal(rows, np.arange(r0, r0 + rows.size)) else rows
            self._suffix_cols = np.ascontiguousarray(self._suffix[self._pin_cols])

    def measure(self, state: RobotState) -> float:
        """m_kin (3.55)."""
        Jc = state.joint_jacobian_world(self.joint_id)[:, self.cols]
        return float(np.sqrt(max(np.linalg.det(Jc @ Jc.T), 0.0)))

    def gradient(self, state: RobotState) -> tuple[float, np.ndarray]:
        """(m_kin, dm_kin/dy (n,)) without forming the kinematic Hessian.

        dm/dq_b = m sum_j Bp_j . (ad(J_b) J_j) over the chain columns j > b (pin coordinates),
        Bp = (J J^T)^-1 J S_cols^T; with triple products this is
        w_b . sum_{j>b} (v_j x Bv_j + w_j x Bw_j) + v_b . sum_{j>b} (w_j x Bv_j) (suffix sums),
        i.e. dm/dq_b = m J_b . sum_{j>b} R_j with the spatial motion-force cross product
        R_j = J_j x* Bp_j = (w_j x Bv_j, v_j x Bv_j + w_j x Bw_j).  Per cycle: R = X (J (x) Bp)
        (one constant (6, 36) matrix X on the column-wise outer products) and the suffix sums
        as one product with a constant strictly triangular matrix.
        """
        f = self._factor(state)
        return (0.0, np.zeros(self.robot.nv)) if f is None else (f[3], self._gradient(*f))

    def _factor(self, state: RobotState):
        """(J (6, n_pin), its columns Jc (6, k), the Cholesky factorization of Jc Jc^T, m_kin > 0),
        or None where m_kin = 0 (singular)."""
        Jp = pin.getJointJacobian(self.robot.model, state.data, self.joint_id, WORLD)  # (6, n_pin)
        pc = self._pin_cols
        Jc = Jp.dot(self._S_cols) if pc is None else Jp[:, pc]  # (6, k)
        llt = eigenpy.LLT(Jc.dot(Jc.T))
        if llt.info() != _SUCCESS:
            return None
        m = math.prod(llt.matrixL().diagonal().tolist())  # sqrt(det A) = prod(diag(L))
        return (Jp, Jc, llt, m) if m > 0.0 else None

    def _gradient(self, Jp: np.ndarray, Jc: np.ndarray, llt, m: float) -> np.ndarray:
        """dm_kin/dy (n,) from the factorization of ``_factor`` (see ``gradient``)."""
        pc = self._pin_cols
        Bc = llt.solve(Jc)  # (J J^T)^-1 J, (6, k)
        if pc is None:
            Bp = Bc.dot(self._S_cols.T)  # (6, n_pin)
            R = _CROSS_STAR.dot((Jp[:, None, :] * Bp[None, :, :]).reshape(36, -1))  # (6, n_pin): J_j x* Bp_j
            Rs = R.dot(self._suffix)
        else:  # Bp = 0 outside the columns pc: R_j = 0 there
            R = _CROSS_STAR.dot((Jc[:, None, :] * Bc[None, :, :]).reshape(36, -1))  # (6, k)
            Rs = R.dot(self._suffix_cols)
        g_pin = _ONES6.dot(Jp * Rs)  # J_b . sum_{j>b} R_j (column sums)
        return (m * g_pin).dot(self.robot.S)

    def evaluate(self, state: RobotState, jacobian_if_inactive: bool = True) -> TaskEvaluation:
        """The task at ``state``. ``jacobian_if_inactive=False``: above the threshold, where the task
        has no force and no activation, its row is not computed (about half the cost): J and x_dot
        are zero, x = m_kin is exact. Nothing of an inactive row acts: its torque is zero and a
        hierarchy skips rows of activation 0 (for a controller that needs only the torques)."""
        f = self._factor(state)
        if f is None:
            m, grad_m = 0.0, np.zeros(self.robot.nv)
        elif not jacobian_if_inactive and f[3] >= self.m0:
            return self._inactive(f[3])
        else:
            m, grad_m = f[3], self._gradient(*f)
        active = m < self.m0
        Jm = grad_m[None, :]  # (1, n), also when inactive (the lean evaluation above leaves it out)
        e = min(m - self.m0, 0.0)
        f = -2.0 * self.k * e  # -dV/dm (3.56)
        if active:
            w = float(state.M_inv.dot(grad_m).dot(grad_m))  # J M^-1 J^T = 1 / m_red (3.20)
            k_loc = 2.0 * self.k
            d = 2.0 * self.xi * math.sqrt(k_loc / w) if w > 0.0 else 0.0  # (3.23), 1-D
        else:
            k_loc = d = 0.0
        xd = float(grad_m.dot(state.y_dot))
        F = f - d * xd  # (3.57)
        tau = grad_m * F
        xs = np.array([m, xd, F])  # x, x_dot, F as read-only views of one array
        xs.setflags(False)
        x, x_dot, Fa = xs[0:1], xs[1:2], xs[2:3]
        if active:
            K, D, act = self._K_active, np.array([[d]]), self._one
            D.setflags(False)
        else:
            K = D = self._zero11
            act = self._zero
        Jm.setflags(False)
        tau.setflags(False)
        return new_evaluation(self.name, x, Jm, x_dot, Fa, tau, self.k * e * e, abs(e), K, D, act)

    def _inactive(self, m: float) -> TaskEvaluation:
        """The evaluation above the threshold without the row: x = m, J = 0, x_dot = F = tau = 0."""
        x = np.array([m])
        x.setflags(False)
        z = self._zero
        return new_evaluation(self.name, x, self._zero_row, z, z, self._zero_tau, 0.0, 0.0, self._zero11, self._zero11, z)


def _cross_star() -> np.ndarray:
    """(6, 36) X with X (a (x) b) = a x* b = (a_w x b_v, a_v x b_v + a_w x b_w) for a, b in R^6 =
    (v, w) stacked; (a (x) b)[6 i + j] = a_i b_j."""
    X = np.zeros((6, 36))
    for r in range(3):
        for i in range(3):
            for j in range(3):
                eps = LEVI_CIVITA[r, i, j]
                if eps:
                    X[r, 6 * (3 + i) + j] += eps  # a_w x b_v
                    X[3 + r, 6 * i + j] += eps  # a_v x b_v
                    X[3 + r, 6 * (3 + i) + 3 + j] += eps  # a_w x b_w
    X.setflags(False)
    return X


_CROSS_STAR = _cross_star()
_ONES6 = np.ones(6)
_ONES6.setflags(False)
_SUCCESS = eigenpy.ComputationInfo.Success
