"""Reproduce the Sec. 5.2.5 simulations #1-#3 (Fig. 5.16-5.20, Tables 5.4, 5.5) on the planar 4-DOF arm.

Continuous closed loop (controller inside every RK4 stage, dt = 1 ms) for the figures; the table
also gives the settling times with the torque held over each 1 ms step (ZOH), and simulation #3
with the wrong model in the gravity compensation too ("controller") or exact gravity ("true").

Run: ``python examples/ch5_sec525_sims.py`` -> examples/output/fig5_16_17_sim1.png,
fig5_18_sim2.png, fig5_19_20_sim3.png and a summary table.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from wbc_controller.compliance.planar_sims import settling_time, simulate, storage_settling

OUT = Path(__file__).resolve().parent / "output"
ERR_LABELS = ("x~ TCP [m]", "y~ TCP [m]", "sum(q)~ [rad]", "q1~ [rad]")


def _errors(ax_col, r, label=None, style="-"):
    for k, ax in enumerate(ax_col):
        ax.plot(r.t, r.errors[:, k], style, label=label)
        ax.set_ylabel(ERR_LABELS[k])
        ax.grid(True, alpha=0.3)


def fig_sim1(r):
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True)
    _errors(axes[:, 0], r)
    names = ("level 1 (TCP xy)", "level 2 (TCP phi)", "level 3 (q1)")
    for j in range(3):
        axes[j, 1].plot(r.t, r.tau_p[:, j, :], lw=0.9)
        axes[j, 1].set_ylabel(f"tau_p{j + 1} [Nm]")
        axes[j, 1].set_title(names[j], fontsize=8)
        axes[j, 1].grid(True, alpha=0.3)
    ax = axes[3, 1]
    for i, j in ((0, 1), (0, 2), (1, 2), (1, 0), (2, 0)):
        ax.semilogy(r.t, np.maximum(r.accel_coupling[:, i, j], 1e-16), label=f"on level {i + 1} from tau_p{j + 1}")
    ax.semilogy(r.t, np.maximum((r.v_coupling * (1 - np.eye(3))).max(axis=(1, 2)), 1e-16), "k--", label="max in v (5.62)")
    ax.set_ylabel("induced accel. [SI]")
    ax.legend(fontsize=6)
    ax.grid(True, alpha=0.3)
    for a in axes[-1]:
        a.set_xlabel("Time [s]")
    fig.suptitle("Sim. #1 (Fig. 5.16, 5.17): errors (left), level torques and inter-level accelerations (right)")
    fig.tight_layout()
    fig.savefig(OUT / "fig5_16_17_sim1.png", dpi=110)
    plt.close(fig)


def fig_sim2(r):
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True)
    _errors(axes[:, 0], r)
    for i in range(3):
        ax = axes[i, 1]
        ax.plot(r.t, r.S[:, i], label="S_i (5.64)")
        ax.set_ylabel(f"S_{i + 1} [J]")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    axes[3, 1].plot(r.t, r.S_dot, lw=0.9)
    axes[3, 1].set_ylabel("S_i_dot (5.65) [W]")
    axes[3, 1].legend(["S1_dot", "S2_dot", "S3_dot"], fontsize=7)
    axes[3, 1].set_ylim(-60, 20)
    axes[3, 1].grid(True, alpha=0.3)
    for a in axes[-1]:
        a.set_xlabel("Time [s]")
    fig.suptitle("Sim. #2 (Fig. 5.18): low damping -- errors (left) and storage functions (right), successive convergence")
    fig.tight_layout()
    fig.savefig(OUT / "fig5_18_sim2.png", dpi=110)
    plt.close(fig)


def fig_sim3(r2, r3w, r3t):
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True)
    _errors(axes[:, 0], r2, "sim #2 (exact model)", "k:")
    _errors(axes[:, 0], r3w, "sim #3, wrong g too")
    _errors(axes[:, 0], r3t, "sim #3, exact g", "--")
    axes[0, 0].legend(fontsize=7)
    for i in range(2):
        axes[i, 1].plot(r3w.t, r3w.accel_coupling[:, i, 2], label="sim #3")
        axes[i, 1].plot(r2.t, r2.accel_coupling[:, i, 2], "k:", label="sim #2")
        axes[i, 1].set_ylabel(f"|J_{i + 1} M^-1 tau_p3| [SI]")
        axes[i, 1].grid(True, alpha=0.3)
    axes[0, 1].legend(fontsize=7)
    axes[2, 1].plot(r3w.t, r3w.accel_coupling[:, 0, 1], label="level 1 from tau_p2")
    axes[2, 1].plot(r3w.t, r3w.accel_coupling[:, 2, 1], label="level 3 from tau_p2")
    axes[2, 1].set_ylabel("other couplings [SI]")
    axes[2, 1].legend(fontsize=7)
    axes[2, 1].grid(True, alpha=0.3)
    axes[3, 1].semilogy(r3w.t, r3w.S, lw=0.9)
    axes[3, 1].set_ylabel("S_i (sim #3) [J]")
    axes[3, 1].grid(True, alpha=0.3)
    for a in axes[-1]:
        a.set_xlabel("Time [s]")
    fig.suptitle("Sim. #3 (Fig. 5.19, 5.20): 10 % mass / 5 cm offset model error -- errors and level-3-induced accelerations")
    fig.tight_layout()
    fig.savefig(OUT / "fig5_19_20_sim3.png", dpi=110)
    plt.close(fig)


def main(T: float = 3.0) -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    runs = {
        "sim1": simulate(1, T=1.0, dt=1e-3, diagnostics=True, record_every=2),
        "sim2": simulate(2, T=T, dt=1e-3, diagnostics=True, record_every=5),
        "sim3 wrong g": simulate(3, T=T, dt=1e-3, diagnostics=True, record_every=5, gravity_model="controller"),
        "sim3 exact g": simulate(3, T=T, dt=1e-3, record_every=5, gravity_model="true"),
        "sim2 ZOH": simulate(2, T=T, dt=1e-3, mode="zoh", record_every=5),
        "sim1 ZOH": simulate(1, T=1.0, dt=1e-3, mode="zoh", record_every=2),
        "sim2 no tau_mu": simulate(2, T=T, dt=1e-3, record_every=5, coriolis_compensation=False),
    }
    fig_sim1(runs["sim1"])
    fig_sim2(runs["sim2"])
    fig_sim3(runs["sim2"], runs["sim3 wrong g"], runs["sim3 exact g"])
    print("2 %-settling times of the errors [s] (x~, y~, phi~, q1~), S_i < 1e-6 S_i(0) times [s], final |errors|")
    print(
        f"{'run':16s} {'x~':>6s} {'y~':>6s} {'phi~':>6s} {'q1~':>6s} | {'S1':>6s} {'S2':>6s} {'S3':>6s} | final max|e| ; max S1 incr/S1(0)"
    )
    for name, r in runs.items():
        ts = [settling_time(r.t, r.errors[:, k]) for k in range(4)]
        tS = [storage_settling(r.t, r.S[:, i], 1e-6) for i in range(3)]
        inc = np.diff(r.S[:, 0]).max() / r.S[0, 0]
        print(
            f"{name:16s} "
            + " ".join(f"{x:6.3f}" for x in ts)
            + " | "
            + " ".join(f"{x:6.3f}" for x in tS)
            + f" | {np.abs(r.errors[-1]).max():.2e} ; {inc:+.1e}"
        )
    r = runs["sim3 wrong g"]
    print(
        f"\nsim #3 max induced accelerations on level 1 from tau_p2 / tau_p3: {r.accel_coupling[:, 0, 1].max():.1f} / "
        f"{r.accel_coupling[:, 0, 2].max():.1f}; on level 2 from tau_p3: {r.accel_coupling[:, 1, 2].max():.1f}  (sim #1: "
        f"{runs['sim1'].accel_coupling[:, 0, 1:].max():.1e})"
    )
    print(
        f"max |tau_mu| sim #2: {np.abs(runs['sim2'].tau_mu).max():.3f} Nm vs max |tau_p1| {np.abs(runs['sim2'].tau_p[:, 0]).max():.1f} Nm"
    )
    return runs


if __name__ == "__main__":
    main()
