#!/usr/bin/env python3
"""Decision time per call of the lc_maneuver core (events, d window, planner check).

Last stdout line: one JSON object {"mean_us", "p50_us", "p99_us", "calls", "advised_share"}.
"""
import json
import time

import numpy as np

from lc_common.params import build
from lc_common.road import RoadParams
from lc_maneuver.fsm import Car, ManeuverCore, ManeuverParams, Situation

if __name__ == "__main__":
    rng = np.random.default_rng(0)
    core = ManeuverCore(build(ManeuverParams, {}), RoadParams(lanes=3))
    n = 3000
    times, advised = np.empty(n), 0
    for k in range(n):
        vdes = rng.uniform(20, 35)
        a = Car(rng.uniform(20, 80), rng.uniform(0.4, 0.95) * vdes, y_m=5.55)
        cars = [Car(rng.uniform(-80, 80), rng.uniform(10, 35), y_m=y) for y in (9.25, 9.25, 1.85, 1.85)]
        left = (max((c for c in cars[:2] if c.x_m >= 0), default=None, key=lambda c: -c.x_m),
                max((c for c in cars[:2] if c.x_m < 0), default=None, key=lambda c: c.x_m))
        right = (max((c for c in cars[2:] if c.x_m >= 0), default=None, key=lambda c: -c.x_m),
                 max((c for c in cars[2:] if c.x_m < 0), default=None, key=lambda c: c.x_m))
        s = Situation(0.0, 5.55, rng.uniform(0.6, 1.0) * vdes, vdes, a, left=left, right=right)
        t0 = time.perf_counter()
        d = core.decide(s)
        times[k] = time.perf_counter() - t0
        advised += d.advised
    us = times * 1e6
    print(json.dumps({"mean_us": float(us.mean()), "p50_us": float(np.percentile(us, 50)),
                      "p99_us": float(np.percentile(us, 99)), "calls": n, "advised_share": advised / n}))
