"""The ACC state machine (Table 2.3, Fig. 2.6) over every state x event, and the
event thresholds on hand-built measurements."""
import pytest

from lc_acc.fsm import AccFsm, AccState, Events, events

C, A, F, L = AccState.CRUISE, AccState.APPROACH, AccState.FOLLOW, AccState.LANE_CHANGE
NONE = Events()

# (state, event set) -> (next state, event name reported)
TABLE = [
    (C, Events(e1=True), A, "E1"), (C, Events(e2=True), C, None), (C, Events(e3=True), C, None),
    (C, Events(e4=True), L, "E4"), (C, Events(e14=True), C, None), (C, NONE, C, None),
    (A, Events(e1=True), A, None), (A, Events(e2=True), C, "E2"), (A, Events(e3=True), F, "E3"),
    (A, Events(e4=True), L, "E4"), (A, Events(e14=True), A, None), (A, NONE, A, None),
    (F, Events(e1=True), F, None), (F, Events(e2=True), C, "E2"), (F, Events(e3=True), F, None),
    (F, Events(e4=True), L, "E4"), (F, Events(e14=True), F, None), (F, NONE, F, None),
    (L, Events(e1=True), L, None), (L, Events(e2=True), L, None), (L, Events(e3=True), L, None),
    (L, Events(e4=True), L, None), (L, Events(e14=True), C, "E14"), (L, NONE, L, None),
    # priorities: the global exits win
    (C, Events(e1=True, e4=True), L, "E4"), (F, Events(e2=True, e4=True), L, "E4"),
    (L, Events(e2=True, e14=True), C, "E14"), (A, Events(e2=True, e3=True), C, "E2"),
    # D36: E14 hands over to the state the new lane's events call for
    (L, Events(e14=True, e3=True), F, "E14"), (L, Events(e14=True, e1=True), A, "E14"),
    (L, Events(e14=True, e1=True, e3=True), F, "E14"), (L, Events(e4=True, e14=True, e3=True), F, "E14"),
    (L, Events(e14=True, near=True), A, "E14"),          # too close to cruise, though not faster
    # near alone moves nothing outside a hand-over (Fig. 2.6's edges)
    (C, Events(near=True), C, None), (A, Events(near=True), A, None), (F, Events(near=True), F, None),
    (L, Events(near=True), L, None),
]


@pytest.mark.parametrize("state, ev, nxt, name", TABLE, ids=[f"{s.value}-{e}" for s, e, _, _ in TABLE])
def test_state_by_event(state, ev, nxt, name):
    fsm = AccFsm()
    fsm.state = state
    assert fsm.update(ev) == name
    assert fsm.state is nxt


def test_table_covers_every_state_and_event():
    for s in AccState:
        for field in ("e1", "e2", "e3", "e4", "e14", "near"):
            assert any(st is s and getattr(ev, field) and sum(vars(ev).values()) == 1 for st, ev, _, _ in TABLE)


H, T_DMAX, DTOL, VTOL = 1.5, 3.0, 10.0, 0.4


def ev(gap, v, vl, lc=False, done=False):
    return events(gap, v, vl, H, T_DMAX, DTOL, VTOL, lc, done)


def test_e1_needs_the_gap_inside_d_max_and_a_slower_lead():
    assert ev(74.9, 25.0, 20.0).e1          # d_max = 75 m
    assert not ev(75.1, 25.0, 20.0).e1
    assert not ev(50.0, 25.0, 25.0).e1      # not slower


def test_e2_far_and_not_slower_or_no_lead():
    assert ev(80.0, 25.0, 25.0).e2 and ev(None, 25.0, None).e2
    assert not ev(80.0, 25.0, 24.0).e2      # far but slower: stay
    assert not ev(70.0, 25.0, 26.0).e2      # faster but inside d_max


def test_e3_needs_gap_and_speed_both():
    """D5: Table 2.3 says OR, the text and section 2.4 say AND; AND is what the design needs."""
    d_set_plus = H * 20.0 + DTOL            # 40 m
    assert ev(d_set_plus - 0.1, 20.0, 19.8).e3
    assert not ev(d_set_plus - 0.1, 20.0, 15.0).e3   # close but still closing fast
    assert not ev(d_set_plus + 20.0, 20.0, 19.9).e3  # matched speed but far
    assert ev(d_set_plus - 10.0, 19.8, 20.0).e3      # |V_x - V_p| < V_tol either sign


def test_e3_needs_the_gap_inside_area_c_not_below_it():
    """D37: area C is the band d_set- .. d_set+ (Table 2.2); closer (a cut-in, a short
    hand-back) the transitional controller brings the ego back to the desired gap."""
    d_set = H * 20.0                                  # 30 m at 20 m/s
    assert ev(d_set - DTOL + 0.1, 20.0, 20.0).e3 and ev(d_set + DTOL - 0.1, 20.0, 20.0).e3
    assert not ev(d_set - DTOL - 0.1, 20.0, 20.0).e3  # 19.9 m: too close for area C
    assert ev(d_set - DTOL - 0.1, 20.0, 20.0).near and not ev(d_set + DTOL + 0.1, 20.0, 20.0).near
    assert ev(2.0, 3.0, 3.0).e3                       # at low speed d_set- < 0: no lower bound
