"""Reproduce Fig. 4.10 (Sec. 4.4.2): the cubic transition (4.68) for N'_max = 2, 5, 20.

Run: ``python examples/ch4_fig4_10_transition.py`` -> examples/output/fig4_10_transition.png
and a table of interval widths (cubic 1.5 / N'_max vs affine 1 / N'_max, ratio 2/3).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from ch4_sims import CubicTransition  # re-exported; ch4_sims sets up the import path

OUT = Path(__file__).resolve().parent / "output"


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    theta = np.linspace(0.0, 1.0, 1001)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    print(f"{'Nmax':>6s} {'theta1':>7s} {'theta2 (cubic)':>15s} {'affine width':>13s} {'ratio':>6s}")
    for n_max in (2.0, 5.0, 20.0):
        tr = CubicTransition.from_max_slope(0.2, n_max)  # theta1 = 0.2: full activation (Fig. 4.10)
        axes[0].plot(theta, tr.activation(theta), label=f"N'max = {n_max:g}")
        axes[1].plot(theta, tr.projector_value(theta), label=f"N_des, N'max = {n_max:g}")
        axes[1].plot(theta, tr.slope(theta) / 20.0, ":", label=f"N'_des / 20, N'max = {n_max:g}")
        width = tr.theta2 - tr.theta1
        print(f"{n_max:6.1f} {tr.theta1:7.2f} {tr.theta2:15.3f} {1.0 / n_max:13.3f} {(1.0 / n_max) / width:6.3f}")
    axes[0].set_ylabel("a_1,des")
    axes[1].set_ylabel("N_des (and scaled slope)")
    for ax in axes:
        ax.set_xlabel("theta")
        ax.axvspan(0.0, 0.2, color="gray", alpha=0.2)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Fig. 4.10: transition shaping (4.68); shaded: unilateral constraint fully active")
    fig.tight_layout()
    fig.savefig(OUT / "fig4_10_transition.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
