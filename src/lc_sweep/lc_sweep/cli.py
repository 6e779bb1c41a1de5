"""Scenario sweeps: N scenarios sampled from a family (lc_sweep.family), each run by the headless engine on
Ray (a local instance with K workers, or a cluster with ``--ray-address``), one row per run, the aggregates,
the plots, every failure as a scenario file that run_highway reproduces, and a search for failures.

Deterministic: the documents are drawn in this process from the family and the seed (run i is the i-th draw),
every run is deterministic, and the table is ordered by run: the same family, N and seed give the same table
whatever the number of workers (the ``wall_s`` column aside: it is the machine's).
"""
from __future__ import annotations

import copy
import dataclasses
import json
import sys
import time
from pathlib import Path

from .plot import write_plot
from .runner import Runner
from .search import search
from .failures import limits
from .stats import aggregates


def write_table(rows: list[dict], out: Path) -> None:
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    cols = list(dict.fromkeys(k for r in rows for k in r))
    table = pa.Table.from_pylist([{k: r.get(k) for k in cols} for r in rows])
    pq.write_table(table, out / "runs.parquet")
    pacsv.write_csv(table, out / "runs.csv")


def write_failures(rows: list[dict], docs: dict[int, dict], fam, out: Path, seed: int) -> list[str]:
    """Every failing run as a scenario file with an expect block (run_highway --scenario FILE reproduces it
    through the real processes and exits 1 on what failed)."""
    import yaml
    d = out / "failures"
    written = []
    lim = limits(fam.failure)
    for r in rows:
        if not r["failure"]:
            continue
        d.mkdir(exist_ok=True)
        doc = copy.deepcopy(docs[r["run"]])
        doc["description"] = (f"Run {r['run']} of the {fam.name} sweep (seed {seed}, {fam.path}): "
                              f"{r['failure_kinds']}. Found by bringup/sweep.py; the expect block is what failed.")
        doc["expect"] = {"no_collision": True, "min_ttc_s": lim["min_ttc_s"], "min_time_gap_s": lim["min_time_gap_s"],
                         "max_accel_mps2": lim["max_accel_mps2"], "min_accel_mps2": lim["min_accel_mps2"]}
        f = d / f"{r['run']:05d}.yaml"
        f.write_text(yaml.safe_dump(doc, sort_keys=False))
        written.append(str(f))
    return written


# -- the command -------------------------------------------------------------------------------------
def source_version() -> dict | None:
    """The commit the sweep runs (and whether the tree had changes): sweep.json says which code gave it."""
    import subprocess
    repo = Path(__file__).resolve().parents[3]
    try:
        head = subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip() != ""
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": head, "dirty": dirty}


