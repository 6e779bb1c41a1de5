"""lc_record.judges: UN R79's rear gap and R171's bounds on a hand-built run, against the closed forms."""
import numpy as np
import pytest

from lc_common import rules
from lc_record.judges import hard_braking, path_threat, totals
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


# -- hard braking (ISO 15622's 3.5 m/s^2; issue 30, class 5) -------------------------------------------------
def _road(v_ego: float, others: dict, brake: tuple[float, float], decel: float = 5.0):
    """A hand-built run of 5 s at 0.05 s: the ego in lane 0 (y 1.85) at ``v_ego``, braking at ``decel`` over
    [brake) (the judge reads each tick's figures as they are, so the positions need not follow the speeds);
    ``others``: id -> (bumper gap ahead of the ego, speed, y(t) or a constant y)."""
    t = np.round(np.arange(0.0, 5.0 + 1e-9, 0.05), 10)
    ego = np.zeros(len(t), dtype=[(k, "f8") for k in ("x", "y", "vx", "vy", "ax", "length", "width")] + [("lane", "i4")])
    ego["x"], ego["y"], ego["vx"], ego["length"], ego["width"], ego["lane"] = 25 * t, 1.85, v_ego, 4.8, 1.8, 0
    ego["ax"] = np.where((t >= brake[0] - 1e-9) & (t < brake[1] - 1e-9), -decel, 0.0)
    out = {}
    for vid, (gap, v, y) in others.items():
        y = np.broadcast_to(np.asarray(y(t) if callable(y) else y, float), t.shape).copy()
        gap = np.broadcast_to(np.asarray(gap(t) if callable(gap) else gap, float), t.shape)
        out[vid] = {"x": ego["x"] + 4.8 + gap, "y": y, "vx": np.full_like(t, v), "lane": np.floor(y / W),
                    "length": np.full_like(t, 4.8), "width": np.full_like(t, 1.8)}
    return {"t": t, "ego": ego, "others": out}


def test_braking_beyond_the_comfort_bound_with_nothing_closing_in_the_path_is_unthreatened():
    """A lead 40 m ahead at the ego's speed (TTC infinite, the floor kept without braking): all of the 1 s of
    braking at 5 m/s^2 is unthreatened; at 3.5 m/s^2, the bound itself, nothing is hard."""
    got = hard_braking(_road(25.0, {1: (40.0, 25.0, 1.85)}, (2.0, 3.0)), W)
    assert got["unthreatened_decel_mps2"] == pytest.approx(5.0) and got["t_s"] == pytest.approx(2.0)
    assert got["unthreatened_s"] == pytest.approx(1.0) and got["hard_s"] == pytest.approx(1.0)
    got = hard_braking(_road(25.0, {1: (40.0, 25.0, 1.85)}, (2.0, 3.0), decel=3.5), W)
    assert got == {"unthreatened_decel_mps2": None, "t_s": None, "unthreatened_s": 0.0, "hard_s": 0.0}


def test_a_lead_the_floor_needs_more_than_the_comfort_bound_for_is_a_threat_and_so_is_a_short_ttc():
    """20 m behind a lead 10 m/s slower at 25 m/s: TTC 2.0 s (above 1.5) but keeping 0.5 s behind it needs
    brake_need(20, 25, 15, 0.5) = 4.17 m/s^2 > 3.5: threatened.  At 2 m/s, 2 m behind a lead at 0.5 m/s: the
    floor needs only 0.68 m/s^2, but the TTC is 1.33 s < 1.5: threatened too.  The same leads at the ego's
    speed: unthreatened."""
    assert rules.brake_need_mps2(20.0, 25.0, 15.0, 0.5) == pytest.approx(100.0 / (12.5 + np.sqrt(131.25)))
    assert rules.brake_need_mps2(20.0, 25.0, 15.0, 0.5) > 3.5
    assert hard_braking(_road(25.0, {1: (20.0, 15.0, 1.85)}, (2.0, 3.0)), W)["unthreatened_decel_mps2"] is None
    ttc, need = path_threat(_road(25.0, {1: (20.0, 15.0, 1.85)}, (2.0, 3.0)), W)
    assert ttc[0] == pytest.approx(2.0) and need[0] == pytest.approx(rules.brake_need_mps2(20.0, 25.0, 15.0, 0.5))
    assert rules.brake_need_mps2(2.0, 2.0, 0.5, 0.5) < 1.0
    assert hard_braking(_road(2.0, {1: (2.0, 0.5, 1.85)}, (2.0, 3.0)), W)["unthreatened_decel_mps2"] is None
    assert hard_braking(_road(2.0, {1: (2.0, 2.0, 1.85)}, (2.0, 3.0)), W)["unthreatened_decel_mps2"] == 5.0


def test_the_threat_answers_braking_for_one_second_after_it():
    """The lead closes (need 4.17 m/s^2) only while 1.0 <= t < 1.5 s; the braking over 2-3 s is answered up to
    1.45 + 1.0 s, unthreatened from 2.5 s: 0.5 s of it."""
    def gap(t):
        return np.where((t >= 1.0 - 1e-9) & (t < 1.5 - 1e-9), 20.0, 60.0)
    s = _road(25.0, {1: (gap, 25.0, 1.85)}, (2.0, 3.0))
    s["others"][1]["vx"] = np.where((s["t"] >= 1.0 - 1e-9) & (s["t"] < 1.5 - 1e-9), 15.0, 25.0)
    got = hard_braking(s, W)
    assert got["t_s"] == pytest.approx(2.5) and got["unthreatened_s"] == pytest.approx(0.5)
    assert got["hard_s"] == pytest.approx(1.0)


def test_a_car_moving_over_in_front_of_the_ego_is_in_its_path_a_second_before_it_arrives():
    """A car 15 m ahead, 10 m/s slower, in lane 1, moves over at 1.85 m/s from 3.0 s: its body (1.8 m wide)
    reaches into lane 0 (y < 3.7 + 0.9) after 3.51 s, the tick 3.55 s, so it is in the path from 2.55 s (1 s
    before).  The ego's braking over 3.2-4.0 s answers it (the floor needs brake_need(15, 25, 15, 0.5) > 3.5); the same car
    staying in lane 1 is not in the path, and the same braking is unthreatened."""
    def y(t):
        return np.clip(5.55 - 1.85 * (t - 3.0), 1.85, 5.55)
    assert rules.brake_need_mps2(15.0, 25.0, 15.0, 0.5) > 3.5
    ttc, _ = path_threat(_road(25.0, {1: (15.0, 15.0, y)}, (3.2, 4.0)), W)
    t = np.round(np.arange(0.0, 5.0 + 1e-9, 0.05), 10)
    assert np.isinf(ttc[t < 2.525]).all() and np.isfinite(ttc[t > 2.525]).all()
    assert hard_braking(_road(25.0, {1: (15.0, 15.0, y)}, (3.2, 4.0)), W)["unthreatened_decel_mps2"] is None
    assert hard_braking(_road(25.0, {1: (15.0, 15.0, 5.55)}, (3.2, 4.0)), W)["unthreatened_decel_mps2"] == 5.0
