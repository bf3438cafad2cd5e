"""Strict or successive torque hierarchy with selectable consistency (Sec. 4.1-4.4).

A stack of levels, level 1 highest. Level i contributes tau_p_i = N_i tau_i (4.3)/(4.8)
and the command is tau = sum_i tau_p_i (4.7) with N_1 = I.

Numerics (a stack of fully active levels: one Cholesky of the Gram matrix of all projected rows,
``TaskHierarchy._stacked_torques``; otherwise, and for the projectors, recursive updates):
every weighting W = L L^T used here is symmetric positive definite, so with
J~ = J L^-T the projector of (4.15)/(4.4) factors as N = L (I - P~) L^-1 where P~ is the
orthogonal projector onto the rows of J~. The hierarchy keeps the filter T (n, n) in
these coordinates and updates it recursively per level, T <- T (I - V A V^T) with V the
orthonormal directions of the level's (projected) rows -- (4.13) in the SVD form (4.60)
with the activation matrix A of (4.61)/(4.71). With A = I this is exactly (4.11)-(4.13)
(augmented) or (4.6) (successive); activations in [0, 1] give the continuous
projectors of Sec. 4.4. A level with a per-row activation is processed row by row
(1 x n fast path (4.72), scalar inversions, Sec. 4.3.3); a level without one by one QR
(reduced SVD as a fall-back near a rank loss).

Consistencies (weighting W, Sec. 4.2):
  static        W = I (4.21)
  dynamic       W = M (4.29); identical to every W of (4.33) (App. B.2)
  stiffness     W = K, the joint stiffness (4.51) of (4.45)
  acceleration  N = M N^s M^-1 with W = I on acceleration level (4.38)-(4.42)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..readonly_arrays import identity, ones
from .activation import CubicTransition
from .errors import (
    LevelSpecError,
    MissingMatrixError,
    NotPositiveDefinite,
    UnknownProjectorType,
)

_all = np.logical_and.reduce  # = ndarray.all() without its Python-level wrapper (~1.3 us a call)

try:  # eigenpy (a Pinocchio dependency) factorizes and inverts ~2x faster than numpy here
    import eigenpy as _eigenpy
except ImportError:  # pragma: no cover
    _eigenpy = None


_SUCCESS = None if _eigenpy is None else _eigenpy.ComputationInfo.Success
def _cholesky(W: np.ndarray, name: str):
    """(L, its eigenpy LLT or None) with W = L L^T, L lower triangular, of a symmetric positive definite W."""
    if _eigenpy is not None:
        llt = _eigenpy.LLT(W)
        if llt.info() == _SUCCESS:
            return llt.matrixL(), llt
        raise NotPositiveDefinite(f"{name} is not positive definite")
    try:
        return np.linalg.cholesky(W), None
    except np.linalg.LinAlgError as exc:
        raise NotPositiveDefinite(f"{name} is not positive definite") from exc


def _cholesky_and_inverse(W: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Lower Cholesky factor L (W = L L^T) and W^-1 of a symmetric positive definite W."""
    L, llt = _cholesky(W, name)
    return L, (np.linalg.inv(W) if llt is None else llt.solve(identity(W.shape[0])))


STRUCTURES: tuple[str, ...] = ("successive", "augmented")
CONSISTENCIES: tuple[str, ...] = ("static", "dynamic", "stiffness", "acceleration")
PROJECTOR_TYPES: tuple[str, ...] = tuple(f"{s}_{c}" for s in STRUCTURES for c in CONSISTENCIES)


@dataclass(frozen=True)
class ProjectorType:
    """A structure (4.1) and a consistency (4.2); ``name`` is ``"<structure>_<consistency>"``."""

    structure: str
    consistency: str

    def __post_init__(self) -> None:
        if self.structure not in STRUCTURES or self.consistency not in CONSISTENCIES:
            raise UnknownProjectorType(f"{self.structure}_{self.consistency}", PROJECTOR_TYPES)

    @property
    def name(self) -> str:
        return f"{self.structure}_{self.consistency}"

    @classmethod
    def from_name(cls, name: str) -> ProjectorType:
        """Parse e.g. ``"augmented_dynamic"``; raises :class:`UnknownProjectorType` listing the valid names."""
        if name not in PROJECTOR_TYPES:
            raise UnknownProjectorType(name, PROJECTOR_TYPES)
        structure, consistency = name.split("_", 1)
        return cls(structure, consistency)


