"""LaneChangeWatch, the one rule for E4 / E14 / abort that lc_acc, lc_maneuver and lc_mpc share."""
import pytest

from lc_common.lanechange import LaneChangeWatch

W = 3.7


def run(steps, lanes=2):
    """steps: (left, right, y); the events in order (None filtered out)."""
    w = LaneChangeWatch(W, lanes, tol_m=0.3, abort_depart_m=0.5)
    return [(e.kind, e.side, e.target_lane) for e in (w.update(*s) for s in steps) if e is not None], w


@pytest.mark.parametrize("title, steps, expected", [
    ("left edge from lane 0 starts a change to lane 1",
     [(False, False, 1.85), (True, False, 1.85)], [("start", 1, 1)]),
    ("a held indicator is one edge, not many",
     [(True, False, 1.85)] * 4, [("start", 1, 1)]),
    ("towards a lane that does not exist: ignored, no change",
     [(False, True, 1.85)], [("ignored", -1, -1)]),
    ("the target lane centre within tol ends it (E14)",
     [(True, False, 1.85), (True, False, 4.0), (True, False, 5.4)], [("start", 1, 1), ("end", 1, 1)]),
    ("0.31 m short of the centre is not the end",
     [(True, False, 1.85), (True, False, 5.55 - 0.31)], [("start", 1, 1)]),
    ("back in the original lane after leaving it: abort, in lane 0",
     [(True, False, 1.85), (True, False, 2.6), (False, False, 1.95)], [("start", 1, 1), ("abort", 1, 0)]),
    ("steering back 0.35 m from the furthest point, mid-way: abort",
     [(True, False, 1.85), (True, False, 3.5), (True, False, 3.4), (True, False, 3.15)],
     [("start", 1, 1), ("abort", 1, 0)]),
    ("indicator off before the line (centre 1.84 m out of 1.85): abort",
     [(True, False, 1.85), (True, False, 3.0), (False, False, 3.69)], [("start", 1, 1), ("abort", 1, 0)]),
    ("indicator off past the line: the change goes on to its end",
     [(True, False, 1.85), (False, False, 3.71), (False, False, 5.4)], [("start", 1, 1), ("end", 1, 1)]),
    ("0.25 m back from the furthest point is not yet an abort",
     [(True, False, 1.85), (True, False, 3.5), (True, False, 3.25)], [("start", 1, 1)]),
    ("wobbling within 0.5 m of the origin is not an abort",
     [(True, False, 1.85), (True, False, 2.2), (True, False, 1.9)], [("start", 1, 1)]),
    ("a new edge during a change is ignored (the change is finished first)",
     [(True, False, 1.85), (False, False, 4.0), (True, False, 4.5), (True, False, 5.5)],
     [("start", 1, 1), ("end", 1, 1)]),
    ("right change from lane 1",
     [(False, True, 5.55), (False, True, 1.9)], [("start", -1, 0), ("end", -1, 0)]),
])
def test_watch(title, steps, expected):
    events, _ = run(steps)
    assert events == expected, title


def test_after_the_end_a_new_edge_starts_again():
    events, w = run([(True, False, 1.85), (True, False, 5.55), (False, False, 5.55), (False, True, 5.55)])
    assert events == [("start", 1, 1), ("end", 1, 1), ("start", -1, 0)]
    assert w.active and w.origin_lane == 1


# -- a change without the indicator (issue 31) --------------------------------------------------------------
DT = 0.05


def unsignalled(ys, indicator=lambda k: (False, False), **kw):
    """The watch over a lateral path ``ys`` (one per tick of 0.05 s) with the intent rule of road.yaml's numbers."""
    w = LaneChangeWatch(W, 2, tol_m=0.3, abort_depart_m=0.5, intent_offset_m=0.35, intent_vy_mps=0.3,
                        intent_hold_s=0.1, **kw)
    out = []
    for k, y in enumerate(ys):
        e = w.update(*indicator(k), y, k * DT)
        if e is not None:
            out.append((k, e.kind, e.side, e.signalled))
    return out, w


