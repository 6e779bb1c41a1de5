"""A person drives in the browser (bringup/drive.py) and a recording is looked at (bringup/view.py): headless
Chromium (the OS's, through Selenium) on the real page, the real bridge and the real graph.  Never skipped: a
machine without chromium and chromium-driver fails here with the install command."""
from __future__ import annotations

import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from browser import ARTIFACTS, LEFT, Person, end_drive, missing, page, wait_for
from harness import REPO, summary_of
from lc_record.bag import read_bag
from lc_common import contract as c

pytestmark = pytest.mark.graph
LANE_W = 3.7


@pytest.fixture(scope="module")
def browser_here():
    why = missing()
    if why:
        pytest.fail(why)


def messages(bag, *topics):
    out = {t.name: [] for t in topics}
    for topic, _t, msg in read_bag(str(bag), set(out)):
        out[topic].append(msg)
    return out


@pytest.fixture(scope="module")
def driven(browser_here, tmp_path_factory):
    """thesis_event3 driven by a "person" at the page: wait for the green arrow, indicator on, steer over, quit.
    20 s instead of the scenario's 10: the person quits, not the scenario's end, even when the machine is busy
    (seen with two test workers: the page's pace fell to 0.9x real time and the 10 s ran out first).  The thesis
    profile: drive's default (regulation) advises no change in thesis_event3 (R79: test_profiles)."""
    out = tmp_path_factory.mktemp("drive") / "run"
    with page("drive.py", "--scenario", "thesis_event3", "--profile", "thesis", "--duration", "20", "--port", "0",
              "--out", str(out)) as (p, d):
        wait_for(d, "window.lc.frame")
        shown = wait_for(d, "document.getElementById('arrow-left').dataset.colour === 'green' && "
                            "[document.getElementById('arrow-left').dataset.tNs, "
                            "document.getElementById('words').dataset.state, "
                            "document.getElementById('words').dataset.level]", 20)
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        d.save_screenshot(str(ARTIFACTS / "drive_advice_green.png"))
        person = Person(d)
        person.press("q")
        wait_for(d, "window.lc.frame.driver && window.lc.frame.driver.left", 5)
        seen = person.steer_to(1.5 * LANE_W)
        d.save_screenshot(str(ARTIFACTS / "drive_changed_lane.png"))
        beat = d.execute_script("return [window.lc.beatGapMs, window.lc.fps]")
        text = end_drive(p, d)
    return {"out": out, "code": p.returncode, "text": text, "shown": shown, "seen": seen, "beat": beat}


def test_the_person_changes_lane_on_the_advice_and_the_bag_has_what_they_did(driven):
    out = driven["out"]
    assert driven["code"] == 0, driven["text"][-3000:]
    assert "lc_web ended the run" in driven["text"]
    m = messages(out / "bag", c.DRIVER, c.PERSON, c.TRUTH, c.ADVICE, c.DIAGNOSTICS)
    drv = [c.decode_driver(x) for x in m[c.DRIVER.name]]
    person = [c.decode_driver(x) for x in m[c.PERSON.name]]
    assert len(drv) > 40 and len(person) > 40
    # /driver/input carried the indicator and the steering the keys asked for ...
    assert any(x.left for x in drv) and not any(x.right for x in drv)
    assert max(x.steer_wheel_rad for x in drv if x.left) > 0.05
    assert min(x.steer_wheel_rad for x in drv) < -0.02            # and the counter-steer
    # ... and nothing else: every input lc_sim drove with is one the person sent
    sent = {(x.steer_wheel_rad, x.left, x.right, x.set_speed_mps) for x in person}
    for x in drv:
        if x.steer_wheel_rad or x.left or x.right:
            assert (x.steer_wheel_rad, x.left, x.right, x.set_speed_mps) in sent, x
    # the ego changed lane: lane 0 at the start, lane 1 at the end, settled near its centre
    egos = [c.decode_truth(x).objects[0] for x in m[c.TRUTH.name]]
    assert egos[0]["lane"] == 0 and egos[-1]["lane"] == 1
    assert abs(egos[-1]["y"] - 1.5 * LANE_W) < 0.4
    # what the advice element showed is what /maneuver/advice said at that stamp
    t_ns, state, level = int(driven["shown"][0]), driven["shown"][1], driven["shown"][2]
    adv = {a.t_ns: a for a in (c.decode_advice(x) for x in m[c.ADVICE.name])}
    assert adv[t_ns].level == c.AdviceLevel.OK and adv[t_ns].side == 1
    assert (adv[t_ns].state.value, adv[t_ns].level.name) == (state, level)
    # the change the person steered is the one advised: lc_maneuver never said it was unsafe
    assert not any(a.level == c.AdviceLevel.ERROR for a in adv.values())
    keys = {s.name for x in m[c.DIAGNOSTICS.name] for s in x.status}
    assert not any("bad_page" in k for k in keys), keys
    # the bridge went neutral only on a page that was silent: its heartbeat (every 50 ms) late by most of the
    # 0.2 s (the page's own measure; headless Chromium at a third of this machine's speed, seen in a fresh clone)
    beat_gap_ms, fps = driven["beat"]
    if any("page:stalled" in k for k in keys):
        assert beat_gap_ms > 150.0, f"lc_web went neutral, yet the page's heartbeat was never over {beat_gap_ms} ms"
    assert fps > 0 and beat_gap_ms >= 40.0, (beat_gap_ms, fps)      # the page drew frames and kept its beat
    s = summary_of(out)
    assert s["exit_code"] == 0 and s["collision"] is None, s["headline"]
    assert (out / "report.png").is_file() and (out / "scenario.yaml").is_file()


