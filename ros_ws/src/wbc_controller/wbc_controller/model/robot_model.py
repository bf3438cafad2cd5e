"""Reduced, coupled Pinocchio robot model in the generalized coordinates y = (r, q).

* r = (x [m], y [m], yaw [rad]) are the planar base coordinates (Sec. 5.1.1), q the upper-body
  joints [rad or m].  A fixed-base robot has no r.
* Wheels, legs, head ... (``locked_joints``) are removed with ``pin.buildReducedModel`` at the
  YAML values.
* Exact linear couplings (the tendon torso q_t2 + q_t3 + q_t4 = 0, (3.41)) are a constant
  selection/coupling map S (n_pin x n) and offset s0: q_pin = S y + s0, v_pin = S y_dot.
  Because S is constant, M_y = S^T M S, C_y = S^T C S, g_y = S^T g, J_y = J S; with a Christoffel
  C (2.7) the property M_y_dot = C_y + C_y^T carries over exactly.

The Pinocchio ``Model`` is immutable after construction; per-cycle numbers live in
:class:`~wbc_controller.model.state.RobotState`.
"""

from __future__ import annotations

import fnmatch
from pathlib import Path

import numpy as np
import pinocchio as pin

from .config import RobotConfig
from .errors import ConfigError, FrameNotFound, GeometryNotFound, JointNotFound, UnsupportedModel

_BODY_SUFFIX = "@body"
_RobotState = None  # wbc_controller.model.state.RobotState, bound on first use of RobotModel.state


def _make_body_frame_names_unique(model: pin.Model) -> None:
    """MJCF bodies and joints often share names; ``buildReducedModel`` then fails ("several frames
    match").  Body frames that clash get a suffix (stripped again in the frame lookup)."""
    from collections import Counter

    count = Counter(f.name for f in model.frames)
    for i in range(len(model.frames)):
        f = model.frames[i]
        if count[f.name] > 1 and f.type == pin.FrameType.BODY:
            f.name = f.name + _BODY_SUFFIX
            model.frames[i] = f


class _CollisionCache:
    """Last exact distance of every pair and the Lipschitz bound accumulated since (temporal broad
    phase of ``RobotState.collision_distances``; conservative for any sequence of states)."""

    def __init__(self, npairs: int) -> None:
        self.q: np.ndarray | None = None
        self.d = np.full(npairs, -np.inf)
        self.bound = np.zeros(npairs)


