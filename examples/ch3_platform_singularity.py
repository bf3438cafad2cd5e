"""Reproduce the platform singularity avoidance simulation (Sec. 3.2.6, Fig. 3.11-3.13) in the simulator.

A base trajectory in (x, y, theta) from quintic Bezier splines (rotational speed up to 2.1 rad/s)
is run three times: ICR repulsion off (pure tracking), on (3.30)-(3.36), and on with leg motions
(3.37)-(3.40).  The base is velocity controlled (Sec. 2.3, 5.1.1): the commanded accelerations
r_ddot = r_ddot_ref + R(theta) r_ddot_sap + (k_p e + k_d e_dot outside the field) (Fig. 3.10,
``PlatformSingularityAvoidance.base_acceleration``) are integrated into the twist command.

Choices (the thesis leaves them open):
* trajectory: the nominal motion is designed by its body-frame ICR (``ICR_KEYS``: the ICR crosses
  wheel 3 at t = 9 s, wheel 1 at 15 s and wheel 4 at 18 s, the thesis' critical instants; pure
  rotation at 2.1 rad/s from 3 to 5 s), integrated, sampled every 0.25 s (pose, velocity,
  acceleration) and interpolated by C2 quintic Bezier segments -- the reference the controller gets.
* loop back (Fig. 3.10): the thesis' gains k1(d_sap), k2(d_sap) "are active once the potential field is
  left"; here they rise with a C1 smoothstep from 0 at d_sap = d0 to k_p = omega^2, k_d = 2 omega at
  d0 + 0.1 m (a hard switch at d0 chatters: the feedback pushes the ICR back into the field).
  This composes ``PlatformSingularityAvoidance.compute`` instead of its ``base_acceleration`` (hard switch).
* the wheels start aligned with the first motion (the simulator's steering is set to its targets).
* the controller's velocity state r_dot is the integrator of its own commanded accelerations (the
  kinematic state the inner velocity loop tracks, r_dot ~ r_dot_des); the position error uses the
  simulator's odometry.  The ICR of the commanded twist is what the wheels steer to.
* field: d0 = 0.15 m around each steering axis, F_max = 1 N (ICR speed 1 m/s at d_sap = 0, 1 m/(Ns));
  loop-back bandwidth 2 rad/s (double pole); leg admittance m_w = 0.3 kg, d_w = 1.5 Ns/m,
  c1 = 1e3 N/m^3 (a leg moves up to ~6 cm, the thesis' A-B distance is 5.5 cm).
* "steering rate" = the rate of the ICR-consistent steering angle (``steering_rate_desired``, not
  limited: what the wheels would need); the thesis gives no steering limit, the servos here are
  limited to STEERING_LIMIT = 5 rad/s (``steering_rate_limit``; the simulator's default is 2 rad/s),
  and the misalignment the limit causes is reported too.  Peaks are taken while the platform moves,
  i.e. without the last STOP_PHASE = 1 s, where v and theta_dot go to zero together and the ICR (and
  with any residual tracking error the steering direction) is undefined.
* deviation from the nominal trajectory: e = r_ref - r over the whole run, translational |e_xy| [m]
  and rotational |e_theta| [deg].
* the simulator's twist limits are raised to 2 m/s, 3 rad/s and its acceleration limits to 50 m/s^2,
  50 rad/s^2 (r_dot ~ r_dot_des); the upper body is held by gravity compensation + joint PD.

Run: ``python examples/ch3_platform_singularity.py`` -> examples/output/fig3_11_icr_steering.png,
fig3_12_accelerations.png, fig3_13_leg_motion.png and a summary table.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from ch3_common import DT, OUT, robot_model, setup_matplotlib
from justin_sim import SimConfig, Simulator, wrap_half
from justin_sim.simulator import LEG_JOINT_NAMES, TORQUE_JOINT_NAMES
from wbc_controller.tasks import PlatformSingularityAvoidance

#: nominal motion as body-frame ICR key points: (time [s], p_icr (x, y) [m], theta_dot [rad/s]); the
#: translational velocity follows from (3.25): (x_dot, y_dot)_body = theta_dot (y_icr, -x_icr)
ICR_KEYS = (
    (0.0, (0.0, 0.0), 0.0),
    (3.0, (0.0, 0.0), 2.1),  # pure rotation at 2.1 rad/s
    (6.0, (-0.05, -0.05), 2.1),
    (8.5, (-0.2, -0.21), 1.5),
    (9.0, (-0.316, -0.328), 1.4),  # 0.8 cm beside wheel 3 (rear right)
    (9.5, (-0.42, -0.46), 1.3),
    (12.0, (-0.6, 0.3), 1.0),
    (13.5, (0.0, 0.6), 1.0),
    (15.0, (0.335, 0.31), 1.0),  # beside wheel 1 (front left)
    (16.5, (0.6, 0.0), 1.0),
    (18.0, (0.31, -0.335), 1.0),  # beside wheel 4 (front right)
    (19.5, (0.0, -0.2), 1.0),
    (20.5, (0.0, 0.0), 1.0),  # back to a pure rotation ...
    (22.0, (0.0, 0.0), 0.0),  # ... and to rest (steering angles stay defined)
)
WAYPOINT_DT = 0.25  # spacing of the spline's waypoints [s]
D0, F_MAX, BANDWIDTH = 0.15, 1.0, 2.0
BLEND = 0.1  # the loop-back gains k(d_sap) rise smoothly from 0 at d0 to full at d0 + BLEND [m]
LEG = {"leg_mass": 0.3, "leg_damping": 1.5, "leg_c1": 1.0e3}
LAMBDA0 = 0.075  # nominal leg length [m] (config/robots/justin.yaml, platform wheels)
STEERING_LIMIT = 5.0  # [rad/s] steering servo limit (not in the thesis; the simulator's default is 2 rad/s)
STOP_PHASE = 1.0  # [s] the final deceleration to rest, left out of the peak statistics
MODES = ("off", "on", "legs")
#: time windows [s] of the three critical crossings (wheel 3, wheel 1, wheel 4) for per-crossing peaks
CROSSINGS = ((8.0, 12.5), (14.0, 17.7), (17.7, 21.0))


def nominal_waypoints(keys=ICR_KEYS, spacing: float = WAYPOINT_DT, dt: float = DT) -> list[tuple]:
    """Waypoints (t, r, r_dot, r_ddot) in the world frame of the nominal motion given by ICR key points.

    p_icr(t) and theta_dot(t) are C1 cubic Hermite (Catmull-Rom) interpolations of the keys; the
    pose is integrated at ``dt`` and sampled every ``spacing`` seconds.
    """
    tk = np.array([k[0] for k in keys])
    X = np.array([[*k[1], k[2]] for k in keys])
    slopes = np.gradient(X, tk, axis=0)
    slopes[0] = slopes[-1] = 0.0
    ts = np.arange(0.0, tk[-1] + dt / 2, dt)
    seg = np.clip(np.searchsorted(tk, ts, side="right") - 1, 0, len(tk) - 2)
    h = tk[seg + 1] - tk[seg]
    u = ((ts - tk[seg]) / h)[:, None]
    h00, h10, h01, h11 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2
    Y = h00 * X[seg] + h10 * h[:, None] * slopes[seg] + h01 * X[seg + 1] + h11 * h[:, None] * slopes[seg + 1]
    w = Y[:, 2]
    vb = np.stack([w * Y[:, 1], -w * Y[:, 0]], axis=1)  # (3.25) inverted
    theta = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * dt)])
    c, s = np.cos(theta), np.sin(theta)
    v = np.stack([c * vb[:, 0] - s * vb[:, 1], s * vb[:, 0] + c * vb[:, 1], w], axis=1)
    r = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (v[1:] + v[:-1]) * dt, axis=0)])
    a = np.gradient(v, dt, axis=0)
    step = round(spacing / dt)
    return [(float(ts[k]), r[k], v[k], a[k]) for k in range(0, len(ts), step)]


class BezierTrajectory:
    """C2 piecewise quintic Bezier spline through waypoints (t, r, r_dot, r_ddot) (Sec. 3.2.6)."""

    def __init__(self, waypoints=None) -> None:
        waypoints = nominal_waypoints() if waypoints is None else waypoints
        self.t = np.array([w[0] for w in waypoints], dtype=float)
        self.segments = []
        for (t0, p0, v0, a0), (t1, p1, v1, a1) in itertools.pairwise(waypoints):
            T = t1 - t0
            # control points of the quintic with end positions, velocities and accelerations
            self.segments.append(
                np.array([p0, p0 + v0 * T / 5, p0 + 2 * v0 * T / 5 + a0 * T * T / 20,
                          p1 - 2 * v1 * T / 5 + a1 * T * T / 20, p1 - v1 * T / 5, p1])
            )
        self.duration = float(self.t[-1])

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(r_ref, r_dot_ref, r_ddot_ref) at ``t`` [s] in the world frame."""
        t = min(max(t, 0.0), self.duration)
        k = min(int(np.searchsorted(self.t, t, side="right")) - 1, len(self.segments) - 1)
        T = self.t[k + 1] - self.t[k]
        s = (t - self.t[k]) / T
        P = self.segments[k]
        D = 5.0 * np.diff(P, axis=0)
        DD = 4.0 * np.diff(D, axis=0)
        return _bernstein(P, s), _bernstein(D, s) / T, _bernstein(DD, s) / T**2