def test_the_driven_bag_replays_through_the_real_nodes_to_the_same_outputs(driven):
    proc = subprocess.run([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(driven["out"] / "bag"),
                           "--through", "lc_perception,lc_maneuver,lc_planner,lc_mpc,lc_acc"],
                          capture_output=True, text=True, timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "outputs equal" in proc.stdout


def test_the_viewer_shows_the_recording_tick_by_tick(driven):
    bag = driven["out"] / "bag"
    m = messages(bag, c.TRUTH, c.ADVICE)
    adv = {a.t_ns: a for a in (c.decode_advice(x) for x in m[c.ADVICE.name])}
    ticks = [c.decode_truth(x).t_ns for x in m[c.TRUTH.name]]
    with page("view.py", str(bag), "--port", "0") as (p, d):
        n = wait_for(d, "window.lc.mode === 'view' && window.lc.frame && document.getElementById('slider').max")
        assert int(n) + 1 == len(ticks)
        for k in (5, len(ticks) // 3, len(ticks) // 2, len(ticks) - 1):
            d.execute_script(f"const s = document.getElementById('slider'); s.value = {k}; "
                             "s.dispatchEvent(new Event('input'))")
            f = wait_for(d, f"window.lc.frame && window.lc.frame.t_ns === {ticks[k]} && window.lc.frame")
            words = d.execute_script("const w = document.getElementById('words'); "
                                     "return [w.dataset.tNs, w.dataset.state, w.dataset.level]")
            a = adv[int(words[0])]
            assert int(words[0]) == ticks[k] == f["advice"]["t_ns"]     # the advice of that very tick
            assert (a.state.value, a.level.name) == (words[1], words[2])
        d.find_element("id", "play").click()
        time.sleep(1.0)                                     # playing from the end starts over at 0
        t_play = d.execute_script("return window.lc.frame.t")
        assert 0.3 < t_play < 2.0
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        d.save_screenshot(str(ARTIFACTS / "view.png"))


def test_a_page_that_goes_away_leaves_the_wheel_neutral_within_0_2_s_and_ctrl_c_ends_the_run(browser_here, tmp_path,
                                                                                           scenario_file):
    """thesis_event3's road and traffic without its expectations: the key is held for as long as the browser
    takes to show the wheel turned, and on a slow machine (this one, when its speed halves) that is long enough
    for the lateral motion to count as an unsignalled change (D47), which thesis_event3's expected ACC states do
    not list.  Asserted here is what the page's going away and Ctrl-C do; exit 0 still says no collision."""
    import yaml
    from lc_sim import scenario as scn
    doc = yaml.safe_load(scn.resolve("thesis_event3").read_text())
    doc.pop("expect"), doc.pop("expect_under")
    path = scenario_file(doc, "thesis_event3_unjudged.yaml")
    out = tmp_path / "run"
    with page("drive.py", "--scenario", str(path), "--duration", "8", "--port", "0", "--out", str(out)) \
            as (p, d):
        wait_for(d, "window.lc.frame && window.lc.frame.t > 0.5")
        Person(d).hold(LEFT)
        wait_for(d, "window.lc.frame.driver.steer_rad > 0.05", 5)
        t_seen = d.execute_script("return window.lc.frame.t")
        t0 = time.monotonic()
        d.quit()                                            # the page is gone with the key held
        quit_s = time.monotonic() - t0
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)                        # Ctrl-C: the end of the run, with its directory
        text = p.communicate(timeout=120)[0]
    assert p.returncode == 0, text[-3000:]
    assert "Ctrl-C: the end of the run" in text
    s = summary_of(out)
    assert s["exit_code"] == 0 and not s["interrupted"] and (out / "report.png").is_file()
    m = messages(out / "bag", c.DRIVER, c.DIAGNOSTICS)
    drv = [c.decode_driver(x) for x in m[c.DRIVER.name]]
    turned = [x.t_ns * 1e-9 for x in drv if x.steer_wheel_rad > 0]
    # the bridge looks every tick (50 ms), lc_sim takes it at its next tick (50 ms); sim time runs <= wall time
    assert turned and max(turned) <= t_seen + quit_s + c.PERSON_STALE_S + 0.1, (max(turned), t_seen, quit_s)
    after = [x for x in drv if x.t_ns * 1e-9 > max(turned)]
    assert after and all(x.steer_wheel_rad == 0 and not x.left and not x.right for x in after)
    keys = {s.name for x in m[c.DIAGNOSTICS.name] for s in x.status}
    assert "lc_web: page:stalled" in keys


PAD = """window.__pad = {index: 0, axes: [%s], buttons: Array.from({length: 16}, (_, i) => ({pressed: %s.includes(i)}))};
navigator.getGamepads = () => [window.__pad];"""


def test_signalling_into_an_unsafe_gap_turns_the_arrow_red_and_a_gamepad_steers(browser_here, tmp_path):
    """unsafe_signal: b just ahead in the left lane, no slower car ahead (nothing to advise: the arrows are off);
    the left indicator makes the left arrow red (lc_maneuver's ERROR for the signalled side); a gamepad's axis sets the wheel (axis x steer_max_rad, left negative) and its RB
    button is the right indicator."""
    out = tmp_path / "run"
    with page("drive.py", "--scenario", "unsafe_signal", "--duration", "5", "--port", "0", "--out", str(out)) \
            as (p, d):
        wait_for(d, "window.lc.frame && window.lc.frame.t > 0.5 && "
                    "document.getElementById('arrow-left').dataset.colour === 'off'", 30)
        person = Person(d)
        person.press("q")
        red = wait_for(d, "document.getElementById('arrow-left').dataset.colour === 'red' && "
                          "document.getElementById('arrow-left').dataset.tNs", 5)
        d.save_screenshot(str(ARTIFACTS / "drive_advice_red.png"))
        person.press("q")
        wait_for(d, "document.getElementById('arrow-left').dataset.colour !== 'red'", 5)
        d.execute_script(PAD % ("-0.1", "[]"))
        wait_for(d, "window.lc.frame.driver.steer_rad === 0.05", 5)
        d.execute_script(PAD % ("0.1", "[5]"))                          # counter-steer, RB: right indicator
        wait_for(d, "window.lc.frame.driver.steer_rad === -0.05 && window.lc.frame.driver.right", 5)
        d.execute_script(PAD % ("0", "[]"))
        wait_for(d, "window.lc.frame.driver.steer_rad === 0", 5)
        text = end_drive(p, d)
    assert p.returncode == 0, text[-3000:]
    m = messages(out / "bag", c.DRIVER, c.ADVICE)
    adv = {a.t_ns: a for a in (c.decode_advice(x) for x in m[c.ADVICE.name])}
    assert adv[int(red)].level == c.AdviceLevel.ERROR and adv[int(red)].side == 1
    drv = [c.decode_driver(x) for x in m[c.DRIVER.name]]
    w = float(np.float32(0.05))                                        # Joy's axes are float32
    assert any(x.steer_wheel_rad == w for x in drv) and any(x.steer_wheel_rad == -w and x.right for x in drv)
