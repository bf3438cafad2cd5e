"""Pinocchio (pin.buildModelFromMJCF on justin.xml) and MuJoCo agree on M(q), g(q), bias forces and frame poses.

Joints are mapped by name. 50 seeded configurations inside the joint limits with the torso coupling
q_t2 + q_t3 + q_t4 = 0 (3.41) and the torso workspace q_t3 in [max(0, -q_t2), min(135 deg, 135 deg - q_t2)]
(Table 3.2).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from justin_sim import robot_xml

N_CONFIGS = 50
TOL = 1e-8
SITES = (
    "left_tcp",
    "right_tcp",
    "left_grasp",
    "right_grasp",
    "base",
    "torso_center",
    "head_camera",
)


@pytest.fixture(scope="module")
def models():
    path = str(robot_xml())
    m = mujoco.MjModel.from_xml_path(path)
    pm = pin.buildModelFromMJCF(path)
    names = [m.joint(i).name for i in range(m.njnt)]
    iq = np.array([pm.idx_qs[pm.getJointId(n)] for n in names])
    iv = np.array([pm.idx_vs[pm.getJointId(n)] for n in names])
    return m, pm, names, iq, iv


def random_configuration(m: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    """A MuJoCo qpos inside the joint limits with the torso coupling satisfied."""
    q = np.zeros(m.nq)
    for j in range(m.njnt):
        lo, hi = m.jnt_range[j] if m.jnt_limited[j] else (-np.pi, np.pi)
        if m.joint(j).name in ("base_x", "base_y"):
            lo, hi = -3.0, 3.0
        q[m.jnt_qposadr[j]] = rng.uniform(lo, hi)
    adr = {n: m.jnt_qposadr[m.joint(n).id] for n in ("torso_2", "torso_3", "torso_4")}
    q2 = rng.uniform(-np.pi / 2, np.pi / 2)
    q3 = rng.uniform(max(0.0, -q2), min(np.deg2rad(135), np.deg2rad(135) - q2))
    q[adr["torso_2"]], q[adr["torso_3"]], q[adr["torso_4"]] = q2, q3, -(q2 + q3)
    return q


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1.0))


def test_same_joints_and_armature(models):
    m, pm, names, _iq, iv = models
    assert pm.nq == m.nq == 35 and pm.nv == m.nv == 35
    assert sorted(names) == sorted(n for n in pm.names if n != "universe")
    np.testing.assert_allclose(pm.armature[iv], m.dof_armature, rtol=0, atol=0)
    # total mass: Pinocchio's subtree of the root joint equals MuJoCo's robot mass
    pd = pm.createData()
    pin.computeTotalMass(pm, pd)
    assert abs(pd.mass[0] - m.body_subtreemass[1]) < 1e-9


def test_dynamics_and_frames_agree(models):
    m, pm, _names, iq, iv = models
    d = mujoco.MjData(m)
    pd = pm.createData()
    rng = np.random.default_rng(20240603)
    errors = {"M": 0.0, "g": 0.0, "bias": 0.0, "site_pos": 0.0, "site_rot": 0.0}
    site_ids = {s: m.site(s).id for s in SITES}
    frame_ids = {s: pm.getFrameId(s) for s in SITES}
    M = np.zeros((m.nv, m.nv))
    for _ in range(N_CONFIGS):
        q = random_configuration(m, rng)
        v = rng.normal(scale=1.0, size=m.nv)
        qp = np.zeros(pm.nq)
        qp[iq] = q
        vp = np.zeros(pm.nv)
        vp[iv] = v
        # gravity: MuJoCo bias at zero velocity
        d.qpos[:] = q
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        g_mj = d.qfrc_bias.copy()
        mujoco.mj_fullM(m, d, M)
        g_pin = pin.computeGeneralizedGravity(pm, pd, qp)[iv]
        Mp = pin.crba(pm, pd, qp)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        errors["M"] = max(errors["M"], rel(Mp[np.ix_(iv, iv)], M))
        errors["g"] = max(errors["g"], rel(g_pin, g_mj))
        # bias forces C(q, v) v + g(q) with random velocities
        d.qvel[:] = v
        mujoco.mj_forward(m, d)
        b_pin = pin.rnea(pm, pd, qp, vp, np.zeros(pm.nv))[iv]
        errors["bias"] = max(errors["bias"], rel(b_pin, d.qfrc_bias))
        pin.framesForwardKinematics(pm, pd, qp)
        for s in SITES:
            oMf = pd.oMf[frame_ids[s]]
            errors["site_pos"] = max(
                errors["site_pos"], rel(oMf.translation, d.site_xpos[site_ids[s]])
            )
            errors["site_rot"] = max(
                errors["site_rot"],
                float(
                    np.max(
                        np.abs(oMf.rotation - d.site_xmat[site_ids[s]].reshape(3, 3))
                    )
                ),
            )
    print("max relative errors:", {k: f"{e:.2e}" for k, e in errors.items()})
    for key, err in errors.items():
        assert err < TOL, f"{key}: {err:.3e}"


def test_collision_geometry_agrees(models):
    """The swept-sphere volumes Pinocchio/coal load from justin.xml sit where MuJoCo puts them."""
    m, pm, _names, iq, _iv = models
    gm = pin.buildGeomFromMJCF(pm, str(robot_xml()), pin.GeometryType.COLLISION)
    col_names = sorted(
        m.geom(i).name for i in range(m.ngeom) if m.geom(i).name.startswith("col_")
    )
    assert len(col_names) == 27  # Fig. 3.2: 28 volumes, the 28th is the scene's floor
    assert sorted(g.name for g in gm.geometryObjects) == col_names
    d = mujoco.MjData(m)
    pd, gd = pm.createData(), gm.createData()
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(5):
        q = random_configuration(m, rng)
        qp = np.zeros(pm.nq)
        qp[iq] = q
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        pin.updateGeometryPlacements(pm, pd, gm, gd, qp)
        for k, go in enumerate(gm.geometryObjects):
            gid = m.geom(go.name).id
            placement = gd.oMg[k]
            worst = max(
                worst, float(np.max(np.abs(placement.translation - d.geom_xpos[gid])))
            )
            # sphere/capsule axis (z) must agree; radii too
            z_mj = d.geom_xmat[gid].reshape(3, 3)[:, 2]
            worst = max(
                worst, float(np.linalg.norm(np.cross(placement.rotation[:, 2], z_mj)))
            )
            assert abs(go.geometry.radius - m.geom_size[gid, 0]) < 1e-12
    assert worst < 1e-9
