#!/usr/bin/env python3
"""False starts of the lane change without the indicator (issue 31): 30 minutes of simulated lane keeping
with the driver's wander on (lane_keeping_wander, wander_m 0.3), on 2 and 3 lanes, headless.  Counts the
changes every node's LaneChangeWatch started (lc_acc's E4) and the largest lateral offset the wander reached.

    python bench/false_starts.py [--minutes 30] [--wander-m 0.3]

Last stdout line: one JSON object {"minutes", "wander_m", "runs": {lanes: {"starts", "max_offset_m", "rtf"}}}.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import yaml

from lc_run.headless import Engine
from lc_sim import scenario as scn


def run(lanes: int, minutes: float, wander_m: float) -> dict:
    doc = yaml.safe_load(scn.resolve("lane_keeping_wander").read_text())
    doc["duration_s"] = 60.0 * minutes
    doc["driver"]["wander_m"] = wander_m
    doc.pop("expect")
    if lanes == 2:
        doc["road"]["lanes"], doc["ego"]["lane"], doc["vehicles"] = 2, 0, [doc["vehicles"][1] | {"lane": 1}]
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "sc.yaml"
        f.write_text(yaml.safe_dump(doc))
        eng = Engine(str(f))
        t0 = time.perf_counter()
        eng.run()
        wall = time.perf_counter() - t0
    st = eng.node_stats()
    y = eng.series()["ego"]["y"]
    centre = (doc["ego"]["lane"] + 0.5) * doc["road"]["lane_width_m"]
    return {"starts": sum(1 for tr in st["lc_acc"]["transitions"] if tr["event"] == "E4"),
            "max_offset_m": round(float(abs(y - centre).max()), 3), "rtf": round(eng.world.t / wall, 1)}


def main() -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--wander-m", type=float, default=0.3)
    a = ap.parse_args()
    runs = {}
    for lanes in (2, 3):
        runs[lanes] = run(lanes, a.minutes, a.wander_m)
        print(lanes, runs[lanes], file=sys.stderr)
    return {"minutes": a.minutes, "wander_m": a.wander_m, "runs": runs}


if __name__ == "__main__":
    print(json.dumps(main()))