def _fully_active(a: np.ndarray | None) -> bool:
    """No row of the level is faded: no activation, the shared ones() or all entries 1 (or no rows)."""
    return a is None or a is ones(a.size) or a.min(initial=1.0) == 1.0


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(False)
    return a


@dataclass(frozen=True)
class HierarchyLevel:
    """One priority level: plain arrays, copied in and read-only.

    J (m, n) task Jacobian [task unit / rad]; tau (n,) unprojected level torque [Nm];
    K (m, m) optional task stiffness (carried for adapters, e.g. Chapter 5);
    activation (m,) optional per-row activation in [0, 1] (Sec. 4.4; None = all rows active).
    """

    J: np.ndarray
    tau: np.ndarray
    K: np.ndarray | None = None
    activation: np.ndarray | None = None
    name: str = ""

    def __post_init__(self) -> None:
        J = np.array(self.J, dtype=float, ndmin=2)
        tau = np.array(self.tau, dtype=float).reshape(-1)
        if J.ndim != 2 or tau.shape != (J.shape[1],):
            raise LevelSpecError(f"level {self.name!r}: J must be (m, n) and tau (n,), got {J.shape} and {tau.shape}")
        if not (np.all(np.isfinite(J)) and np.all(np.isfinite(tau))):
            raise LevelSpecError(f"level {self.name!r}: J and tau must be finite")
        object.__setattr__(self, "J", _readonly(J))
        object.__setattr__(self, "tau", _readonly(tau))
        if self.K is not None:
            K = np.array(self.K, dtype=float, ndmin=2)
            if K.shape != (J.shape[0], J.shape[0]):
                raise LevelSpecError(f"level {self.name!r}: K must be {(J.shape[0],) * 2}, got {K.shape}")
            object.__setattr__(self, "K", _readonly(K))
        if self.activation is not None:
            a = np.array(self.activation, dtype=float).reshape(-1)
            if a.shape != (J.shape[0],) or not np.all((a >= 0.0) & (a <= 1.0)):
                raise LevelSpecError(f"level {self.name!r}: activation must be ({J.shape[0]},) with entries in [0, 1]")
            object.__setattr__(self, "activation", _readonly(a))

    @property
    def dim(self) -> int:
        return self.J.shape[0]

    @classmethod
    def trusted(cls, J: np.ndarray, tau: np.ndarray, activation: np.ndarray | None = None, name: str = ""):
        """A level from arrays the caller guarantees to be well-formed ((m, n), (n,), (m,) in [0, 1]),
        without copies or checks -- for a per-cycle path whose inputs come from validated code."""
        level = object.__new__(cls)
        d = level.__dict__  # the fields, without the frozen dataclass' object.__setattr__ calls
        d["J"], d["tau"], d["K"], d["activation"], d["name"] = J, tau, None, activation, name
        return level

    @classmethod
    def stack(cls, levels: Sequence[HierarchyLevel], name: str = "") -> HierarchyLevel:
        """One level holding several equally prioritized tasks (Sec. 4.1: a level of m_i rows).

        Jacobians are stacked, torques summed, K block-diagonal (if every task has one),
        activations concatenated (missing ones count as 1).
        """
        if not levels:
            raise LevelSpecError("stack needs at least one task")
        J = np.vstack([lv.J for lv in levels])
        tau = np.sum([lv.tau for lv in levels], axis=0)
        K = None
        if all(lv.K is not None for lv in levels):
            K = np.zeros((J.shape[0], J.shape[0]))
            o = 0
            for lv in levels:
                K[o : o + lv.dim, o : o + lv.dim] = lv.K
                o += lv.dim
        a = None
        if any(lv.activation is not None for lv in levels):
            a = np.concatenate([np.ones(lv.dim) if lv.activation is None else lv.activation for lv in levels])
        return cls(J, tau, K, a, name)

    @classmethod
    def from_task(cls, task, name: str = "") -> HierarchyLevel:
        """Adapter for task objects with attributes ``J``, ``tau`` and optionally ``K``, ``activation``."""
        return cls(
            task.J,
            task.tau,
            getattr(task, "K", None),
            getattr(task, "activation", None),
            name or getattr(task, "name", ""),
        )


