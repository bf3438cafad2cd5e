"""Per-cycle robot state: kinematics and dynamics computed once, shared by all tasks.

One ``RobotState`` per control cycle (2.6): M(y) y_ddot + C(y, y_dot) y_dot + g(y) = tau + tau_ext,
with C from the Christoffel symbols so that M_dot = C + C^T (2.7).  Everything is expressed in the
generalized coordinates y of :class:`~wbc_controller.model.robot_model.RobotModel`; arrays handed
out are read-only.  C, frame Jacobians, kinematic Hessians and collision distances are computed
lazily (first request) and cached for the cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import eigenpy
import numpy as np
import pinocchio as pin

from .errors import StateError
from .robot_model import RobotModel

LOCAL = pin.ReferenceFrame.LOCAL
WORLD = pin.ReferenceFrame.WORLD
LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_WORLD_CONVENTION = pin.Convention.WORLD


def _ro(a: np.ndarray) -> np.ndarray:
    a.setflags(False)
    return a


# Levi-Civita tensor: np.einsum("ijk,nj,nk->ni", LEVI_CIVITA, a, b) = rows of a x b (faster than
# np.cross for small arrays, whose axis handling dominates)
LEVI_CIVITA = np.zeros((3, 3, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    LEVI_CIVITA[_i, _j, _k], LEVI_CIVITA[_i, _k, _j] = 1.0, -1.0
LEVI_CIVITA.setflags(False)


_ONES3 = np.ones(3)
_ONES3.setflags(False)


def skew(p: np.ndarray) -> np.ndarray:
    """[p]x such that skew(p) @ w = p x w."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


_new = object.__new__


@dataclass(frozen=True)
class CollisionDistances:
    """Collision-model pairs with distance below the query threshold (Sec. 3.1.1).

    Attributes:
        pair_index: (k,) indices into ``geom_model.collisionPairs``.
        distance: (k,) signed distances d_(i,j) [m] (negative = penetration) (3.4).
        point_a, point_b: (k, 3) witness points x_i, x_j in world [m].
        direction: (k, 3) unit collision direction e from x_i to x_j (3.5).
        n_checked: number of pairs the narrow phase of this cycle evaluated (after the broad phase).
        points: (2k, 3) the witness points interleaved, rows 2p, 2p+1 = x_i, x_j of pair p
            (point_a, point_b are views of it); None if not given.
    """

    pair_index: np.ndarray
    distance: np.ndarray
    point_a: np.ndarray
    point_b: np.ndarray
    direction: np.ndarray
    n_checked: int
    points: np.ndarray | None = None


def _collisions(pair_index, distance, points, direction, n_checked) -> CollisionDistances:
    """``CollisionDistances`` from read-only arrays without the frozen dataclass' per-field setattr."""
    cd = _new(CollisionDistances)
    cd.__dict__.update(pair_index=pair_index, distance=distance, point_a=points[0::2], point_b=points[1::2],
                       direction=direction, n_checked=n_checked, points=points)
    return cd


_base_inertia_cache: tuple = (None, None)  # (the last base_inertia tuple given, its validated array)


def _base_inertia(value, nb: int) -> np.ndarray:
    """``base_inertia`` as a read-only (nb,) array of finite values > 0; a controller passes the same
    tuple every cycle, which is validated once (the numpy checks cost ~15 us a cycle)."""
    global _base_inertia_cache
    key, cached = _base_inertia_cache  # one read: another thread may replace the pair, never half of it
    if value is key and cached.shape == (nb,):
        return cached
    m = np.array(value, dtype=float).reshape(-1)
    if nb == 0 or m.shape != (nb,) or not (np.all(np.isfinite(m)) and np.all(m > 0.0)):
        raise StateError(f"base_inertia: expected {nb} finite values > 0 for the planar base, got {value!r}")
    m.setflags(False)
    if isinstance(value, tuple) and all(type(v) in (float, int) for v in value):  # immutable: recognised by identity
        _base_inertia_cache = (value, m)
    return m


