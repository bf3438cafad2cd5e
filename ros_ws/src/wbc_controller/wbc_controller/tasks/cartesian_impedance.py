"""Cartesian impedance on a tool frame (3.54, Sec. 7.1, Table 7.1).

Error coordinates (x is SO(3)-valued, so x are error coordinates, not a vector space):

    e_p = R^T (p - p_des)            [m]    translation error in the *tool* frame
    e_r = log3(R_des^T R)            [rad]  rotation vector of the relative rotation (equal in the
                                            tool and the desired frame; no Euler angles)

with Jacobians (v, w: LOCAL tool-frame twist)

    d(e_p)/dt = v + e_p x w                  ->  J_p = J_v + [e_p]x J_w
    d(e_r)/dt = Jlog3(R_des^T R) w           ->  J_r = Jlog3 J_w

so tau = J^T F is exactly the gradient of V(x(y)); singular only at a rotation error of pi.

Per axis i (tool-frame x, y, z translation, then rotation) the potential is quadratic with
stiffness k_i until the spring force reaches the (possibly one-sided or infinite) limit
[F_lo,i, F_hi,i] (F_lo <= 0 <= F_hi) and linear beyond, so the spring force is
clip(-k_i e_i, F_lo,i, F_hi,i) = -dV/de_i.  The total force (spring + damping) is clipped again,
so the commanded tool-frame force/torque respects the limits exactly for any pose error and
velocity (Table 7.1, e.g. window wiper x in [-inf, +10] N).  Damping: double diagonalization of
the reflected inertia (J M^-1 J^T)^-1 and the nominal stiffness (3.23), in the diagonal-stiffness
form of ``DiagonalStiffnessDamping`` (one symmetric 6x6 eigendecomposition per cycle).
The Jacobian is one 6x6 product J = T J_local with T = [[I, [e_p]x], [0, Jlog3]].

A target that moves (a trajectory x_des(t), given with its velocity) adds its own part to the
error rate: x_dot = J y_dot - (R^T v_des ; Jlog3 R^T w_des), R the tool's rotation, v_des, w_des
its world-frame velocity. The damping acts on that error rate, the tracking form of (3.54) that
Sec. 2.2.1 points to: a fixed target gives -D J y_dot exactly, while along a stroke the damping
no longer drags the tool back (nor, through the off-diagonal terms of D, off the surface it
presses on).

With ``feedforward`` the task adds the tracking feed-forward Sec. 2.2.1 points to ("a feed-forward
term taking x_des_ddot(t) and the corresponding reflected inertia into account"), in the passive
form of the tracking impedance: with nu the LOCAL twist of the tool, Lambda = (J M^-1 J^T)^-1 its
reflected inertia and mu = Lambda (J M^-1 C - J_dot) J^+ (J^+ = M^-1 J^T Lambda) its Coriolis term,

    tau_ff = J^T (Lambda nu_dot_des + mu nu_des),

so the tool's task-space dynamics Lambda nu_dot + mu nu = F (for a motion without null-space
velocity; a null-space velocity adds its coupling term as in the regulation case) become
Lambda e_dot + mu e = F for the twist error e = nu - nu_des: the impedance acts on the tracking
error, and Lambda_dot - 2 mu is skew also with the dynamically consistent J^+ (it equals
Lambda J_dot J^+ - its transpose plus J^+^T (M_dot - 2 C) J^+), so the error storage keeps the
structure of the plain impedance's. A fixed target gives tau_ff = 0, the regulation case of (3.54)
unchanged. Along a stroke on a surface it keeps the tool's own inertia and Coriolis forces, which
the tangential motion couples into the pressing direction through the off-diagonal terms of Lambda
and mu, out of the contact force. ``F`` stays the impedance force (within its limits); tau_ff is
added to the torque.

A held tool (Table 7.1: stiffness and limits along the TOOL axes, about the tool's origin) is a
constant ``tcp`` transform of the tool frame in the model frame: the task then controls
oMt = oMf tcp, with the LOCAL twist of the tool frame Ad(tcp^-1) J_local(f).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..damping import DiagonalStiffnessDamping, check_damping_ratio
from ..model.errors import ConfigError
from ..model.robot_model import RobotModel
from ..model.state import LOCAL, RobotState
from .base import Task, TaskEvaluation, as_vector, new_evaluation


def _limits(value, key: str) -> tuple[np.ndarray, np.ndarray]:
    """(3, 2) or scalar/(3,) symmetric limits -> (lo, hi) with lo <= 0 <= hi."""
    if value is None:
        return np.full(3, -np.inf), np.full(3, np.inf)
    a = np.array(value, dtype=float)
    if a.ndim <= 1:
        hi = as_vector(a, 3, key, allow_inf=True)
        lo = -hi
    elif a.shape == (3, 2):
        lo, hi = a[:, 0].copy(), a[:, 1].copy()
    else:
        raise ConfigError(key, f"expected a scalar, 3 values or 3 [lower, upper] pairs, got {value!r}")
    if np.any(np.isnan(lo) | np.isnan(hi)) or np.any(lo > 0.0) or np.any(hi < 0.0) or np.any(lo >= hi):
        raise ConfigError(key, f"limits must satisfy lower <= 0 <= upper, lower < upper; got {value!r}")
    return lo, hi


def saturated_quadratic(e: np.ndarray, k: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Per-axis potential V_i [J] and spring force f_i = -dV/de_i = clip(-k_i e_i, lo_i, hi_i).

    Quadratic 1/2 k e^2 inside, continued linearly (C^1) where the spring force would leave
    [lo, hi]; infinite limits give the plain quadratic.  One closed form covers both branches:
    V_i = -f_i e_i - f_i^2 / (2 k_i) (= 1/2 k e^2 for f = -k e; for f = lim it is the tangent
    1/2 k e_b^2 - lim (e - e_b) at the saturation point e_b = -lim / k).
    """
    f = np.minimum(np.maximum(-k * e, lo), hi)
    return -f * e - 0.5 * f * f / k, f