@dataclass(frozen=True)
class HierarchyResult:
    """Output of :meth:`TaskHierarchy.evaluate` (arrays read-only).

    tau (n,) total command (4.7) [Nm]; tau_projected (r, n) per-level N_i tau_i [Nm];
    ratios (r,) r_i = ||tau_p_i|| / ||tau_i|| (Sec. 4.4.4; 1 where tau_i = 0), None if not requested;
    projectors: N_i (n, n) per level if requested, else None;
    activations: for every level but the last, the effective activation of its directions
    (user activation times the singular-value transition) with which it claims null space
    from the levels below; 0 marks a direction dropped at an (algorithmic) singularity.
    """

    tau: np.ndarray
    tau_projected: np.ndarray
    ratios: np.ndarray | None
    projectors: tuple[np.ndarray, ...] | None
    activations: tuple[np.ndarray, ...] = field(default=())


def projected_torque_ratios(taus: np.ndarray, tau_projected: np.ndarray) -> np.ndarray:
    """(r,) |tau_p_i| / |tau_i| per level (1 where a level commands no torque): how much of a level's
    torque passes the projection into the null space of the levels above (a diagnostic, read-only).
    taus, tau_projected: (r, n) the levels' torques before and after projection [N m]."""
    norms = np.sqrt(np.einsum("ij,ij->i", taus, taus))
    pn = np.sqrt(np.einsum("ij,ij->i", tau_projected, tau_projected))
    return _readonly(np.where(norms > 0.0, pn / np.where(norms > 0.0, norms, 1.0), 1.0))


