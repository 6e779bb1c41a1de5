"""A platoon of ACC vehicles behind a braking lead, in-process (string stability, eq. 2.2.8).

Every follower runs its own lc_acc ``AccCore`` (public constructor and ``update()`` only: it
starts in FOLLOW, constant-time-gap law) on the point-mass plant of eq. 2.1.1, seeing only its
predecessor.  Simulation, not control: it lives with the plant.  Used by the string stability
test and by docs/make_figures.py.
"""
from __future__ import annotations

import numpy as np

from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_acc.core import AccCore, AccInput, AccParams, AccState
from lc_common.params import build
from lc_common.vehicle import VehicleParams

from .models import V, X, rk4_step


def lead_accel(t: float) -> float:
    """The lead brakes at -2 m/s^2 for 5 s (25 -> 15 m/s), then recovers at 1 m/s^2."""
    return -2.0 if 5.0 <= t < 10.0 else (1.0 if 20.0 <= t < 30.0 else 0.0)


def simulate_platoon(n: int = 8, h_s: float = 1.5, seconds: float = 80.0, tick_s: float = 0.05,
                     substeps: int = 5, v0: float = 25.0, length_m: float = 4.8, acc: dict | None = None,
                     plant: dict | None = None) -> dict:
    """Returns t [s], v [m/s] (n+1 columns, 0 = lead), gap [m] and spacing error delta = h v - gap.
    ``acc``: AccParams overrides; ``plant``: VehicleParams overrides of the followers' plant only (a vehicle
    that is not the one the controllers model)."""
    options = AccParams().time_gap_options_s
    p = build(AccParams, {"time_gap_s": h_s, "time_gap_options_s": sorted(set(options) | {h_s})} | (acc or {}))
    veh = VehicleParams(length_m=length_m)
    real = VehicleParams(**{"length_m": length_m} | (plant or {}))
    cores = [AccCore(p, veh, tick_s, state=AccState.FOLLOW) for _ in range(n)]
    x = np.array([-(i * (h_s * v0 + length_m)) for i in range(n + 1)], dtype=float)
    v = np.full(n + 1, v0)
    obj = np.zeros(1, dtype=dtype_of(SENSING_FIELDS))
    steps = int(round(seconds / tick_s))
    t_out = np.arange(steps) * tick_s
    v_out, gap_out = np.zeros((steps, n + 1)), np.zeros((steps, n))
    for k in range(steps):
        t = k * tick_s
        v_out[k], gap_out[k] = v, x[:-1] - x[1:] - length_m
        new_x, new_v = x.copy(), v.copy()
        a0 = lead_accel(t)
        new_v[0] = v[0] + a0 * tick_s
        new_x[0] = x[0] + 0.5 * (v[0] + new_v[0]) * tick_s
        for i in range(1, n + 1):
            obj[0] = (i - 1, x[i - 1], 1.85, v[i - 1], 0.0, length_m, 1.8)
            # set speed above the lead's: the followers follow, the cruise cap never binds
            out = cores[i - 1].update(AccInput(t, x[i], 1.85, v[i], v0 + 5.0, obj))
            s = np.array([x[i], 1.85, 0, v[i], 0, 0])
            for _ in range(substeps):
                s = rk4_step(real, "point_mass", s, out.force_n, 0.0, tick_s / substeps)
            new_x[i], new_v[i] = s[X], s[V]
        x, v = new_x, new_v
    return {"t": t_out, "v": v_out, "gap": gap_out, "delta": h_s * v_out[:, 1:] - gap_out}
