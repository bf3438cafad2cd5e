"""Shared helpers for the Chapter 4 tests: realistic M(q) and frame Jacobians.

Uses the Justin-like MJCF (ros_ws/src/justin_sim/justin_sim/models/justin.xml, 35 DoF).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parents[1]
JUSTIN_XML = ROOT / "ros_ws/src/justin_sim/justin_sim/models/justin.xml"
EXAMPLES = ROOT / "examples"
if str(EXAMPLES) not in sys.path:
    sys.path.insert(0, str(EXAMPLES))
try:  # the colcon overlay (scripts/env.sh) provides wbc_controller; fall back to the source tree
    import wbc_controller  # noqa: F401
except ImportError:  # pragma: no cover
    sys.path.insert(0, str(ROOT / "ros_ws/src/wbc_controller"))


def load_robot(allow_sample: bool = False) -> tuple[pin.Model, list[int], str]:
    """(model, task frame ids, source name) of the Justin-like MJCF.

    Task frames: both TCP sites plus torso_center and head_camera. If justin.xml is absent,
    tests are skipped with a clear message; ``allow_sample=True`` (benchmark) falls back to
    Pinocchio's sample humanoid instead. A file that exists but does not parse is an error.
    """
    if JUSTIN_XML.exists():
        model = pin.buildModelFromMJCF(str(JUSTIN_XML))
        names = [f.name for f in model.frames]
        tcp = [i for i, nm in enumerate(names) if nm.lower().endswith("tcp")]
        extra = [names.index(nm) for nm in ("torso_center", "head_camera") if nm in names]
        if len(tcp) < 2:
            raise RuntimeError(f"{JUSTIN_XML} has no left/right *tcp frames: {names}")
        return model, tcp + extra, "justin.xml"
    if not allow_sample:
        import pytest

        pytest.skip(f"Justin model {JUSTIN_XML} is absent (built by the justin_sim work package)")
    model = pin.buildSampleModelHumanoid()
    names = [f.name for f in model.frames]
    wanted = ["rarm_effector_body", "larm_effector_body", "rleg_effector_body", "larm_elbow_body"]
    return model, [names.index(w) for w in wanted if w in names], "sample humanoid"


def random_state(model: pin.Model, frame_ids: list[int], rng: np.random.Generator):
    """M (nv, nv) [kg m^2] and 6 x nv frame Jacobians (LOCAL_WORLD_ALIGNED) at a random q."""
    data = model.createData()
    lo = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -np.pi)
    hi = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, np.pi)
    lo, hi = np.maximum(lo, -3.0), np.minimum(hi, 3.0)
    # from the caller's seeded generator: pin.randomConfiguration draws from Pinocchio's global
    # C++ generator, which made every configuration depend on the tests that ran before
    q = rng.uniform(lo, hi) if model.nq == model.nv else pin.randomConfiguration(model)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Js = [pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED) for f in frame_ids]
    return q, M, Js


def rel_err(A: np.ndarray, B: np.ndarray) -> float:
    return float(np.linalg.norm(A - B) / max(np.linalg.norm(B), 1e-300))


def full_rank_stack(frame_jacobians: list[np.ndarray], n: int, count: int, min_sigma: float = 1e-2) -> list[np.ndarray]:
    """Up to ``count`` task Jacobians (3 x n position/orientation blocks of the frames, then
    single joint rows) whose stack keeps full row rank with sigma_min > ``min_sigma``
    (the projector theory of Sec. 4.1 assumes non-singular augmented Jacobians)."""
    candidates = []
    for J in frame_jacobians:
        candidates += [J[:3], J[3:]]
    candidates += [np.eye(n)[k : k + 1] for k in range(n)]
    chosen: list[np.ndarray] = []
    for C in candidates:
        S = np.vstack([*chosen, C])
        if S.shape[0] < n and np.linalg.svd(S, compute_uv=False)[-1] > min_sigma:
            chosen.append(C)
        if len(chosen) == count:
            break
    return chosen
