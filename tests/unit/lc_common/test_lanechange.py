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
