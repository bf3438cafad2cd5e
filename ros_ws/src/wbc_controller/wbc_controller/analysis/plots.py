"""PNG plots of a recorded run in the style of the thesis figures. ROS-free (matplotlib, Agg).

- storage.png: per-level storage functions over time, logarithmic (Fig. 5.21)
- activations.png: activations and projected-torque ratios of the tasks (Fig. 4.16, 4.19)
- icr.png: path of the instantaneous center of rotation in the base frame (Fig. 3.11)
- tcp_error_force.png: Cartesian task errors and contact-force norms
- base.png: base twist and steering rates
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .series import RunSeries


def _figure(rows: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.6 * rows), sharex=True, squeeze=False)
    return plt, fig, axes[:, 0]


def _save(plt, fig, axes, path: Path) -> Path:
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_plots(run: RunSeries, out_dir: Path) -> list[Path]:
    """Write every plot the run has data for; returns the files written."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if run.storage:
        plt, fig, (ax,) = _figure(1)
        for name, (t, s) in run.storage.items():
            ax.semilogy(t, np.maximum(s, 1e-12), label=name)
        ax.set_ylabel("storage S_i [J]")
        ax.set_title("storage functions (cf. Fig. 5.21)")
        written.append(_save(plt, fig, [ax], out_dir / "storage.png"))
    if run.activation:
        plt, fig, (ax1, ax2) = _figure(2)
        for name, (t, a) in run.activation.items():
            ax1.plot(t, a, label=name)
            ax2.plot(*run.ratio[name], label=name)
        ax1.set_ylabel("activation [-]")
        ax1.set_title("activations and projected-torque ratios (cf. Fig. 4.16, 4.19)")
        ax2.set_ylabel("||tau_p|| / ||tau|| [-]")
        written.append(_save(plt, fig, [ax1, ax2], out_dir / "activations.png"))
    if run.icr is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 6))
        ax.plot(run.icr[1][:, 0], run.icr[1][:, 1], lw=1)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title("ICR path in the base frame (cf. Fig. 3.11)")
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(out_dir / "icr.png", dpi=110)
        plt.close(fig)
        written.append(out_dir / "icr.png")
    cart = {n: v for n, v in run.task_error.items() if run.task_type.get(n) == "cartesian_impedance"}
    if cart or run.wrench:
        plt, fig, (ax1, ax2) = _figure(2)
        for name, (t, e) in cart.items():
            ax1.plot(t, e, label=name)
        ax1.set_ylabel("task error norm")
        ax1.set_title("Cartesian task errors and contact forces")
        for topic, (t, w) in run.wrench.items():
            ax2.plot(t, np.linalg.norm(w[:, :3], axis=1), label=topic)
        ax2.set_ylabel("|F| [N]")
        written.append(_save(plt, fig, [ax1, ax2], out_dir / "tcp_error_force.png"))
    if run.base_twist is not None:
        plt, fig, (ax1, ax2) = _figure(2)
        t, tw = run.base_twist
        for k, label in enumerate(("vx [m/s]", "vy [m/s]", "wz [rad/s]")):
            ax1.plot(t, tw[:, k], label=label)
        ax1.set_title("base twist and steering rates")
        if run.steering_rate is not None:
            ax2.plot(run.steering_rate[0], run.steering_rate[1])
        ax2.set_ylabel("steering rate [rad/s]")
        written.append(_save(plt, fig, [ax1, ax2], out_dir / "base.png"))
    return written
