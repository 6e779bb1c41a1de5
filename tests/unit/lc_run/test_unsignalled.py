"""Lane changes without the indicator (issue 31), headless: seen in the lateral motion by every node's
LaneChangeWatch, warned when unsafe, committed and tracked when advised, a late indicator joining, and no
false start while the driver only wanders."""
import pytest

from lc_common import contract as c
from lc_run.headless import Engine


def run(name):
    eng = Engine(name)
    eng.run()
    return eng, eng.series(), eng.node_stats()


def advice(eng):
    out = []
    for topic, t_ns, msg in eng.kept:
        if topic == c.ADVICE.name:
            a = msg.value if isinstance(msg, c.Passed) else c.decode_advice(msg)
            out.append((a.t_ns * 1e-9, a))
    return out


def test_an_unsignalled_change_into_an_unsafe_gap_is_warned_within_half_a_second_of_being_seen():
    eng, s, st = run("unsignalled_unsafe")
    start = next(tr["t_s"] for tr in st["lc_acc"]["transitions"] if tr["event"] == "E4")
    assert not any(s["driver"][k][3] or s["driver"][k][4] for k in range(len(s["driver"])))   # no indicator, ever
    errors = [(t, a) for t, a in advice(eng) if a.level is c.AdviceLevel.ERROR]
    assert errors and start - 1e-9 <= errors[0][0] <= start + 0.5
    assert "steered without the indicator" in errors[0][1].reason and errors[0][1].side == 1
    assert eng.world.collision is None


def test_an_unsignalled_change_into_an_unsafe_gap_ends_no_closer_than_the_signalled_one(tmp_path):
    """D49: moving toward the next lane, before the motion counts as a change, the car ahead there is the floor's
    too.  The signalled unsafe_signal brakes for b from its indicator, 0.45 s before the steering; without it
    the ego went in at 0.10 s.  Now its least time gap, its least time gap during the change and RSS's verdict
    are no worse than the signalled run's; with drift_vy_mps 0 (off) it is 0.10 s again.  It brakes to the
    emergency bound to get there (the signalled run needs only the comfort bound): kept to the comfort bound, as
    issue 30's class 5 rule keeps braking for a target-lane car before the ego has left its lane
    (drift_comfort_only), the ego goes in at 0.17 s, nearly as close as with D49 off, so D49 keeps the emergency
    bound (docs/thesis-deviations.md).  D54 releases that braking once the floor asks for less: the ego goes in at
    0.545 s instead of 0.97 s (above the floor, RSS's verdict no worse than the signalled run's); with the release
    of before (release_jerk_mps3: 0) D49's run is again no closer than the signalled one."""
    import numpy as np
    from harness import params_with
    from lc_sweep.row import outcome
    fig, a_min = {}, {}
    for name, pd in (("unsafe_signal", None), ("unsignalled_unsafe", None),
                     ("off", params_with(tmp_path / "off", "lc_acc.yaml", "drift_vy_mps: 0.3", "drift_vy_mps: 0.0")),
                     ("comfort", params_with(tmp_path / "comfort", "lc_acc.yaml", "drift_comfort_only: false",
                                             "drift_comfort_only: true")),
                     ("d49", params_with(tmp_path / "d49", "lc_acc.yaml", "release_jerk_mps3: 25.0",
                                         "release_jerk_mps3: 0.0"))):
        eng = Engine(name if name in ("unsafe_signal", "unsignalled_unsafe") else "unsignalled_unsafe", params_dir=pd)
        eng.run()
        fig[name] = outcome(eng)
        s = eng.series()
        a_min[name] = float((np.diff(s["ego"]["vx"]) / np.diff(s["t"])).min())
    sig, uns, off, comfort = fig["unsafe_signal"], fig["unsignalled_unsafe"], fig["off"], fig["comfort"]
    d49 = fig["d49"]
    assert d49["min_time_gap_s"] >= sig["min_time_gap_s"] and d49["lc_min_time_gap_s"] >= sig["lc_min_time_gap_s"]
    assert uns["min_time_gap_s"] >= 0.5 and uns["hard_brake_s"] < d49["hard_brake_s"]
    assert uns["unthreatened_decel_mps2"] is None and d49["unthreatened_decel_mps2"] > 5.0
    for run in (uns, d49):
        assert run["rss_ego_improper"] <= sig["rss_ego_improper"] and run["rss_ego_created"] <= sig["rss_ego_created"]
    assert off["min_time_gap_s"] < 0.15 < sig["min_time_gap_s"]
    assert a_min["unsignalled_unsafe"] < -7.5 and -3.6 < a_min["unsafe_signal"] and -3.6 < a_min["comfort"]
    assert comfort["min_time_gap_s"] < 0.2 < 0.5 < uns["min_time_gap_s"]


def test_an_advised_change_without_the_indicator_is_committed_planned_and_tracked():
    eng, s, st = run("unsignalled_safe")
    acc = [(tr["event"], tr["state"]) for tr in st["lc_acc"]["transitions"]]
    assert ("E4", "LANE_CHANGE") in acc and ("E14", "CRUISE") in acc
    (change,) = st["lc_mpc"]["changes"]
    assert change.get("tracked", True) and change["how"] in ("settled", "timeout")
    assert [t for t, a in advice(eng) if a.level is c.AdviceLevel.ERROR] == []
    assert any("not signalled" in a.reason for _, a in advice(eng))
    assert eng.world.ego_lane() == 1


def test_a_late_indicator_joins_the_change_the_motion_started():
    eng, s, st = run("late_signal")
    e4 = [tr for tr in st["lc_acc"]["transitions"] if tr["event"] == "E4"]
    first_on = next(t for t, _, _, left, _ in s["driver"] if left)
    assert len(e4) == 1 and e4[0]["t_s"] < first_on           # seen before the indicator came, one change
    assert len(st["lc_mpc"]["changes"]) == 1 and eng.world.ego_lane() == 1


@pytest.mark.parametrize("lanes", [2, 3])
def test_five_minutes_of_wandering_lane_keeping_start_no_change(lanes, scenario_file):
    """The shipped ten minutes cut to five here (issue 28's suite); bench/false_starts.py runs 30 minutes."""
    import yaml
    from lc_sim import scenario as scn
    doc = yaml.safe_load(scn.resolve("lane_keeping_wander").read_text())
    doc["duration_s"] = 300.0
    if lanes == 2:
        doc["road"]["lanes"], doc["ego"]["lane"], doc["vehicles"] = 2, 0, [doc["vehicles"][1] | {"lane": 1}]
        doc["expect"]["final_lane"] = 0
    eng = Engine(str(scenario_file(doc)))
    eng.run()
    st = eng.node_stats()
    assert [tr["event"] for tr in st["lc_acc"]["transitions"]] == []
    assert st["lc_mpc"]["changes"] == []
    assert eng.series()["ego"]["ax"].min() > -0.5        # nor any braking: the wander is no drift (D49)
    wander = abs(eng.series()["ego"]["y"] - (doc["ego"]["lane"] + 0.5) * 3.7).max()
    assert 0.2 < wander < 0.35                                   # it did wander, below the 0.35 m threshold
