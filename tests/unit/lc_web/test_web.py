"""The driver's page without a browser: the person's controls (lc_web.controls), lc_sim's person driver
(lc_sim.person), the frames the page shows (lc_web.scene) and the frames of a bag (lc_web.view)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lc_common import contract as c
from lc_common.vehicle import VehicleParams
from lc_sim.driver import MAX_FRONT_WHEEL_RAD
from lc_sim.person import PersonDriver
from lc_web.controls import BadPage, Controls, PageState, WebParams, parse_page
from lc_web.scene import STATE_WORDS, Frames, arrows
from lc_web.view import frames_of

DT = 0.05
W = 3.7


def controls(**kw) -> Controls:
    return Controls(WebParams(**kw), W, 2, 25.0)


# -- page messages ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, reason", [
    ("{", "not JSON"),
    ("[1, 2]", "not a JSON object"),
    ('{"type": "steer"}', "type 'steer'"),
    ('{"type": "state", "steer": 2}', "steer 2"),
    ('{"type": "state", "steer": true}', "steer True"),
    ('{"type": "state", "steer": 0, "axis": NaN}', "axis nan"),
    ('{"type": "state", "steer": 0, "axis": 1.5}', "axis 1.5"),
    ('{"type": "state", "steer": 0, "axis": "left"}', "axis 'left'"),
    ('{"type": "press", "what": "fly"}', "press 'fly'"),
    ('{"type": "press", "what": "' + "x" * 5000 + '"}', "at most 4096"),
])
def test_a_bad_page_message_is_refused_with_its_reason(text, reason):
    with pytest.raises(BadPage, match=reason.replace("(", r"\(")):
        parse_page(text)


def test_page_messages_parse_to_held_state_or_a_press():
    assert parse_page('{"type": "state", "steer": -1, "axis": null}') == PageState(-1, None)
    assert parse_page('{"type": "state", "steer": 0, "axis": -0.5}') == PageState(0, -0.5)
    assert parse_page('{"type": "press", "what": "ind_left"}') == "ind_left"


# -- steering --------------------------------------------------------------------------------------------
def test_a_held_key_turns_the_wheel_at_its_rate_up_to_the_limit_and_back_to_the_centre_on_release():
    k = controls(steer_rate_radps=0.3, steer_max_rad=0.5)
    k.page(PageState(1, None), 0.0)
    wheel = []
    for i in range(50):
        k.page(PageState(1, None), i * DT)           # the heartbeat
        k.step(DT, i * DT, 1.85)
        wheel.append(k.wheel)
    # 0.3 rad/s for n ticks of 50 ms, held at 0.5 rad
    assert wheel[:5] == pytest.approx([0.015 * (n + 1) for n in range(5)])
    assert max(wheel) == pytest.approx(0.5) and wheel[-1] == pytest.approx(0.5)
    back = []
    for i in range(50, 100):
        k.page(PageState(0, None), i * DT)
        k.step(DT, i * DT, 1.85)
        back.append(k.wheel)
    assert back[0] == pytest.approx(0.5 - 0.015)
    assert back[-1] == 0.0 and min(back) == 0.0       # back to the centre, never past it
    assert sum(1 for b in back if b > 0) == math.ceil(0.5 / 0.015) - 1


def test_right_is_negative_and_an_axis_sets_the_wheel_at_once_with_a_deadzone():
    k = controls(steer_max_rad=0.5, axis_deadzone=0.05)
    k.page(PageState(-1, None), 0.0)
    k.step(DT, 0.0, 1.85)
    assert k.wheel == pytest.approx(-0.3 * DT)
    k.page(PageState(0, -0.4), 0.01)                 # the Gamepad API's left is negative: wheel left positive
    assert k.wheel == pytest.approx(0.2)
    k.step(DT, 0.02, 1.85)
    assert k.wheel == pytest.approx(0.2)
    k.page(PageState(0, 0.04), 0.03)
    assert k.wheel == 0.0


def test_a_silent_page_gives_neutral_input_within_the_stall_time_and_says_so():
    k = controls(stall_s=0.2)
    k.page("ind_left", 0.0)
    k.page(PageState(1, None), 0.0)
    for i in range(4):                               # 0.15 s: still the person's
        assert k.step(DT, i * DT, 1.85) == []
    assert k.wheel > 0 and k.indicator == 1
    d = k.step(DT, 0.2001, 1.85)
    assert k.wheel == 0.0 and k.indicator == 0 and k.held == PageState(0, None)
    assert [x.key for x in d] == ["page:stalled"]
    inp = k.driver_input(123)
    assert (inp.steer_wheel_rad, inp.left, inp.right, inp.set_speed_mps) == (0.0, False, False, 25.0)
    k.step(DT, 0.25, 1.85)                           # it stays neutral: the held key is forgotten
    k.page(PageState(0, None), 0.3)
    k.step(DT, 0.3, 1.85)
    assert k.wheel == 0.0


def test_the_page_is_live_once_its_heartbeat_runs_and_not_once_it_goes_quiet():
    """lc_web reports ready (lc_sim starts t = 0) only on a live page: the message of the socket's opening alone
    is not one (a slow page then left the bridge 0.35 s without a heartbeat and the run began neutral)."""
    k = controls(stall_s=0.2)
    assert not k.live(0.0)
    k.page(PageState(0, None), 0.0)                  # the socket opened
    assert not k.live(0.01)
    k.page(PageState(0, None), 0.05)
    assert not k.live(0.06)
    k.page(PageState(0, None), 0.10)                 # the third: the heartbeat runs
    assert k.live(0.11) and k.live(0.30)
    assert not k.live(0.3001)                        # quiet for more than stall_s: no longer live
    k.page("speed_up", 0.4)                          # a press counts as a message
    assert k.live(0.41)


def test_no_page_yet_is_neutral_without_a_report():
    k = controls()
    assert k.step(DT, 10.0, 1.85) == [] and k.wheel == 0.0


# -- presses ---------------------------------------------------------------------------------------------
def test_indicators_toggle_like_a_latched_stalk_and_cancel_in_the_new_lane_once_the_wheel_is_back():
    k = controls(cancel_wheel_rad=0.05)
    k.step(DT, 0.0, 1.85)
    k.page("ind_left", 0.0)
    assert (k.driver_input(0).left, k.driver_input(0).right) == (True, False)
    k.page("ind_left", 0.01)
    assert k.indicator == 0
    k.page("ind_right", 0.02)
    k.page("ind_left", 0.03)                         # the other side takes over
    assert k.indicator == 1
    k.wheel = 0.2
    k.page(PageState(1, None), 0.04)
    k.step(DT, 0.05, 4.0)                            # in lane 1, the wheel still turned: stays on
    assert k.indicator == 1
    k.page(PageState(0, None), 0.06)
    for i in range(20):
        k.page(PageState(0, None), 0.06 + i * DT)
        k.step(DT, 0.06 + i * DT, 5.0)
    assert k.wheel <= 0.05 and k.indicator == 0


def test_set_speed_steps_and_stays_within_its_range():
    k = controls(set_speed_step_mps=1.0, set_speed_max_mps=27.0)
    for _ in range(5):
        k.page("speed_up", 0.0)
    assert k.set_speed == 27.0
    for _ in range(40):
        k.page("speed_down", 0.0)
    assert k.set_speed == 0.0


def test_a_time_gap_press_is_one_tick_of_the_button_with_a_tick_off_between_presses():
    k = controls()
    k.page("gap", 0.0)
    k.page("gap", 0.0)
    seen = []
    for i in range(6):
        k.page(PageState(0, None), i * DT)
        k.step(DT, i * DT, 1.85)
        seen.append(k.driver_input(0).gap_button)
    assert seen == [True, False, True, False, False, False]


def test_quit_is_a_press():
    k = controls()
    k.page("quit", 0.0)
    assert k.quit


# -- lc_sim's person driver ------------------------------------------------------------------------------
def test_the_person_steers_the_plant_through_the_steering_ratio_and_goes_neutral_when_stale():
    v = VehicleParams()
    p = PersonDriver(v, 25.0, stale_s=0.2)
    out = p.update(0.0, 1.85, 0.0, 25.0, 0.0)
    assert (out.front_wheel_rad, out.left, out.set_speed_mps) == (0.0, False, 25.0)      # nothing yet
    p.hands(1.0, c.DriverInput(1, 0.32, 27.0, True, False, True))
    out = p.update(1.2, 1.85, 0.0, 25.0, 0.0)
    assert out.front_wheel_rad == pytest.approx(0.32 / v.steering_ratio)
    assert (out.steer_wheel_rad, out.set_speed_mps, out.left, out.right, out.gap_button) == \
        (pytest.approx(0.32), 27.0, True, False, True)
    out = p.update(1.21, 1.85, 0.0, 25.0, 0.0)        # 0.21 s after the input: neutral, the last set speed
    assert (out.front_wheel_rad, out.steer_wheel_rad, out.left, out.set_speed_mps) == (0.0, 0.0, False, 27.0)
    p.hands(2.0, c.DriverInput(2, 19.0, 20.0, False, True))
    out = p.update(2.0, 1.85, 0.0, 25.0, 0.0)
    assert out.front_wheel_rad == MAX_FRONT_WHEEL_RAD and out.right      # 19/16 rad: held to a driver's reach


# -- what the page shows ---------------------------------------------------------------------------------
def advice(level, side, event="", **kw):
    return c.Advice(5, level, c.ManeuverState.S3_ACCEL_LEAD_B, event, side, **kw)


@pytest.mark.parametrize("adv, lane, left, right", [
    (advice(c.AdviceLevel.OK, 1, T=4.2), 0, "green", "off"),
    (advice(c.AdviceLevel.WARN, 1, wait_s=3.0), 0, "amber", "off"),
    (advice(c.AdviceLevel.ERROR, 1), 0, "red", "off"),
    (advice(c.AdviceLevel.ERROR, 1, c.ABORT_EVENT), 0, "red", "off"),
    (advice(c.AdviceLevel.OK, -1), 1, "off", "green"),
    (advice(c.AdviceLevel.OK, 1), 1, "off", "off"),      # no lane to the left of the left lane
    (advice(c.AdviceLevel.WARN, 0), 0, "off", "off"),    # no side: nothing advised
    (None, 0, "off", "off"),
])
def test_the_advice_arrows(adv, lane, left, right):
    a = arrows(adv, lane, 2)
    assert (a["left"]["colour"], a["right"]["colour"]) == (left, right)


def test_the_arrow_texts_carry_the_wait_the_duration_and_ttc_tiv():
    a = arrows(advice(c.AdviceLevel.WARN, 1, wait_s=3.2, ttc_rear=4.5, tiv_rear=0.8), 0, 2)["left"]
    assert a["text"] == "wait about 3 s" and "rear 4.5 s" in a["detail"] and "TIV front - rear 0.8 s" in a["detail"]
    assert arrows(advice(c.AdviceLevel.OK, 1, T=4.25), 0, 2)["left"]["text"] == "change lanes over 4.2 s"
    assert arrows(advice(c.AdviceLevel.ERROR, 1, c.ABORT_EVENT), 0, 2)["left"]["text"] == "steer back"


def test_every_maneuver_state_has_words_and_an_error_says_so_whatever_the_state():
    from lc_web.scene import ABORT_WORDS, UNSAFE_WORDS, words_of
    assert set(STATE_WORDS) == set(c.ManeuverState)
    for st in c.ManeuverState:
        assert words_of(c.Advice(0, c.AdviceLevel.OK, st, side=1)) == STATE_WORDS[st]
        assert words_of(c.Advice(0, c.AdviceLevel.ERROR, st, side=1)) == UNSAFE_WORDS
        assert words_of(c.Advice(0, c.AdviceLevel.ERROR, st, c.ABORT_EVENT, 1)) == ABORT_WORDS


def truth(t_ns, ego_y=1.85, v=25.0):
    rows = np.zeros(2, dtype=c.TRUTH_DTYPE)
    rows[0] = (0, 10.0, ego_y, v, 0.0, 0.0, 4.8, 1.8, 0)
    rows[1] = (1, 50.0, 1.85, 20.0, 0.0, 0.0, 4.5, 1.8, 0)
    return c.ObjectList(t_ns, rows)


def test_a_frame_is_json_with_the_stamps_of_what_it_shows_and_no_stale_plan():
    f = Frames(2, W, DT)
    f.add(c.TRUTH, truth(100_000_000))
    f.add(c.ACC_STATUS, c.AccStatus(100_000_000, c.AccState.FOLLOW, "follow", 0.0, 1.5, 1, 37.5, 25.0))
    f.add(c.ADVICE, advice(c.AdviceLevel.OK, 1, T=4.0))
    plan = c.Trajectory(0, *(np.linspace(0, 1, 5) for _ in range(7)))
    f.add(c.TRAJECTORY, plan)                        # 100 ms old: two ticks, not shown
    fr = f.frame()
    json.dumps(fr, allow_nan=False)
    assert fr["t_ns"] == 100_000_000 and fr["advice"]["t_ns"] == 5 and fr["advice"]["level"] == "OK"
    assert fr["cluster"]["lead_time_gap_s"] == 1.5 and fr["cluster"]["v_kmh"] == 90.0
    assert fr["plan"] == [] and fr["vehicles"][0]["id"] == 1 and fr["ego"]["lane"] == 0
    f.add(c.TRAJECTORY, plan.restamped(100_000_000))
    assert len(f.frame()["plan"]) == 5


def test_the_frames_of_a_recording_are_one_per_tick_with_that_ticks_advice():
    from diagnostic_msgs.msg import DiagnosticStatus
    msgs = []
    for k in range(3):
        t = k * 50_000_000
        tick = [(c.TRUTH.name, t, c.encode_objects(t, truth(t).objects)),
                (c.ADVICE.name, t, c.encode_advice(c.Advice(t, c.AdviceLevel(k % 2), c.ManeuverState.S2_WAIT,
                                                            side=1)))]
        msgs += tick if k != 1 else tick[::-1]          # a tick's messages share a log time, in any order
    msgs.append((c.ADVICE.name, 100_000_000, DiagnosticStatus(name=c.ADVICE_NAME)))   # refused: left out
    fr = frames_of(msgs, lanes=2)
    assert [x["t_ns"] for x in fr] == [0, 50_000_000, 100_000_000]
    assert [x["advice"]["t_ns"] for x in fr] == [0, 50_000_000, 100_000_000]
    assert [x["arrows"]["left"]["colour"] for x in fr] == ["green", "amber", "green"]


# -- parameters and refusals before anything starts --------------------------------------------------------
def test_the_shipped_lc_web_params_validate_and_declare_only_known_keys():
    from dataclasses import fields

    from harness import REPO
    from lc_common.params import build, load_yaml
    doc = load_yaml(str(REPO / "bringup/params/lc_web.yaml"), "lc_web")
    assert set(doc) <= {f.name for f in fields(WebParams)}
    p = build(WebParams, doc, owner="lc_web")
    assert p.stall_s == c.PERSON_STALE_S and p.wait_for_page


def _cli(script, *args, timeout=60):
    import subprocess
    import sys

    from harness import REPO
    return subprocess.run([sys.executable, str(REPO / "bringup" / script), *args], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)
