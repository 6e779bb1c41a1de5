"""Issue 8's scenario catalogue through the headless engine, with its bag (run_headless --record): every
expectation of each file (exit 0), plus what each scenario is about, read from summary.json and the bag.

The headless engine is the node graph bit for bit (issue 16): tests/graph/test_catalogue.py runs the catalogue's
scenarios through the real processes and compares the two tick by tick, and bench/bag_hashes.py does it for
any scenario.  What a scenario is about is asserted here, where a run takes a second instead of fifteen
(issue 28)."""
from lc_run.headless import run_headless

from harness import params_with, summary_of


def run(tmp_path, name):
    out = tmp_path / "run"
    code = run_headless(name, out, record=True, report=False)     # the bag (report.png: test_headless_graph)
    s = summary_of(out)
    assert code == 0 and s["exit_code"] == 0, (s["headline"], s["expectations"])
    assert s["engine"] == "headless" and s["lost_messages"] == {}
    return s


def test_cut_in_is_followed_within_the_comfort_bounds(tmp_path):
    """The cut-in leaves the ego 15 m behind (far below d_set-): the transitional law opens
    the gap (D37) without braking to far below the lead's 22 m/s - the CTG law, handed a
    20 m spacing error, took the ego 4.3 m/s below it at the comfort bound."""
    import numpy as np
    from lc_record.bag import read_bag
    from lc_common.cloud import decode
    from lc_common.contract import TRUTH_FIELDS
    m = run(tmp_path, "cut_in")["metrics"]
    assert m["acc_states"] == ["CRUISE", "APPROACH", "FOLLOW"]
    assert m["min_accel_mps2"] >= -3.5 - 1e-6 and m["min_gap_m"] > 8.0
    assert m["lane_changes"] == []                     # the ego itself never changes lane
    v = np.array([(r[r["id"] == 0]["vx"][0], r[r["id"] == 1]["vx"][0]) for r in
                  (decode(msg, TRUTH_FIELDS) for _, _, msg in read_bag(str(tmp_path / "run" / "bag"),
                                                                        {"/sim/ground_truth"}))])
    assert (v[:, 1] - v[:, 0]).max() < 3.0             # never 3 m/s below the lead


def test_abort_half_way_releases_the_ego_back_in_its_lane(tmp_path):
    m = run(tmp_path, "abort_halfway")["metrics"]
    (lc,) = m["lane_changes"]
    assert lc["mpc"]["how"] == "abort" and lc["from_lane"] == lc["to_lane"] == 0
    assert lc["duration_s"] < 3.0                      # ended when the driver gave up, not at a timeout
    assert m["final_lane"] == 0 and m["acc_states"][-1] == "FOLLOW"   # following vehicle a again


def test_three_lanes_take_the_open_side(tmp_path):
    m = run(tmp_path, "three_lane")["metrics"]
    (lc,) = m["lane_changes"]
    assert (lc["from_lane"], lc["to_lane"]) == (1, 0)   # right: b blocks the left


def test_b_accelerating_during_the_change_stays_behind(tmp_path):
    m = run(tmp_path, "b_accelerates")["metrics"]
    (lc,) = m["lane_changes"]
    b = lc["neighbours"]["2"]
    assert b["position_at_start"] == "behind" and b["min_gap_m"] > 2.0


def test_signalling_into_an_unsafe_gap_is_warned_and_braked_for(tmp_path):
    """The driver ignores the advice: lc_maneuver answers ERROR from the first signalled tick,
    nothing is planned (lc_mpc untracked), lc_acc's fallback brakes for b within the ISO bound."""
    from lc_record.bag import read_bag
    s = run(tmp_path, "unsafe_signal")
    (lc,) = s["metrics"]["lane_changes"]
    assert lc["mpc"]["tracked"] is False and lc["to_lane"] == 1
    advice = [(int({kv.key: kv.value for kv in m.values}["stamp_ns"]), m.level[0])
              for _, _, m in read_bag(str(tmp_path / "run" / "bag"), {"/maneuver/advice"})]
    errors = [t for t, lvl in advice if lvl == 2]
    assert errors and abs(min(errors) * 1e-9 - lc["start_s"]) < 0.06      # warned at once
    assert lc["neighbours"]["1"]["min_gap_m"] > 5.0 and s["metrics"]["min_accel_mps2"] >= -3.5 - 1e-6


