"""Reproduce Fig. 4.11-4.14 (Sec. 4.4.3): singularity avoidance as a unilateral constraint.

Run: ``python examples/ch4_sim3_unilateral.py`` -> examples/output/fig4_11_sim3_arm.png,
fig4_12_sim3_transition.png, fig4_13_sim3_constraint_direction.png, fig4_14_sim3_torques.png
and a summary table (maximum torque rates of the smooth and the classical projection).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from ch4_sims import SIM3_GOAL, SIM3_M0, SIM3_Q_INIT, run_sim3, three_dof_arm

OUT = Path(__file__).resolve().parent / "output"


def torque_rates(r, dt: float) -> dict:
    """Max |d tau/dt| [Nm/s] of the command, of tau2p, and of the projector part N_dot tau2."""
    x = r.extra
    a = x["a"]
    d_tau = np.abs(np.diff(r.tau, axis=0)).max() / dt
    d_tau2p = np.abs(np.diff(x["tau2p"], axis=0)).max() / dt
    return {"dtau": d_tau, "dtau2p": d_tau2p, "a_max": a.max()}


def main(t_end: float = 6.0, dt: float = 1e-3) -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    smooth = run_sim3(True, t_end=t_end, dt=dt)
    classic = run_sim3(False, t_end=t_end, dt=dt)
    tr = smooth.extra["transition"]
    t = smooth.t
    x = smooth.extra
    full = t[x["a"] >= 0.999]

    arm = three_dof_arm()
    fig, ax = plt.subplots(figsize=(6, 5))
    for qq, style, lab in (
        (SIM3_Q_INIT, "o-", "initial"),
        (None, "s-", "final (smooth)"),
    ):
        if qq is None:
            qq = smooth.extra["q_final"]
        P = arm.joint_positions(qq)
        ax.plot(P[:, 0], P[:, 1], style, label=lab)
    ax.plot(*SIM3_GOAL, "o", color="gray", ms=12, label="goal TCP")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Fig. 4.11: planar 3-DOF arm (y up, angles from +y)")
    fig.savefig(OUT / "fig4_11_sim3_arm.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    axes[0].plot(t, x["a"], label="a_1,des")
    axes[0].set_ylabel("activation")
    axes[1].plot(t, 1 - x["a"], label="N_des")
    axes[1].set_ylabel("N_des")
    axes[2].plot(t, x["theta"], label="m_kin")
    axes[2].axhline(SIM3_M0, color="k", ls="--", lw=0.8, label="theta2 = m0")
    axes[2].axhline(tr.theta1, color="k", ls=":", lw=0.8, label="theta1")
    axes[2].set_ylabel("m_kin [-]")
    axes[2].legend(fontsize=7)
    for j in range(3):
        axes[3].plot(t, x["tau2"][:, j], label=f"tau2,{j + 1}")
        axes[4].plot(t, x["tau2p"][:, j], label=f"tau2p,{j + 1}")
    axes[3].set_ylabel("tau2 [Nm]")
    axes[4].set_ylabel("tau2p [Nm]")
    axes[4].set_xlabel("Time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        if full.size:
            ax.axvspan(full.min(), full.max(), color="gray", alpha=0.2)
    axes[3].legend(fontsize=7)
    fig.suptitle(f"Fig. 4.12: smooth transition, N'max = {tr.max_slope:.0f}")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_12_sim3_transition.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, x["tau2p_j"], label="j^T tau2p (constraint direction)")
    ax.plot(t, x["tau2_j"], "--", label="j^T tau2")
    if full.size:
        ax.axvspan(full.min(), full.max(), color="gray", alpha=0.2, label="full activation")
    ax.set_xlabel("Time [s]")
    ax.set_ylabel("torque along j [Nm]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Fig. 4.13: no level-2 torque passes in the constraint direction when fully active")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_13_sim3_constraint_direction.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, r, title in (
        (axes[0], smooth, "continuous null space (4.68), (4.72)"),
        (axes[1], classic, "classical SVD cut-off (4.62)"),
    ):
        for j in range(3):
            ax.plot(r.t, r.tau[:, j], label=f"joint {j + 1}")
        ax.set_title(title)
        ax.set_ylabel("tau = tau1 + tau2p [Nm]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("Time [s]")
    fig.suptitle("Fig. 4.14: control input, smooth vs. classical")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_14_sim3_torques.png", dpi=110)
    plt.close(fig)

    rs, rc = torque_rates(smooth, dt), torque_rates(classic, dt)
    head = ("max|dtau/dt| [Nm/s]", "max|dtau2p/dt| [Nm/s]", "max N_dot tau2 [Nm/s]", "bound [Nm/s]")
    print(f"{'projection':12s} {head[0]:>20s} {head[1]:>22s} {head[2]:>22s} {head[3]:>13s}")
    for name, r, rr in (("smooth", smooth, rs), ("classical", classic, rc)):
        print(f"{name:12s} {rr['dtau']:20.1f} {rr['dtau2p']:22.1f} {r.extra['ndot_tau2'].max():22.1f} {r.extra['rate_bound'].max():13.1f}")
    print(
        f"full activation (smooth): {full.min() if full.size else float('nan'):.3f}-{full.max() if full.size else float('nan'):.3f} s;"
        f" first activation at {t[np.argmax(x['a'] > 0)]:.3f} s; final m_kin {x['theta'][-1]:.3f}"
    )
    return {"smooth": smooth, "classic": classic}


if __name__ == "__main__":
    main()
