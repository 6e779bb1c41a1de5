#!/usr/bin/env python3
"""UN R157's cut-in grid with the system and with R157's careful driver, cell for cell (issue 29).

Runs ``bringup/sweep.py --family r157_cut_in`` twice with the same N and seed: once as the family is (the
system: lc_acc and the stack), once with ``ego.controller: cc_driver`` (the careful driver of Annex 4
Appendix 3, lc_sim.ccdriver).  The draws are the same cells.  Counts the four outcomes (both avoid, both
collide, only the careful driver avoids, only the system avoids), says what the cells where only the careful
driver avoids have in common (the ranges of their parameters), and draws the map: one panel per relative
speed, dx0 against the lateral speed, a marker per outcome.

    python bench/r157_compare.py [--n 300] [--seed 0] [--workers 2] [--out runs/r157]

Last stdout line: one JSON object {"n", "counts": {...}, "only_careful_avoids": {param: [min, max]}, ...}.
"""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PARAMS = ("p.ego.v_mps", "p.vehicles.0.v_mps", "p.vehicles.0.x_m", "p.vehicles.0.lateral.vy_mps")


def sweep(family: Path, n: int, seed: int, workers: int, out: Path) -> list[dict]:
    subprocess.run([sys.executable, str(ROOT / "bringup" / "sweep.py"), "--family", str(family), "--n", str(n),
                    "--seed", str(seed), "--workers", str(workers), "--out", str(out), "--quiet"], check=True)
    with open(out / "runs.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def cell(r: dict) -> dict:
    v = {k: float(r[k]) for k in PARAMS}
    return {"ego_mps": v["p.ego.v_mps"], "dv_mps": round(v["p.vehicles.0.v_mps"] - v["p.ego.v_mps"], 2),
            "dx0_m": round(v["p.vehicles.0.x_m"] - 4.8, 2), "vy_mps": v["p.vehicles.0.lateral.vy_mps"]}


def main() -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "r157")
    ap.add_argument("--reuse", action="store_true", help="count the tables already in --out instead of sweeping")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    fam = ROOT / "bringup" / "families" / "r157_cut_in.yaml"
    doc = yaml.safe_load(fam.read_text())
    doc["family"] = "r157_cut_in_careful_driver"
    doc["base"]["ego"]["controller"] = "cc_driver"
    cc_fam = a.out / "r157_cut_in_careful_driver.yaml"
    cc_fam.write_text(yaml.safe_dump(doc, sort_keys=False))
    if a.reuse:                      # the tables of an earlier run of this script in --out
        system, careful = (list(csv.DictReader(open(a.out / d / "runs.csv", newline="")))
                           for d in ("system", "careful_driver"))
    else:
        system = sweep(fam, a.n, a.seed, a.workers, a.out / "system")
        careful = sweep(cc_fam, a.n, a.seed, a.workers, a.out / "careful_driver")
    outcomes = []
    for rs, rc in zip(system, careful):
        assert cell(rs) == cell(rc), "the two sweeps drew different cells"
        s_hit, c_hit = rs["collision"].lower() == "true", rc["collision"].lower() == "true"   # pyarrow's csv
        kind = ("both_collide" if s_hit and c_hit else "only_system_avoids" if c_hit
                else "only_careful_avoids" if s_hit else "both_avoid")
        outcomes.append({**cell(rs), "outcome": kind, "system_from": rs["collision_from"] or None,
                         "system_t_s": rs["collision_t_s"] or None})
    counts = {k: sum(o["outcome"] == k for o in outcomes)
              for k in ("both_avoid", "both_collide", "only_careful_avoids", "only_system_avoids")}
    only = [o for o in outcomes if o["outcome"] == "only_careful_avoids"]
    common = {k: [min(o[k] for o in only), max(o[k] for o in only)] for k in ("ego_mps", "dv_mps", "dx0_m", "vy_mps")} \
        if only else {}
    (a.out / "outcomes.json").write_text(json.dumps(outcomes, indent=1))
    plot(outcomes, a.out / "r157_map.png")
    return {"n": a.n, "seed": a.seed, "counts": counts, "only_careful_avoids": common,
            "only_careful_avoids_struck_from": sorted({str(o["system_from"]) for o in only}),
            "map": str(a.out / "r157_map.png")}


def plot(outcomes: list[dict], png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    dvs = sorted({o["dv_mps"] for o in outcomes})
    fig, axes = plt.subplots(1, len(dvs), figsize=(4 * len(dvs), 4), sharey=True, squeeze=False)
    style = {"both_avoid": ("o", "tab:green"), "both_collide": ("x", "black"),
             "only_careful_avoids": ("v", "tab:red"), "only_system_avoids": ("^", "tab:blue")}
    for ax, dv in zip(axes[0], dvs):
        for kind, (m, col) in style.items():
            pts = [o for o in outcomes if o["dv_mps"] == dv and o["outcome"] == kind]
            ax.scatter([o["vy_mps"] for o in pts], [o["dx0_m"] for o in pts], marker=m, c=col, s=28,
                       label=kind.replace("_", " "))
        ax.set_title(f"cutter {dv:+.1f} m/s relative")
        ax.set_xlabel("lateral speed [m/s]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("dx0: its rear to the ego's front [m]")
    axes[0][-1].legend(fontsize=8)
    fig.suptitle("R157 cut-ins: the system against the careful driver (all ego speeds overlaid)")
    fig.tight_layout()
    fig.savefig(png, dpi=80)
    plt.close(fig)


if __name__ == "__main__":
    print(json.dumps(main()))
