"""Input synchronisation (lc_common.sync): exact stamps, refusals, and optional inputs that die."""
import pytest

from lc_common.sync import InputSync, StampSync

MS = 1_000_000


def test_a_tick_completes_when_every_key_of_its_stamp_is_in_whatever_the_order():
    s = StampSync(("odom", "objects"))
    assert s.add("objects", 50 * MS, "o1") is None
    assert s.add("odom", 100 * MS, "d2") is None           # the next tick's odom first
    assert s.add("odom", 50 * MS, "d1") == (50 * MS, {"odom": "d1", "objects": "o1"})
    with pytest.raises(ValueError, match="not newer"):
        s.add("objects", 50 * MS, "late")


def test_an_optional_key_that_stops_is_waited_for_once_then_not_until_it_returns():
    s = StampSync(("odom", "mpc"), optional=("mpc",), grace_s=0.3)
    s.add("odom", 50 * MS, "d1")
    assert s.expire(10.0) == []                             # first seen now ...
    assert s.expire(10.29) == []                            # ... not yet given up
    assert s.expire(10.31) == [(50 * MS, {"odom": "d1", "mpc": None})]
    assert s.lost == {"mpc"}
    assert s.add("odom", 100 * MS, "d2") == (100 * MS, {"odom": "d2", "mpc": None})   # no wait now
    s.add("mpc", 150 * MS, "m3")                            # it is back: waited for again
    assert s.lost == set()
    assert s.add("odom", 150 * MS, "d3") == (150 * MS, {"odom": "d3", "mpc": "m3"})
    s.add("odom", 200 * MS, "d4")
    assert s.expire(20.0) == []


def test_a_required_key_is_never_given_up():
    s = StampSync(("odom", "mpc"), optional=("mpc",), grace_s=0.3)
    s.add("mpc", 50 * MS, "m1")
    s.expire(0.0)
    assert s.expire(100.0) == [] and s.lost == set()


def test_input_sync_expires_only_in_exact_mode_with_optional_keys():
    plain = InputSync(("odom", "objects"), "objects", "exact", 0.2)
    plain.add("odom", 50 * MS, "d")
    assert plain.expire(1e9) == []
    opt = InputSync(("objects", "mpc"), "objects", "exact", 0.2, optional=("mpc",), grace_s=0.0)
    opt.add("objects", 50 * MS, "o")
    assert opt.expire(1.0) == [(50 * MS, {"objects": "o", "mpc": None})]


S = 1_000_000_000


@pytest.mark.parametrize("mode", ["exact", "latest"])
def test_one_message_from_the_future_is_refused_and_poisons_nothing(mode):
    """Issue 15: one /vehicle/odom stamped an hour ahead made every real one after it out of order."""
    s = InputSync(("odom", "objects"), "objects", mode, stale_s=0.2, future_s=0.5)
    now = 100 * S
    assert s.add("odom", now + 3600 * S, "forged", now)[:2] == ("refused", "future:odom")
    for k in range(1, 5):       # the real ones go on as if it had never come
        t = now + k * 50 * MS
        assert s.add("odom", t, f"d{k}", t) is None
        res = s.add("objects", t, f"o{k}", t)
        assert res[0] == "step" and res[2]["odom"] == f"d{k}"
    assert s.resets == 0
    assert s.add("odom", now + 400 * MS, "near", now) is None     # within the tolerance: accepted


@pytest.mark.parametrize("mode", ["exact", "latest"])
def test_a_clock_that_jumps_back_starts_the_synchroniser_afresh(mode):
    s = InputSync(("odom", "objects"), "objects", mode, stale_s=0.2, future_s=0.5)
    t = 500 * S
    s.add("odom", t, "d", t)
    assert s.add("objects", t, "o", t)[0] == "step"
    back = 2 * S                 # the vehicle computer restarted: its clock and stamps begin again
    assert s.add("odom", back, "d2", back) is None and s.resets == 1
    assert s.add("objects", back, "o2", back) == ("step", back, {"odom": "d2", "objects": "o2"})
    # without the clock reset every new message was refused as out of order
    t3 = back + 50 * MS
    assert s.add("odom", t3, "d3", t3) is None and s.add("objects", t3, "o3", t3)[0] == "step"


MS = 1_000_000


def _waiting():
    return InputSync(("odom", "objects", "mpc"), "objects", "latest", 0.2, optional=("mpc",), wait_for=("mpc",),
                     wait_s=0.03)


def test_latest_mode_steps_with_the_answer_to_the_same_trigger_whatever_the_order():
    """Issue 17 item 5: lc_acc and lc_mpc step on the same object list; lc_acc forwarded sometimes this tick's MPC
    force, sometimes the previous one (329 of 3,142 ticks repeated a force).  Now it waits for the answer."""
    s = _waiting()
    now = 1000 * MS
    s.add("odom", now - 5 * MS, "o1", now)
    s.add("mpc", now - 50 * MS, "m0", now)
    # objects first, the MPC's answer 10 ms later: the step waits for it
    assert s.add("objects", now, "b1", now) is None
    assert s.add("mpc", now, "m1", now + 10 * MS) == ("step", now, {"odom": "o1", "objects": "b1", "mpc": "m1"})
    # the answer first (lc_mpc was faster than lc_acc's own reader): at once
    t2 = now + 50 * MS
    s.add("mpc", t2, "m2", t2 + 2 * MS)
    assert s.add("objects", t2, "b2", t2 + 3 * MS) == ("step", t2, {"odom": "o1", "objects": "b2", "mpc": "m2"})


def test_an_answer_that_does_not_come_within_the_bound_is_not_replaced_by_the_previous_one():
    s = _waiting()
    now = 1000 * MS
    s.add("odom", now, "o", now)
    s.add("mpc", now - 50 * MS, "m0", now)
    assert s.add("objects", now, "b", now) is None
    assert s.expire_waits(now + 29 * MS) is None
    # 30 ms: the step goes on without it (the fallback law), not with the previous tick's command
    assert s.expire_waits(now + 30 * MS) == ("step", now, {"odom": "o", "objects": "b", "mpc": None})
    assert s.gave_up == 1 and s.expire_waits(now + 40 * MS) is None


def test_a_dead_mpc_is_awaited_three_times_then_not_until_it_answers_again():
    s = _waiting()
    t = 1000 * MS
    for k in range(3):
        assert s.add("objects", t + k * 50 * MS, k, t + k * 50 * MS) is None
        assert s.expire_waits(t + k * 50 * MS + 30 * MS)[0] == "step"
    t3 = t + 150 * MS
    assert s.add("objects", t3, 3, t3) == ("step", t3, {"odom": None, "objects": 3, "mpc": None})
    s.add("mpc", t3, "back", t3 + MS)                     # it answers again: awaited again
    t4 = t3 + 50 * MS
    assert s.add("objects", t4, 4, t4) is None


def test_a_new_trigger_releases_the_pending_step_first():
    s = _waiting()
    t = 1000 * MS
    assert s.add("objects", t, "b1", t) is None
    assert s.add("objects", t + 50 * MS, "b2", t + 50 * MS) == ("step", t, {"odom": None, "objects": "b1",
                                                                            "mpc": None})
    assert s.add("mpc", t + 50 * MS, "m2", t + 55 * MS) == ("step", t + 50 * MS,
                                                             {"odom": None, "objects": "b2", "mpc": "m2"})


def test_exact_mode_ignores_the_wait():
    from lc_common.sync import SyncParams
    s = SyncParams().input_sync_for(("objects", "mpc"), "objects", wait_for=("mpc",), wait_s=0.03)
    assert s.wait_for == () and s.wait_ns == 0
