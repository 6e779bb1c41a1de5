"""Scenario sweeps: N scenarios sampled from a family (lc_bringup.family), each run by the headless engine on
Ray (a local instance with K workers, or a cluster with ``--ray-address``), one row per run, the aggregates,
the plots, every failure as a scenario file that run_highway reproduces, and a search for failures.

Deterministic: the documents are drawn in this process from the family and the seed (run i is the i-th draw),
every run is deterministic, and the table is ordered by run: the same family, N and seed give the same table
whatever the number of workers (the ``wall_s`` column aside: it is the machine's).
"""
from __future__ import annotations

import copy
import functools
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

#: what makes a run a failure unless the family says otherwise (``failure:``): a collision always does
DEFAULT_FAILURE = {"min_ttc_s": 1.0, "min_time_gap_s": 0.5}


@functools.cache
def envelope() -> dict:
    """The safety envelope's bounds, from lc_acc's params file (its one source): no command asks more than
    ``acc.envelope_a_max_mps2`` nor brakes harder than ``acc.emergency_a_min_mps2``."""
    from lc_acc.core import AccParams
    from lc_common.params import build, load_yaml
    from . import graph
    acc = build(AccParams, load_yaml(str(graph.ACC.params_file), graph.ACC.name).get("acc", {}))
    return {"max_accel_mps2": acc.envelope_a_max_mps2, "min_accel_mps2": acc.emergency_a_min_mps2}


def limits(failure: dict) -> dict:
    """What makes a run a failure: the defaults, the envelope's bounds, and the family's own ``failure:``."""
    return {**DEFAULT_FAILURE, **envelope(), **failure}


# -- one run (in a Ray worker) -------------------------------------------------------------------
def probe(doc: dict) -> dict:
    """Vehicle b of the thesis's possibility map (Fig. 3.1/3.2): the first vehicle in the lane left of the ego
    (else right) at t = 0, relative to the ego: speed and position."""
    ego = doc["ego"]
    for side in (1, -1):
        for v in doc.get("vehicles", []):
            if v["lane"] == ego["lane"] + side:
                return {"b_rel_v_mps": v["v_mps"] - ego["v_mps"], "b_rel_x_m": v["x_m"] - ego.get("x_m", 0.0),
                        "b_side": "left" if side == 1 else "right"}
    return {"b_rel_v_mps": None, "b_rel_x_m": None, "b_side": None}


def _param_value(v):
    return json.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else v


#: a time gap the ego was handed (a cut-in) and did not let shrink by more than this is not its failure
HANDED_TOLERANCE_S = 0.02


def handed_gap(row: dict, threshold_s: float) -> bool:
    """The least time gap below the threshold is the one a vehicle entering ahead left the ego (at most
    HANDED_TOLERANCE_S less than at its entry): physics, not the ego's control (counted apart: ``handed_time_gap``)."""
    entry = row.get("time_gap_at_entry_s")
    return entry is not None and entry < threshold_s and row["min_time_gap_s"] >= entry - HANDED_TOLERANCE_S


def failure_kinds(row: dict, failure: dict) -> list[str]:
    kinds = []
    if row["collision"]:
        kinds.append("collision")
    lim = limits(failure)
    if row["min_ttc_s"] is not None and row["min_ttc_s"] < lim["min_ttc_s"]:
        kinds.append("ttc")
    if row["min_time_gap_s"] is not None and row["min_time_gap_s"] < lim["min_time_gap_s"]:
        if not handed_gap(row, lim["min_time_gap_s"]):
            kinds.append("time_gap")
    if (row["max_accel_mps2"] is not None and row["max_accel_mps2"] > lim["max_accel_mps2"]) or \
            (row["min_accel_mps2"] is not None and row["min_accel_mps2"] < lim["min_accel_mps2"]):
        kinds.append("bound")
    if row.get("error"):
        kinds.append("error")
    return kinds


