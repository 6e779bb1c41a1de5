"""Scenario families and sweeps (issue 16): deterministic sampling, validated family files, the thesis's events
inside random_2lane, a sweep on Ray that gives the same table with 1 and 2 workers, failures written as scenario
files that reproduce through the real processes, and the search for failures."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from lc_sweep import family as fm
import lc_sweep as sw
from lc_sim import scenario as scn

from harness import REPO

SWEEP = REPO / "bringup" / "sweep.py"
FAMILIES = ("random_2lane", "random_3lane", "cut_ins", "accelerating_b", "accelerating_b_reactive", "r157_cut_in", "cut_ins_careful",
            "random_2lane_signal", "cut_ins_reactive")


def sweep(*args, timeout=600):
    return subprocess.run([sys.executable, str(SWEEP), *args], capture_output=True, text=True, timeout=timeout,
                          cwd=REPO)


@pytest.mark.parametrize("name", FAMILIES)
def test_shipped_families_draw_valid_scenarios_deterministically(name):
    fam = fm.load(name)
    a, b = fam.sample(25, 3), fam.sample(25, 3)
    assert a == b and a != fam.sample(25, 4)
    for doc, drawn in a:
        scn.parse(doc, doc["name"])                      # every draw is a valid scenario
        for key, d in fam.params.items():
            if "uniform" in d and key in drawn:
                lo, hi = d["uniform"]
                assert lo <= drawn[key] <= hi
    assert [d["name"] for d, _ in a][:2] == [f"{name}_00000", f"{name}_00001"]


def test_a_range_of_runs_is_those_runs_of_the_whole_sweep():
    """sweep --first K --n N: runs K .. K+N-1 of the sweep of K+N runs (the same documents and names), so two
    sweeps of consecutive ranges are one sweep's rows."""
    fam = fm.load("random_2lane")
    whole = fam.sample(7, 3)
    tail = fam.runs(4, 3, 3)
    assert [i for i, _, _ in tail] == [4, 5, 6]
    assert [(d, dr) for _, d, dr in tail] == whole[4:]
    assert tail[0][1]["name"] == "random_2lane_00004"
    assert [(i, d, dr) for i, (d, dr) in enumerate(whole)] == fam.runs(0, 4, 3) + fam.runs(4, 3, 3)


def test_r157s_grid_draws_its_cells_and_a_cut_in_at_the_drawn_lateral_speed():
    """bringup/families/r157_cut_in.yaml: every draw is a cell of the ALKS cut-in grid at highway speed (ego
    20-36 m/s, 10-50 km/h slower, dx0 0-60 m by 10, 0.5-3.0 m/s lateral by 0.5), and the cutter's lane change
    is linear in time at that speed (lc_sim.traffic.lateral)."""
    from lc_sim.traffic import lateral
    fam = fm.load("r157_cut_in")
    for doc, drawn in fam.sample(60, 1):
        sc = scn.parse(doc, doc["name"])
        ego, cut = sc.ego, sc.vehicles[0]
        assert ego.v_mps in (20.0, 24.0, 28.0, 32.0, 36.0) and sc.set_speed_mps == ego.v_mps
        assert round(ego.v_mps - cut.v_mps, 2) in (13.89, 11.11, 8.33, 5.56, 2.78)
        assert round(cut.x_m - 4.8, 6) in (0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0)
        assert cut.lateral_vy_mps in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0) and (cut.lane, cut.to_lane) == (1, 0)
        t = np.arange(0.0, 10.0, 0.01)
        y, vy = lateral(cut, t, 3.7)
        moving = (t >= 0.5) & (t < 0.5 + 3.7 / cut.lateral_vy_mps - 0.01)
        assert np.allclose(vy[moving], -cut.lateral_vy_mps) and np.allclose(y[moving], 5.55 - cut.lateral_vy_mps
                                                                             * (t[moving] - 0.5))
        assert y[-1] == pytest.approx(1.85) and vy[-1] == 0.0


