#!/usr/bin/env python3
"""Sweep throughput (issue 16) on this machine: the same N runs of a family (default accelerating_b, 8 s each)
as a plain loop in this process (the baseline), on a local Ray instance with 1 worker and with 2 workers.
Ray's start-up is timed apart.  Goal: 2 workers at least 1.8x the runs/s of 1 (this machine has 2 cores, so
nothing else should run meanwhile).

Last stdout line: one JSON object {"family", "n", "loop_runs_per_s", "ray": {"1": {"runs_per_s", "startup_s"},
"2": {...}}, "speedup_2_vs_1", "ray_overhead_1_worker"} (the loop's runs/s over Ray's with one worker).
"""
import json
import sys
import time

from lc_sweep import family as fm
import lc_sweep as sw

FAMILY = sys.argv[1] if len(sys.argv) > 1 else "accelerating_b"
N = int(sys.argv[2]) if len(sys.argv) > 2 else 24


def main() -> dict:
    fam = fm.load(FAMILY)
    items = [(i, d, dr) for i, (d, dr) in enumerate(fam.sample(N, 0))]
    sw.LocalRunner().run(items[:1], fam.failure)          # imports and first-run costs out of the timing
    t0 = time.perf_counter()
    base = sw.LocalRunner().run(items, fam.failure)
    loop = N / (time.perf_counter() - t0)
    ray = {}
    tables = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        runner = sw.Runner(workers, None, quiet=True)
        runner.run(items[:workers], fam.failure)            # the workers up and their imports done
        startup = time.perf_counter() - t0
        t0 = time.perf_counter()
        rows = runner.run(items, fam.failure)
        rate = N / (time.perf_counter() - t0)
        runner.close()
        ray[str(workers)] = {"runs_per_s": round(rate, 3), "startup_s": round(startup, 1)}
        tables[workers] = [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]
        print(workers, ray[str(workers)], file=sys.stderr)
    same = tables[1] == tables[2] == [{k: v for k, v in r.items() if k != "wall_s"} for r in base]
    return {"family": FAMILY, "n": N, "loop_runs_per_s": round(loop, 3), "ray": ray,
            "speedup_2_vs_1": round(ray["2"]["runs_per_s"] / ray["1"]["runs_per_s"], 2),
            "ray_overhead_1_worker": round(loop / ray["1"]["runs_per_s"], 2), "same_rows": same}


if __name__ == "__main__":
    print(json.dumps(main()))
