#!/usr/bin/env python3
"""Time per control step of the lc_acc core (lead selection, events, FSM, controllers, limits).

Last stdout line: one JSON object {"objects": {"n": {"mean_us", "p50_us", "p99_us"}}}.
"""
import json
import time

import numpy as np

from lc_acc.core import AccCore, AccInput, AccParams
from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_common.params import build
from lc_common.vehicle import VehicleParams


def bench(n_objects: int, steps: int = 20000) -> dict:
    rng = np.random.default_rng(0)
    obj = np.zeros(n_objects, dtype=dtype_of(SENSING_FIELDS))
    obj["id"] = np.arange(1, n_objects + 1)
    obj["x"] = rng.uniform(-100, 200, n_objects)
    obj["y"] = rng.choice([1.85, 5.55], n_objects)
    obj["vx"] = rng.uniform(15, 30, n_objects)
    obj["length"], obj["width"] = 4.8, 1.8
    core = AccCore(build(AccParams, {}), VehicleParams(), 0.05)
    times = np.empty(steps)
    for k in range(steps):
        inp = AccInput(k * 0.05, 0.0, 1.85, 25.0, 25.0, obj)
        t0 = time.perf_counter()
        core.update(inp)
        times[k] = time.perf_counter() - t0
    us = times * 1e6
    return {"mean_us": float(us.mean()), "p50_us": float(np.percentile(us, 50)),
            "p99_us": float(np.percentile(us, 99))}


if __name__ == "__main__":
    print(json.dumps({"objects": {str(n): bench(n) for n in (1, 10, 50)}}))