def test_refs_plus_and_present_p_shape_the_document(tmp_path):
    fam = fm.load("random_3lane")
    docs = fam.sample(200, 0)
    counts = [len(d["vehicles"]) for d, _ in docs]
    assert set(counts) == {1, 2, 3}
    # each side vehicle is there with probability 0.8: 3 vehicles in 0.64 of the draws
    assert abs(counts.count(3) / 200 - 0.64) < 0.1
    for d, drawn in docs:
        for v in d["vehicles"][1:]:
            assert v["acc"]["set_speed_mps"] == v["v_mps"]           # ref: the same value
    acc = fm.load("accelerating_b").sample(50, 0)
    for d, _ in acc:
        (t0, v0), (t1, v1) = d["vehicles"][1]["speed_profile"]
        assert v0 == d["vehicles"][1]["v_mps"] and 1.0 <= t1 - t0 <= 4.0 and 0.0 <= v1 - v0 <= 6.0


def test_every_thesis_event_lies_in_random_2lanes_space():
    """E1-E13 are reachable: each event_NN.yaml (the thesis's situations, section 3.3) has the structure of
    random_2lane's base (the ego, a ahead in its lane, b in the left lane) and every value the family draws lies
    in the range it draws from."""
    fam = fm.load("random_2lane")
    events = sorted((REPO / "bringup" / "scenarios").glob("event_*.yaml"))
    assert len(events) == 13
    for f in events:
        doc = scn.read_yaml(f)
        assert [v["lane"] for v in doc["vehicles"]] == [v["lane"] for v in fam.base["vehicles"]], f.name
        for key, d in fam.params.items():
            if "uniform" not in d:
                continue
            try:
                value = fm.get_path(doc, key)
            except KeyError:
                continue                    # a key the event leaves at its default (sensor noise 0)
            lo, hi = d["uniform"]
            assert lo <= value <= hi, (f.name, key, value)


def test_a_time_gap_a_cut_in_hands_the_ego_is_not_its_failure_unless_it_lets_it_shrink():
    row = {"collision": False, "min_ttc_s": 5.0, "max_accel_mps2": 1.0, "min_accel_mps2": -3.0, "error": None}
    handed = dict(row, min_time_gap_s=0.30, time_gap_at_entry_s=0.31)
    shrunk = dict(row, min_time_gap_s=0.25, time_gap_at_entry_s=0.31)
    own = dict(row, min_time_gap_s=0.45, time_gap_at_entry_s=1.2)
    assert sw.failure_kinds(handed, {}) == [] and sw.handed_gap(handed, 0.5)
    assert sw.failure_kinds(shrunk, {}) == ["time_gap"] and sw.failure_kinds(own, {}) == ["time_gap"]


def test_the_judges_and_every_neighbour_of_a_change_are_failure_kinds():
    row = {"collision": False, "min_ttc_s": 5.0, "min_time_gap_s": 1.5, "max_accel_mps2": 1.0, "min_accel_mps2": -1.0,
           "error": None}
    assert sw.failure_kinds(row, {}) == []
    # the car behind in the target lane at 0.4 s (the lead's figures alone would not show it)
    assert sw.failure_kinds(dict(row, lc_min_time_gap_s=0.4), {}) == ["neighbour"]
    assert sw.failure_kinds(dict(row, lc_min_ttc_s=0.9), {}) == ["neighbour"]
    assert sw.failure_kinds(dict(row, lc_min_ttc_s=1.2, lc_min_time_gap_s=0.6), {}) == []
    assert sw.failure_kinds(dict(row, r79_violations=1), {}) == ["r79"]
    # R171's bounds on what the system does fail a run; the driver's lateral steering is a column, not a failure
    assert sw.failure_kinds(dict(row, r171_system="decel"), {}) == ["r171"]
    assert sw.failure_kinds(dict(row, r171_system="", r171_violated="lat_accel"), {}) == []
    # ISO 15622's bound: braking beyond 3.5 m/s^2 that nothing in the path called for (issue 30, class 5)
    assert sw.failure_kinds(dict(row, unthreatened_decel_mps2=5.3), {}) == ["braking"]
    assert sw.failure_kinds(dict(row, unthreatened_decel_mps2=None, hard_brake_s=1.2), {}) == []


