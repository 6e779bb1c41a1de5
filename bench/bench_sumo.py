#!/usr/bin/env python3
"""SUMO traffic in lc_sim (issue 18), without ROS: for each shipped SUMO scenario, lc_sim's World stepped over
the whole run with the ego holding its speed (F = b v, eq. 2.1.1; nobody controls it, so a collision may end
the run early), timed per tick: SUMO's own step (libsumo) and everything World adds (pushing the ego and the
scripted vehicles in, reading SUMO's vehicles back, the plant, the collision check).  Baseline in the same run:
the same scenario with its SUMO traffic removed (scripted traffic only), so the ratio is SUMO's cost.

Last stdout line: one JSON object {scenario: {"vehicles", "ticks", "sumo_step_ms": {"mean", "p99"},
"world_tick_ms": {"mean", "p99"}, "scripted_tick_ms": {"mean"}, "ratio_to_scripted"}}.
"""
import dataclasses
import json
import sys
import tempfile
import time

import numpy as np

from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn
from lc_sim.world import World

SCENARIOS = ("sumo_dense_3lane", "sumo_onramp", "sumo_cutins")


def run(sc, work: str) -> tuple[np.ndarray, World]:
    veh = VehicleParams()
    w = World(sc, veh, "bicycle", sc.seed, 0.05, work)
    every = int(round(0.05 / sc.dt_s))
    ticks = []
    while not w.done:
        t0 = time.perf_counter()
        for _ in range(every):
            w.step(veh.damping_n_s_per_m * w.s[3])
        ticks.append(time.perf_counter() - t0)
    w.close()
    return np.array(ticks), w


def main(names) -> dict:
    out = {}
    for name in names:
        sc = scn.load(name)
        with tempfile.TemporaryDirectory() as work:
            ticks, w = run(sc, work)
            st = w.traffic_stats()
        scripted = dataclasses.replace(sc, traffic=dataclasses.replace(sc.traffic, engine="scripted",
                                                                        onramp=None))
        base, _ = run(scripted, "")
        out[name] = {"vehicles": st["vehicles"], "ticks": len(ticks),
                     "sumo_step_ms": {"mean": round(st["step_ms_mean"], 3), "p99": round(st["step_ms_p99"], 3)},
                     "world_tick_ms": {"mean": round(ticks.mean() * 1e3, 3),
                                       "p99": round(float(np.percentile(ticks, 99)) * 1e3, 3)},
                     "scripted_tick_ms": {"mean": round(base.mean() * 1e3, 3)},
                     "ratio_to_scripted": round(float(ticks.mean() / base.mean()), 2)}
        print(name, out[name], file=sys.stderr)
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:] or SCENARIOS)))
