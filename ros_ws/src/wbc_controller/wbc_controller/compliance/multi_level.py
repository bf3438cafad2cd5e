"""Multi-objective compliance control with hierarchical decoupling (thesis Sec. 5.2, App. C).

Given the joint inertia M (n, n), the task Jacobians J_i (m_i, n) of r priority levels (1 = top)
and, for the Coriolis/centrifugal decoupling, their time derivatives, this module computes

* the null-space bases Z_i (5.51) and the null-space Jacobians J_bar_i = (Z_i M Z_i^T)^-1 Z_i M (5.44),
* the extended Jacobian J_bar (5.41) and its inverse J_bar^-1 = [Z_1^T ... Z_r^T] (5.52),
* the block-diagonal inertia Lambda = J_bar^-T M J_bar^-1 = diag(Z_i M Z_i^T) (5.55), (5.56),
* the Coriolis/centrifugal matrix mu (5.57) and the power-conserving compensation tau_mu (5.60),
* the control law (5.58) with the projected level torques (5.59),
* the storage functions S_i (5.64) and their rates (5.65).

Dimensions: levels 1..r-1 keep their m_i; the last level's velocity v_r has dimension
n - sum_{i<r} m_i (Z_r = Y_{r-1}, the whole remaining null space), while its Jacobian J_r may have
any number of rows (e.g. an n-dimensional joint compliance).

Time derivative of the bases (needed for mu): with J_bar^-1 = Z^T (Z = stacked Z_i),
d/dt (J_bar J_bar^-1) = 0 gives J_bar_dot J_bar^-1 = -J_bar Z_dot^T and Lambda J_bar = Z M, so (5.57) is

    mu = Lambda (J_bar M^-1 C - J_bar_dot) J_bar^-1 = Z C Z^T + Z M Z_dot^T,

and mu + mu^T = d/dt (Z M Z^T) = Lambda_dot whenever M_dot = C + C^T (2.7). Z_dot is computed
analytically from J_i, J_i_dot, M and M_dot = C + C^T. The last level's basis Y (unique only up to an
invertible m_bar_r x m_bar_r factor) needs a derivative with Y_dot J_aug^T = -Y J_aug_dot^T (so that
Y J_aug^T = 0 is kept); any two such choices differ by a term within span(Y), which changes only the
diagonal block mu_rr. tau_mu, the projected torques and S_r do not depend on that choice (the
reference uses the minimal rotation -Y J_aug_dot^T (J_aug J_aug^T)^-1 J_aug, :func:`decompose` the
cheaper -Y J_aug_dot^T (J_aug M^-1 J_aug^T)^-1 J_aug M^-1; both agree on tau_mu to round-off).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import pairwise

import numpy as np

from .errors import HierarchyDimensionError, InvalidParameter
from .storage import LevelStorage, MultiLevelOutput, readonly


# ----------------------------------------------------------------------------- level input
@dataclass(frozen=True)
class LevelInput:
    """Per-cycle data of one priority level.

    Attributes:
        J: task Jacobian (m, n) [task unit / joint unit], dx_i = J_i q_dot (5.25).
        gradient: dV_i/dx_i (m,) [N | Nm], e.g. K x_tilde for (5.9).
        potential: V_i(x_tilde_i) [J].
        D: task damping (m, m) [Ns/m | Nms/rad], positive definite.
        J_dot: dJ_i/dt (m, n) along the current motion; needed only for tau_mu (None: treated as
            unknown, tau_mu is then not computed).
        name: label used in messages.
    """

    J: np.ndarray
    gradient: np.ndarray
    potential: float
    D: np.ndarray
    J_dot: np.ndarray | None = None
    name: str = ""

    def __post_init__(self) -> None:
        J = np.array(self.J, dtype=float, ndmin=2)
        m = J.shape[0]
        grad = np.array(self.gradient, dtype=float).reshape(-1)
        D = np.array(self.D, dtype=float, ndmin=2)
        if grad.shape != (m,):
            raise InvalidParameter(f"{self.name or 'level'}.gradient", f"expected ({m},), got {grad.shape}")
        if D.shape != (m, m):
            raise InvalidParameter(f"{self.name or 'level'}.D", f"expected ({m}, {m}), got {D.shape}")
        if not (np.all(np.isfinite(J)) and np.all(np.isfinite(grad)) and np.all(np.isfinite(D))):
            raise InvalidParameter(self.name or "level", "J, gradient and D must be finite")
        object.__setattr__(self, "J", readonly(J))
        object.__setattr__(self, "gradient", readonly(grad))
        object.__setattr__(self, "D", readonly(D))
        object.__setattr__(self, "potential", float(self.potential))
        if self.J_dot is not None:
            Jd = np.array(self.J_dot, dtype=float, ndmin=2)
            if Jd.shape != J.shape:
                raise InvalidParameter(f"{self.name or 'level'}.J_dot", f"expected {J.shape}, got {Jd.shape}")
            object.__setattr__(self, "J_dot", readonly(Jd))

    @classmethod
    def quadratic(
        cls,
        J: np.ndarray,
        x_err: np.ndarray,
        K: np.ndarray,
        D: np.ndarray,
        J_dot: np.ndarray | None = None,
        name: str = "",
    ) -> LevelInput:
        """Level with the quadratic potential V = 1/2 x_tilde^T K x_tilde (5.9), gradient K x_tilde.

        ``x_err`` = x_i(q) - x_i,des (m,) [m | rad]; ``K`` (m, m) [N/m | Nm/rad].
        """
        x = np.asarray(x_err, dtype=float).reshape(-1)
        K = np.array(K, dtype=float, ndmin=2)
        return cls(J=J, gradient=K @ x, potential=0.5 * x @ K @ x, D=D, J_dot=J_dot, name=name)


# ----------------------------------------------------------------------------- decomposition
@dataclass(frozen=True)
class HierarchicalDecomposition:
    """Hierarchical velocity coordinates of Sec. 5.2.2 at one configuration (arrays read-only).

    Attributes:
        Z: null-space bases Z_i (m_bar_i, n) (5.51).
        Z_dot: their time derivatives, or None if no Jacobian derivatives were given.
        J_bar: extended Jacobian (n, n) (5.41), rows J_bar_i (5.44).
        J_bar_inv: its inverse [Z_1^T ... Z_r^T] (n, n) (5.52).
        Lambda_blocks: Lambda_i = Z_i M Z_i^T (5.56).
        N: dynamically consistent projectors N_i (5.45), N_1 = I (only from :func:`decompose_reference`).
        slices: index ranges of the levels in v.
    """

    Z: tuple[np.ndarray, ...]
    Z_dot: tuple[np.ndarray, ...] | None
    J_bar: np.ndarray
    J_bar_inv: np.ndarray
    Lambda_blocks: tuple[np.ndarray, ...]
    N: tuple[np.ndarray, ...]
    slices: tuple[slice, ...]

    @property
    def Lambda(self) -> np.ndarray:
        """Full Lambda = J_bar^-T M J_bar^-1 assembled from the blocks (5.55)."""
        n = self.J_bar.shape[0]
        L = np.zeros((n, n))
        for s, Li in zip(self.slices, self.Lambda_blocks):
            L[s, s] = Li
        return L

    def J_bar_level(self, i: int) -> np.ndarray:
        """J_bar_i (m_bar_i, n) of level i (0-based)."""
        return self.J_bar[self.slices[i]]


def _dc_transpose_inverse(J, Jd, A, Ad):
    """Z = (J^{M+})^T = (J A J^T)^-1 J A (5.33) with A = M^-1, and its time derivative.

    Z_dot = L (J_dot A + J A_dot - d/dt(J A J^T) Z), L = (J A J^T)^-1.
    """
    JA = J @ A
    L_inv = JA @ J.T
    Z = np.linalg.solve(L_inv, JA)
    if Jd is None:
        return Z, None
    L_inv_dot = Jd @ A @ J.T + J @ Ad @ J.T + JA @ Jd.T
    Zd = np.linalg.solve(L_inv, Jd @ A + J @ Ad - L_inv_dot @ Z)
    return Z, Zd


def decompose_reference(
    M: np.ndarray,
    jacobians: Sequence[np.ndarray],
    jacobian_dots: Sequence[np.ndarray] | None = None,
    C: np.ndarray | None = None,
    M_inv: np.ndarray | None = None,
) -> HierarchicalDecomposition:
    """Null-space bases (5.51), J_bar (5.44), (5.41), its inverse (5.52) and Lambda_i (5.56), literally.

    Reference implementation (one projector (5.45) per level, Z_r from the SVD (5.46)); the
    per-cycle :func:`decompose` computes the same quantities through one Cholesky factorization.

    Args:
        M: joint inertia (n, n) [kg m^2].
        jacobians: J_1..J_r, (m_i, n); J_1..J_{r-1} of full row rank and jointly non-conflicting.
        jacobian_dots: dJ_i/dt (m_i, n) along the current motion; with ``C`` enables Z_dot (for mu).
        C: Coriolis/centrifugal matrix (n, n) with M_dot = C + C^T (2.7); needed with jacobian_dots.
        M_inv: M^-1 if already known.

    Raises:
        HierarchyDimensionError: sum_{i<r} m_i >= n (no null space left for the last level), or a
            single level that is not square.
    """
    M = np.asarray(M, dtype=float)
    n = M.shape[0]
    Js = [np.atleast_2d(np.asarray(J, dtype=float)) for J in jacobians]
    r = len(Js)
    dims = [J.shape[0] for J in Js]
    if r == 0:
        raise HierarchyDimensionError("a hierarchy needs at least one level")
    if any(J.shape[1] != n for J in Js):
        raise HierarchyDimensionError(f"all Jacobians need {n} columns, got {[J.shape for J in Js]}")
    m_upper = sum(dims[:-1])
    if r == 1 and dims[0] != n:
        raise HierarchyDimensionError(f"a single level must be square (m_1 = n = {n}), got m_1 = {dims[0]}")
    if r > 1 and m_upper >= n:
        raise HierarchyDimensionError(
            f"levels 1..{r - 1} have {m_upper} rows in total (dims {dims[:-1]}), leaving no null space of n = {n}"
        )
    with_dot = jacobian_dots is not None
    if with_dot:
        if C is None:
            raise InvalidParameter("C", "the Coriolis matrix is needed with jacobian_dots (M_dot = C + C^T)")
        Jds = [np.atleast_2d(np.asarray(Jd, dtype=float)) for Jd in jacobian_dots]
        A = np.linalg.inv(M) if M_inv is None else np.asarray(M_inv, dtype=float)
        Ad = -A @ (C + C.T) @ A  # d/dt M^-1 = -M^-1 M_dot M^-1
    else:
        Jds = [None] * r
        A = np.linalg.inv(M) if M_inv is None else np.asarray(M_inv, dtype=float)
        Ad = None
    eye = np.eye(n)
    Z, Zd, N = [], [], [eye]
    # level 1: Z_1 = (J_1^{M+})^T (5.51)
    Z1, Z1d = _dc_transpose_inverse(Js[0], Jds[0], A, Ad)
    Z.append(Z1)
    Zd.append(Z1d)
    for i in range(1, r):
        Ja = np.vstack(Js[:i])  # J_aug_{i-1} (4.10)
        Jad = np.vstack(Jds[:i]) if with_dot else None
        Za, Zad = _dc_transpose_inverse(Ja, Jad, A, Ad)
        Ni = eye - Ja.T @ Za  # (5.45): N_i = I - J_aug^T (J_aug^{M+})^T
        N.append(Ni)
        if i < r - 1:  # Z_i = J_i M^-1 N_i (5.51)
            Zi = Js[i] @ A @ Ni
            Zid = None
            if with_dot:
                Nid = -(Jad.T @ Za + Ja.T @ Zad)
                Zid = Jds[i] @ A @ Ni + Js[i] @ Ad @ Ni + Js[i] @ A @ Nid
        else:  # Z_r = Y_{r-1} from the SVD of J_aug_{r-1} (5.46)-(5.48)
            _, _, Vt = np.linalg.svd(Ja)
            Zi = Vt[Ja.shape[0] :]
            Zid = None
            if with_dot:  # minimal-rotation derivative keeping Y J_aug^T = 0
                Zid = -Zi @ Jad.T @ np.linalg.solve(Ja @ Ja.T, Ja)
        Z.append(Zi)
        Zd.append(Zid)
    ZM = [Zi @ M for Zi in Z]
    Lam = [zm @ Zi.T for zm, Zi in zip(ZM, Z)]  # (5.56)
    Jbar = np.vstack([np.linalg.solve(L, zm) for L, zm in zip(Lam, ZM)])  # (5.44)
    slices = _slices([Zi.shape[0] for Zi in Z])
    return HierarchicalDecomposition(
        Z=tuple(readonly(z) for z in Z),
        Z_dot=tuple(readonly(z) for z in Zd) if with_dot else None,
        J_bar=readonly(Jbar),
        J_bar_inv=readonly(np.vstack(Z).T),
        Lambda_blocks=tuple(readonly(L) for L in Lam),
        N=tuple(readonly(x) for x in N),
        slices=slices,
    )


def _slices(sizes: Sequence[int]) -> tuple[slice, ...]:
    """Consecutive index ranges of blocks with the given sizes."""
    b = np.cumsum([0, *sizes])
    return tuple(slice(int(x), int(y)) for x, y in pairwise(b))


def _freeze(a: np.ndarray) -> np.ndarray:
    """Mark an array this module created as read-only (no copy)."""
    a.setflags(False)
    return a


def _check_levels(M, jacobians):
    n = M.shape[0]
    Js = [np.atleast_2d(np.asarray(J, dtype=float)) for J in jacobians]
    r = len(Js)
    if r == 0:
        raise HierarchyDimensionError("a hierarchy needs at least one level")
    if any(J.shape[1] != n for J in Js):
        raise HierarchyDimensionError(f"all Jacobians need {n} columns, got {[J.shape for J in Js]}")
    dims = [J.shape[0] for J in Js]
    if r == 1 and dims[0] != n:
        raise HierarchyDimensionError(f"a single level must be square (m_1 = n = {n}), got m_1 = {dims[0]}")
    if r > 1 and sum(dims[:-1]) >= n:
        raise HierarchyDimensionError(
            f"levels 1..{r - 1} have {sum(dims[:-1])} rows in total (dims {dims[:-1]}), leaving no null space of n = {n}"
        )
    return Js, dims


def decompose(
    M: np.ndarray,
    jacobians: Sequence[np.ndarray],
    jacobian_dots: Sequence[np.ndarray] | None = None,
    C: np.ndarray | None = None,
    M_inv: np.ndarray | None = None,
) -> HierarchicalDecomposition:
    """Same quantities as :func:`decompose_reference` -- (5.44), (5.51), (5.52), (5.56) -- per cycle.

    Let J_s = [J_1; ...; J_{r-1}], W = J_s M^-1 and G = W J_s^T = R R^T (Cholesky, R lower). The
    rows of Q = R^-1 W are M-orthonormal (Q M Q^T = I), and block i of W minus its M-projection on the
    blocks above -- J_i M^-1 N_i of (5.51) -- equals R_ii Q_i. Hence Z_1 = R_11^-T Q_1 (= (J_1^{M+})^T),
    Z_i = R_ii Q_i (1 < i < r), Lambda_1 = (R_11 R_11^T)^-1, Lambda_i = R_ii R_ii^T, J_bar_1 = J_1,
    J_bar_i = R_ii^-T (R^-1 J_s)_i; Z_r = Y_{r-1}, an orthonormal null-space basis of J_s (from a
    complete QR instead of the SVD (5.46): the same subspace; torques and storages are invariant to the
    choice of basis within it). Time derivatives follow from
    G_dot: R_dot = R Phi(R^-1 G_dot R^-T) (Phi: lower triangle, half diagonal), Q_dot = R^-1 W_dot - Phi Q.
    Projectors N_i are not formed (``N`` is empty).
    """
    M = np.asarray(M, dtype=float)
    n = M.shape[0]
    Js, dims = _check_levels(M, jacobians)
    r = len(Js)
    A = np.linalg.inv(M) if M_inv is None else np.asarray(M_inv, dtype=float)
    with_dot = jacobian_dots is not None
    if with_dot and C is None:
        raise InvalidParameter("C", "the Coriolis matrix is needed with jacobian_dots (M_dot = C + C^T)")
    upper = dims if r == 1 else dims[:-1]
    up = _slices(upper)
    Js_u = np.vstack(Js[: len(upper)])
    W = Js_u @ A
    G = W @ Js_u.T
    R = np.linalg.cholesky(G)
    Rinv = np.linalg.inv(R)
    Q = Rinv @ W
    QM = Rinv @ Js_u
    if with_dot:
        Jds_u = np.vstack([np.atleast_2d(np.asarray(Jd, dtype=float)) for Jd in jacobian_dots[: len(upper)]])
        # W_dot = J_s_dot M^-1 + J_s d/dt(M^-1) = (J_s_dot - W M_dot) M^-1, M_dot = C + C^T
        Wd = (Jds_u - W @ (C + C.T)) @ A
        Gd = Wd @ Js_u.T + W @ Jds_u.T
        X = Rinv @ Gd @ Rinv.T
        Phi = np.tril(X, -1) + 0.5 * np.diag(np.diag(X))
        Rd = R @ Phi
        Qd = Rinv @ Wd - Phi @ Q
    # all upper levels at once with block-diagonal factors (R^-1 is block lower triangular too)
    mask = _block_mask(tuple(upper))
    s0 = up[0]
    R11inv = Rinv[s0, s0]
    Rb = R * mask  # diag(R_ii)
    T = Rb.copy()
    T[s0, s0] = R11inv.T  # Z_u = T Q: Z_1 = R_11^-T Q_1, Z_i = R_ii Q_i
    S = Rinv.T * mask
    S[s0, s0] = R[s0, s0]  # J_bar_u = S R^-1 J_s: J_bar_1 = J_1, J_bar_i = R_ii^-T (R^-1 J_s)_i
    Zu = T @ Q
    Jbu = S @ QM
    RRt = Rb @ Rb.T
    Lam = [R11inv.T @ R11inv] + [RRt[sl, sl] for sl in up[1:]]  # (5.56)
    Z_rows, Jb_rows, Zd_rows = [Zu], [Jbu], []
    if with_dot:
        Td = Rd * mask
        Td[s0, s0] = -(R11inv @ Rd[s0, s0] @ R11inv).T
        Zd_rows.append(Td @ Q + T @ Qd)
    if r > 1:  # Z_r = Y_{r-1} (5.51): orthonormal basis of the null space of J_s (complete QR of J_s^T)
        Qf, _ = np.linalg.qr(Js_u.T, mode="complete")
        Y = Qf[:, Js_u.shape[0] :].T
        YM = Y @ M
        Lr = YM @ Y.T
        Z_rows.append(Y)
        Lam.append(Lr)
        Jb_rows.append(np.linalg.solve(Lr, YM))
        if with_dot:
            # Any Y_dot with Y_dot J_s^T = -Y J_s_dot^T belongs to a smooth basis; they differ by a
            # within-span term that changes only mu_rr (unused by tau_mu). Y_dot = -Y J_s_dot^T G^-1 W
            # (G^-1 W = R^-T Q) needs no further factorization.
            Zd_rows.append(-(Y @ Jds_u.T) @ (Rinv.T @ Q))
    slices = _slices([*upper, n - Js_u.shape[0]] if r > 1 else upper)
    Zs = _freeze(np.vstack(Z_rows))
    Zds = _freeze(np.vstack(Zd_rows)) if with_dot else None
    return HierarchicalDecomposition(
        Z=tuple(Zs[sl] for sl in slices),
        Z_dot=tuple(Zds[sl] for sl in slices) if with_dot else None,
        J_bar=_freeze(np.vstack(Jb_rows)),
        J_bar_inv=Zs.T,
        Lambda_blocks=tuple(_freeze(np.array(x)) for x in Lam),
        N=(),
        slices=slices,
    )


@lru_cache(maxsize=64)
def _block_mask(sizes: tuple[int, ...]) -> np.ndarray:
    """(m, m) with ones on the diagonal blocks of the given sizes (read-only, cached)."""
    m = sum(sizes)
    out = np.zeros((m, m))
    for sl in _slices(sizes):
        out[sl, sl] = 1.0
    return _freeze(out)


def coriolis_mu(dec: HierarchicalDecomposition, M: np.ndarray, C: np.ndarray) -> np.ndarray:
    """mu = Lambda (J_bar M^-1 C - J_bar_dot) J_bar^-1 = Z C Z^T + Z M Z_dot^T, eq. (5.57), (n, n)."""
    if dec.Z_dot is None:
        raise InvalidParameter("jacobian_dots", "mu needs the decomposition computed with jacobian_dots and C")
    Z = dec.J_bar_inv.T
    Zd = np.vstack(dec.Z_dot)
    return Z @ C @ Z.T + Z @ M @ Zd.T


def off_block_diagonal(mu: np.ndarray, slices: Sequence[slice]) -> np.ndarray:
    """mu with its diagonal blocks mu_ii set to zero (the couplings cancelled by (5.60))."""
    out = np.array(mu, dtype=float)
    for s in slices:
        out[s, s] = 0.0
    return out


def tau_mu(dec: HierarchicalDecomposition, mu: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Power-conserving compensation tau_mu = sum_i J_bar_i^T sum_{j != i} mu_ij v_j, eq. (5.60), (n,) [Nm].

    tau_mu^T q_dot = v^T mu_off v = 0 because mu_ij = -mu_ji^T for i != j (Lambda block-diagonal).
    """
    return dec.J_bar.T @ (off_block_diagonal(mu, dec.slices) @ v)


