#!/usr/bin/env python3
"""Sweep throughput (issue 16) on this machine: the same N runs of a family (default accelerating_b, 8 s each)
as a plain loop in this process (the baseline), on a local Ray instance with 1 worker and with 2 workers.
Ray's start-up is timed apart.  Goal: 2 workers at least 1.8x the runs/s of 1 (this machine has 2 cores, so
nothing else should run meanwhile).

Last stdout line: one JSON object {"family", "n", "loop_runs_per_s", "ray": {"1": {"runs_per_s", "startup_s"},
"2": {...}}, "speedup_2_vs_1", "ray_overhead_1_worker"} (the loop's runs/s over Ray's with one worker).

``--sweep`` (issue 28's case: ``python bench/bench_sweep.py random_2lane 1000 --sweep``): only the sweep a user
runs, 2 Ray workers with Ray's start-up included, as ``bringup/sweep.py`` does it; the last line is
{"family", "n", "workers", "runs_per_s", "wall_s", "startup_s" (Ray up and a first run), "projected_10000_s"}
(the goal: 10,000 runs of random_2lane in at most 600 s).
"""
import json
import sys
import time

from lc_sweep import family as fm
import lc_sweep as sw

ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
FAMILY = ARGS[0] if ARGS else "accelerating_b"
N = int(ARGS[1]) if len(ARGS) > 1 else 24


def sweep_case(workers: int = 2) -> dict:
    """The user's sweep: Ray up (timed), N runs, Ray down; runs/s over the whole of it."""
    fam = fm.load(FAMILY)
    items = [(i, d, dr) for i, (d, dr) in enumerate(fam.sample(N, 0))]
    t0 = time.perf_counter()
    runner = sw.Runner(workers, None, quiet=True)
    runner.run(items[:1], fam.failure)
    startup = time.perf_counter() - t0
    runner.run(items, fam.failure)
    runner.close()
    wall = time.perf_counter() - t0
    return {"family": FAMILY, "n": N, "workers": workers, "runs_per_s": round(N / wall, 3), "wall_s": round(wall, 1),
            "startup_s": round(startup, 1), "projected_10000_s": round(10000 * wall / N)}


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
    print(json.dumps(sweep_case() if "--sweep" in sys.argv else main()))