def invalid(row: dict) -> bool:
    """A run that ended on two traffic vehicles colliding (scripts that ran into each other): it says nothing
    about the ego; counted apart, outside the rates."""
    return bool(row.get("traffic_collision")) and not row["collision"]


def margin(row: dict, failure: dict) -> float:
    """Robustness: the smallest relative distance to a failure threshold (< 0: a failure), for the search."""
    if row["collision"] or row.get("error"):
        return -1.0
    lim = limits(failure)
    ms = [10.0]
    if row["min_ttc_s"] is not None:
        ms.append(row["min_ttc_s"] / lim["min_ttc_s"] - 1.0)
    if row["min_time_gap_s"] is not None:
        ms.append(row["min_time_gap_s"] / lim["min_time_gap_s"] - 1.0)
    return float(min(ms))


def run_one(index: int, doc: dict, drawn: dict, failure: dict) -> dict:
    """One sampled scenario through the headless engine: its row.  Never raises: a run that cannot run is a
    row with ``error`` (a failure of kind error)."""
    t0 = time.perf_counter()
    row = {"run": index, "name": doc["name"], "seed": doc.get("seed", 0)}
    row.update({f"p.{k}": _param_value(v) for k, v in drawn.items()})
    row.update(probe(doc))
    out = {"collision": False, "traffic_collision": False, "time_gap_at_entry_s": None, "collision_t_s": None, "collision_with": None, "collision_from": None,
           "min_gap_m": None, "min_ttc_s": None, "min_time_gap_s": None, "max_accel_mps2": None,
           "min_accel_mps2": None, "max_jerk_mps3": None, "advised": False, "first_advice_s": None,
           "lc_started": 0, "lc_completed": 0, "lc_aborted": 0, "lc_time_s": None,
           "first_maneuver_state": None, "maneuver_states": "", "final_lane": None, "sim_s": None, "error": None}
    try:
        from lc_sim import scenario as scn
        from .headless import Engine
        eng = Engine(scn.parse(copy.deepcopy(doc), doc["name"]))
        eng.run()
        out.update(eng.outcome())
    except Exception as exc:  # noqa: BLE001 - a run that cannot run is a row, never the end of the sweep
        out["error"] = f"{type(exc).__name__}: {exc}"
    row.update(out)
    kinds = [] if invalid(row) else failure_kinds(row, failure)
    lim = limits(failure)
    row["handed_time_gap"] = bool(row["min_time_gap_s"] is not None and row["min_time_gap_s"] < lim["min_time_gap_s"]
                                  and handed_gap(row, lim["min_time_gap_s"]))
    row["invalid"] = invalid(row)
    row["failure"] = bool(kinds)
    row["failure_kinds"] = ",".join(kinds)
    row["margin"] = margin(row, failure)
    row["wall_s"] = time.perf_counter() - t0
    return row


# -- running many (Ray) ---------------------------------------------------------------------------
class Runner:
    """Runs batches of documents on Ray and reports progress (runs/s, failures so far) on stderr."""

    def __init__(self, workers: int, address: str | None, quiet: bool = False):
        try:
            import ray
        except ImportError:
            raise RuntimeError("Ray is not installed: pip install -e '.[sweep]'") from None
        self.ray, self.quiet = ray, quiet
        if address:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        else:
            # a local instance on this machine only: 127.0.0.1, no dashboard
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False,
                     _node_ip_address="127.0.0.1", object_store_memory=200 * 1024 * 1024)
        self.remote = ray.remote(num_cpus=1, max_retries=0)(run_one)
        self.done = self.failures = 0
        self.t0 = time.perf_counter()

    def run(self, items: list[tuple[int, dict, dict]], failure: dict, total: int | None = None) -> list[dict]:
        ray = self.ray
        pending = [self.remote.remote(i, doc, drawn, failure) for i, doc, drawn in items]
        rows = []
        last = 0.0
        while pending:
            ready, pending = ray.wait(pending, num_returns=min(len(pending), 8), timeout=1.0)
            for r in ray.get(ready):
                rows.append(r)
                self.done += 1
                self.failures += r["failure"]
            now = time.perf_counter()
            # on a terminal one line, redrawn; in a log a line every 10 s
            every = 0.5 if sys.stderr.isatty() else 10.0
            if not self.quiet and (now - last > every or not pending):
                last = now
                rate = self.done / max(now - self.t0, 1e-9)
                of = f"/{total}" if total else ""
                tty = sys.stderr.isatty()
                print(f"{chr(13) if tty else ''}sweep: {self.done}{of} runs, {rate:.2f} runs/s, {self.failures} "
                      "failures", end="" if pending and tty else "\n", file=sys.stderr, flush=True)
        return sorted(rows, key=lambda r: r["run"])

    def close(self) -> None:
        self.ray.shutdown()


