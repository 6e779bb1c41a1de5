"""lc_record.judges: UN R79's rear gap and R171's bounds on a hand-built run, against the closed forms."""
import numpy as np
import pytest

from lc_common import rules
from lc_record.judges import totals
from lc_record.lanechanges import lane_change_metrics

from run_cases import TRANSITIONS, W, series


def test_r79_is_judged_from_the_side_reaching_the_line_to_the_centre_crossing_it():
    """test_lanechanges' run: y moves 1.85 -> 5.55 m linearly over 2..6 s (0.925 m/s), the line is at 3.7 m:
    the ego's side (width 1.8) reaches it at 2 + 0.95 / 0.925 = 3.03 s, its centre at 4.0 s.  Vehicle 2 in lane 1
    closes at 3 m/s, gap 35.2 - 3 t: at 4.0 s 23.2 m against S_rear(28, 25) = 1.2 + 1.5 + 25 = 27.7 m."""
    (rc,) = lane_change_metrics(series(), TRANSITIONS, None, W)
    r79 = rc["judges"]["r79"]
    assert rc["judges"]["target_lane"] == 1
    assert r79["rear_id"] == 2
    assert r79["t_s"] == pytest.approx(4.0)                 # the worst tick of the window: its end
    assert r79["gap_m"] == pytest.approx(35.2 - 3 * 4.0)
    assert r79["s_rear_m"] == pytest.approx(27.7)
    assert r79["margin_m"] == pytest.approx(23.2 - 27.7) and not r79["ok"]
    r171 = rc["judges"]["r171"]
    # the rear vehicle's need is largest at the end (6 s): 9 / (2 (17.2 - 1.2))
    assert r171["rear_decel_needed_mps2"] == pytest.approx(9.0 / 32.0)
    assert r171["decel_mps2"] == 0.0 and r171["ok_rear_decel"] and r171["ok_decel"]
    assert totals([rc])["r79_violations"] == 1 and totals([rc])["r79_min_margin_m"] == pytest.approx(-4.5)


def test_a_rear_vehicle_far_enough_back_passes_r79_and_a_faster_one_fails_r171():
    s = series()
    s["others"][2]["x"] = s["others"][2]["x"] - 20.0      # 20 m further back: 43.2 m at 4.0 s, 15.5 m above S_rear
    (rc,) = lane_change_metrics(s, TRANSITIONS, None, W)
    assert rc["judges"]["r79"]["margin_m"] == pytest.approx(43.2 - 27.7) and rc["judges"]["r79"]["ok"]
    s = series()
    s["others"][2]["vx"] = np.full_like(s["t"], 40.0)    # 15 m/s faster, the same positions
    (rc,) = lane_change_metrics(s, TRANSITIONS, None, W)
    need = max(rules.rear_decel_needed_mps2(35.2 - 3 * t, 40.0, 25.0) for t in np.arange(3.05, 6.0 + 1e-9, 0.05))
    assert rc["judges"]["r171"]["rear_decel_needed_mps2"] == pytest.approx(need)
    assert need > 3.0 and not rc["judges"]["r171"]["ok"] and "rear_decel" in rc["judges"]["r171"]["violated"]


def test_braking_during_the_change_beyond_2_mps2_breaks_r171():
    s = series()
    t = s["t"]
    s["ego"]["ax"] = np.where((t > 3.0) & (t < 3.5), -2.5, 0.0)
    (rc,) = lane_change_metrics(s, TRANSITIONS, None, W)
    assert rc["judges"]["r171"]["decel_mps2"] == pytest.approx(2.5)
    assert rc["judges"]["r171"]["violated"] == ["decel"]
    # the side reaches the line at 3.03 s (the first tick over it 3.05 s): all of it in R79's manoeuvre
    assert rc["judges"]["r171"]["decel_manoeuvre_mps2"] == pytest.approx(2.5)
    assert rc["judges"]["r171"]["decel_before_manoeuvre_mps2"] == 0.0


def test_braking_with_the_indicator_on_before_the_ego_moves_over_is_told_apart_from_braking_in_the_manoeuvre():
    """The record starts at 2.0 s (E4), the side reaches the line at 3.03 s: braking at 2.2-2.8 s is the
    procedure's (the ego still in its lane), not the manoeuvre's; the headline decel (the whole procedure) has it."""
    s = series()
    t = s["t"]
    s["ego"]["ax"] = np.where((t > 2.2) & (t < 2.8), -3.0, np.where((t > 4.0) & (t < 4.2), -1.0, 0.0))
    (rc,) = lane_change_metrics(s, TRANSITIONS, None, W)
    r171 = rc["judges"]["r171"]
    assert r171["decel_mps2"] == pytest.approx(3.0) and r171["violated"] == ["decel"]
    assert r171["decel_before_manoeuvre_mps2"] == pytest.approx(3.0)
    assert r171["decel_manoeuvre_mps2"] == pytest.approx(1.0)


def test_a_change_that_never_reached_the_line_has_no_r79_check():
    s = series()
    s["ego"]["y"] = np.minimum(s["ego"]["y"], 2.7)       # its side stops 0.1 m short of the line
    s["ego"]["lane"] = 0
    (rc,) = lane_change_metrics(s, [{"t_s": 2.0, "event": "E4", "state": "LANE_CHANGE"},
                                    {"t_s": 6.0, "event": "E14", "state": "FOLLOW"}], None, W)
    assert rc["judges"]["r79"] is None and totals([rc])["r79_checked"] == 0
    assert rc["judges"]["r171"]["decel_manoeuvre_mps2"] is None      # no manoeuvre: it never reached the line