def _bernstein(P: np.ndarray, s: float) -> np.ndarray:
    n = len(P) - 1
    w = np.array([math.comb(n, i) * s**i * (1.0 - s) ** (n - i) for i in range(n + 1)])
    return w @ P


@dataclass
class Run:
    """Time series of one run (t [s])."""

    mode: str
    t: np.ndarray
    r: np.ndarray  # (N, 3) odometry [m, m, rad]
    r_ref: np.ndarray  # (N, 3)
    icr: np.ndarray  # (N, 2) ICR of the commanded twist, body frame [m] (nan: pure translation)
    d_sap: np.ndarray  # (N,) ICR - nearest wheel [m]
    active: np.ndarray  # (N,) repulsion active
    acc_sap: np.ndarray  # (N, 3) body-frame singularity avoidance accelerations [m/s^2, rad/s^2]
    acc: np.ndarray  # (N, 3) commanded world-frame accelerations
    rate_desired: np.ndarray  # (N, 4) ICR-consistent steering rates [rad/s]
    rate: np.ndarray  # (N, 4) measured steering rates [rad/s]
    misalignment: np.ndarray  # (N, 4) steering target - angle [rad]
    legs: np.ndarray  # (N, 4) leg lengths [m]
    wheels: np.ndarray  # (N, 4, 2) wheel points the controller uses, body frame [m]
    t_stop: float  # start of the final deceleration to rest [s]

    def deviation(self) -> tuple[np.ndarray, np.ndarray]:
        """Translational |e_xy| [m] and rotational |e_theta| [deg] of e = r_ref - r."""
        e = self.r_ref - self.r
        return np.hypot(e[:, 0], e[:, 1]), np.degrees(np.abs((e[:, 2] + np.pi) % (2 * np.pi) - np.pi))

    def metrics(self) -> dict:
        """Peaks while the platform moves (t < t_stop: at the final stop v and theta_dot vanish together and
        the ICR is undefined); deviations over the whole run."""
        et, er = self.deviation()
        moving = self.t < self.t_stop
        return {
            "peak_rate_desired": float(np.abs(self.rate_desired[moving]).max()),
            "peak_rate": float(np.abs(self.rate[moving]).max()),
            "max_misalignment_deg": float(np.degrees(np.abs(self.misalignment[moving]).max())),
            "max_dev_trans": float(et.max()),
            "max_dev_rot_deg": float(er.max()),
            "min_d_sap": float(np.nanmin(self.d_sap)),
            "active_time": float(self.active.sum() * DT),
            "max_leg_deflection": float(np.abs(self.legs - LAMBDA0).max()),
            "max_acc_sap": np.abs(self.acc_sap).max(axis=0).tolist(),
        }