class RobotModel:
    """Robot model in generalized coordinates y (see module docstring).

    Attributes:
        config: the validated :class:`RobotConfig`.
        model: reduced Pinocchio model (n_pin = model.nv coordinates, 1 per scalar joint).
        geom_model: reduced collision ``GeometryModel`` with the active pairs.
        nv: n = dim(y).
        joint_names: names of the entries of y.
        S: (n_pin, n) constant coupling/selection map, q_pin = S y + s0.
        s0: (n_pin,) offset.
        lower, upper: (n,) position limits of y (+-inf where unlimited).
        viscous_friction: (n, n) S^T diag(d) S, the joints' viscous friction d [N m s/rad, N s/m] of the
            model file (MJCF joint ``damping``, URDF ``<dynamics damping>``): tau_friction = -D y_dot.
        pin_names: names of the Pinocchio coordinates (n_pin,).
    """

    def __init__(self, config: RobotConfig) -> None:
        self.config = config
        path = config.model_file
        if not path.is_file():
            raise ConfigError("robot.model_file", f"file not found: {path}")
        if path.suffix.lower() == ".xml":
            full = pin.buildModelFromMJCF(str(path))
            geom_full = pin.buildGeomFromMJCF(full, str(path), pin.COLLISION)
        else:
            full = pin.buildModelFromUrdf(str(path))
            geom_full = pin.buildGeomFromUrdf(full, str(path), pin.COLLISION)
        for j in range(1, full.njoints):
            # Only scalar joints: q_pin = S y + s0 must be affine.  Pinocchio merges several MJCF
            # joints of one body into a composite joint, for which computeCoriolisMatrix (pin 4.1)
            # is inconsistent with RNEA -- put each base joint on its own body instead.
            if full.nqs[j] != 1 or full.nvs[j] != 1:
                raise UnsupportedModel(
                    f"{path.name}: joint {full.names[j]!r} ({full.joints[j].shortname()}, nq={full.nqs[j]}) is "
                    "not a scalar revolute/prismatic joint; give every joint its own body/link"
                )
        names = [full.names[i] for i in range(1, full.njoints)]
        _make_body_frame_names_unique(full)
        self.full_model = full
        self._full_names = names  # per full-model coordinate
        self._lock(config, geom_full)
        self._build_coupling(config)
        self._build_limits(config)
        self._build_collision_pairs(config)
        self.frame_ids: dict[str, int] = {}
        for i, f in enumerate(self.model.frames):  # body frames win over equally named joint frames
            name = f.name.removesuffix(_BODY_SUFFIX)
            if name not in self.frame_ids or f.type == pin.FrameType.BODY:
                self.frame_ids[name] = i
        self.tool_frames = {alias: self.frame_id(name, key=f"robot.tool_frames.{alias}") for alias, name in config.tool_frames.items()}
        self.joint_groups = {g: self.joint_indices(names, key=f"robot.joint_groups.{g}") for g, names in config.joint_groups.items()}
        # Scratch buffers reused by RobotState (one state per cycle).
        self._data = self.model.createData()
        self._aux_data = self.model.createData()  # scratch of RobotState.coriolis_product (RNEA)
        self._zero_v_pin = np.zeros(self.model.nv)
        self._zero_v_pin.setflags(False)
        self._geom_data = self.create_geometry_data()
        self._cycle = 0
        self._eye = np.eye(self.nv)
        self._ones_2n = np.ones(2 * self.nv)
        self._no_rows = np.zeros((0, self.nv))  # J_d of no collision pair
        self._no_rows.setflags(False)
        self._ST = np.ascontiguousarray(self.S.T)
        # viscous joint friction of the model file (MJCF joint damping, URDF <dynamics damping>) in y
        self.viscous_friction = self._ST.dot(np.diag(self.model.damping)).dot(self.S)
        self.viscous_friction.setflags(False)
        self._inertias0 = [inertia.copy() for inertia in self.model.inertias]  # without payloads
        self._strict_lower = np.tril(np.ones((self.model.nv, self.model.nv)), -1)
        # support[j, i] = 1 if Pinocchio coordinate i moves joint j: getJointJacobian(j, WORLD)
        # equals data.J * support[j] (data.J from computeJointJacobians / computeAllTerms).
        support = np.zeros((self.model.njoints, self.model.nv))
        for j in range(1, self.model.njoints):
            for s_ in self.model.supports[j]:
                if s_ > 0:
                    support[j, self.model.idx_vs[s_]] = 1.0
        support.setflags(False)
        self.joint_support = support
        # (n_pairs, 2, n_pin): support columns of the parent joints of both volumes of every pair
        self.pair_joint_support = support[self.geom_parent_joints[self.pair_geoms]]
        self.pair_joint_support.setflags(False)
        # Largest distance any self-collision task of this robot queries: RobotState computes the
        # collision pairs once per cycle at this distance and filters it for smaller queries.
        self.collision_query_distance = 0.0

    @classmethod
    def from_yaml(cls, path: str | Path) -> RobotModel:
        return cls(RobotConfig.from_yaml(path))

    # ------------------------------------------------------------------ construction

    def _lock(self, config: RobotConfig, geom_full: pin.GeometryModel) -> None:
        full, names = self.full_model, self._full_names
        coord = {n: i for i, n in enumerate(names)}
        q_ref = pin.neutral(full)
        lock_ids = []
        for jname, value in config.locked_joints.items():
            if jname not in coord:
                raise JointNotFound(f"robot.locked_joints.{jname}", "no such joint", names)
            iq = coord[jname]
            q_ref[iq] = value
            jid = next(j for j in range(1, full.njoints) if full.idx_qs[j] <= iq < full.idx_qs[j] + full.nqs[j])
            if full.nqs[jid] != 1:
                raise UnsupportedModel(f"{jname!r} is part of a multi-joint body; it cannot be locked alone")
            lock_ids.append(jid)
        # Keep only the collision volumes (prefix) in the geometry model.
        prefix = config.collision.geom_prefix
        geom = pin.GeometryModel()
        for i in range(geom_full.ngeoms):
            o = geom_full.geometryObjects[i]
            if o.name.startswith(prefix):
                geom.addGeometryObject(o)
        if lock_ids:
            self.model, self.geom_model = pin.buildReducedModel(full, geom, sorted(lock_ids), q_ref)
        else:
            self.model, self.geom_model = full.copy(), geom
        kept = [i for i, n in enumerate(names) if n not in config.locked_joints]
        self.pin_names = [names[i] for i in kept]
        self.q_ref_full = q_ref
        if len(self.pin_names) != self.model.nq:
            raise UnsupportedModel("reduced model size mismatch; check locked_joints")

    def _build_coupling(self, config: RobotConfig) -> None:
        pin_idx = {n: i for i, n in enumerate(self.pin_names)}
        dependent = {}
        for i, c in enumerate(config.couplings):
            key = f"robot.couplings[{i}]"
            if c.joint not in pin_idx:
                raise JointNotFound(f"{key}.joint", f"{c.joint!r} not in the reduced model", self.pin_names)
            for t in c.terms:
                if t not in pin_idx:
                    raise JointNotFound(f"{key}.terms.{t}", "not in the reduced model", self.pin_names)
                if t in (cc.joint for cc in config.couplings):
                    raise ConfigError(f"{key}.terms.{t}", "a coupling term must be an independent joint")
            dependent[c.joint] = c
        if config.base.type == "planar":
            for k, b in enumerate(config.base.joints):
                if b not in pin_idx or pin_idx[b] != k:
                    raise JointNotFound(
                        f"robot.base.joints[{k}]",
                        f"{b!r} must be the coordinate {k} of the model (base joints come first)",
                        self.pin_names[:3],
                    )
        self.joint_names = [n for n in self.pin_names if n not in dependent]
        y_idx = {n: i for i, n in enumerate(self.joint_names)}
        npin, n = len(self.pin_names), len(self.joint_names)
        S = np.zeros((npin, n))
        s0 = np.zeros(npin)
        for i, name in enumerate(self.pin_names):
            if name in dependent:
                c = dependent[name]
                for t, coef in c.terms.items():
                    S[i, y_idx[t]] = coef
                s0[i] = c.offset
            else:
                S[i, y_idx[name]] = 1.0
        S.setflags(False)
        s0.setflags(False)
        self.S, self.s0 = S, s0
        self.nv = n
        self.n_base = 3 if config.base.type == "planar" else 0
        self._y_idx = y_idx
        # Rows of the independent coordinates: y = S_pinv (q_pin - s0) exactly for consistent q_pin.
        self._indep_rows = np.array([pin_idx[nm] for nm in self.joint_names], dtype=int)

    def _build_limits(self, config: RobotConfig) -> None:
        lo = self.model.lowerPositionLimit[self._indep_rows].copy()
        hi = self.model.upperPositionLimit[self._indep_rows].copy()
        # MJCF joints without range come out as +-inf or as huge numbers; normalize.
        lo[lo < -1e10] = -np.inf
        hi[hi > 1e10] = np.inf
        for name, (a, b) in config.joint_limits.items():
            i = self.joint_index(name, key=f"robot.joint_limits.{name}")
            lo[i], hi[i] = a, b
        lo.setflags(False)
        hi.setflags(False)
        self.lower, self.upper = lo, hi

    def _build_collision_pairs(self, config: RobotConfig) -> None:
        gm = self.geom_model
        gnames = [gm.geometryObjects[i].name for i in range(gm.ngeoms)]
        for i, (a, b) in enumerate(config.collision.exclude_pairs):
            for pat in (a, b):
                if not fnmatch.filter(gnames, pat):
                    raise GeometryNotFound(f"robot.collision.exclude_pairs[{i}]", f"{pat!r} matches no geometry", gnames)

        def excluded(na: str, nb: str) -> bool:
            for a, b in config.collision.exclude_pairs:
                if (fnmatch.fnmatch(na, a) and fnmatch.fnmatch(nb, b)) or (fnmatch.fnmatch(na, b) and fnmatch.fnmatch(nb, a)):
                    return True
            return False

        gm.removeAllCollisionPairs()
        for i in range(gm.ngeoms):
            for j in range(i + 1, gm.ngeoms):
                oi, oj = gm.geometryObjects[i], gm.geometryObjects[j]
                if oi.parentJoint == oj.parentJoint:  # rigidly connected: distance constant
                    continue
                if excluded(oi.name, oj.name):
                    continue
                gm.addCollisionPair(pin.CollisionPair(i, j))
        self.geom_names = gnames
        npairs = len(gm.collisionPairs)
        self.pair_geoms = np.array([[gm.collisionPairs[k].first, gm.collisionPairs[k].second] for k in range(npairs)], dtype=int).reshape(
            npairs, 2
        )
        # Bounding-sphere radius of each volume about its placement origin (Lipschitz bound):
        # capsule (halfLength + radius), sphere (radius); other shapes: coal's AABB radius.
        radii = np.zeros(gm.ngeoms)
        for i in range(gm.ngeoms):
            g = gm.geometryObjects[i].geometry
            if hasattr(g, "halfLength"):
                radii[i] = g.halfLength + g.radius
            elif hasattr(g, "radius"):
                radii[i] = g.radius
            else:
                g.computeLocalAABB()
                radii[i] = g.aabb_radius + np.linalg.norm(g.aabb_center)
        self.geom_bounding_radii = radii
        self.geom_parent_joints = np.array([gm.geometryObjects[i].parentJoint for i in range(gm.ngeoms)], dtype=int)
        self.pair_lipschitz = self._pair_lipschitz_weights(radii)
        self._collision_cache = _CollisionCache(npairs)

    def _pair_lipschitz_weights(self, radii: np.ndarray) -> np.ndarray:
        """(n_pairs, n_pin) W with |d_p(q1) - d_p(q0)| <= W_p . |q1 - q0| (conservative).

        A joint moving both volumes of a pair (common ancestor) does not change their distance; a
        joint moving only one moves its points by at most lever * |dq| (revolute: distance bound
        from the joint origin along the kinematic chain plus the volume's bounding radius [m];
        prismatic: 1).
        """
        model, gm = self.model, self.geom_model
        supports = [list(model.supports[j]) for j in range(model.njoints)]

        def lever(k: int, g: int) -> float:
            if "Prismatic" in model.joints[k].shortname() or model.joints[k].shortname()[-2:-1] == "P":
                return 1.0
            path = supports[self.geom_parent_joints[g]]
            chain = path[path.index(k) + 1 :]
            o = gm.geometryObjects[g]
            return float(
                sum(np.linalg.norm(model.jointPlacements[j].translation) for j in chain)
                + np.linalg.norm(o.placement.translation)
                + radii[g]
            )

        W = np.zeros((self.pair_geoms.shape[0], model.nv))
        for p, (ga, gb) in enumerate(self.pair_geoms.tolist()):
            sa = set(supports[self.geom_parent_joints[ga]]) - {0}
            sb = set(supports[self.geom_parent_joints[gb]]) - {0}
            for k in sa - sb:
                W[p, model.idx_vs[k]] += lever(k, ga)
            for k in sb - sa:
                W[p, model.idx_vs[k]] += lever(k, gb)
        W.setflags(False)
        return W

    def request_collision_distance(self, d_max: float) -> None:
        """Announce a per-cycle query ``RobotState.collision_distances(d_max)`` [m] (tasks call this at
        construction): every state then runs one narrow phase at the largest announced distance."""
        self.collision_query_distance = max(self.collision_query_distance, float(d_max))

    def create_geometry_data(self, tolerance: float = 1e-10) -> pin.GeometryData:
        """GeometryData with tight GJK/EPA tolerances [m]: spheres/capsules are exact anyway, other
        convex shapes (boxes, cylinders of URDFs) then give gradients consistent to ~1e-10."""
        gd = pin.GeometryData(self.geom_model)
        for r in gd.distanceRequests:
            r.gjk_tolerance = tolerance
            r.epa_tolerance = tolerance
        return gd

    # ------------------------------------------------------------------ lookups

    def joint_index(self, name: str, key: str = "joint") -> int:
        """Index of joint ``name`` in y."""
        if name not in self._y_idx:
            raise JointNotFound(key, f"{name!r} is not a generalized coordinate", self.joint_names)
        return self._y_idx[name]

    def joint_indices(self, names, key: str = "joints") -> np.ndarray:
        """Indices of joints or of a joint group name in y."""
        if isinstance(names, str):
            if names in getattr(self, "joint_groups", {}):
                return self.joint_groups[names]
            if names == "all":
                return np.arange(self.nv)
            raise ConfigError(key, f"unknown joint group {names!r}", [*getattr(self, "joint_groups", {}), "all"])
        return np.array([self.joint_index(n, key=key) for n in names], dtype=int)

    def frame_id(self, name: str, key: str = "frame") -> int:
        """Frame id of ``name`` (a tool alias or a model frame name)."""
        if name in getattr(self, "tool_frames", {}):
            return self.tool_frames[name]
        if name not in self.frame_ids:
            raise FrameNotFound(key, f"{name!r} not in the model", sorted(self.frame_ids))
        return self.frame_ids[name]

    def pin_coordinate_index(self, name: str) -> int:
        """Index of ``name`` in the Pinocchio coordinates q_pin (incl. coupled joints)."""
        if name not in self.pin_names:
            raise JointNotFound("joint", f"{name!r} not in the reduced model", self.pin_names)
        return self.pin_names.index(name)

    # ------------------------------------------------------------------ coordinates

    def q_pin(self, y: np.ndarray) -> np.ndarray:
        """Pinocchio configuration q_pin = S y + s0."""
        return self.S @ y + self.s0

    def y_from_q_pin(self, q_pin: np.ndarray) -> np.ndarray:
        """Independent coordinates of a (consistent) Pinocchio configuration."""
        return np.asarray(q_pin)[self._indep_rows].copy()

    def y_from_positions(self, positions, default: float = 0.0) -> np.ndarray:
        """y from a name -> value mapping (e.g. a JointState plus the base odometry) [m, rad].

        Locked and coupled joints in ``positions`` are ignored; missing coordinates get ``default``.
        """
        y = np.full(self.nv, float(default))
        for name, value in positions.items():
            i = self._y_idx.get(name)
            if i is not None:
                y[i] = float(value)
        return y

    def y_index_map(self, names) -> tuple[np.ndarray, np.ndarray]:
        """(k, i): y[i] = values[k] puts the values of ``names`` that are coordinates of y where
        ``y_from_positions`` puts them (the last of repeated names wins, unknown names are skipped)."""
        last = {}
        for k, name in enumerate(names):
            i = self._y_idx.get(name)
            if i is not None:
                last[i] = k
        return np.array(list(last.values()), dtype=int), np.array(list(last), dtype=int)

    def named(self, vector: np.ndarray) -> dict[str, float]:
        """{joint name: value} of a vector in y coordinates (e.g. tau [N, Nm] for the actuators:
        tau_y = S^T tau_pin is the generalized force of the independent (motor) joints)."""
        return {n: float(v) for n, v in zip(self.joint_names, np.asarray(vector))}

    def neutral(self) -> np.ndarray:
        """y = 0 clipped into the limits."""
        return np.clip(np.zeros(self.nv), self.lower, self.upper)

    def random_configuration(self, rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
        """Uniform y within the limits (+-pi / +-1 m where unlimited), ``margin`` inside."""
        lo = np.where(np.isfinite(self.lower), self.lower + margin, -np.pi)
        hi = np.where(np.isfinite(self.upper), self.upper - margin, np.pi)
        if self.n_base:
            lo[:2], hi[:2] = -1.0, 1.0
        return rng.uniform(lo, hi)

    def set_payloads(self, payloads) -> None:
        """Held objects as point masses fixed to frames, ``(frame, mass [kg], com (3,) [m] in the frame)``
        tuples; replaces the previous payloads. The mass is added to the body of the frame's parent joint, so M, C
        and g of every later :meth:`state` include it (the object's own rotational inertia is neglected)."""
        model = self.model
        for j, inertia in enumerate(self._inertias0):
            model.inertias[j] = inertia
        for frame, mass, com in payloads:
            f = model.frames[self.frame_id(frame, key="payload frame")]
            c = f.placement.act(np.asarray(com, dtype=float))  # the centre of mass in the parent joint's frame
            model.inertias[f.parentJoint] = model.inertias[f.parentJoint] + pin.Inertia(float(mass), c, np.zeros((3, 3)))

    def state(self, y: np.ndarray, y_dot: np.ndarray | None = None, **kwargs):
        """Shorthand for :class:`RobotState` ``(self, y, y_dot)``."""
        global _RobotState
        if _RobotState is None:  # deferred import (state.py imports this module)
            from .state import RobotState as _RobotState
        return _RobotState(self, y, np.zeros(self.nv) if y_dot is None else y_dot, **kwargs)