def test_a_family_may_draw_the_profile_and_the_row_says_which(tmp_path):
    doc = scn.read_yaml(fm.resolve("accelerating_b"))
    doc["params"]["profile"] = {"choice": ["thesis", "regulation"]}
    f = tmp_path / "drawn.yaml"
    import yaml
    f.write_text(yaml.safe_dump(doc))
    fam = fm.load(str(f))
    drawn = {d["profile"] for d, _ in fam.sample(40, 3)}
    assert drawn == {"thesis", "regulation"}            # families may draw it
    row = sw.run_one(0, dict(fam.sample(1, 0)[0][0], profile="regulation"), {}, {})
    assert row["profile"] == "regulation" and row["error"] is None and row["r79_violations"] == 0


def test_the_collision_bound_is_clopper_pearsons():
    assert sw.upper_bound(0, 1000) == pytest.approx(1 - 0.05 ** (1 / 1000), rel=1e-9)   # about 3/n
    from scipy.stats import binom
    ub = sw.upper_bound(3, 200)
    assert binom.cdf(3, 200, ub) == pytest.approx(0.05, abs=1e-9)    # P(<= 3 events | rate ub) = 5 %
    assert sw.upper_bound(5, 5) == 1.0


def test_the_search_finds_a_failure_where_plain_sampling_of_the_same_budget_did_not_need_to(tmp_path):
    """The cross-entropy search over cut_ins drives the runs towards a smaller robustness margin: its batches
    after the first have a lower mean margin than its first (which is plain sampling), and it finds failures."""
    fam = fm.load("cut_ins")
    rows, info, docs = sw.search(fam, 24, 2, sw.LocalRunner())
    assert info["runs"] == 24 and info["iterations"] == 3 and info["failures"] >= 1
    assert info["first_failure_run"] is not None and set(docs) == {r["run"] for r in rows}
    first = [r["margin"] for r in rows if r["search_iteration"] == 0]
    later = [r["margin"] for r in rows if r["search_iteration"] == 2]
    assert np.mean(later) < np.mean(first)
    assert all(math.isfinite(r["margin"]) for r in rows)


def test_a_collision_is_classified_by_rss_and_the_careful_driver():
    """issue 30's classes on two hand-made collisions: the ego's driver steering into a car alongside (ignoring
    the ERROR) is the ego's (RSS: its lateral move created the danger); a car cutting in 10 m ahead at 3 m/s
    lateral and 10 m/s slower is one the careful driver cannot avoid either (RSS: the cutter created it)."""
    base = {"duration_s": 6.0, "profile": "regulation", "road": {"lanes": 2, "lane_width_m": 3.7},
            "driver": {"lane_change": "never"}}
    steer_in = dict(base, name="steer_in", ego={"lane": 0, "v_mps": 25.0, "set_speed_mps": 25.0},
                    vehicles=[{"lane": 1, "x_m": 0.0, "v_mps": 25.0}],
                    driver={"lane_change": "at_time", "at_s": 0.5, "direction": "left", "duration_s": 3.0,
                            "abort_on_advice": False})
    row = sw.run_one(0, steer_in, {}, {})
    assert row["collision"] and row["collision_from"] == "side"
    assert row["rss_ego_responsible"] is True and row["collision_class"] == "ego_responsible"
    assert row["careful_driver_avoids"] is False         # taking over the pedals only: the driver still steers in
    assert row["careful_driver_steady_avoids"] is True   # keeping its lane from the start, nobody hits it
    cut = dict(base, name="cut", ego={"lane": 0, "v_mps": 30.0, "set_speed_mps": 30.0},
               vehicles=[{"lane": 1, "x_m": 14.8, "v_mps": 20.0, "to_lane": 0, "lane_change_at_s": 0.2,
                          "lateral": {"vy_mps": 3.0}}])
    row = sw.run_one(1, cut, {}, {})
    assert row["collision"] and row["rss_ego_responsible"] is False
    assert row["careful_driver_avoids"] is False and row["collision_class"] == "unavoidable"
    assert row["careful_driver_steady_avoids"] is False
    agg = sw.aggregates([dict(row, invalid=False, failure=True, handed_time_gap=False)])
    assert agg["collisions_by_class"] == {"unavoidable": 1} and agg["ego_responsible_collisions"] == 0
    assert agg["collisions_avoided_by_steady_careful_driver"] == 0