def test_a_platoon_of_eight_acc_vehicles_does_not_amplify_the_leads_braking(tmp_path):
    """7 ACC-driven traffic vehicles (lc_acc's core in the plant) and the ego (the lc_acc node
    behind lc_perception) at h = 1.5 s behind a lead braking 25 -> 15 m/s: the peak spacing
    error delta = gap - h v (eq. 2.2.5) never grows down the traffic string (eq. 2.2.8, as the
    in-process test of issue 3), and the ego's stays below the first follower's."""
    import numpy as np
    from lc_record.summary import load_series
    s = run(tmp_path, "platoon")
    assert s["metrics"]["min_time_gap_s"] > 1.45
    ser = load_series(tmp_path / "run" / "bag")
    o, ego = ser["others"], ser["ego"]
    xs = [o[i]["x"] for i in range(1, 9)] + [ego["x"]]
    vs = [o[i]["vx"] for i in range(1, 9)] + [ego["vx"]]
    peaks = np.array([np.abs(xs[i - 1] - xs[i] - 4.8 - 1.5 * vs[i]).max() for i in range(1, 9)])
    assert min(vs[0]) < 15.01 and min(vs[8]) < 16.0               # the disturbance reached the ego
    assert peaks[0] > 0.01                                          # measurable at the first follower
    assert np.all(np.diff(peaks[:7]) <= 1e-4), peaks                # ACC traffic: never amplified
    assert peaks[7] <= peaks[0], peaks                               # the ego: not above follower 1


def test_a_car_entering_the_target_lane_is_answered_by_an_abort_and_the_floor(tmp_path):
    """Issue 17 item 4 through the real processes: a car moves from lane 2 into lane 1 while the ego changes
    into it.  lc_maneuver advises an abort (D41) before the ego is over the line, the driver steers back after
    the reaction time, lc_mpc lets go at the abort.  On 746bbec: 0.499 s, and the ego went on into lane 2 in one
    LANE_CHANGE of 9 s.  With D41 alone the abort came at 2.65 s, when c's centre crossed into lane 1, and the
    time-gap floor (D40) had to brake to hold 0.504 s; with D45 c counts in lane 1 while it is still merging:
    the abort comes at 1.85 s, and the time gap stays above 1.5 s without the floor."""
    from lc_record.bag import read_bag
    from lc_common import contract as c
    s = run(tmp_path, "target_lane_intrusion")
    m = s["metrics"]
    (lc,) = m["lane_changes"]
    assert lc["mpc"]["how"] == "abort" and m["final_lane"] == 0
    assert m["min_accel_mps2"] >= -8.0 - 1e-6
    aborts, sources = [], set()
    for topic, _, msg in read_bag(str(tmp_path / "run" / "bag"), {"/maneuver/advice", "/acc/status"}):
        if topic == "/acc/status":
            sources.add(c.decode_acc_status(msg).source)
        else:
            a = c.decode_advice(msg)
            if a.event == c.ABORT_EVENT:
                assert a.level is c.AdviceLevel.ERROR and a.side == 1 and "entered the target lane" in a.reason
                aborts.append(a.t_ns * 1e-9)
    assert aborts and aborts[0] + 0.5 <= lc["mpc"]["release_s"] + 1e-9   # the driver's reaction, then back
    assert aborts[0] < 2.0 and m["min_time_gap_s"] > 1.5 and "mpc" in sources


def test_a_change_begun_after_the_advice_was_withdrawn_is_steered_back(tmp_path):
    """random_2lane run 163 (issue 16): the advice withdrawn during the driver's reaction; the ERROR says steer
    back (D41) and the driver does, in lane 0 (before: b ran into the ego at 3.8 s)."""
    s = run(tmp_path, "advice_withdrawn")
    (lc,) = s["metrics"]["lane_changes"]
    assert lc["from_lane"] == lc["to_lane"] == 0 and s["metrics"]["final_lane"] == 0
    assert s["metrics"]["min_time_gap_s"] > 0.5


def test_a_close_cut_in_is_a_lead_before_its_centre_crosses(tmp_path):
    """cut_ins run 33 (issue 16): D43 takes the cutter as the lead early enough to keep 0.5 s (before: 0.15 s)."""
    m = run(tmp_path, "cut_in_close")["metrics"]
    assert m["min_time_gap_s"] >= 0.5 and m["min_accel_mps2"] >= -8.0 - 1e-6 and m["lane_changes"] == []


def test_a_cutter_the_ego_is_alongside_is_passed_not_braked_for_until_it_strikes(tmp_path):
    """Issue 30's class 6 (D48): a car 10 m/s slower moving over beside the ego.  Braking for it (at gap 0 once
    alongside) held the ego beside it until it struck; driving on clears it.  With pass_alongside off the same
    runs collide."""
    from lc_run.headless import Engine
    for name, t_hit in (("cut_in_alongside", 2.41), ("cut_in_alongside_slow", 4.31)):
        m = run(tmp_path / name, name)["metrics"]
        assert m["acc_states"] == ["CRUISE"] and m["lane_changes"] == []   # never a lead: it is passed
        assert m["min_accel_mps2"] > -1.0
        e = Engine(name, params_dir=params_with(tmp_path / name, "lc_acc.yaml", "pass_alongside: true", "pass_alongside: false"))
        e.run()
        assert e.world.collision is not None and abs(e.world.collision.t_s - t_hit) < 0.05
        s = e.series()
        assert s["ego"]["ax"].min() < -7.5                   # it braked at the emergency bound, beside the car


