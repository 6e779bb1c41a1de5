"""lc_sim.lockstep.AnswerBook: when a tick counts as answered, which force is held, what
counts as late, and the sensor-to-command latency - without ROS."""
import math

from lc_sim.lockstep import AnswerBook

ADVICE = "/maneuver/advice"


def test_a_tick_is_answered_when_every_topic_carries_its_stamp():
    book = AnswerBook(["/control/cmd", ADVICE], ADVICE)
    t = 50_000_000
    assert book.pending(t) == ["/control/cmd", ADVICE]
    assert book.on_force("/control/cmd", t, 1200.0, 0.0)
    assert book.pending(t) == [ADVICE]
    assert book.on_advice(str(t))
    assert book.pending(t) == []
    assert book.close([]) == 1200.0 and book.late == {"/control/cmd": 0, ADVICE: 0}
    # an answer to an earlier tick does not answer this one
    assert book.pending(t + 50_000_000) == ["/control/cmd", ADVICE]


def test_late_topics_are_counted_and_their_last_force_held():
    book = AnswerBook(["/control/cmd", "/extra/cmd"], ADVICE)
    book.on_force("/control/cmd", 0, 500.0, 0.0)
    book.on_force("/extra/cmd", 0, -100.0, 0.0)
    t1 = 50_000_000
    book.on_force("/control/cmd", t1, 800.0, 0.0)
    pending = book.pending(t1)
    assert pending == ["/extra/cmd"]
    assert book.close(pending) == 800.0 - 100.0          # the late topic's last force, held
    assert book.late == {"/control/cmd": 0, "/extra/cmd": 1}


def test_bad_answers_are_refused_and_change_nothing():
    book = AnswerBook(["/control/cmd", ADVICE], ADVICE)
    book.on_force("/control/cmd", 0, 300.0, 0.0)
    assert not book.on_force("/control/cmd", 50_000_000, math.nan, 0.0)
    assert not book.on_force("/control/cmd", 50_000_000, math.inf, 0.0)
    assert book.stamp["/control/cmd"] == 0 and book.close([]) == 300.0
    assert not book.on_advice("soon")
    assert book.stamp[ADVICE] == -1


def test_latency_is_measured_for_control_cmd_only_and_memory_is_bounded():
    book = AnswerBook(["/control/cmd", "/other/cmd"], ADVICE, keep_sent=3)
    for k in range(5):
        book.sent(k, 10.0 + k)
    assert sorted(book.sent_wall) == [2, 3, 4]           # the oldest dropped
    book.on_force("/other/cmd", 3, 0.0, 13.5)            # not the latency topic
    book.on_force("/control/cmd", 3, 0.0, 13.004)
    book.on_force("/control/cmd", 0, 0.0, 99.0)          # its send time was dropped: no sample
    assert len(book.latency_s) == 1 and abs(book.latency_s[0] - 0.004) < 1e-9
    assert book.latency_ms()["n"] == 1
