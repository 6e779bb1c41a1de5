#!/usr/bin/env python3
"""Draw the documentation figures into docs/img/ (run from the repository root)."""
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lc_acc.controllers import string_gain  # noqa: E402
from lc_acc.core import AccParams  # noqa: E402
from lc_acc.platoon import simulate_platoon  # noqa: E402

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


if __name__ == "__main__":
    IMG.mkdir(exist_ok=True)
    string_stability()