def main(argv: list[str] | None = None) -> int:
    import argparse
    code_version = source_version()
    from .family import FamilyError, load
    from lc_run.config import seed_arg
    ap = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--family", required=True, help="family NAME (bringup/families) or PATH")
    ap.add_argument("--n", type=int, required=True, help="number of sampled runs")
    ap.add_argument("--first", type=int, default=0,
                    help="run only runs FIRST .. FIRST+N-1 of the sweep (default 0): sweeps of consecutive ranges, "
                         "on other machines or days, are the rows of one sweep of their total")
    ap.add_argument("--out", required=True, help="output directory (created; must be empty)")
    ap.add_argument("--workers", type=int, default=2, help="Ray workers of the local instance (default 2)")
    ap.add_argument("--ray-address", help="an existing Ray cluster (ray start --head ...) instead of a local one")
    ap.add_argument("--seed", type=seed_arg, default=0, help="sampling seed (default 0)")
    ap.add_argument("--search", action="store_true", help="also search for failures (cross-entropy, budget N) "
                                                          "and compare with the plain sampling")
    ap.add_argument("--quiet", action="store_true", help="no progress line")
    ap.add_argument("--profile", choices=("thesis", "regulation"),
                    help="decision profile of every run (default: the family's base, profile:, else regulation)")
    args = ap.parse_args(argv)
    if args.n < 1 or args.n > 1_000_000:
        print(f"sweep: --n {args.n}: must be 1..1000000", file=sys.stderr)
        return 2
    if args.first < 0 or args.first > 1_000_000:
        print(f"sweep: --first {args.first}: must be 0..1000000", file=sys.stderr)
        return 2
    if args.workers < 1 or args.workers > 1024:
        print(f"sweep: --workers {args.workers}: must be 1..1024", file=sys.stderr)
        return 2
    try:
        fam = load(args.family)
        if args.profile is not None:
            if "profile" in fam.params:
                raise FamilyError(fam.path, "params.profile", "the family draws the profile: --profile would "
                                                              "override what it draws")
            fam = dataclasses.replace(fam, base=dict(fam.base, profile=args.profile))
    except FamilyError as exc:
        print(f"sweep: bad family: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        print(f"sweep: --out {out}: exists and is not an empty directory", file=sys.stderr)
        return 2
    from lc_run.config import BadInput, prepare
    from lc_sim import scenario as scn
    try:
        first = fam.sample(1, args.seed)[0][0]
        prepare(scn.parse(copy.deepcopy(first), first["name"]))   # SUMO installed, parameters valid
    except (FamilyError, BadInput) as exc:
        print(f"sweep: bad family: {exc}", file=sys.stderr)
        return 2
    try:
        runner = Runner(args.workers, args.ray_address, args.quiet)
    except RuntimeError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        items = fam.runs(args.first, args.n, args.seed)
        rows = runner.run(items, fam.failure, total=args.n)
        wall = time.perf_counter() - t0
        search_rows, search_info, search_docs = (search(fam, args.n, args.seed, runner) if args.search
                                                 else (None, None, None))
    finally:
        runner.close()
    by_run = {i: d for i, d, _ in items}
    write_table(rows, out)
    agg = aggregates(rows)
    failures = write_failures(rows, by_run, fam, out, args.seed)
    summary = {"family": fam.name, "family_file": fam.path, "profile": fam.base.get("profile", "regulation"),
               "code": code_version, "n": args.n, "first": args.first, "seed": args.seed,
               "workers": args.workers, "ray_address": args.ray_address, "wall_s": wall,
               "runs_per_s": args.n / wall if wall > 0 else None,
               "simulated_s": float(sum(r["sim_s"] or 0.0 for r in rows)), **agg, "failure_files": failures}
    if args.search:
        first_random = next((k + 1 for k, r in enumerate(rows) if r["failure"]), None)
        search_info["random_first_failure_run"] = first_random
        search_info["random_failures"] = agg["failures"]
        summary["search"] = search_info
        (out / "search").mkdir()
        write_table(search_rows, out / "search")
        summary["search"]["failure_files"] = write_failures(search_rows, search_docs, fam, out / "search", args.seed)
    (out / "sweep.json").write_text(json.dumps(summary, indent=1))
    classes = ", ".join(f"{n} {c}" for c, n in agg["collisions_by_class"].items())
    of = f"of {agg['collisions']} collisions" + (f" ({classes})" if classes else "")
    which = f"runs {args.first}-{args.first + args.n - 1}" if args.first else f"{args.n} runs"
    title = (f"{fam.name} ({summary['profile']}): {which} (seed {args.seed}), "
             f"{agg['ego_responsible_collisions']} ego-responsible collisions (rate <= "
             f"{agg['ego_responsible_collision_rate_upper_95']:.2g} at 95 %) {of}, {agg['failures']} failures")
    write_plot(rows, out, title, search_rows)
    print(f"sweep: {fam.name}: {args.n} runs in {wall:.1f} s ({summary['runs_per_s']:.2f} runs/s, "
          f"{args.workers} workers); ego-responsible collisions {agg['ego_responsible_collisions']} (95 % upper "
          f"bound {agg['ego_responsible_collision_rate_upper_95']:.3g}) {of}, failures {agg['failures']} "
          f"{agg['failures_by_kind']}; {out}")
    if args.search:
        s = summary["search"]
        print(f"sweep: search: first failure at run {s['first_failure_run']} of {s['runs']} "
              f"(plain sampling: {s['random_first_failure_run']}); {s['failures']} failures")
    return 0