def test_a_steady_drift_off_the_centre_starts_an_unsignalled_change_after_the_hold():
    # 0.5 m/s to the left from 0.01 m off the centre of lane 0: over 0.35 m at k = 14 (0.36 m); held 0.1 s (two
    # more ticks at 0.5 m/s >= 0.3): the start at k = 16
    ys = [1.86 + 0.5 * DT * k for k in range(40)]
    ev, w = unsignalled(ys)
    assert ev[0] == (16, "start", 1, False) and w.active and not w.signalled
    # the same drift to the right, from lane 1: a change to lane 0
    ev, _ = unsignalled([5.54 - 0.5 * DT * k for k in range(40)])
    assert ev[0] == (16, "start", -1, False)


def test_slow_drifts_and_wander_start_nothing_and_zero_switches_it_off():
    import math
    # lane keeping that wanders 0.3 m (the drift of a driver model: 17 s) never reaches 0.35 m
    wander = [1.85 + 0.3 * math.sin(2 * math.pi * k * DT / 17.0) for k in range(int(120 / DT))]
    assert unsignalled(wander)[0] == []
    # 0.6 m off the centre but drifting at 0.2 m/s (below 0.3): nothing
    slow = [1.85 + 0.2 * DT * k for k in range(60)]
    assert unsignalled(slow)[0] == []
    # the same steady drift as above with intent_offset_m = 0 (the thesis's indicator alone): nothing
    w = LaneChangeWatch(W, 2, intent_offset_m=0.0)
    assert all(w.update(False, False, 1.85 + 0.5 * DT * k, k * DT) is None for k in range(60))
    # without the time (old callers) only the indicator starts one
    w = LaneChangeWatch.of(__import__("lc_common.road", fromlist=["RoadParams"]).RoadParams())
    assert all(w.update(False, False, 1.85 + 0.5 * DT * k) is None for k in range(60))


def test_a_late_indicator_joins_the_change_and_only_steering_back_aborts_an_unsignalled_one():
    ys = [1.85 + 0.5 * DT * k for k in range(40)]
    ev, w = unsignalled(ys, indicator=lambda k: (k >= 25, False))     # the indicator at k = 25, after the start
    assert [e[1] for e in ev] == ["start"] and w.signalled             # no second start: it joined
    # drifting out, then back: no indicator to switch off; the steer-back rule ends it
    out = [1.85 + 0.5 * DT * k for k in range(30)]                     # to 2.575 m (0.725 m out)
    back = [out[-1] - 0.5 * DT * k for k in range(1, 20)]
    ev, w = unsignalled(out + back)
    assert [e[1] for e in ev] == ["start", "abort"] and not w.active
    k_abort = ev[1][0]
    assert out[-1] - (out + back)[k_abort] > 0.3                       # steered back more than abort_back_m


def test_after_an_abort_the_motion_starts_nothing_until_the_ego_is_back_near_a_centre():
    """abort_halfway's pattern: the indicator goes off (abort) while the car still moves out at 0.5 m/s; that
    outward motion is not a new change.  Within 0.35 m of the centre and no longer moving off, the rule is
    armed again."""
    out = [1.86 + 0.5 * DT * k for k in range(20)]                 # to 2.335 m, the indicator on for k < 12
    back = [out[-1] - 0.25 * DT * k for k in range(1, 60)]         # back to 1.6 m
    again = [back[-1] + 0.0, 1.6] + [1.6 - 0.5 * DT * k for k in range(1, 30)]   # then off to the right
    ev, _ = unsignalled(out + back + again, indicator=lambda k: (k < 12, False))
    kinds = [(e[1], e[2], e[3]) for e in ev]
    assert kinds[:2] == [("start", 1, True), ("abort", 1, True)]
    assert kinds[2:] == []                 # lane 0 has no lane to its right: the drift right starts nothing
    out = [5.54 - 0.5 * DT * k for k in range(20)]                 # lane 1, to the right, indicator k < 12
    back = [out[-1] + 0.25 * DT * k for k in range(1, 31)]         # back up to 5.44 m
    again = [back[-1] - 0.5 * DT * k for k in range(1, 41)]        # and off to the right once more
    ev, _ = unsignalled(out + back + again, indicator=lambda k: (False, k < 12))
    kinds = [(e[1], e[2], e[3]) for e in ev]
    assert kinds[0] == ("start", -1, True) and kinds[1] == ("abort", -1, True)
    assert kinds[2:] == [("start", -1, False)]     # back near lane 1's centre, a new drift is a new change
