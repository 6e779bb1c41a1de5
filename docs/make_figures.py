#!/usr/bin/env python3
"""Draw the documentation figures into docs/img/ (run from the repository root)."""
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lc_acc.controllers import string_gain  # noqa: E402
from lc_acc.core import AccParams  # noqa: E402
from lc_sim.platoon import simulate_platoon  # noqa: E402

IMG = Path(__file__).resolve().parent / "img"


def string_stability() -> None:
    p = AccParams()
    w = np.logspace(-3, 2, 2000)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.5))
    for h in p.time_gap_options_s:
        ax1.semilogx(w, [string_gain(x, h, p.ctg_lambda, 0.05) for x in w], label=f"h = {h} s")
    ax1.semilogx(w, [string_gain(x, 0.8, 2.0, 0.6) for x in w], "k:", label="h = 0.8 s, lambda = 2, tau = 0.6 s (unstable)")
    ax1.axhline(1.0, color="r", lw=0.8)
    ax1.set_xlabel("omega [rad/s]")
    ax1.set_ylabel("|delta_i / delta_(i-1)|")
    ax1.set_title(f"eq. 2.2.8, CTG law, lambda = {p.ctg_lambda} 1/s, actuator lag 0.05 s")
    ax1.legend()
    r = simulate_platoon(n=8, h_s=1.5)
    for i in range(r["delta"].shape[1]):
        ax2.plot(r["t"], r["delta"][:, i], label=f"follower {i + 1}")
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("spacing error delta = h v - gap [m]")
    ax2.set_title("8 ACC vehicles behind a lead braking 25 -> 15 m/s at t = 5 s")
    ax2.legend(fontsize=7, ncol=2)
    for a in (ax1, ax2):
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(IMG / "string_stability.png", dpi=90)


def mpc_driver_pace() -> None:
    """lc_mpc (shipped parameters) on the eq. 2.1.1 plant through the Table 4.1 change, the
    driver steering the plan's lateral profile at 0.8, 1.0 and 1.2 x its pace (section 1.2)."""
    from lc_common.params import build, load_yaml
    from lc_common.vehicle import VehicleParams
    from lc_mpc.core import LongitudinalMpc, MpcParams, PlanClock, Reference
    from lc_planner.obstacle import Request, trajectory
    from lc_sim.models import V, X, rk4_step

    shipped = load_yaml(str(IMG.parent.parent / "bringup" / "params" / "lc_mpc.yaml"), "lc_mpc")
    p = build(MpcParams, shipped["mpc"])
    veh, req = VehicleParams(), Request(25.0, 28.0, 3.576, 101.0, 3.7, y0_m=1.85)
    tr = trajectory(req, 0.0, np.linspace(0, req.T_s, 201))
    ref = Reference.from_arrays(tr.t, tr.x[0], tr.y[0], 28.0)
    fig, axes = plt.subplots(2, 2, figsize=(13, 7.5))
    for gain, colour in ((0.8, "tab:blue"), (1.0, "k"), (1.2, "tab:red")):
        mpc, clock = LongitudinalMpc(p, veh.mass_kg, veh.damping_n_s_per_m), PlanClock(ref, pace_min=shipped["lookup"]["pace_min"])
        mpc.reset(veh.damping_n_s_per_m * 25.0)
        s, rows = np.array([0.0, 1.85, 0.0, 25.0, 0.0, 0.0]), []
        for t in np.arange(0.0, req.T_s / 0.8 + 3.0, p.tick_s):
            y = float(np.interp(min(t * gain, req.T_s), tr.t, tr.y[0]))
            tau = clock.tau(t, y)
            res = mpc.step(np.array([s[X], s[V]]), clock.horizon_at(tau, t, p.np_steps, p.tick_s), [])
            rows.append((t, y, s[X] - clock.x_ref(tau), s[V], res.force_n))
            for _ in range(5):
                s = rk4_step(veh, "point_mass", s, res.force_n, 0.0, p.tick_s / 5)
        t, y, err, v, f = np.array(rows).T
        label = f"driver at {gain:g} x the plan's pace"
        for a, val in zip(axes.flat, (y, err, v, f / 1000.0)):
            a.plot(t, val, color=colour, label=label)
    axes[0, 0].plot(tr.t, tr.y[0], "k--", lw=0.8, label="plan")
    axes[1, 0].plot(tr.t, np.gradient(tr.x[0], tr.t), "k--", lw=0.8, label="plan")
    for a, title, unit in zip(axes.flat, ("lateral position (the driver steers)", "x - x_ref (the look-up, D30/D35)",
                                          "speed", "force (eq. 5.2.1: +-10 kN)"), ("y [m]", "[m]", "[m/s]", "[kN]")):
        a.set_title(title)
        a.set_ylabel(unit)
        a.set_xlabel("time [s]")
        a.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("lc_mpc through the Table 4.1 change (25 -> 28 m/s, T = 3.58 s): the driver faster or slower than planned")
    fig.tight_layout()
    fig.savefig(IMG / "mpc_driver_pace.png", dpi=90)


if __name__ == "__main__":
    IMG.mkdir(exist_ok=True)
    string_stability()
    mpc_driver_pace()
