#!/usr/bin/env python3
"""Tracker time per frame (predict, gate, associate, update, manage, roles) for 1, 10, 50 objects.

Last stdout line: one JSON object {"1": {"mean_ms", "p50_ms", "p99_ms"}, "10": ..., "50": ...}.
"""
import json
import time

import numpy as np

from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_common.params import build
from lc_common.road import RoadParams
from lc_perception.tracker import Tracker, TrackerParams


def bench(n: int, frames: int = 2000) -> dict:
    rng = np.random.default_rng(0)
    x0 = rng.uniform(-100, 200, n)
    lane = rng.integers(0, 3, n)
    v = rng.uniform(18, 32, n)
    tr = Tracker(build(TrackerParams, {}), RoadParams(lanes=3))
    det = np.zeros(n, dtype=dtype_of(SENSING_FIELDS))
    det["length"], det["width"] = 4.8, 1.8
    times = np.empty(frames)
    for k in range(frames):
        t = k * 0.05
        det["x"] = x0 + v * t + 0.3 * rng.standard_normal(n)
        det["y"] = (lane + 0.5) * 3.7 + 0.3 * rng.standard_normal(n)
        det["vx"] = v + 0.2 * rng.standard_normal(n)
        det["vy"] = 0.2 * rng.standard_normal(n)
        t0 = time.perf_counter()
        tr.step(int(round(t * 1e9)), det)
        tr.objects(25.0 * t, 5.55)
        times[k] = time.perf_counter() - t0
    ms = times[50:] * 1e3
    return {"mean_ms": float(ms.mean()), "p50_ms": float(np.percentile(ms, 50)),
            "p99_ms": float(np.percentile(ms, 99)), "tracks": int(len(tr.ids))}


if __name__ == "__main__":
    print(json.dumps({str(n): bench(n) for n in (1, 10, 50)}))
