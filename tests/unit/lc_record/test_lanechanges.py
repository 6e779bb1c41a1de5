"""Per-lane-change metrics (summary.json) against closed forms on a hand-built run."""
import pytest

from lc_record.lanechanges import intervals, lane_change_metrics

from run_cases import TRANSITIONS, W, series


def test_metrics_of_one_change_match_the_closed_forms():
    mpc = [{"start_s": 2.0, "tracked": True, "how": "settled", "final_error_m": 0.2, "release_s": 6.0}]
    (rc,) = lane_change_metrics(series(), TRANSITIONS, mpc, W)
    assert (rc["start_s"], rc["end_s"], rc["duration_s"]) == (2.0, 6.0, 4.0)
    assert (rc["from_lane"], rc["to_lane"]) == (0, 1)
    b = rc["neighbours"]["2"]               # behind, closing at 3 m/s: gap 35.2 - 3 t, least at t = 6
    assert b["position_at_start"] == "behind"
    assert b["min_gap_m"] == pytest.approx(35.2 - 18.0)
    assert b["min_ttc_s"] == pytest.approx((35.2 - 18.0) / 3.0)
    assert b["min_time_gap_s"] == pytest.approx((35.2 - 18.0) / 28.0)
    a = rc["neighbours"]["1"]               # ahead at the same speed: constant gap, no TTC
    assert a["min_gap_m"] == pytest.approx(55.2) and a["min_ttc_s"] is None
    assert a["min_time_gap_s"] == pytest.approx(55.2 / 25.0)
    assert rc["min_time_gap_s"] == pytest.approx(17.2 / 28.0)
    assert rc["peak_accel_mps2"] == 0.0
    assert rc["mpc"] == {"tracked": True, "how": "settled", "release_s": 6.0, "final_error_m": 0.2}


def test_a_vehicle_counts_only_while_the_ego_covers_its_lane():
    """Vehicle 2 only enters the window once the ego's left side crosses into lane 1
    (y + 0.9 >= 3.7, t >= 3.03 s): moving the change's end to 3.0 s leaves it out."""
    short = [{"t_s": 2.0, "event": "E4", "state": "LANE_CHANGE"}, {"t_s": 3.0, "event": "E14", "state": "CRUISE"}]
    (rc,) = lane_change_metrics(series(), short, None, W)
    assert "2" not in rc["neighbours"] and "1" in rc["neighbours"]
    assert "mpc" not in rc


def test_intervals_pair_e4_with_the_next_exit_and_keep_an_unfinished_change():
    tr = TRANSITIONS + [{"t_s": 8.0, "event": "E4", "state": "LANE_CHANGE"}]
    assert intervals(tr, 10.0) == [(2.0, 6.0), (8.0, None)]
    assert intervals([], 10.0) == []


def test_an_infinite_ttc_meets_the_ttc_expectation_and_a_missing_gap_does_not():
    """min_ttc_s is None when the ego never closed on a lead (TTC infinite): that meets any
    bound; a missing min_time_gap_s (no lead at all) does not meet a time-gap bound."""
    from lc_record.summary import check_expectations
    m = {"min_ttc_s": None, "min_time_gap_s": None, "min_gap_m": 12.0}
    res = check_expectations({"min_ttc_s": 1.5, "min_time_gap_s": 0.5, "min_gap_m": 15.0}, m, None)
    assert res["min_ttc_s"]["ok"] and not res["min_time_gap_s"]["ok"] and not res["min_gap_m"]["ok"]
    assert not check_expectations({"min_ttc_s": 1.5}, {"min_ttc_s": 1.2}, None)["min_ttc_s"]["ok"]
