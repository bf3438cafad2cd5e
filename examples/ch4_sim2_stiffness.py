"""Reproduce Fig. 4.4 and 4.5 (Sec. 4.3.1, simulation #2): stiffness-consistent projection.

Run: ``python examples/ch4_sim2_stiffness.py`` -> examples/output/fig4_4_sim2_errors.png,
examples/output/fig4_5_sim2_torques.png and a summary table.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from ch4_sims import SIM2_METHODS, run_sim2, settling_time

OUT = Path(__file__).resolve().parent / "output"


def main(t_end: float = 6.0) -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    results = {label: run_sim2(p, t_end=t_end) for label, p in SIM2_METHODS.items()}
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for label, r in results.items():
        axes[0].plot(r.t, r.errors[:, 0], label=label)
        axes[1].plot(r.t, r.errors[:, 1], label=label)
        axes[2].plot(r.t, r.q[:, 0], label=label)
    r0 = next(iter(results.values()))
    axes[2].plot(r0.t, r0.q[:, 0] - r0.errors[:, 2], "k--", label="reference q1")
    axes[0].set_ylabel("TCP error x [m]")
    axes[1].set_ylabel("TCP error y [m]")
    axes[2].set_ylabel("Joint 1 [rad]")
    axes[2].set_xlabel("Time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[2].legend(fontsize=8)
    fig.suptitle("Simulation #2 (Fig. 4.4): level 1 held by parallel springs, level 2 repels link 1")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_4_sim2_errors.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for ax, (label, r) in zip(axes.flat, results.items()):
        for j in range(4):
            ax.plot(r.t, r.tau[:, j], label=f"joint {j + 1}")
        ax.set_title(label)
        ax.set_ylabel("Control torque [Nm]")
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("Time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Simulation #2 (Fig. 4.5): control inputs")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_5_sim2_torques.png", dpi=110)
    plt.close(fig)

    print(f"{'method':32s} {'max |e_TCP| [m]':>16s} {'|e_TCP|(end) [m]':>17s} {'e_q1(end) [rad]':>16s} {'t_settle q1 [s]':>16s}")
    for label, r in results.items():
        n1 = np.linalg.norm(r.errors[:, :2], axis=1)
        ts = settling_time(r.t, r.errors[:, 2], 0.02 * 0.2)
        print(f"{label:32s} {n1.max():16.5f} {n1[-1]:17.5f} {r.errors[-1, 2]:+16.5f} {ts:16.3f}")
    return results


if __name__ == "__main__":
    main()