def make_task(d0: float = D0, f_max: float = F_MAX, leg: dict | None = None) -> PlatformSingularityAvoidance:
    return PlatformSingularityAvoidance.from_robot(robot_model(), d0=d0, f_max=f_max, loop_bandwidth=BANDWIDTH, **(leg or LEG))


def loop_gain(d_sap: float, d0: float) -> float:
    """k(d_sap) / k of the loop back to the nominal trajectory (Fig. 3.10): 0 inside the field, a C1
    smoothstep over [d0, d0 + BLEND], 1 beyond (and when the ICR is undefined)."""
    if not math.isfinite(d_sap):
        return 1.0
    u = min(max((d_sap - d0) / BLEND, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def run(mode: str, T: float | None = None, t0: float = 0.0, traj: BezierTrajectory | None = None, **task_args) -> Run:
    """One run of ``mode`` (off | on | legs) over [t0, t0 + T] of the trajectory (T None: to its end).

    Starting at t0 > 0 (short test versions) places the base on the reference at t0 with its velocity.
    """
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}; valid modes: {list(MODES)}")
    traj = traj if traj is not None else BezierTrajectory()
    T = traj.duration - t0 if T is None else T
    sim = Simulator(
        SimConfig(scene="empty", max_linear_speed=2.0, max_angular_speed=3.0, max_linear_accel=50.0,
                  max_angular_accel=50.0, leg_speed_limit=0.5, steering_rate_limit=STEERING_LIMIT)
    )
    sim.set_configuration(dict.fromkeys(LEG_JOINT_NAMES, LAMBDA0))
    task = make_task(**task_args)
    r0, v0, _ = traj(t0)
    _set_base(sim, r0, v0, v0 if np.any(v0 != 0.0) else traj(t0 + 0.5)[1])
    names = list(sim.state(include_tools=False).joint_names)
    up = np.array([names.index(n) for n in TORQUE_JOINT_NAMES])
    q_hold = sim.state(include_tools=False).position[up].copy()
    r_dot = v0.copy()  # the controller's velocity state (world frame)
    keys = ("t", "r", "rr", "icr", "d", "act", "asap", "acc", "rd", "rate", "mis", "legs", "wh")
    rec = {k: [] for k in keys}
    for k in range(round(T / DT)):
        t = t0 + k * DT
        s = sim.state(include_tools=False)
        r = np.array(s.base_pose)
        r_ref, v_ref, a_ref = traj(t)
        cmd = task.compute(*_body(r[2], r_dot))  # (3.25)-(3.40), body frame
        c, sn = math.cos(r[2]), math.sin(r[2])
        acc_sap = cmd.acc_sap if mode != "off" else np.zeros(3)
        active = cmd.active and mode != "off"
        e = r_ref - r
        e[2] = (e[2] + math.pi) % (2 * math.pi) - math.pi
        k_fb = 1.0 if mode == "off" else loop_gain(cmd.d_sap, task.d0)
        acc = (a_ref + np.array([c * acc_sap[0] - sn * acc_sap[1], sn * acc_sap[0] + c * acc_sap[1], acc_sap[2]])
               + k_fb * (task.kp * e + task.kd * (v_ref - r_dot)))  # Fig. 3.10
        if mode == "legs":
            task.step_legs(cmd.leg_acc, DT)
            sim.set_leg_lengths(LAMBDA0 + task.leg_deflection)
        r_dot = r_dot + DT * acc
        vb = _body(r[2], r_dot)
        sim.set_base_twist(vb)
        sim.set_joint_torques(sim.safe_torques() + 200.0 * (q_hold - s.position[up]))
        sim.step()
        for key, val in zip(
            keys,
            (t, r, r_ref, cmd.icr.p if abs(vb[2]) > 1e-9 else (np.nan, np.nan), cmd.d_sap, active, acc_sap, acc,
             s.steering_rate_desired, s.steering_rate, wrap_half(s.steering_target - s.steering_angle), s.leg_length,
             task.wheel_points()),
        ):
            rec[key].append(np.array(val, dtype=float))
    a = {k: np.array(v) for k, v in rec.items()}
    return Run(mode, a["t"], a["r"], a["rr"], a["icr"], a["d"], a["act"].astype(bool), a["asap"], a["acc"], a["rd"], a["rate"],
               a["mis"], a["legs"], a["wh"], traj.duration - STOP_PHASE)


def _body(yaw: float, r_dot: np.ndarray) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * r_dot[0] + s * r_dot[1], -s * r_dot[0] + c * r_dot[1], r_dot[2]])


