"""Reproduce Fig. 4.2 (Sec. 4.3.1, simulation #1): five projectors plus "no projection".

Run: ``python examples/ch4_sim1_projectors.py`` -> examples/output/fig4_2_sim1.png,
examples/output/fig4_1_sim1_model.png (initial, goal and final configurations) and a
summary table (final errors, settling times into a 2 % band of the initial error).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from ch4_sims import SIM1_GOAL, SIM1_METHODS, run_sim1, settling_time, sim1_initial_state

OUT = Path(__file__).resolve().parent / "output"


def main(t_end: float = 1.5) -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    results = {label: run_sim1(p, t_end=t_end) for label, p in SIM1_METHODS.items()}
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    titles = [
        ("Level 1", "Translational error at TCP\nin x-direction [m]"),
        ("Level 2", "Translational error at TCP\nin y-direction [m]"),
        ("Level 3", "Orientation error at TCP\nabout z-axis [rad]"),
        ("Level 4", "Euclidean norm of joint error [-]"),
    ]
    styles = ["-", "--", "-", "--", "-.", ":"]
    for i, ax in enumerate(axes.flat):
        for (label, r), ls in zip(results.items(), styles):
            ax.plot(r.t, r.errors[:, i], ls, label=label)
        ax.set_title(titles[i][0])
        ax.set_ylabel(titles[i][1])
        ax.set_xlabel("Time [s]")
        ax.grid(True, alpha=0.3)
    axes[1, 1].legend(fontsize=7, loc="best")
    fig.suptitle("Simulation #1 (Fig. 4.2): torque null space projections on the planar 4-DOF arm")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_2_sim1.png", dpi=110)
    plt.close(fig)

    arm, q0, q_des = sim1_initial_state()
    fig, ax = plt.subplots(figsize=(6, 6))
    for qq, style, lab in (
        (q0, "o-", "initial q(0) (Table 5.4)"),
        (q_des, "o:", "level-4 goal q_des"),
        (results["Augmented, dynamically cons., W=M"].q[-1], "s-", "final, augmented W=M"),
        (results["Augmented, dynamically cons., W=I"].q[-1], "s--", "final, augmented acc. W=I"),
    ):
        P = arm.joint_positions(qq)
        ax.plot(P[:, 0], P[:, 1], style, label=lab)
    ax.plot(SIM1_GOAL[0], SIM1_GOAL[1], "k*", ms=12, label="goal TCP (0.90, 0.80)")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Fig. 4.1 model: 4 links of 0.5 m, 1 kg at each middle;\nangles from +y (CCW), elbow branch q3 < 0")
    fig.savefig(OUT / "fig4_1_sim1_model.png", dpi=110)
    plt.close(fig)

    print(f"{'method':38s} {'e_x(end)':>10s} {'e_y(end)':>10s} {'e_phi(end)':>11s} {'|e_q|(end)':>11s} {'t_settle 1-3 [s]':>17s}")
    for label, r in results.items():
        e = r.errors
        ts = max(settling_time(r.t, e[:, i], 0.02 * abs(e[0, i])) for i in range(3))
        print(f"{label:38s} {e[-1, 0]:+10.5f} {e[-1, 1]:+10.5f} {e[-1, 2]:+11.5f} {e[-1, 3]:11.4f} {ts:17.3f}")
    return results


if __name__ == "__main__":
    main()