class CartesianImpedance(Task):
    """6-D Cartesian impedance of ``frame`` towards a desired pose (3.54).

    Args:
        robot: the robot model.
        frame: tool frame (alias from ``tool_frames`` or a model frame name).
        stiffness_translation: (3,) [N/m] along the tool x, y, z axes.
        stiffness_rotation: (3,) [Nm/rad] about the tool axes.
        damping_ratio: xi [-] for the double diagonalization.
        force_limits: None (unlimited), scalar/(3,) symmetric [N], or (3, 2) [[lo, hi], ...] with
            +-inf allowed, in the tool frame.
        torque_limits: same for the torques [Nm].
        name: task name.
        tcp: pose of the controlled tool frame in ``frame`` (a held tool); None = ``frame`` itself.
        feedforward: add the tracking feed-forward of a moving target (module doc).
    """

    def __init__(
        self,
        robot: RobotModel,
        frame: str,
        stiffness_translation=(500.0, 500.0, 500.0),
        stiffness_rotation=(30.0, 30.0, 30.0),
        damping_ratio: float = 0.7,
        force_limits=None,
        torque_limits=None,
        name: str | None = None,
        tcp: pin.SE3 | None = None,
        feedforward: bool = False,
    ) -> None:
        self.name = name or f"cartesian_{frame}"
        self.robot = robot
        self.frame_id = robot.frame_id(frame, key=f"{self.name}.frame")
        if tcp is not None and not (np.all(np.isfinite(tcp.homogeneous))
                                    and np.allclose(tcp.rotation.T @ tcp.rotation, np.eye(3), atol=1e-9)
                                    and np.linalg.det(tcp.rotation) > 0.0):
            raise ConfigError(f"{self.name}.tcp", f"expected a finite rigid transform, got {tcp}")
        self.tcp = None if tcp is None or tcp.isIdentity(1e-15) else pin.SE3(tcp)
        self._Ad_tcp_inv = None if self.tcp is None else self.tcp.inverse().action  # LOCAL twist f -> tool
        kt = as_vector(stiffness_translation, 3, f"{self.name}.stiffness_translation")
        kr = as_vector(stiffness_rotation, 3, f"{self.name}.stiffness_rotation")
        if np.any(kt <= 0.0) or np.any(kr <= 0.0):
            raise ConfigError(f"{self.name}.stiffness", "stiffnesses must be > 0")
        self.k = np.concatenate([kt, kr])
        self.K = np.diag(self.k)
        self.K.setflags(False)
        self.xi = check_damping_ratio(damping_ratio, f"{self.name}.damping_ratio")
        flo, fhi = _limits(force_limits, f"{self.name}.force_limits")
        tlo, thi = _limits(torque_limits, f"{self.name}.torque_limits")
        self.lo = np.concatenate([flo, tlo])
        self.hi = np.concatenate([fhi, thi])
        self._neg_k = -self.k
        self._limited = bool(np.any(np.isfinite(self.lo)) or np.any(np.isfinite(self.hi)))  # else clip = identity
        self._half_inv_k = 0.5 / self.k
        self._damping = DiagonalStiffnessDamping(self.k, self.xi)
        self._T0 = np.eye(6)  # T = [[I, [e_p]x], [0, Jlog3]] (filled per cycle)
        self._target = pin.SE3.Identity()
        self._target_velocity: np.ndarray | None = None  # (6,) world-frame v, w of the target; None = fixed
        self._target_acceleration: np.ndarray | None = None  # (6,) world-frame a, alpha; None = zero
        self.feedforward = bool(feedforward)

    @property
    def target(self) -> pin.SE3:
        """Desired pose of the tool frame in world (a copy)."""
        return pin.SE3(self._target)

    def set_target(self, transform_world_target: pin.SE3, velocity=None, acceleration=None) -> None:
        """Set the desired tool pose (copied in) and, for a moving target, its (6,) world-frame linear
        [m/s] and angular [rad/s] velocity and its (6,) linear [m/s^2] and angular [rad/s^2]
        acceleration (used by the feed-forward only); None or zeros = a fixed target / no acceleration."""
        self._target = pin.SE3(transform_world_target)
        self._target_velocity = self._vector6(velocity, "velocity")
        self._target_acceleration = self._vector6(acceleration, "acceleration")

    def _vector6(self, value, what: str) -> np.ndarray | None:
        if value is None:
            return None
        v = np.array(value, dtype=float)
        if v.shape != (6,) or not np.all(np.isfinite(v)):
            raise ValueError(f"{self.name}: target {what} must be 6 finite values, got {value!r}")
        return v if np.any(v) else None

    def pose(self, state: RobotState) -> pin.SE3:
        """World pose of the controlled (tool) frame at ``state`` (a copy)."""
        oMf = state.frame_pose(self.frame_id)
        return oMf if self.tcp is None else oMf * self.tcp

    def set_target_from_state(self, state: RobotState) -> None:
        """Desired pose = current pose (zero error)."""
        self._target = self.pose(state)
        self._target_velocity = self._target_acceleration = None

    def _feedforward_torque(self, state: RobotState, Jl: np.ndarray, R: np.ndarray) -> np.ndarray:
        """J^T (Lambda nu_dot_des + mu nu_des) in the LOCAL tool frame of rotation ``R`` (module doc)."""
        vel, acc = self._target_velocity, self._target_acceleration
        vx, vy, vz = (0.0, 0.0, 0.0) if vel is None else vel[:3].dot(R).tolist()  # R^T v: desired LOCAL twist
        wx, wy, wz = (0.0, 0.0, 0.0) if vel is None else vel[3:].dot(R).tolist()
        ax, ay, az = (0.0, 0.0, 0.0) if acc is None else acc[:3].dot(R).tolist()
        bx, by, bz = (0.0, 0.0, 0.0) if acc is None else acc[3:].dot(R).tolist()
        # d/dt (R^T p_dot) = R^T p_ddot - w_l x v_l: the desired LOCAL (body) acceleration
        nu_dot_des = np.array((ax - (wy * vz - wz * vy), ay - (wz * vx - wx * vz), az - (wx * vy - wy * vx), bx, by, bz))
        JMi, llt = state.reflected_inertia_solver(Jl)  # one Cholesky of Lambda^-1 for both solves
        if vel is not None:  # + mu nu_des = Lambda (J M^-1 C - J_dot) J^+ nu_des
            dJ = state.frame_jacobian_time_variation(self.frame_id, LOCAL)
            if self._Ad_tcp_inv is not None:
                dJ = self._Ad_tcp_inv.dot(dJ)
            u = JMi.T.dot(llt.solve(np.array((vx, vy, vz, wx, wy, wz))))  # J^+ nu_des = M^-1 J^T Lambda nu_des
            nu_dot_des += JMi.dot(state.coriolis_product(u)) - dJ.dot(u)
        return llt.solve(nu_dot_des).dot(Jl)

    def evaluate(self, state: RobotState) -> TaskEvaluation:
        oMf = state.data.oMf[self.frame_id]
        rel = self._target.actInv(oMf if self.tcp is None else oMf * self.tcp)  # (R_des^T R, R_des^T (p - p_des))
        R_e = rel.rotation
        e_p = rel.translation.dot(R_e)  # R_e^T R_des^T (p - p_des) = R^T (p - p_des)
        e_r = pin.log3(R_e)
        Jl = state.frame_jacobian(self.frame_id, LOCAL)  # (6, n): v, w in the tool frame
        if self._Ad_tcp_inv is not None:
            Jl = self._Ad_tcp_inv.dot(Jl)  # the held tool's frame
        ex, ey, ez = e_p.tolist()
        T = self._T0.copy()
        T[0, 4], T[0, 5], T[1, 3], T[1, 5], T[2, 3], T[2, 4] = -ez, ey, ez, -ex, -ey, ex  # [e_p]x
        T[3:, 3:] = pin.Jlog3(R_e)
        J = T.dot(Jl)  # (J_v + [e_p]x J_w ; Jlog3 J_w)
        er = e_r.tolist()
        x = np.array((ex, ey, ez, *er))  # (e_p, e_r)
        f_spring = self._neg_k * x  # saturated_quadratic: clip(-k e, lo, hi)
        if self._limited:
            f_spring = np.minimum(np.maximum(f_spring, self.lo), self.hi)
        V = -float(f_spring.dot(x + self._half_inv_k * f_spring))  # sum of -f e - f^2 / (2 k)
        D = self._damping(J.dot(state.M_inv).dot(J.T))  # (3.23) on Lambda = (J M^-1 J^T)^-1
        x_dot = J.dot(state.y_dot)
        if self._target_velocity is not None:  # the error rate of a moving target (see the module doc)
            Rt = (self._target.rotation @ R_e).T  # world -> tool
            x_dot[:3] -= Rt.dot(self._target_velocity[:3])
            x_dot[3:] -= T[3:, 3:].dot(Rt.dot(self._target_velocity[3:]))
        F = f_spring - D.dot(x_dot)
        if self._limited:
            F = np.minimum(np.maximum(F, self.lo), self.hi)
        tau = F.dot(J)  # J^T F
        if self.feedforward and (self._target_velocity is not None or self._target_acceleration is not None):
            tau = tau + self._feedforward_torque(state, Jl, self._target.rotation @ R_e)
        x.setflags(False)
        J.setflags(False)
        x_dot.setflags(False)
        F.setflags(False)
        tau.setflags(False)
        D.setflags(False)
        return new_evaluation(
            self.name,
            x,
            J,
            x_dot,
            F,
            tau,
            V,
            math.sqrt(ex * ex + ey * ey + ez * ez) + math.sqrt(er[0] * er[0] + er[1] * er[1] + er[2] * er[2]),  # [m] + [rad]
            self.K,
            D,
            None,
        )