def _set_base(sim: Simulator, r: np.ndarray, v: np.ndarray, v_align: np.ndarray) -> None:
    """Teleport the planar base to pose r with world velocity v (test setup) and steer the wheels to the
    ICR-consistent angles of the world velocity ``v_align`` (the motion about to start)."""
    import mujoco

    m, d = sim.model, sim.data
    vb = _body(r[2], v_align)
    cmd = sim.steering.update(vb, sim.state(include_tools=False).leg_length, np.zeros(4), np.zeros(4), DT)
    sim.set_configuration({f"wheel_{w}_steer": float(a) for w, a in zip(("fl", "rl", "rr", "fr"), cmd.target)})
    for name, p, vel in zip(("base_x", "base_y", "base_yaw"), r, v):
        j = m.joint(name).id
        d.qpos[m.jnt_qposadr[j]] = p
        d.qvel[m.jnt_dofadr[j]] = vel
    if np.any(v != 0.0):
        sim.set_base_twist(_body(r[2], v))
        sim._twist_ref = list(_body(r[2], v))  # start on the reference speed (short test runs)
    mujoco.mj_forward(m, d)


def _plot(runs: dict[str, Run]) -> None:
    plt = setup_matplotlib()
    task = make_task()
    colors = {"off": "C0", "on": "C3", "legs": "C2"}
    styles = {"off": "-", "on": "--", "legs": ":"}
    labels = {"off": "ICR repulsion off", "on": "ICR repulsion on", "legs": "repulsion + leg motion"}
    # Fig. 3.11: ICR path with the fields, steering rates
    fig, axes = plt.subplots(2, 1, figsize=(9, 10), gridspec_kw={"height_ratios": [1.3, 1]})
    ax = axes[0]
    for p in task.wheel_positions:
        ax.add_patch(plt.Circle(p, D0, color="0.8", alpha=0.6))
        ax.plot(*p, "ks", ms=6)
    for m, r in runs.items():
        mv = r.t < r.t_stop  # the ICR is undefined at the final stop
        ax.plot(r.icr[mv, 0], r.icr[mv, 1], styles[m], color=colors[m], lw=1, label=labels[m])
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x_icr [m] (body frame)")
    ax.set_ylabel("y_icr [m]")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"ICR path and the potential fields (d0 = {D0} m) around the steering axes")
    for m in ("off", "on"):
        r = runs[m]
        axes[1].plot(r.t, np.abs(r.rate_desired).max(axis=1), styles[m], color=colors[m], lw=1, label=labels[m])
    axes[1].axhline(STEERING_LIMIT, color="k", ls=":", lw=1, label="steering servo limit")
    axes[1].axvspan(runs["off"].t_stop, runs["off"].t[-1], color="0.9", label="final stop (ICR undefined)")
    axes[1].set_yscale("log")
    axes[1].set_ylim(1e-2, None)
    axes[1].set_xlabel("Time [s]")
    axes[1].set_ylabel("max_i |ICR-consistent steering rate| [rad/s]")
    axes[1].legend(fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle("Fig. 3.11: platform singularity avoidance (quintic Bezier trajectory, up to 2.1 rad/s)")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_11_icr_steering.png", dpi=100)
    plt.close(fig)
    # Fig. 3.12: commanded accelerations, repulsion state, deviation
    r = runs["on"]
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for i, lab in enumerate(("x_ddot_sap [m/s^2]", "y_ddot_sap [m/s^2]", "theta_ddot_sap [rad/s^2]")):
        axes[0].plot(r.t, r.acc_sap[:, i], label=lab)
    axes[0].set_ylabel("r_ddot_sap (body)")
    axes[0].legend(fontsize=8)
    axes[1].plot(r.t, r.active.astype(float), "k")
    axes[1].set_ylabel("repulsion active")
    for m, rr in runs.items():
        et, er = rr.deviation()
        axes[2].plot(rr.t, et * 100, styles[m], color=colors[m], label=labels[m])
        axes[3].plot(rr.t, er, styles[m], color=colors[m], label=labels[m])
    axes[2].set_ylabel("|e_xy| [cm]")
    axes[3].set_ylabel("|e_theta| [deg]")
    axes[2].legend(fontsize=8)
    axes[3].set_xlabel("Time [s]")
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle("Fig. 3.12: commanded accelerations, repulsion state, deviation from the nominal path")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_12_accelerations.png", dpi=100)
    plt.close(fig)
    _plot_legs(runs, plt, colors, styles, labels)


def _plot_legs(runs, plt, colors, styles, labels) -> None:
    """Fig. 3.13: ICR path near the wheel that moves most, with and without leg motion; accelerations; leg deflection."""
    on, legs = runs["on"], runs["legs"]
    dev = np.abs(legs.legs - LAMBDA0)
    w = int(np.argmax(dev.max(axis=0)))
    k_max = int(np.argmax(dev[:, w]))
    window = (legs.t > legs.t[k_max] - 1.5) & (legs.t < legs.t[k_max] + 1.5)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    A, B = legs.wheels[0, w], legs.wheels[k_max, w]
    ax.add_patch(plt.Circle(A, D0, color="0.85"))
    for m, r in (("on", on), ("legs", legs)):
        ax.plot(r.icr[window, 0], r.icr[window, 1], styles[m], color=colors[m], label=labels[m])
    ax.plot(*A, "ks")
    ax.annotate("A", A, xytext=(5, 5), textcoords="offset points")
    ax.plot(*B, "k^")
    ax.annotate(f"B (|A-B| = {100 * np.linalg.norm(B - A):.1f} cm)", B, xytext=(5, -12), textcoords="offset points")
    ax.set_aspect("equal")
    ax.set_xlim(A[0] - 0.5, A[0] + 0.5)
    ax.set_ylim(A[1] - 0.5, A[1] + 0.5)
    ax.set_title(f"ICR near wheel {w + 1}, t = {legs.t[window][0]:.1f}..{legs.t[window][-1]:.1f} s")
    ax.legend(fontsize=8)
    for i, (ax, lab) in enumerate(zip((axes[0, 1], axes[1, 0], axes[1, 1]), ("x_ddot_sap [m/s^2]", "theta_ddot_sap [rad/s^2]", ""))):
        if i < 2:
            col = 0 if i == 0 else 2
            for m, r in (("on", on), ("legs", legs)):
                ax.plot(r.t[window], r.acc_sap[window, col], styles[m], color=colors[m], label=labels[m])
            ax.set_ylabel(lab)
            ax.legend(fontsize=8)
    axes[1, 1].plot(legs.t[window], 100 * (legs.legs[window, w] - LAMBDA0), color=colors["legs"])
    axes[1, 1].set_ylabel(f"leg {w + 1} length - lambda_0 [cm]")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    for ax in (axes[0, 1], axes[1, 0], axes[1, 1]):
        ax.set_xlabel("Time [s]")
    fig.suptitle("Fig. 3.13: leg motion moves the wheel away from the ICR (A -> B) and reduces the accelerations")
    fig.tight_layout()
    fig.savefig(OUT / "fig3_13_leg_motion.png", dpi=100)
    plt.close(fig)


def summary(runs: dict[str, Run]) -> dict[str, dict]:
    return {m: r.metrics() for m, r in runs.items()}


def crossing_peaks(r: Run) -> list[tuple[float, float]]:
    """Peak |e_xy| [m] and |e_theta| [deg] within each of the CROSSINGS windows."""
    et, er = r.deviation()
    out = []
    for a, b in CROSSINGS:
        w = (r.t >= a) & (r.t < b)
        out.append((float(et[w].max()), float(er[w].max())) if w.any() else (float("nan"), float("nan")))
    return out


def main() -> dict[str, dict]:
    OUT.mkdir(parents=True, exist_ok=True)
    runs = {m: run(m) for m in MODES}
    _plot(runs)
    table = summary(runs)
    print(f"{'mode':5s} {'peak ICR steer rate':>19s} {'peak servo rate':>15s} {'max misalign':>12s} {'max |e_xy|':>10s} "
          f"{'max |e_th|':>10s} {'min d_sap':>9s} {'active':>7s} {'max leg dev':>11s}")
    for m, w in table.items():
        print(f"{m:5s} {w['peak_rate_desired']:13.2f} rad/s {w['peak_rate']:9.2f} rad/s {w['max_misalignment_deg']:8.1f} deg "
              f"{100 * w['max_dev_trans']:7.2f} cm {w['max_dev_rot_deg']:6.2f} deg {w['min_d_sap']:7.3f} m {w['active_time']:5.2f} s "
              f"{100 * w['max_leg_deflection']:8.2f} cm")
    for (a, b), p_on, p_legs in zip(CROSSINGS, crossing_peaks(runs["on"]), crossing_peaks(runs["legs"])):
        print(f"crossing {a:4.1f}-{b:4.1f} s: peak |e_xy| {100 * p_on[0]:.2f} -> {100 * p_legs[0]:.2f} cm "
              f"({100 * (p_legs[0] / p_on[0] - 1):+.0f} %), |e_th| {p_on[1]:.2f} -> {p_legs[1]:.2f} deg "
              f"({100 * (p_legs[1] / p_on[1] - 1):+.0f} %) with leg motion")
    on, legs = table["on"], table["legs"]
    print(f"leg motion reduces the max deviation by {100 * (1 - legs['max_dev_trans'] / on['max_dev_trans']):.0f} % (translation), "
          f"{100 * (1 - legs['max_dev_rot_deg'] / on['max_dev_rot_deg']):.0f} % (rotation); thesis: 32 %, 24 %")
    return table


if __name__ == "__main__":
    main()