class LocalRunner:
    """The same runs in this process, one after the other, without Ray (bench_sweep's baseline)."""

    def run(self, items: list[tuple[int, dict, dict]], failure: dict, total: int | None = None) -> list[dict]:
        return [run_one(i, doc, drawn, failure) for i, doc, drawn in items]

    def close(self) -> None:
        pass


# -- the search for failures (cross-entropy method) ------------------------------------------------
def search(fam, n: int, seed: int, runner, elite_frac: float = 0.2) -> tuple[list[dict], dict, dict]:
    """Falsification by the cross-entropy method over the family's continuous parameters: batches drawn from a
    Gaussian on [0, 1]^d (mapped to each parameter's range), the robustness margin (min TTC and min time gap
    relative to their thresholds; a collision is -1) of each run, and the Gaussian refitted to the lowest
    ``elite_frac`` of the runs so far.  ``n`` runs in all; the first failure's run number is reported.
    Returns the rows, the figures and the documents by run number (runs 100000 on)."""
    space = fam.continuous()
    keys = list(space)
    lo = np.array([space[k][0] for k in keys], dtype=float)
    hi = np.array([space[k][1] for k in keys], dtype=float)
    rng = np.random.default_rng([seed, 0xCE])
    mu, sd = np.full(len(keys), 0.5), np.full(len(keys), 0.3)
    batch = max(8, n // 10)
    rows: list[dict] = []
    us: list[np.ndarray] = []
    by_run: dict[int, dict] = {}
    first = None
    it = 0
    while len(rows) < n:
        k = min(batch, n - len(rows))
        u = np.clip(rng.normal(mu, sd, size=(k, len(keys))), 0.0, 1.0)
        fixed = [{key: float(lo[j] + u[i, j] * (hi[j] - lo[j])) for j, key in enumerate(keys)} for i in range(k)]
        docs = fam.sample(k, seed, start=100000 + len(rows), fixed=fixed)
        items = [(100000 + len(rows) + i, doc, drawn) for i, (doc, drawn) in enumerate(docs)]
        by_run.update({i: doc for i, doc, _ in items})
        got = runner.run(items, fam.failure, total=None)
        for i, r in enumerate(got):
            r["search_iteration"] = it
            if r["failure"] and first is None:
                first = len(rows) + i + 1
        rows += got
        us += list(u)
        m = np.array([r["margin"] for r in rows])
        elite = np.argsort(m, kind="stable")[: max(2, int(elite_frac * len(rows)))]
        U = np.array(us)[elite]
        mu, sd = U.mean(axis=0), np.maximum(U.std(axis=0), 0.02)
        it += 1
    return rows, {"method": "cross-entropy", "runs": len(rows), "batch": batch, "iterations": it,
                  "first_failure_run": first, "failures": int(sum(r["failure"] for r in rows)),
                  "least_margin": float(min(r["margin"] for r in rows)),
                  "parameters": keys}, by_run


# -- outputs -----------------------------------------------------------------------------------------
def upper_bound(k: int, n: int, conf: float = 0.95) -> float | None:
    """One-sided Clopper-Pearson upper confidence bound of a rate with k events in n runs."""
    if n == 0:
        return None
    if k >= n:
        return 1.0
    from scipy.stats import beta
    return float(beta.ppf(conf, k + 1, n - k))


def _pct(values) -> dict | None:
    a = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if not a.size:
        return None
    return {f"p{q}": float(np.percentile(a, q)) for q in (1, 5, 50, 95, 99)} | {"min": float(a.min()),
                                                                               "max": float(a.max()), "n": int(a.size)}


def kinds_count(rows: list[dict]) -> dict[str, int]:
    """Failures by kind (a run may have several)."""
    kinds: dict[str, int] = {}
    for r in rows:
        for k in filter(None, r["failure_kinds"].split(",")):
            kinds[k] = kinds.get(k, 0) + 1
    return kinds


def aggregates(rows: list[dict]) -> dict:
    """The rates over the valid runs (``invalid``: traffic that ran into itself, counted apart)."""
    n_all = len(rows)
    rows = [r for r in rows if not r["invalid"]]
    n = len(rows)
    coll = sum(r["collision"] for r in rows)
    fail = sum(r["failure"] for r in rows)
    kinds = kinds_count(rows)
    rear = sum(1 for r in rows if r["collision"] and r["collision_from"] == "behind")
    states: dict[str, int] = {}
    for r in rows:
        states[str(r["first_maneuver_state"])] = states.get(str(r["first_maneuver_state"]), 0) + 1
    return {"runs": n_all, "valid_runs": n, "invalid_runs": n_all - n, "collisions": coll, "collision_rate": coll / n if n else None,
            "collision_rate_upper_95": upper_bound(coll, n), "collisions_struck_from_behind": rear,
            "failures": fail, "failure_rate": fail / n if n else None, "failure_rate_upper_95": upper_bound(fail, n),
            "failures_by_kind": dict(sorted(kinds.items())), "errors": sum(1 for r in rows if r["error"]),
            "handed_time_gaps": sum(1 for r in rows if r["handed_time_gap"]),
            "advised": sum(r["advised"] for r in rows), "lane_changes_started": sum(r["lc_started"] > 0 for r in rows),
            "lane_changes_completed": sum(r["lc_completed"] > 0 for r in rows),
            "lane_changes_aborted": sum(r["lc_aborted"] > 0 for r in rows),
            "first_maneuver_state": dict(sorted(states.items())),
            "percentiles": {k: _pct(r[k] for r in rows) for k in
                            ("min_gap_m", "min_ttc_s", "min_time_gap_s", "max_accel_mps2", "min_accel_mps2",
                             "max_jerk_mps3", "lc_time_s", "wall_s")}}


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


def tiv_ttc_curves(v_ego: float, ttc: float = 1.0, tiv: float = 0.5, length_m: float = 4.8):
    """Thesis section 3.2 on the (relative speed, relative position) plane of b: the TTC and TIV limits.
    b behind (x < 0), gap g = -x - L: TTC = g / dv (dv > 0), TIV = g / (v_ego + dv); b ahead, g = x - L:
    TTC = g / -dv (dv < 0), TIV = g / v_ego.  Returns dv and the four boundary positions."""
    dv = np.linspace(-15, 15, 301)
    rear_ttc = np.where(dv > 0, -(length_m + ttc * dv), np.nan)
    rear_tiv = -(length_m + tiv * np.maximum(v_ego + dv, 0.0))
    front_ttc = np.where(dv < 0, length_m + ttc * -dv, np.nan)
    front_tiv = np.full_like(dv, length_m + tiv * v_ego)
    return dv, rear_ttc, rear_tiv, front_ttc, front_tiv


def outcome_of(r: dict) -> str:
    if r["failure"]:
        return "failure"
    if r["lc_completed"]:
        return "changed"
    if r["lc_aborted"]:
        return "aborted"
    return "advised" if r["advised"] else "not advised"


COLOURS = {"changed": "tab:green", "advised": "tab:olive", "not advised": "tab:gray", "aborted": "tab:orange",
           "failure": "tab:red"}


def _say(ax, text: str) -> None:
    """An empty panel says why it is empty (an empty pair of axes reads as a bug)."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=10, color="0.35")


def write_plot(rows: list[dict], out: Path, title: str, search_rows: list[dict] | None = None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 4, figsize=(20, 8.5))
    panels = (("min_ttc_s", "least TTC to the lead [s] (finite only, capped at 20)", 20.0, 1.0),
              ("min_time_gap_s", "least time gap to the lead [s]", 5.0, 0.5),
              ("min_gap_m", "least bumper gap to the lead [m]", 150.0, None),
              ("max_jerk_mps3", "peak |jerk| [m/s^3]", 30.0, None),
              ("lc_time_s", "lane-change duration (completed) [s]", 15.0, None))
    for ax, (key, label, cap, limit) in zip(axes.flat, panels):
        v = np.array([min(r[key], cap) for r in rows if r[key] is not None and math.isfinite(r[key])])
        if v.size:
            ax.hist(v, bins=40, color="tab:blue", alpha=0.8)
        else:
            _say(ax, "no run has a value here" if key != "lc_time_s" else "no lane change completed in this family")
        if limit is not None:
            ax.axvline(limit, color="tab:red", ls="--", lw=1, label=f"failure below {limit:g}")
            ax.legend(fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    ax = axes.flat[5]
    kinds = kinds_count(rows)
    extra = {"handed time gap": sum(1 for r in rows if r.get("handed_time_gap")),
             "invalid (traffic)": sum(1 for r in rows if r.get("invalid"))}
    names = list(kinds) + list(extra)
    ax.barh(names, [kinds.get(n, extra.get(n)) for n in names],
            color=["tab:red"] * len(kinds) + ["tab:gray"] * len(extra))
    ax.set_xlabel(f"runs of {len(rows)} (red: failures by kind, a run may have several)")
    pts = [r for r in rows if r["b_rel_v_mps"] is not None]
    v_ego = float(np.median([r["p.ego.v_mps"] for r in rows if r.get("p.ego.v_mps") is not None] or [25.0]))
    dv, rttc, rtiv, fttc, ftiv = tiv_ttc_curves(v_ego)
    states = sorted({str(r["first_maneuver_state"]) for r in pts})
    cmap = plt.get_cmap("tab10")
    ax = axes.flat[7]
    for i, st in enumerate(states):
        sel = [r for r in pts if str(r["first_maneuver_state"]) == st]
        ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=6, color=cmap(i % 10),
                   label=f"{'none (S8)' if st == 'None' else st} ({len(sel)})", alpha=0.8, linewidths=0)
    ax.set_title("first decision by b's start (Table 3.1 states)", fontsize=10)
    ax.set_xlabel("v_b - v_E at t = 0 [m/s]")
    ax.set_ylabel("x_b - x_E at t = 0 [m]")
    if pts:                     # a family without a vehicle beside the ego (SUMO's traffic) has no map
        ax.legend(fontsize=6, loc="upper left", markerscale=2)
    else:
        for a in (axes.flat[6], axes.flat[7]):
            _say(a, "no scripted vehicle b in this family\n(its traffic is SUMO's): no map, the curves only")
    ax = axes.flat[6]
    for name, colour in COLOURS.items():
        sel = [r for r in pts if outcome_of(r) == name]
        if sel:
            ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=6 if name != "failure" else 14,
                       c=colour, label=f"{name} ({len(sel)})", alpha=0.7, linewidths=0)
    if search_rows:
        sel = [r for r in search_rows if r["failure"] and r["b_rel_v_mps"] is not None]
        if sel:
            ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=18, marker="x",
                       c="black", label=f"search failures ({len(sel)})")
    for a in (axes.flat[6], axes.flat[7]):
        a.plot(dv, rttc, "k-", lw=1)
        a.plot(dv, rtiv, "k--", lw=1)
        a.plot(dv, fttc, "k-", lw=1)
        a.plot(dv, ftiv, "k--", lw=1)
    ax.plot(dv, rttc, "k-", lw=1, label="TTC = 1 s")
    ax.plot(dv, rtiv, "k--", lw=1, label=f"TIV = 0.5 s (v_E = {v_ego:.0f} m/s)")
    ax.plot(dv, fttc, "k-", lw=1)
    ax.plot(dv, ftiv, "k--", lw=1)
    ax.set_xlabel("v_b - v_E at t = 0 [m/s]")
    ax.set_ylabel("x_b - x_E at t = 0 [m]")
    ax.set_title("possibility map (thesis Fig. 3.1/3.2): outcome by b's start", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", markerscale=2)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=110)
    plt.close(fig)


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
    from .launch import _seed
    ap = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--family", required=True, help="family NAME (bringup/families) or PATH")
    ap.add_argument("--n", type=int, required=True, help="number of sampled runs")
    ap.add_argument("--out", required=True, help="output directory (created; must be empty)")
    ap.add_argument("--workers", type=int, default=2, help="Ray workers of the local instance (default 2)")
    ap.add_argument("--ray-address", help="an existing Ray cluster (ray start --head ...) instead of a local one")
    ap.add_argument("--seed", type=_seed, default=0, help="sampling seed (default 0)")
    ap.add_argument("--search", action="store_true", help="also search for failures (cross-entropy, budget N) "
                                                          "and compare with the plain sampling")
    ap.add_argument("--quiet", action="store_true", help="no progress line")
    args = ap.parse_args(argv)
    if args.n < 1 or args.n > 1_000_000:
        print(f"sweep: --n {args.n}: must be 1..1000000", file=sys.stderr)
        return 2
    if args.workers < 1 or args.workers > 1024:
        print(f"sweep: --workers {args.workers}: must be 1..1024", file=sys.stderr)
        return 2
    try:
        fam = load(args.family)
    except FamilyError as exc:
        print(f"sweep: bad family: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        print(f"sweep: --out {out}: exists and is not an empty directory", file=sys.stderr)
        return 2
    from .launch import BadInput, prepare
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
        docs = fam.sample(args.n, args.seed)
        rows = runner.run([(i, d, dr) for i, (d, dr) in enumerate(docs)], fam.failure, total=args.n)
        wall = time.perf_counter() - t0
        search_rows, search_info, search_docs = (search(fam, args.n, args.seed, runner) if args.search
                                                 else (None, None, None))
    finally:
        runner.close()
    by_run = {i: d for i, (d, _) in enumerate(docs)}
    write_table(rows, out)
    agg = aggregates(rows)
    failures = write_failures(rows, by_run, fam, out, args.seed)
    summary = {"family": fam.name, "family_file": fam.path, "code": code_version, "n": args.n, "seed": args.seed,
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
    title = (f"{fam.name}: {args.n} runs (seed {args.seed}), {agg['collisions']} collisions "
             f"(rate <= {agg['collision_rate_upper_95']:.2g} at 95 %), {agg['failures']} failures")
    write_plot(rows, out, title, search_rows)
    print(f"sweep: {fam.name}: {args.n} runs in {wall:.1f} s ({summary['runs_per_s']:.2f} runs/s, "
          f"{args.workers} workers); collisions {agg['collisions']} (95 % upper bound "
          f"{agg['collision_rate_upper_95']:.3g}), failures {agg['failures']} {agg['failures_by_kind']}; {out}")
    if args.search:
        s = summary["search"]
        print(f"sweep: search: first failure at run {s['first_failure_run']} of {s['runs']} "
              f"(plain sampling: {s['random_first_failure_run']}); {s['failures']} failures")
    return 0
