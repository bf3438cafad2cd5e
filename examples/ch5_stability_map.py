"""Reproduce Fig. 5.3: closed-loop stability of the linear 3-DOF mobile system (Fig. 5.2, Table 5.1).

For every admittance (m_adm, d_adm) the largest real part of the closed-loop eigenvalues is computed,
(a) with compensation of the inertia coupling M_qr (5.13)-(5.14), (b) without it (5.12).

Run: ``python examples/ch5_stability_map.py`` -> examples/output/fig5_3_stability_map.png and a table.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from wbc_controller.compliance import LinearMobileSystem

OUT = Path(__file__).resolve().parent / "output"
TOL = 1e-9  # max Re(lambda) above this is unstable (two eigenvalues are exactly 0: redundancy)


def main(n: int = 61) -> dict:
    OUT.mkdir(parents=True, exist_ok=True)
    sysm = LinearMobileSystem()
    m = np.logspace(-2, 1, n)
    d = np.logspace(-2, 1, n)
    maps = {c: sysm.stability_map(m, d, compensate=c) for c in (True, False)}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    cmap = ListedColormap(["#4c9f50", "#d0453a"])
    for ax, c, title in zip(axes, (True, False), ("(a) compensated, M_qr cancelled", "(b) uncompensated, M_qr != 0")):
        Z = maps[c]
        ax.pcolormesh(m, d, (Z > TOL).astype(float), cmap=cmap, vmin=0, vmax=1, shading="nearest")
        cs = ax.contour(m, d, Z, levels=[0.01, 0.1, 0.5, 1.0], colors="k", linewidths=0.7)
        ax.clabel(cs, fontsize=7, fmt="%.2f")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("m_adm [kg]")
        ax.set_title(title + f"\nunstable: {100 * np.mean(Z > TOL):.0f} % of the grid")
    axes[0].set_ylabel("d_adm [kg/s]")
    fig.suptitle("Fig. 5.3: green stable, red unstable; contours: max Re(lambda) [1/s] (Table 5.1: m_i = 1 kg, K = 1 N/m, D_qq = I)")
    fig.tight_layout()
    fig.savefig(OUT / "fig5_3_stability_map.png", dpi=120)
    plt.close(fig)
    rows = [(0.01, 0.01), (0.1, 0.1), (1.0, 0.1), (1.0, 1.0), (0.1, 3.0), (10.0, 10.0)]
    print(f"{'m_adm [kg]':>10s} {'d_adm [kg/s]':>12s} {'max Re comp.':>14s} {'max Re uncomp.':>15s}")
    for mm, dd in rows:
        a = sysm.max_real_eigenvalue(mm, dd, True)
        b = sysm.max_real_eigenvalue(mm, dd, False)
        print(f"{mm:10.2f} {dd:12.2f} {a:14.2e} {b:15.3e}{'  unstable' if b > TOL else ''}")
    print(f"\nunstable share of the grid: compensated {np.mean(maps[True] > TOL):.3f}, uncompensated {np.mean(maps[False] > TOL):.3f}")
    return maps


if __name__ == "__main__":
    main()