def tau_mu_from_terms(dec: HierarchicalDecomposition, M: np.ndarray, C: np.ndarray, v: np.ndarray) -> np.ndarray:
    """tau_mu of (5.60) without forming mu: same result as ``tau_mu(dec, coriolis_mu(dec, M, C), v)``.

    With V (n, r) holding v_i in block i of column i, column i of Z (C Z^T + M Z_dot^T) V is
    mu[:, block i] v_i; their sum is mu v, and block i of column i is mu_ii v_i.
    """
    if dec.Z_dot is None:
        raise InvalidParameter("jacobian_dots", "tau_mu needs the decomposition computed with jacobian_dots and C")
    r = len(dec.slices)
    V = np.zeros((v.size, r))
    for i, sl in enumerate(dec.slices):
        V[sl, i] = v[sl]
    Z = dec.J_bar_inv.T
    Zd = np.vstack(dec.Z_dot)
    cols = Z @ (C @ (dec.J_bar_inv @ V) + M @ (Zd.T @ V))  # (n, r)
    mu_off_v = cols.sum(axis=1)
    for i, sl in enumerate(dec.slices):
        mu_off_v[sl] -= cols[sl, i]
    return dec.J_bar.T @ mu_off_v


# ----------------------------------------------------------------------------- storages
def level_storages(
    dec: HierarchicalDecomposition,
    levels: Sequence[LevelInput],
    q_dot: np.ndarray,
    v: np.ndarray | None = None,
    F_ext: Sequence[np.ndarray] | None = None,
) -> tuple[LevelStorage, ...]:
    """S_i = 1/2 v_i^T Lambda_i v_i + V_i (5.64) and S_i_dot (5.65) for every level.

    S_i_dot = v_i^T F_i,ext - v_i^T Z_i J_i^T D_i J_i q_dot - v_i^T Z_i J_i^T dV_i/dx_i^T
    + dV_i/dx_i J_i q_dot, the rate along the ideal closed loop (5.62); ``F_ext`` (per level,
    (m_bar_i,)) defaults to zero (free motion).
    """
    v = dec.J_bar @ q_dot if v is None else v
    out = []
    for i, (lvl, s, Zi, Li) in enumerate(zip(levels, dec.slices, dec.Z, dec.Lambda_blocks)):
        vi = v[s]
        kin = 0.5 * vi @ Li @ vi
        xd = lvl.J @ q_dot
        ZJt = Zi @ lvl.J.T  # (m_bar_i, m_i)
        rate = -vi @ ZJt @ (lvl.D @ xd) - vi @ ZJt @ lvl.gradient + lvl.gradient @ xd
        if F_ext is not None:
            rate += vi @ np.asarray(F_ext[i], dtype=float)
        out.append(LevelStorage(level=i + 1, storage=kin + lvl.potential, kinetic=kin, potential=lvl.potential, rate=rate))
    return tuple(out)


