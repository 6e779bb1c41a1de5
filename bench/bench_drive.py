"""bench_drive: how fast the page answers a person (bringup/drive.py in headless Chromium).

* key press -> /driver/input latency: the left-indicator key pressed through Selenium, timed from the page's
  keydown handler (its wall clock, performance.timeOrigin + now) until /driver/input (lc_sim's tick that
  carries it) shows the new state (the system clock on both sides); p50 / p99 over
  ``--presses`` presses at random phases of the 50 ms tick (goal: p99 <= 50 ms).  The same for /driver/person (the
  bridge's message, sent at once on a press): the baseline of the same run, so the tick's share is seen.
* the page's frame rate (requestAnimationFrame draws) and the frames it receives per second, with 30 vehicles.

Needs the OS's chromium and chromium-driver (as the tests).  The last line is one JSON object.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))


def scenario_30(path: Path, duration_s: float) -> None:
    """Three lanes, 30 vehicles at constant speed (one speed per lane: nobody runs into anybody)."""
    vehicles = [{"lane": 1, "x_m": 40.0 + 35.0 * k, "v_mps": 24.0} for k in range(8)]
    vehicles += [{"lane": 0, "x_m": -150.0 + 45.0 * k, "v_mps": 22.0} for k in range(11)]
    vehicles += [{"lane": 2, "x_m": -200.0 + 50.0 * k, "v_mps": 28.0} for k in range(11)]
    doc = {"name": "bench_drive_30", "description": "bench_drive: 30 vehicles", "duration_s": duration_s,
           "dt_s": 0.01, "seed": 1, "road": {"lanes": 3, "lane_width_m": 3.7},
           "ego": {"lane": 1, "x_m": 0.0, "v_mps": 24.0, "set_speed_mps": 26.0}, "vehicles": vehicles,
           "driver": {"lane_change": "never"}}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))


def pct(v: list[float]) -> dict:
    a = np.asarray(v) * 1e3
    return {"p50_ms": round(float(np.percentile(a, 50)), 1), "p99_ms": round(float(np.percentile(a, 99)), 1),
            "max_ms": round(float(a.max()), 1), "n": len(v)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--presses", type=int, default=60)
    args = ap.parse_args()
    from browser import missing, page, wait_for
    why = missing()
    if why:
        print(why, file=sys.stderr)
        return 2
    tmp = Path(tempfile.mkdtemp(prefix="bench_drive_"))
    scenario_30(tmp / "s.yaml", 30.0 + args.presses * 0.5)
    with page("drive.py", "--scenario", str(tmp / "s.yaml"), "--port", "0", "--out", str(tmp / "run")) as (p, d):
        line = next(x for x in p.before if "ROS domain" in x)   # "drive: <name> (<s>) on ROS domain N -> <out>"
        domain = int(line.split("ROS domain ")[1].split()[0])
        from lc_common.rosnode import ros_environment
        os.environ.update(ros_environment())
        os.environ["ROS_DOMAIN_ID"] = str(domain)
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        from lc_common import contract as c
        rclpy.init()
        node = rclpy.create_node("bench_drive")
        seen = {c.DRIVER.name: [], c.PERSON.name: []}
        for t in (c.DRIVER, c.PERSON):
            node.create_subscription(t.msg, t.name, lambda m, name=t.name: seen[name].append(
                (time.time(), bool(m.buttons[0]))), t.sub_qos)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        threading.Thread(target=ex.spin, daemon=True).start()
        wait_for(d, "window.lc.frame && window.lc.frame.t > 1.0")
        from selenium.webdriver.common.action_chains import ActionChains
        lat = {c.DRIVER.name: [], c.PERSON.name: []}
        state = False
        rng = random.Random(0)
        for _ in range(args.presses):
            time.sleep(rng.uniform(0.2, 0.35))
            n0 = {k: len(v) for k, v in seen.items()}
            ActionChains(d).send_keys("q").perform()
            t0 = d.execute_script("return window.lc.pressed") / 1000.0    # the page's keydown, epoch s
            state = not state
            for name in lat:
                end = time.time() + 2.0
                while time.time() < end:
                    hit = next((t for t, left in seen[name][n0[name]:] if left == state), None)
                    if hit is not None:
                        lat[name].append(hit - t0)
                        break
                    time.sleep(0.001)
        f0, n0, t0 = d.execute_script("return [window.lc.drawn, window.lc.frames, performance.now()]")   # drawn: one per frame
        time.sleep(5.0)
        f1, n1, t1 = d.execute_script("return [window.lc.drawn, window.lc.frames, performance.now()]")
        vehicles = d.execute_script("return window.lc.frame.vehicles.length")
        beat_gap_ms = d.execute_script("return window.lc.beatGapMs")   # the page's longest heartbeat gap
        d.find_element("id", "quit").click()
        p.communicate(timeout=120)
    tick_ms = 50.0
    res = {"bench": "drive", "vehicles": vehicles, "tick_ms": tick_ms,
           "key_to_driver_input": pct(lat["/driver/input"]), "key_to_driver_person": pct(lat["/driver/person"]),
           "page_fps": round((f1 - f0) * 1000 / (t1 - t0), 1), "frames_per_s": round((n1 - n0) * 1000 / (t1 - t0), 1),
           "heartbeat_gap_max_ms": round(beat_gap_ms, 1), "stall_ms": 200.0, "goal_p99_ms": 50.0}
    res["p99_ratio_to_goal"] = round(res["key_to_driver_input"]["p99_ms"] / 50.0, 2)
    res["input_over_person_p50"] = round(res["key_to_driver_input"]["p50_ms"] / res["key_to_driver_person"]["p50_ms"], 2)
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