class RobotState:
    """Kinematics/dynamics of ``robot`` at (y [m|rad], y_dot [m/s|rad/s]).

    Attributes (all read-only numpy arrays):
        y, y_dot: (n,) generalized coordinates and velocities.
        q_pin, v_pin: Pinocchio configuration/velocity of the reduced model.
        M: (n, n) inertia the control law shapes: S^T M S [kg, kg m, kg m^2], or with
            ``base_inertia`` the closed-loop inertia of a velocity-controlled base (see below).
        C: (n, n) Christoffel Coriolis/centrifugal matrix of M (S^T C S without ``base_inertia``).
        g: (n,) gravity torques S^T g [N, Nm].
        M_inv: (n, n) inverse of M (one Cholesky per cycle, shared by every task).
        M_cholesky: (n, n) lower Cholesky factor L of M = L L^T (the same factorization).
        M_physical, C_physical: S^T M S and S^T C S of the robot (M, C themselves without
            ``base_inertia``).
        data: the Pinocchio ``Data`` holding the computed kinematics (do not modify): joint
            placements oMi, frame placements oMf, joint Jacobians J (WORLD), M, g of the
            Pinocchio model (C of the last ``C`` or ``C_physical`` read).  (Not filled: nle, centroidal quantities,
            energies -- call the Pinocchio algorithm on your own Data if you need them.)

    ``base_inertia`` (n_base,) [kg, kg, kg m^2]: the planar base is velocity-controlled through the
    admittance (5.1) and the upper body gets the coupling compensation (5.14). The closed loop is
    then (5.16) with M_bar = diag(M_adm, M_qq) -- no coupling, the admittance's constant inertia for
    the base -- and C_bar = diag(0, C_qq(q, q_dot)), its Christoffel matrix (M_qq depends on q only).
    Sec. 5.2 and Ch. 4 are applied to that system (Sec. 5.3), so the reflected inertias of the
    tasks (their damping design) use M_bar, not the physical M with its coupling M_qr that the
    compensation removed. (The whole-body controller's projectors take M_bar with the base
    standing; see ``whole_body.STANDING_BASE``.)
    """

    def __init__(
        self,
        robot: RobotModel,
        y: np.ndarray,
        y_dot: np.ndarray,
        data: pin.Data | None = None,
        geom_data: pin.GeometryData | None = None,
        base_inertia=None,
    ) -> None:
        n = robot.nv
        y = np.array(y, dtype=float)  # copies: the caller keeps its arrays
        y_dot = np.array(y_dot, dtype=float)
        if y.ndim != 1 or y_dot.ndim != 1:
            y, y_dot = y.reshape(-1), y_dot.reshape(-1)
        if y.shape != (n,) or y_dot.shape != (n,):
            raise StateError(f"expected y, y_dot of size {n}, got {y.shape} and {y_dot.shape}")
        if not math.isfinite(y.dot(y) + y_dot.dot(y_dot)):
            raise StateError("non-finite entries in y or y_dot")
        y.setflags(False)
        y_dot.setflags(False)
        self.robot = robot
        self.y, self.y_dot = y, y_dot
        model = robot.model
        if data is None:  # the robot's scratch Data: this state is valid until the next one
            data, geom_data = robot._data, robot._geom_data
            robot._cycle += 1
            self._cycle = robot._cycle
        else:
            self._cycle = None
        self.data = data
        self._geom_data = geom_data
        S = robot.S
        q = S.dot(y) + robot.s0
        v = S.dot(y_dot)
        q.setflags(False)
        v.setflags(False)
        self.q_pin, self.v_pin = q, v
        # One pass each, all in C++ (the minimal set for what the tasks read):
        # * crba (WORLD convention): placements oMi, joint Jacobians data.J (WORLD) and M; the
        #   Python binding returns M symmetrized;
        # * computeGeneralizedGravity: g;  * updateFramePlacements: oMf of every frame;
        # * the Christoffel C (2.7) only when read (property ``C``).
        # (computeAllTerms would add nle, centroidal terms, energies that nothing reads.)
        Mp = pin.crba(model, data, q, _WORLD_CONVENTION)
        gp = pin.computeGeneralizedGravity(model, data, q)
        pin.updateFramePlacements(model, data)
        ST = robot._ST
        M = ST.dot(Mp).dot(S)  # ndarray.dot: ~2x less overhead than @ for small matrices
        g = ST.dot(gp)
        M_phys = M
        self._n_bar = 0
        if base_inertia is not None:  # (5.16): M_bar = diag(M_adm, M_qq)
            nb = robot.n_base
            m = _base_inertia(base_inertia, nb)
            M = M_phys.copy()
            M[:nb, :] = 0.0
            M[:, :nb] = 0.0
            M.flat[0:nb * (n + 1):n + 1] = m  # the diagonal's first nb entries (fancy indexing costs ~7 us more)
            self._n_bar = nb
        # M is SPD: one Cholesky per cycle, shared by every task (3.20: "inverting the joint
        # inertia matrix has to be done only once per sample time") and by the hierarchy
        self._llt = eigenpy.LLT(M)
        M_inv = self._llt.solve(robot._eye)
        for a in (M, M_phys, g, M_inv):
            a.setflags(False)
        self.M, self.g, self.M_inv, self.M_physical = M, g, M_inv, M_phys
        self._C = self._C_phys = self._L = None
        self._frame_J: dict[tuple[int, int], np.ndarray] = {}
        self._frame_dJ: dict[tuple[int, int], np.ndarray] = {}
        self._joint_J: dict[int, np.ndarray] = {}
        self._collisions: dict[float, CollisionDistances] = {}
        self._collision_rows: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._collision_sel: dict[float, tuple[float, np.ndarray]] = {}

    @property
    def C(self) -> np.ndarray:
        """(n, n) Christoffel Coriolis/centrifugal matrix of M (2.7), computed on first read: S^T C S,
        or with ``base_inertia`` C_bar = diag(0, C_qq) -- the physical Christoffel matrix at the
        velocity with the base at rest, whose qq block has exactly the symbols of M_qq(q)."""
        C = self._C
        if C is None:
            nb = self._n_bar
            if nb == 0:
                C = self._C = self.C_physical
            else:
                y_dot_q = self.y_dot.copy()
                y_dot_q[:nb] = 0.0
                C = self._coriolis(self.robot.S.dot(y_dot_q))
                C[:nb, :] = 0.0
                C[:, :nb] = 0.0
                self._C = _ro(C)
        return C

    @property
    def C_physical(self) -> np.ndarray:
        """(n, n) Christoffel Coriolis/centrifugal matrix S^T C S of the robot (2.7), on first read."""
        C = self._C_phys
        if C is None:
            C = self._C_phys = _ro(self._coriolis(self.v_pin))
        return C

    def _coriolis(self, v_pin: np.ndarray) -> np.ndarray:
        fresh = self._cycle is None or self._cycle == self.robot._cycle
        # computeCoriolisMatrix also rewrites oMi and J: of this state's q into its own Data
        # (same values), never into the Data a newer state owns
        data = self.data if fresh else self.robot.model.createData()
        pin.computeCoriolisMatrix(self.robot.model, data, self.q_pin, v_pin)
        return self.robot._ST.dot(data.C).dot(self.robot.S)

    def coriolis_product(self, u: np.ndarray, physical: bool = False) -> np.ndarray:
        """(n,) C(y, y_dot) u of this state's C (C_bar with ``base_inertia``; the robot's own
        ``C_physical`` with ``physical=True``) without forming C: the Christoffel form is symmetric,
        C(v) u = C(u) v, so C(v) u = (h(v + u) - h(v - u)) / 4 with h(v) = C(v) v from two RNEA
        passes (gravity cancels; base velocities zeroed for C_bar)."""
        robot = self.robot
        u = np.asarray(u, dtype=float)
        nb = 0 if physical else self._n_bar
        if nb:
            v, u = self.y_dot.copy(), u.copy()
            v[:nb] = u[:nb] = 0.0
            v_pin = robot.S.dot(v)
        else:
            v_pin = self.v_pin  # S y_dot
        su = robot.S.dot(u)
        model, data, zero = robot.model, robot._aux_data, robot._zero_v_pin
        h_plus = pin.rnea(model, data, self.q_pin, v_pin + su, zero)  # rnea returns a copy of data.tau
        h_minus = pin.rnea(model, data, self.q_pin, v_pin - su, zero)
        out = robot._ST.dot(h_plus - h_minus) * 0.25
        if nb:
            out[:nb] = 0.0
        return out

    @property
    def M_cholesky(self) -> np.ndarray:
        """(n, n) lower Cholesky factor L of M = L L^T (the factorization behind ``M_inv``)."""
        L = self._L
        if L is None:
            L = self._L = _ro(self._llt.matrixL())
        return L

    def check_fresh(self) -> None:
        """Raise StateError if a newer state reused the robot's scratch Data this state reads."""
        if self._cycle is not None and self._cycle != self.robot._cycle:
            raise StateError(
                "stale RobotState: a newer state reused the robot's scratch Data; "
                "pass data=robot.model.createData() to keep several states alive"
            )

    # ------------------------------------------------------------------ kinematics

    def frame_pose(self, frame: str | int) -> pin.SE3:
        """Pose oMf of ``frame`` in world (a copy)."""
        self.check_fresh()
        fid = frame if isinstance(frame, int) else self.robot.frame_id(frame)
        return pin.SE3(self.data.oMf[fid])

    def frame_jacobian(self, frame: str | int, reference_frame=LOCAL_WORLD_ALIGNED) -> np.ndarray:
        """(6, n) frame Jacobian J S w.r.t. y_dot; rows (v [m/s], omega [rad/s]) in ``reference_frame``."""
        if self._cycle is not None and self._cycle != self.robot._cycle:
            self.check_fresh()
        key = (frame, reference_frame)
        J = self._frame_J.get(key)
        if J is None:
            fid = frame if isinstance(frame, int) else self.robot.frame_id(frame)
            J = pin.getFrameJacobian(self.robot.model, self.data, fid, reference_frame).dot(self.robot.S)
            J.setflags(False)
            self._frame_J[key] = J
        return J

    def frame_jacobian_time_variation(self, frame: str | int, reference_frame=LOCAL_WORLD_ALIGNED) -> np.ndarray:
        """(6, n) time derivative J_dot(y, y_dot) of :meth:`frame_jacobian` along this state's velocity
        (Pinocchio's computeJointJacobiansTimeVariation, one pass per frame on first read)."""
        self.check_fresh()
        key = (frame, reference_frame)
        dJ = self._frame_dJ.get(key)
        if dJ is None:
            fid = frame if isinstance(frame, int) else self.robot.frame_id(frame)
            # rewrites oMi and J of this state's q into its Data (same values) and fills dJ
            pin.computeJointJacobiansTimeVariation(self.robot.model, self.data, self.q_pin, self.v_pin)
            dJ = self._frame_dJ[key] = _ro(
                pin.getFrameJacobianTimeVariation(self.robot.model, self.data, fid, reference_frame).dot(self.robot.S))
        return dJ

    def frame_velocity(self, frame: str | int, reference_frame=LOCAL_WORLD_ALIGNED) -> np.ndarray:
        """(6,) spatial velocity of ``frame`` (v, omega) in ``reference_frame``."""
        return self.frame_jacobian(frame, reference_frame) @ self.y_dot

    def joint_jacobian_world(self, joint_id: int) -> np.ndarray:
        """(6, n) Jacobian of Pinocchio joint ``joint_id`` in the WORLD convention, w.r.t. y_dot."""
        self.check_fresh()
        J = self._joint_J.get(joint_id)
        if J is None:
            J = _ro(pin.getJointJacobian(self.robot.model, self.data, joint_id, WORLD) @ self.robot.S)
            self._joint_J[joint_id] = J
        return J

    def point_jacobian(self, joint_id: int, p_world: np.ndarray) -> np.ndarray:
        """(3, n) Jacobian of a point rigidly attached to joint ``joint_id`` at ``p_world`` [m] (3.15)."""
        J = self.joint_jacobian_world(joint_id)
        return J[:3] - skew(p_world) @ J[3:]

    def kinematic_hessian(self, joint_id: int) -> np.ndarray:
        """(6, n, n) H[:, a, b] = d J[:, a] / d y_b of the WORLD Jacobian of joint ``joint_id``.

        For scalar joints along one chain, d J_j / d q_k = ad(J_k) J_j (spatial cross product
        (w_k x v_j + v_k x w_j, w_k x w_j)) for k < j and 0 otherwise; mapped to y by S.
        """
        self.check_fresh()
        J = pin.getJointJacobian(self.robot.model, self.data, joint_id, WORLD)  # (6, n_pin)
        v, w = J[:3].T, J[3:].T  # (n_pin, 3)
        Hv = np.cross(w[None, :, :], v[:, None, :]) + np.cross(v[None, :, :], w[:, None, :])  # [j, k, 3]
        Hw = np.cross(w[None, :, :], w[:, None, :])
        H = np.concatenate([Hv, Hw], axis=2) * self.robot._strict_lower[:, :, None]  # k < j
        S = self.robot.S
        return np.einsum("jki,ja,kb->iab", H, S, S, optimize=True)

    # ------------------------------------------------------------------ dynamics helpers

    def reflected_inertia(self, J: np.ndarray, regularization: float = 1e-9) -> np.ndarray:
        """(m, m) task-space inertia Lambda = (J M^-1 J^T)^-1 (cf. (3.20)).

        Near kinematic singularities J M^-1 J^T is regularized by ``regularization`` * its trace
        (damped inverse), so Lambda stays finite and positive definite.
        """
        _, llt = self.reflected_inertia_solver(J, regularization)
        return llt.solve(np.eye(J.shape[0]))

    def reflected_inertia_solver(self, J: np.ndarray, regularization: float = 1e-9):
        """(J M^-1, Cholesky of the regularized J M^-1 J^T): ``llt.solve(x)`` = Lambda x without forming
        Lambda (the damped inverse of :meth:`reflected_inertia`)."""
        JMi = J.dot(self.M_inv)
        A = JMi.dot(J.T)
        m = A.shape[0]
        eps = regularization * max(float(A.trace()) / max(m, 1), 1e-12)
        return JMi, eigenpy.LLT(A + eps * np.eye(m))

    # ------------------------------------------------------------------ collision model

    @property
    def geom_data(self) -> pin.GeometryData:
        if self._geom_data is None:
            self._geom_data = self.robot.create_geometry_data()
        return self._geom_data

    def collision_distances(self, d_max: float) -> CollisionDistances:
        """All active collision pairs with d < ``d_max`` [m], with witness points (3.4, 3.5).

        One narrow phase per cycle: at the larger of ``d_max`` and the robot's announced
        ``collision_query_distance``; smaller queries select their pairs from it (same pairs,
        distances and points as a query of their own).  Cached per ``d_max``.
        """
        self.check_fresh()
        res = self._collisions.get(d_max)
        if res is None:
            d_q = max(d_max, self.robot.collision_query_distance)
            full = self._collisions.get(d_q)
            if full is None:
                full = self._collisions[d_q] = self._narrow_phase(d_q)
            res = full
            if d_q != d_max:
                sel = (full.distance < d_max).nonzero()[0]
                self._collision_sel[d_max] = (d_q, sel)
                if not sel.size:
                    res = _empty_collisions(full.n_checked)
                elif sel.size != full.distance.size:
                    res = _collisions(_ro(full.pair_index[sel]), _ro(full.distance[sel]),
                                      _ro(full.points.reshape(-1, 6)[sel].reshape(-1, 3)),
                                      _ro(full.direction[sel]), full.n_checked)
            self._collisions[d_max] = res
        return res

    def _narrow_phase(self, d_max: float) -> CollisionDistances:
        """Volume placements are updated in C++ from the kinematics of this cycle.  Broad phase
        (temporal, conservative): the robot keeps every pair's last exact distance d_p and the
        bound W_p . |q - q_last| accumulated since (``RobotModel.pair_lipschitz``); only pairs with
        d_p - bound < d_max call coal's GJK distance (one C++ call each) and refresh d_p.  At
        1 kHz this is the pairs near d0 plus the few whose bound ran out."""
        robot, gd = self.robot, self.geom_data
        gm = robot.geom_model
        pin.updateGeometryPlacements(robot.model, self.data, gm, gd)
        if robot.pair_geoms.shape[0] == 0:
            return _EMPTY
        cache = robot._collision_cache
        q = self.q_pin
        if cache.q is not None:
            cache.bound += robot.pair_lipschitz.dot(np.abs(q - cache.q))
        cache.q = q
        cand = (cache.d - cache.bound < d_max).nonzero()[0]  # the method: no Python wrapper of np.flatnonzero
        cand_l = cand.tolist()
        if not cand_l:
            return _EMPTY
        cache.bound[cand] = 0.0
        compute = pin.computeDistance
        results = [compute(gm, gd, k) for k in cand_l]  # coal GJK, one C++ call per candidate
        d_new = [r.min_distance for r in results]
        cache.d[cand] = d_new
        inside = [i for i, dk in enumerate(d_new) if dk < d_max]
        if len(inside) == len(cand_l):
            rs, dist_l, idx = results, d_new, cand
        elif inside:
            rs, dist_l = [results[i] for i in inside], [d_new[i] for i in inside]
            idx = np.array([cand_l[i] for i in inside])
        else:
            return _empty_collisions(len(cand_l))
        pts = np.array([p for r in rs for p in (r.getNearestPoint1(), r.getNearestPoint2())])  # (2k, 3): x_i, x_j
        diff = pts[1::2] - pts[0::2]
        nd = np.sqrt((diff * diff).dot(_ONES3))  # |x_j - x_i|
        if min(dist_l) > 1e-9 and nd.min() > 1e-12:
            e = diff / nd[:, None]  # (3.5)
        else:  # touching/penetrating pairs: coal's normal (from o1 to o2) instead of (x_j - x_i) / |.|
            bad = [r for r, (dk, n_) in enumerate(zip(dist_l, nd.tolist())) if dk <= 1e-9 or n_ <= 1e-12]
            nd[bad] = 1.0
            e = diff / nd[:, None]
            for r in bad:
                e[r] = rs[r].normal
        return _collisions(_ro(idx), _ro(np.array(dist_l)), _ro(pts), _ro(e), len(cand_l))

    def collision_rows(self, d_max: float) -> tuple[CollisionDistances, np.ndarray, np.ndarray]:
        """(pairs, J_d, w) of ``collision_distances(d_max)``: J_d (k, n) with d_dot = J_d y_dot, the
        difference of the collision-direction Jacobians J_j - J_i of both witness points (3.17),
        (3.18), and w (k,) = J_i M^-1 J_i^T + J_j M^-1 J_j^T = 1/m_i + 1/m_j (3.20).  Computed once
        per cycle for the shared narrow phase, selected for smaller ``d_max``; read-only."""
        cd = self.collision_distances(d_max)
        rows = self._collision_rows.get(d_max)
        if rows is None:
            d_q, sel = self._collision_sel.get(d_max, (d_max, None))
            if sel is None or not sel.size:
                rows = self._pair_rows(cd)
            else:
                full = self._collision_rows.get(d_q)
                if full is None:
                    full = self._collision_rows[d_q] = self._pair_rows(self._collisions[d_q])
                rows = full if sel.size == full[1].size else (_ro(full[0][sel]), _ro(full[1][sel]))
            self._collision_rows[d_max] = rows
        return cd, rows[0], rows[1]

    def _pair_rows(self, cd: CollisionDistances) -> tuple[np.ndarray, np.ndarray]:
        robot = self.robot
        k = cd.distance.size
        if k == 0:
            return robot._no_rows, _Z0
        # Both witness points of every pair, interleaved: rows 2p, 2p+1 = x_i, x_j of pair p.
        E = cd.direction.repeat(2, axis=0)  # (2k, 3)
        # e^T (J_v - [p]x J_w) = (e, p x e) . (J_v, J_w): point Jacobian (3.15) projected (3.17);
        # J of a joint = data.J (WORLD, all joints) restricted to the joint's support columns.
        pxe = (cd.points[:, :, None] * E[:, None, :]).reshape(2 * k, 9).dot(_CROSS)  # rows p x e
        Ce = np.concatenate((E, pxe), axis=1)  # (2k, 6)
        mask = robot.pair_joint_support[cd.pair_index].reshape(2 * k, -1)  # support columns of each point's joint
        Jz = (Ce.dot(self.data.J) * mask).dot(robot.S)  # (2k, n): rows J_i, J_j (3.18)
        J = Jz[1::2] - Jz[0::2]  # (k, n): d_dot = z_j_dot - z_i_dot
        # reflected masses m = 1 / (J_z M^-1 J_z^T) (3.20); per pair 1/m_i + 1/m_j
        w = (Jz.dot(self.M_inv) * Jz).reshape(k, -1).dot(robot._ones_2n)
        return _ro(J), _ro(w)

    def all_pair_distances(self) -> np.ndarray:
        """(n_pairs,) distance of every active pair [m] (slow: reads every result; for tests/tools)."""
        pin.updateGeometryPlacements(self.robot.model, self.data, self.robot.geom_model, self.geom_data)
        pin.computeDistances(self.robot.geom_model, self.geom_data)
        return np.array([r.min_distance for r in self.geom_data.distanceResults])


_Z0I = _ro(np.zeros(0, dtype=int))
_Z0 = _ro(np.zeros(0))
_Z3 = _ro(np.zeros((0, 3)))
# (9, 3): (p (x) e).reshape(9) @ _CROSS = p x e
_CROSS = _ro(LEVI_CIVITA.transpose(1, 2, 0).reshape(9, 3).copy())


def _empty_collisions(n_checked: int = 0) -> CollisionDistances:
    return _collisions(_Z0I, _Z0, _Z3, _Z3, n_checked) if n_checked else _EMPTY


_EMPTY = _collisions(_Z0I, _Z0, _Z3, _Z3, 0)  # no pair inside, none checked (frozen: shared)