# ----------------------------------------------------------------------------- controllers
def _check_vectors(n: int, g: np.ndarray, q_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    g = np.asarray(g, dtype=float).reshape(-1)
    q_dot = np.asarray(q_dot, dtype=float).reshape(-1)
    if g.shape != (n,) or q_dot.shape != (n,):
        raise InvalidParameter("g, q_dot", f"expected ({n},), got {g.shape} and {q_dot.shape}")
    return g, q_dot


class MultiLevelComplianceController:
    """Control law (5.58): tau = sum_i tau_p_i + tau_mu + g(q), with tau_p_i of (5.59) and tau_mu of (5.60).

    ``coriolis_compensation`` switches tau_mu (Experiment #2 of Sec. 5.2.5 runs without it);
    ``gravity_compensation`` switches g(q). Stateless: one call per control cycle.
    """

    name = "multi_level"

    def __init__(self, coriolis_compensation: bool = True, gravity_compensation: bool = True) -> None:
        self.coriolis_compensation = bool(coriolis_compensation)
        self.gravity_compensation = bool(gravity_compensation)

    def compute(
        self,
        M: np.ndarray,
        C: np.ndarray,
        g: np.ndarray,
        q_dot: np.ndarray,
        levels: Sequence[LevelInput],
        M_inv: np.ndarray | None = None,
        F_ext: Sequence[np.ndarray] | None = None,
    ) -> MultiLevelOutput:
        """One cycle. M, C (n, n) with M_dot = C + C^T, g (n,) [Nm], q_dot (n,) [rad/s]; ``F_ext`` only for S_i_dot."""
        M = np.asarray(M, dtype=float)
        C = np.asarray(C, dtype=float)
        g, q_dot = _check_vectors(M.shape[0], g, q_dot)
        use_mu = self.coriolis_compensation
        if use_mu and any(lvl.J_dot is None for lvl in levels):
            missing = [lvl.name or str(k + 1) for k, lvl in enumerate(levels) if lvl.J_dot is None]
            raise InvalidParameter("J_dot", f"tau_mu needs J_dot on every level; missing on {missing}")
        dec = decompose(M, [lvl.J for lvl in levels], [lvl.J_dot for lvl in levels] if use_mu else None, C=C, M_inv=M_inv)
        v = dec.J_bar @ q_dot  # (5.41)
        tau_p, storages = [], []
        for i, (lvl, Zi, s, Li) in enumerate(zip(levels, dec.Z, dec.slices, dec.Lambda_blocks)):
            xd = lvl.J @ q_dot
            F = lvl.gradient + lvl.D @ xd  # F_i of (5.59)
            ZJtF = Zi @ (lvl.J.T @ F)  # null-space task force (Fig. 5.12)
            tau_p.append(_freeze(-dec.J_bar[s].T @ ZJtF))  # (5.59)
            vi = v[s]
            kin = 0.5 * float(vi @ Li @ vi)
            rate = float(lvl.gradient @ xd - vi @ ZJtF)  # (5.65) with F_ext = 0
            if F_ext is not None:
                rate += float(vi @ np.asarray(F_ext[i], dtype=float))
            storages.append(LevelStorage(i + 1, kin + lvl.potential, kin, lvl.potential, rate))  # (5.64)
        t_mu = tau_mu_from_terms(dec, M, C, v) if use_mu else np.zeros_like(q_dot)
        tau = np.sum(tau_p, axis=0) + t_mu + (g if self.gravity_compensation else 0.0)  # (5.58)
        return MultiLevelOutput(
            tau=_freeze(tau),
            tau_p=tuple(tau_p),
            tau_mu=_freeze(t_mu),
            v=_freeze(v),
            storages=tuple(storages),
            formulation=self.name,
        )


class ProjectorStackController:
    """Chapter 4 formulation: tau = sum_i N_i J_i^T (-F_i) + g(q) with the projectors of
    :class:`wbc_controller.hierarchy.TaskHierarchy` (``projector_type`` from its PROJECTOR_TYPES,
    default ``augmented_dynamic`` = (4.9)-(4.13) with W = M).

    With ``augmented_dynamic`` the projected torques equal (5.59) by (5.50); the difference to
    :class:`MultiLevelComplianceController` is the missing tau_mu. The storages S_i (5.64) are
    evaluated with the same hierarchical decomposition, so both formulations publish them.
    """

    name = "projector_stack"

    def __init__(self, projector_type: str = "augmented_dynamic", gravity_compensation: bool = True) -> None:
        from ..hierarchy import TaskHierarchy

        self._hierarchy = TaskHierarchy(projector_type)  # raises UnknownProjectorType listing the valid names
        self.projector_type = projector_type
        self.gravity_compensation = bool(gravity_compensation)

    def compute(
        self,
        M: np.ndarray,
        C: np.ndarray,
        g: np.ndarray,
        q_dot: np.ndarray,
        levels: Sequence[LevelInput],
        M_inv: np.ndarray | None = None,
        F_ext: Sequence[np.ndarray] | None = None,
        K_joint: np.ndarray | None = None,
    ) -> MultiLevelOutput:
        """One cycle; same arguments as :meth:`MultiLevelComplianceController.compute` (C is unused)."""
        from ..hierarchy import HierarchyLevel

        M = np.asarray(M, dtype=float)
        g, q_dot = _check_vectors(M.shape[0], g, q_dot)
        hl = [HierarchyLevel(J=lvl.J, tau=-lvl.J.T @ (lvl.gradient + lvl.D @ (lvl.J @ q_dot)), name=lvl.name) for lvl in levels]
        res = self._hierarchy.evaluate(hl, M, K_joint)
        dec = decompose(M, [lvl.J for lvl in levels], M_inv=M_inv)
        v = dec.J_bar @ q_dot
        tau = res.tau + (g if self.gravity_compensation else 0.0)
        return MultiLevelOutput(
            tau=readonly(tau),
            tau_p=tuple(readonly(t) for t in res.tau_projected),
            tau_mu=readonly(np.zeros_like(q_dot)),
            v=readonly(v),
            storages=level_storages(dec, levels, q_dot, v, F_ext),
            formulation=self.name,
        )


FORMULATIONS: tuple[str, ...] = (MultiLevelComplianceController.name, ProjectorStackController.name)


def make_formulation(name: str, **options) -> MultiLevelComplianceController | ProjectorStackController:
    """Construct a hierarchical controller by name (one of :data:`FORMULATIONS`), e.g. from configuration.

    ``options`` go to the constructor (``coriolis_compensation``/``gravity_compensation`` for
    ``multi_level``; ``projector_type``/``gravity_compensation`` for ``projector_stack``).

    Raises:
        UnknownFormulation: ``name`` is not in FORMULATIONS (the message lists them).
    """
    from .errors import UnknownFormulation

    if name == MultiLevelComplianceController.name:
        return MultiLevelComplianceController(**options)
    if name == ProjectorStackController.name:
        return ProjectorStackController(**options)
    raise UnknownFormulation(name, FORMULATIONS)