def test_a_change_ending_behind_b_keeps_the_floor_now_that_the_floor_aims_above_it(tmp_path):
    """Issue 30's class 3 (random_2lane run 5588): an S6 change that ends close behind b.  lc_mpc's h_min is soft
    and the floor aimed at exactly 0.5 s: 0.484 s.  Aimed 0.05 s above (floor_margin_s), the gap stays above the
    floor; with the margin at 0 the run falls below it again."""
    from lc_run.headless import Engine
    from lc_sweep.row import outcome
    m = run(tmp_path, "behind_b_at_the_floor")["metrics"]
    assert m["first_maneuver_state"] == "S6_DECEL_FOLLOW_B" and m["min_time_gap_s"] >= 0.5
    e = Engine("behind_b_at_the_floor", params_dir=params_with(tmp_path, "lc_acc.yaml", "floor_margin_s: 0.05", "floor_margin_s: 0.0"))
    e.run()
    assert 0.47 < outcome(e)["min_time_gap_s"] < 0.5


def test_a_cutter_merging_behind_that_brakes_leaves_the_ego_unhurt_and_one_that_never_brakes_is_judged(tmp_path):
    """Issue 30 (cut_ins_careful's 3 preventable collisions): a car merges behind the ego while the ego slows
    to its set speed.  Driven by lc_acc's law (the catalogue file) it brakes behind the ego: no collision, the
    ego's braking only its cruise law's.  Scripted at a constant speed, the same lateral move strikes the ego
    from behind.  RSS blames the cutter's lateral move (the ego's response proper).  R157's careful driver
    taking over the pedals never perceives a risk (it looks ahead) and is struck as the system is:
    'unavoidable'.  Keeping its initial 30 m/s from the start it would have avoided it, which is what the sweep
    at 12806c8 called 'preventable' (a driver ignoring the set speed, not a better response)."""
    import copy
    import yaml
    from lc_sweep.row import run_one
    from lc_sim.scenario import resolve
    s = run(tmp_path, "cut_in_merges_behind")
    m = s["metrics"]
    assert m["acc_states"] == ["CRUISE"] and m["lane_changes"] == [] and m["min_accel_mps2"] > -3.5
    (ep,) = m["rss"]["highway"]["episodes"]                      # the danger is the cutter's, and answered
    assert ep["vehicle"] == 1 and ep["created_by"] == "other" and ep["how"] == "lateral" and ep["ego_proper"]
    doc = yaml.safe_load(resolve("cut_in_merges_behind").read_text())
    scripted = copy.deepcopy(doc)
    del scripted["vehicles"][0]["acc"], scripted["expect"]
    row = run_one(0, scripted, {}, {})
    assert row["collision"] and row["collision_with"] == 1 and abs(row["collision_t_s"] - 8.05) < 0.05
    assert row["rss_ego_responsible"] is False and row["rss_other_created"] >= 1
    assert row["careful_driver_avoids"] is False and row["collision_class"] == "unavoidable"
    assert row["careful_driver_steady_avoids"] is True


def test_the_emergency_braking_ends_with_the_threat_and_the_expectation_catches_it_going_on(tmp_path):
    """D54 (issue 30, class 5 on this plant): cut_in_close's cutter has no closing speed left by 3.6 s.  Released
    at the comfort jerk, as before D54, the braking went on beyond 3.5 m/s^2 until 4.85 s and the ego fell to
    13 m/s behind a car at 21 m/s; the catalogue's expectation ``no_unthreatened_braking`` fails on that run
    (with the braking it names) and holds on the shipped one, which keeps the floor."""
    from lc_run.headless import Engine
    shipped = run(tmp_path / "shipped", "cut_in_close")
    assert shipped["expectations"]["no_unthreatened_braking"] == {"expected": True, "actual": None, "ok": True}
    assert shipped["metrics"]["braking"]["hard_s"] < 0.65 and shipped["metrics"]["min_time_gap_s"] >= 0.5
    e = Engine("cut_in_close", params_dir=params_with(tmp_path, "lc_acc.yaml", "release_jerk_mps3: 25.0",
                                                      "release_jerk_mps3: 0.0"))
    e.run()
    before = e.summary(tmp_path / "stats", 0.0)
    got = before["expectations"]["no_unthreatened_braking"]
    assert not got["ok"] and 5.0 < got["actual"] < 5.5
    assert before["metrics"]["braking"]["hard_s"] > 1.8 and e.series()["ego"]["vx"].min() < 13.5