class TaskHierarchy:
    """Evaluate a priority stack of :class:`HierarchyLevel` with one projector type.

    ``projector_type``: a name from :data:`PROJECTOR_TYPES` or a :class:`ProjectorType`.
    ``singular_transition``: activation of a direction as a function of its relative
    singular value sigma / ||row|| (Sec. 4.4.5: transitions parameterized by singular
    values); default full activation above 1e-3, none below 1e-4, cubic (4.68) between.
    ``compute_projectors``: also return the N_i matrices (costs a few matrix products).
    """

    def __init__(
        self,
        projector_type: str | ProjectorType = "augmented_dynamic",
        singular_transition: CubicTransition | None = None,
        compute_projectors: bool = False,
    ) -> None:
        if isinstance(projector_type, str):
            projector_type = ProjectorType.from_name(projector_type)
        self.projector_type = projector_type
        self.singular_transition = singular_transition or CubicTransition(theta1=1e-3, theta2=1e-4)
        self.compute_projectors = compute_projectors
        st = self.singular_transition
        self._full_above = max(st.theta1, st.theta2) if st.theta1 > st.theta2 else np.inf

    # -- metric -----------------------------------------------------------------------
    def _weight(self, n: int, M: np.ndarray | None, K: np.ndarray | None, M_factor=None):
        """(W, L, W^-1) of the consistency, W = L L^T (validated), or None for the static type (W = I)."""
        c = self.projector_type.consistency
        if c == "static":
            return None
        W = M if c in ("dynamic", "acceleration") else K
        if W is None:
            what = "joint stiffness K (n, n)" if c == "stiffness" else "inertia M (n, n)"
            raise MissingMatrixError(f"projector type {self.projector_type.name!r} needs the {what}")
        W = np.asarray(W, dtype=float)
        if W.shape != (n, n):
            raise MissingMatrixError(f"weighting matrix must be {(n, n)}, got {W.shape}")
        if M_factor is not None and c != "stiffness":  # the caller's Cholesky of M (one per cycle)
            L, Winv = M_factor
        else:
            L, Winv = _cholesky_and_inverse(W, "K" if c == "stiffness" else "M")
        return W, L, Winv

    def _metric(self, weight):
        """(Jmap, tau_in, tau_out) of ``_weight``'s result: J~ = J @ Jmap, N tau = tau_out @ T @ tau_in @ tau."""
        if weight is None:
            return None, None, None
        W, L, Winv = weight
        if self.projector_type.consistency == "acceleration":  # N = M N^s M^-1, filter with W = I (4.42)
            return None, Winv, W
        if L is None:  # the caller gave (None, M^-1): only the level-by-level path needs L
            L = _cholesky(W, "M")[0]
        Linv = L.T @ Winv  # L^-1 = L^T W^-1, since W^-1 = L^-T L^-1
        return Linv.T, Linv, L

    def _singular_activation(self, rel: np.ndarray) -> np.ndarray:
        return np.asarray(self.singular_transition.activation(rel), dtype=float)

    # -- level filters ----------------------------------------------------------------
    def _level_block(self, Jh: np.ndarray, row_norms: np.ndarray):
        """Rank-m update factors of a level without user activation: T <- T - (T @ Lf) * a @ Rg.

        Fully active, well-conditioned level: V V^T = J_hat^T (J_hat J_hat^T)^-1 J_hat with one
        small Cholesky (the inversion of (4.13) in the rotated coordinates; scalar for m = 1,
        (4.72)); the Cholesky diagonal is the Gram-Schmidt norm of each projected row. Near a
        rank loss the reduced SVD gives the directions and their activations (4.59)-(4.62).
        """
        m = Jh.shape[0]
        thr = self._full_above
        if m == 1:  # 1 x n: scalar inversion (4.72)
            nrm2 = float(Jh[0] @ Jh[0])
            if nrm2 >= (thr * row_norms[0]) ** 2:
                return Jh.T, None, Jh / nrm2
        else:
            G = Jh @ Jh.T
            if _eigenpy is not None:
                llt = _eigenpy.LLT(G)
                if llt.info() == _SUCCESS and _all(llt.matrixL().diagonal() >= thr * row_norms):
                    return Jh.T, None, llt.solve(Jh)
            else:
                try:
                    Lg = np.linalg.cholesky(G)
                    if (Lg.diagonal() >= thr * row_norms).all():
                        return Jh.T, None, np.linalg.solve(G, Jh)
                except np.linalg.LinAlgError:
                    pass
        _, s, Vt = np.linalg.svd(Jh, full_matrices=False)
        return (
            Vt.T,
            self._singular_activation(s / max(float(row_norms.max()), 1e-300)),
            Vt,
        )

    def _stacked_torques(self, levels: Sequence[HierarchyLevel], taus: np.ndarray, Winv: np.ndarray | None):
        """tau_p (r, n) of an augmented stack whose projected levels are all fully active and
        well-conditioned, from one Cholesky of the Gram matrix of all their rows; None near a rank loss.

        With J (k, n) the rows of every level but the last in level order, G = J W^-1 J^T = Lg Lg^T
        is the Gram matrix of the transformed rows J~ = J L^-T, and Q = Lg^-1 J~ their Gram-Schmidt
        orthonormalization.  The rows of the levels above level i are the first o_i rows, so the
        augmented projector (4.11)-(4.13) is N_i = L (I - Q_<i^T Q_<i) L^-1, i.e.
        tau_p_i = tau_i - J^T Lg^-T mask_i(Lg^-1 J W^-1 tau_i), mask_i keeping the first o_i
        entries: no (n, n) product.  The leading
        blocks of Lg are the Cholesky factors of the levels above, so diag(Lg) holds the Gram-Schmidt
        norm of every projected row -- ``_level_block``'s test for all levels at once.  Near a rank
        loss the caller takes the level-by-level path with its SVD.
        """
        Js = [lv.J for lv in levels[:-1]]
        J = Js[0] if len(Js) == 1 else np.concatenate(Js)
        k = J.shape[0]
        if k == 0:  # every projected level is empty: nothing is projected
            return taus
        if _eigenpy is None:
            return None
        JW = J if Winv is None else J.dot(Winv)
        G = JW.dot(J.T)
        llt = _eigenpy.LLT(G)
        if llt.info() != _SUCCESS:
            return None
        Lg = llt.matrixL()
        if not _all(Lg.diagonal() >= self._full_above * np.sqrt(G.diagonal())):  # row norms of J~
            return None
        # (k, r - 1): Lg^-1 J W^-1 tau_i = Lg^T G^-1 (.) (eigenpy returns one column as (k,))
        C = Lg.T.dot(llt.solve(JW.dot(taus[1:].T)).reshape(k, -1))
        o = 0
        for i in range(len(Js) - 1):  # level i + 1 sees only the rows of levels 0..i (the last one: all)
            o += Js[i].shape[0]
            C[o:, i] = 0.0
        tau_p = taus.copy()
        tau_p[1:] -= llt.solve(Lg.dot(C)).reshape(k, -1).T.dot(J)  # Lg^-T C = G^-1 Lg C
        return tau_p

    def _level_rows(self, Jh: np.ndarray, row_norms: np.ndarray, a_user: np.ndarray):
        """Level-local filter T_loc = prod_k (I - a_k v_k v_k^T), row by row (4.72)."""
        n = Jh.shape[1]
        T_loc = np.eye(n)
        a_eff = np.zeros(Jh.shape[0])
        for k in range(Jh.shape[0]):
            if a_user[k] == 0.0:
                continue
            jh = T_loc @ Jh[k]
            nrm = float(np.sqrt(jh @ jh))
            ak = a_user[k] * float(self._singular_activation(nrm / max(row_norms[k], 1e-300)))
            a_eff[k] = ak
            if ak == 0.0:
                continue
            v = jh / nrm
            T_loc -= ak * np.outer(T_loc @ v, v)
        return T_loc, a_eff

    # -- evaluation -------------------------------------------------------------------
    def evaluate(
        self,
        levels: Sequence[HierarchyLevel],
        M: np.ndarray | None = None,
        K: np.ndarray | None = None,
        M_factor: tuple[np.ndarray, np.ndarray] | None = None,
        ratios: bool = True,
    ) -> HierarchyResult:
        """Project every level into the null space of the levels above and sum, (4.7).

        ``M`` (n, n) inertia [kg m^2] for the dynamic and acceleration types; ``K`` (n, n)
        joint stiffness [Nm/rad] (4.45) for the stiffness type.  ``M_factor``: optional (L, M^-1)
        with M = L L^T, L lower triangular, if the caller has factorized M already
        (``RobotState.M_cholesky``, ``RobotState.M_inv``); otherwise M is factorized here.  L may
        be None: a stack filtered in one factorization (``_stacked_torques``) needs only M^-1.
        ``ratios=False`` skips the diagnostic ratios (``HierarchyResult.ratios`` is None then).
        """
        if not levels:
            raise LevelSpecError("a hierarchy needs at least one level")
        n = levels[0].J.shape[1]
        for lv in levels:
            if lv.J.shape[1] != n:
                raise LevelSpecError(f"level {lv.name!r} has {lv.J.shape[1]} columns, expected {n}")
        # a single level is never projected (N_1 = I): no weighting matrix needed
        r = len(levels)
        weight = self._weight(n, M, K, M_factor) if r > 1 else None
        taus = np.array([lv.tau for lv in levels])  # (r, n)
        tau_p = projectors = None
        pt = self.projector_type
        if (r > 1 and pt.structure == "augmented" and pt.consistency != "acceleration" and not self.compute_projectors
                and all(_fully_active(lv.activation) for lv in levels[:-1])):
            tau_p = self._stacked_torques(levels, taus, None if weight is None else weight[2])
        if tau_p is None:
            tau_p, activations, projectors = self._level_by_level(levels, taus, n, weight)
        else:  # every projected direction fully active
            activations = [ones(lv.dim) for lv in levels[:-1]]
        tau = tau_p.sum(axis=0)
        ratios = projected_torque_ratios(taus, tau_p) if ratios else None
        return HierarchyResult(
            tau=_readonly(tau),
            tau_projected=_readonly(tau_p),
            ratios=ratios,
            projectors=None if projectors is None else tuple(_readonly(P) for P in projectors),
            activations=tuple(activations),
        )

    def _level_by_level(self, levels: Sequence[HierarchyLevel], taus: np.ndarray, n: int, weight):
        """(tau_p (r, n), activations, projectors or None): the filter T updated level by level."""
        Jmap, tau_in, tau_out = self._metric(weight)
        augmented = self.projector_type.structure == "augmented"
        accel = self.projector_type.consistency == "acceleration"
        r = len(levels)
        X = taus if tau_in is None else taus @ tau_in.T  # torques in filter coordinates
        F = np.empty((r, n))  # filtered torques, F[i] = T_{i-1} X[i]
        F[0] = X[0]
        if r > 1:
            # transformed Jacobians J~ = J L^-T of all levels but the last, in one product
            Jstack = np.concatenate([lv.J for lv in levels[:-1]])  # every J is (m_i, n)
            Jt_all = Jstack if Jmap is None else Jstack @ Jmap
            norms_all = np.sqrt((Jt_all * Jt_all).dot(ones(n)))  # row norms (einsum's wrapper costs ~1.3 us more)
            offsets = [0]
            for lv in levels[:-1]:
                offsets.append(offsets[-1] + lv.dim)
        T = None  # filter in transformed coordinates; None = identity
        projectors = [np.eye(n)] if self.compute_projectors else None
        activations = []
        for i in range(r - 1):
            lv = levels[i]
            if lv.J.shape[0] == 0:  # no rows (e.g. no pair inside d0): it claims nothing, the filter stays
                activations.append(ones(0))
                F[i + 1] = X[i + 1] if T is None else T @ X[i + 1]
                if projectors is not None:
                    projectors.append(self._projector(T, n, tau_in, tau_out))
                continue
            Jt = Jt_all[offsets[i] : offsets[i + 1]]
            row_norms = norms_all[offsets[i] : offsets[i + 1]]
            Jh = Jt  # successive: the level's own rows (4.6)
            if augmented and T is not None:
                Jh = Jt @ T if accel else Jt @ T.T  # projected rows (4.40) resp. (4.12)
            a_user = lv.activation
            if _fully_active(a_user):  # also 0 rows
                Lf, a, Rg = self._level_block(Jh, row_norms)
                TL = Lf if T is None else T @ Lf
                T = (identity(n) if T is None else T) - (TL if a is None else TL * a) @ Rg
                activations.append(ones(lv.dim) if a is None else a)
            else:
                T_loc, a = self._level_rows(Jh, row_norms, a_user)
                T = T_loc if T is None else T @ T_loc
                activations.append(a)
            F[i + 1] = T @ X[i + 1]
            if projectors is not None:
                projectors.append(self._projector(T, n, tau_in, tau_out))
        return (F if tau_out is None else F @ tau_out.T), activations, projectors

    @staticmethod
    def _projector(T, n, tau_in, tau_out) -> np.ndarray:
        if T is None:
            return np.eye(n)
        P = T if tau_in is None else T @ tau_in
        return P if tau_out is None else tau_out @ P


def evaluate_hierarchy(
    levels: Sequence[HierarchyLevel],
    projector_type: str = "augmented_dynamic",
    M: np.ndarray | None = None,
    K: np.ndarray | None = None,
    compute_projectors: bool = True,
) -> HierarchyResult:
    """One-shot convenience wrapper around :class:`TaskHierarchy`."""
    return TaskHierarchy(projector_type, compute_projectors=compute_projectors).evaluate(levels, M, K)
