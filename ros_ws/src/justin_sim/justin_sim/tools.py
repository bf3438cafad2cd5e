"""Tools of Table 7.1 (sponge for the mug, window wiper, broom), the mug, and the rigid grasp mechanism.

Each tool is a free body in the scene whose origin is its grasp frame (site ``{tool}_grasp``) and
whose tool frame is the site ``{tool}_tcp`` (x axis = pressing direction, as in Table 7.1). The scene
holds one weld equality ``grasp_{side}_{tool}`` per hand and tool, inactive at load. Attaching
teleports the tool so that ``{tool}_grasp`` coincides with the hand's ``{side}_grasp`` site, gives
it the hand's velocity, writes the weld's relative pose and activates it. Grasping (:func:`grasp`)
welds the object where it is: the weld's relative pose is the current one, nothing moves; a second hand
is welded to a held tool the same way (a two-handed grip).
Detaching deactivates the weld (the tool then falls freely). Hand-tool contacts are excluded in the scene.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .errors import UnknownNameError

TOOL_NAMES: tuple[str, ...] = ("sponge", "wiper", "broom", "mug")
"""Objects a hand can hold in the default scene: the Table 7.1 tools and the mug."""
HAND_SIDES: tuple[str, ...] = ("left", "right")
"""Hands that can hold a tool."""


@dataclass(frozen=True)
class ToolGrasp:
    """Indices of one tool in a compiled model."""

    name: str
    body: int
    qpos_adr: int
    dof_adr: int
    grasp_site: int
    tcp_site: int
    welds: dict[str, int]  # side -> equality id


def find_tools(model: mujoco.MjModel) -> dict[str, ToolGrasp]:
    """Tools present in ``model`` (a tool needs a body, a free joint, both sites and its welds)."""
    tools = {}
    for name in TOOL_NAMES:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            continue
        jnt = model.body_jntadr[body]
        welds = {
            side: mujoco.mj_name2id(
                model, mujoco.mjtObj.mjOBJ_EQUALITY, f"grasp_{side}_{name}"
            )
            for side in HAND_SIDES
        }
        if (
            jnt < 0
            or int(model.jnt_type[jnt]) != int(mujoco.mjtJoint.mjJNT_FREE)
            or min(welds.values()) < 0
        ):
            continue
        tools[name] = ToolGrasp(
            name=name,
            body=body,
            qpos_adr=int(model.jnt_qposadr[jnt]),
            dof_adr=int(model.jnt_dofadr[jnt]),
            grasp_site=mujoco.mj_name2id(
                model, mujoco.mjtObj.mjOBJ_SITE, f"{name}_grasp"
            ),
            tcp_site=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{name}_tcp"),
            welds=welds,
        )
    return tools


def transform_grasp_tcp(model: mujoco.MjModel, tool: ToolGrasp) -> np.ndarray:
    """Homogeneous transform (4, 4) of the tool frame in the grasp frame (constant: the tool is rigid).

    With the tool held, T_world_tcp = T_world_{side}_grasp @ transform_grasp_tcp: this is the offset the
    controller appends to its ``{side}_grasp`` frame.
    """
    # tool body origin == grasp frame, so the tcp site's local pose is the answer
    T = np.eye(4)
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, model.site_quat[tool.tcp_site])
    T[:3, :3] = mat.reshape(3, 3)
    T[:3, 3] = model.site_pos[tool.tcp_site]
    return T


def attach(
    model: mujoco.MjModel, data: mujoco.MjData, tool: ToolGrasp, side: str
) -> None:
    """Rigidly attach ``tool`` to the hand ``side`` at its grasp (teleport, match velocity, activate weld)."""
    if side not in HAND_SIDES:
        raise UnknownNameError(
            f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}"
        )
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{side}_grasp")
    hand = model.site_bodyid[site]
    mujoco.mj_kinematics(model, data)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, data.site_xmat[site])
    data.qpos[tool.qpos_adr : tool.qpos_adr + 3] = data.site_xpos[site]
    data.qpos[tool.qpos_adr + 3 : tool.qpos_adr + 7] = quat
    mujoco.mj_forward(model, data)
    vel = np.zeros(6)  # [angular; linear] at the site, world orientation
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
    rot = data.site_xmat[site].reshape(3, 3)
    data.qvel[tool.dof_adr : tool.dof_adr + 3] = vel[
        3:
    ]  # free joint: world linear velocity
    data.qvel[tool.dof_adr + 3 : tool.dof_adr + 6] = (
        rot.T @ vel[:3]
    )  # body-frame angular velocity
    eq = tool.welds[side]
    assert model.eq_obj1id[eq] == hand, "weld body1 must be the hand"
    # weld data: anchor (3), relpos (3) = tool origin in hand frame, relquat (4) = tool orientation in hand frame
    model.eq_data[eq, 0:3] = 0.0
    model.eq_data[eq, 3:6] = model.site_pos[site]
    model.eq_data[eq, 6:10] = model.site_quat[site]
    data.eq_active[eq] = 1


def grasp(model: mujoco.MjModel, data: mujoco.MjData, tool: ToolGrasp, side: str) -> None:
    """Weld ``tool`` to the hand ``side`` at their current relative pose (no teleport, velocities untouched).

    Needs the current kinematics (``xpos``/``xquat``), as between two :meth:`Simulator.step` calls.
    """
    if side not in HAND_SIDES:
        raise UnknownNameError(
            f"unknown hand {side!r}; valid hands: {list(HAND_SIDES)}"
        )
    eq = tool.welds[side]
    hand = model.site_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{side}_grasp")]
    assert model.eq_obj1id[eq] == hand and model.eq_obj2id[eq] == tool.body, "weld must be hand -> tool"
    # weld with anchor 0: xpos_hand + R_hand relpos = xpos_tool and quat_hand * relquat = quat_tool
    rot = data.xmat[hand].reshape(3, 3)
    inv = np.zeros(4)
    mujoco.mju_negQuat(inv, data.xquat[hand])
    relquat = np.zeros(4)
    mujoco.mju_mulQuat(relquat, inv, data.xquat[tool.body])
    model.eq_data[eq, 0:3] = 0.0
    model.eq_data[eq, 3:6] = rot.T @ (data.xpos[tool.body] - data.xpos[hand])
    model.eq_data[eq, 6:10] = relquat
    data.eq_active[eq] = 1


def detach(data: mujoco.MjData, tool: ToolGrasp, side: str) -> None:
    """Release ``tool`` from hand ``side`` (deactivate its weld)."""
    data.eq_active[tool.welds[side]] = 0


def hand_distance(model: mujoco.MjModel, data: mujoco.MjData, tool: ToolGrasp, hand_body: int,
                  distmax: float) -> float:
    """Smallest signed distance [m] between the geoms of ``hand_body`` and those of ``tool`` (negative:
    they overlap, as a hand closed around a stick), at most ``distmax``; needs the current kinematics."""
    hand = np.flatnonzero(model.geom_bodyid == hand_body)
    own = np.flatnonzero(model.geom_bodyid == tool.body)
    return min(
        (mujoco.mj_geomDistance(model, data, int(a), int(b), distmax, None) for a in hand for b in own),
        default=distmax,
    )
