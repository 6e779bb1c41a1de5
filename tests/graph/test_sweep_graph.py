"""The process-starting tests of test_sweep.py (tests/unit/lc_sweep/test_sweep.py has the rest)."""
from __future__ import annotations

import json
import subprocess
import sys

import pyarrow.parquet as pq
import pytest
import yaml

from lc_sweep import family as fm
import lc_sweep as sw
from lc_sim import scenario as scn

from harness import REPO, run_highway, summary_of

SWEEP = REPO / "bringup" / "sweep.py"


def sweep(*args, timeout=600):
    return subprocess.run([sys.executable, str(SWEEP), *args], capture_output=True, text=True, timeout=timeout,
                          cwd=REPO)


@pytest.mark.parametrize("mutate,key", [
    (lambda d: d.pop("family"), "family"),
    (lambda d: d.update(extra=1), "extra"),
    (lambda d: d["params"].update({"ego.v_mps": {"uniform": [30, 20]}}), "params.ego.v_mps.uniform"),
    (lambda d: d["params"].update({"ego.v_mps": {"gauss": [1, 2]}}), "params.ego.v_mps"),
    (lambda d: d["params"].update({"vehicles.7.x_m": {"uniform": [0, 1]}}), "params.vehicles.7.x_m"),
    (lambda d: d["params"].update({"ego.v_mps": {"ref": "nowhere"}}), "params.ego.v_mps.ref"),
    (lambda d: d["params"].update({"vehicles.1": {"present_p": 2}}), "params.vehicles.1.present_p"),
    (lambda d: d["base"]["ego"].update(lane=5), "base"),
    (lambda d: d["params"].update({"vehicles.0.x_m": {"uniform": [-1.0, 1.0]}}), "params"),   # always overlaps
])
def test_a_bad_family_is_refused_with_the_key_and_exit_2(tmp_path, mutate, key):
    doc = scn.read_yaml(fm.resolve("random_2lane"))
    mutate(doc)
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(fm.FamilyError) as err:
        fm.load(str(f))
    assert err.value.key == key
    proc = sweep("--family", str(f), "--n", "2", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and key in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()


def test_profile_on_a_family_that_draws_it_is_refused_before_anything_starts(tmp_path):
    doc = scn.read_yaml(fm.resolve("accelerating_b"))
    doc["params"]["profile"] = {"choice": ["thesis", "regulation"]}
    f = tmp_path / "drawn.yaml"
    f.write_text(yaml.safe_dump(doc))
    proc = sweep("--family", str(f), "--n", "2", "--out", str(tmp_path / "out"), "--profile", "thesis")
    assert proc.returncode == 2 and "params.profile" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_a_sweep_on_ray_gives_the_same_table_with_one_and_two_workers(tmp_path):
    tables = []
    for workers in (1, 2):
        out = tmp_path / f"w{workers}"
        proc = sweep("--family", "accelerating_b", "--n", "6", "--seed", "5", "--out", str(out),
                     "--workers", str(workers))
        assert proc.returncode == 0, proc.stdout + proc.stderr
        t = pq.read_table(out / "runs.parquet").drop(["wall_s"]).to_pylist()
        tables.append(t)
        s = json.loads((out / "sweep.json").read_text())
        assert s["runs"] == 6 and s["workers"] == workers and (out / "sweep.png").stat().st_size > 20_000
        assert (out / "runs.csv").read_text().count("\n") == 7
    assert tables[0] == tables[1]
    assert [r["run"] for r in tables[0]] == list(range(6))
    # a range of the same sweep (--first): its rows are those rows, so sweeps of consecutive ranges add up
    out = tmp_path / "tail"
    proc = sweep("--family", "accelerating_b", "--n", "4", "--first", "2", "--seed", "5", "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert pq.read_table(out / "runs.parquet").drop(["wall_s"]).to_pylist() == tables[0][2:]
    assert json.loads((out / "sweep.json").read_text())["first"] == 2
    proc = sweep("--family", "accelerating_b", "--n", "4", "--first", "-1", "--out", str(tmp_path / "bad"))
    assert proc.returncode == 2 and "--first -1" in proc.stderr and not (tmp_path / "bad").exists()
    assert all(r["error"] is None and r["sim_s"] == pytest.approx(8.0) for r in tables[0])
    # the rows are the runs: the drawn b and the outcome of its run
    doc0 = fm.load("accelerating_b").sample(1, 5)[0][0]
    assert tables[0][0]["p.vehicles.1.v_mps"] == doc0["vehicles"][1]["v_mps"]
    assert tables[0][0]["b_rel_x_m"] == doc0["vehicles"][1]["x_m"]


def test_a_failure_found_is_a_scenario_that_fails_through_the_real_processes(tmp_path):
    """The cut-in family holds cars that cut in too close: each failing run is written with an expect block;
    run_highway on that file runs the same scenario through the node graph, fails on the same expectation
    (exit 1), with the same least time gap."""
    fam = fm.load("cut_ins")
    docs = fam.sample(39, 11)
    # run 25 (seed 11) is fine; run 38: a cut-in 0.18 s ahead that the ego lets shrink to 0.13 s while its
    # braking builds up (more than the 0.02 s a handed gap may lose: not a handed_time_gap)
    rows = [sw.run_one(i, *docs[i], fam.failure) for i in (25, 38)]
    assert [r["failure"] for r in rows] == [False, True] and rows[1]["failure_kinds"] == "time_gap"
    assert rows[1]["time_gap_at_entry_s"] - rows[1]["min_time_gap_s"] > sw.HANDED_TOLERANCE_S
    files = sw.write_failures(rows, {i: docs[i][0] for i in (25, 38)}, fam, tmp_path, 11)
    r = rows[1]
    f = tmp_path / "failures" / "00038.yaml"
    assert files == [str(f)]
    out = tmp_path / "graph"
    proc = run_highway("--scenario", str(f), "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 1 and s["headline"].startswith("expectation failed")
    assert s["metrics"]["min_time_gap_s"] == r["min_time_gap_s"]        # the same run, bit for bit
    failed = {k for k, e in s["expectations"].items() if not e["ok"]}
    assert failed == {{"ttc": "min_ttc_s", "time_gap": "min_time_gap_s"}[k]
                      for k in r["failure_kinds"].split(",")}