def test_preventable_means_the_careful_driver_taking_over_where_it_perceives_the_risk_avoids_it():
    """The classification's careful driver takes over the pedals where it perceives the risk (cc_takeover), not
    from the start at the initial speed.  The ego speeds up to its set speed beside a slower car in the next
    lane, which moves over into its side: the careful driver, from that state, hits it too ('unavoidable');
    keeping its initial speed it would not have been there (counted apart: the speed the driver set, not the
    response, made the difference)."""
    base = {"duration_s": 8.0, "profile": "regulation", "road": {"lanes": 2, "lane_width_m": 3.7},
            "driver": {"lane_change": "never"}}
    passing = dict(base, name="passing", ego={"lane": 0, "v_mps": 22.0, "set_speed_mps": 24.0},
                   vehicles=[{"lane": 1, "x_m": 45.0, "v_mps": 17.0, "to_lane": 0, "lane_change_at_s": 6.0,
                              "lane_change_s": 2.4}])
    row = sw.run_one(0, passing, {}, {})
    assert row["collision"] and row["collision_from"] == "side" and row["rss_ego_responsible"] is False
    assert row["careful_driver_avoids"] is False and row["careful_driver_steady_avoids"] is True
    assert row["collision_class"] == "unavoidable"
    agg = sw.aggregates([dict(row, invalid=False, failure=True, handed_time_gap=False)])
    assert agg["collisions_by_class"] == {"unavoidable": 1} and agg["collisions_avoided_by_steady_careful_driver"] == 1


def test_a_histogram_of_one_value_up_to_rounding_gets_one_bin_not_a_crash():
    """accelerating_b's 1,000 regulation runs: every completed change lasted the same 5.15 s up to 1e-15, and
    numpy refused 40 bins over that range, so the sweep ended on a traceback after its runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from lc_sweep.plot import hist_bins
    v = np.array([5.15, 5.15 + 8.9e-16, 5.15])
    with pytest.raises(ValueError):
        np.histogram(v, bins=40)
    counts, edges, _ = plt.subplots()[1].hist(v, **hist_bins(v))
    assert counts.tolist() == [3.0] and edges[0] < 5.15 < edges[-1]
    assert hist_bins(np.array([1.0, 2.0])) == {"bins": 40}


def test_r171_braking_is_counted_for_the_procedure_and_apart_for_the_manoeuvre():
    """sweep.json's r171_violation_runs counts the runs braking beyond 2 m/s^2 from the indicator on
    (r171_system); r171_manoeuvre_decel_runs those of them that did so while moving over (R79's manoeuvre):
    random_3lane run 3 braked for its own lead with the change suppressed and never moved; run 17 braked at
    5.1 m/s^2 while crossing."""
    rows = [{"r171_system": "decel", "r171_decel_manoeuvre_mps2": None},       # suppressed: never moved over
            {"r171_system": "decel", "r171_decel_manoeuvre_mps2": 5.14},       # braking while crossing
            {"r171_system": "decel", "r171_decel_manoeuvre_mps2": 2.0},        # 2.0 is within the bound
            {"r171_system": "", "r171_decel_manoeuvre_mps2": 0.4}]
    base = {"run": 0, "collision": False, "collision_class": None, "collision_from": None, "failure": False,
            "failure_kinds": "", "error": None, "handed_time_gap": False, "invalid": False, "advised": True,
            "lc_started": 1, "lc_completed": 1, "lc_aborted": 0, "first_maneuver_state": "S1_NORMAL_LC",
            "profile": "regulation", **{k: 1.0 for k in ("min_gap_m", "min_ttc_s", "min_time_gap_s",
            "max_accel_mps2", "min_accel_mps2", "max_jerk_mps3", "lc_time_s", "r79_min_margin_m",
            "lc_min_time_gap_s", "wall_s")}}
    rows[1]["unthreatened_decel_mps2"] = 4.2
    agg = sw.aggregates([dict(base, **r, run=k) for k, r in enumerate(rows)])
    assert agg["r171_violation_runs"] == 3 and agg["r171_manoeuvre_decel_runs"] == 1
    assert agg["unthreatened_braking_runs"] == 1
