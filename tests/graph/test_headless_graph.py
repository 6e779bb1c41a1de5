"""The process-starting tests of test_headless.py (tests/unit/lc_run/test_headless.py has the rest)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from lc_common import contract as c

from harness import REPO, commands_and_truth

RUN_HEADLESS = REPO / "bringup" / "run_headless.py"


def headless(*args, timeout=300):
    return subprocess.run([sys.executable, str(RUN_HEADLESS), *args], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)


def test_the_passed_transport_equals_the_messages_and_a_recorded_run_reads_like_the_graphs(tmp_path):
    """--record sends every message through the contract's encode and decode (a bag needs the messages); without
    it, object lists and plans are handed on as samples.  Both give the same forces and ground truth; the
    recorded run writes the bag, launch.json, the params and the report as run_highway does."""
    from lc_record.bag import read_bag
    from lc_run.headless import Engine
    out = tmp_path / "run"
    proc = headless("--scenario", "event_03", "--out", str(out), "--record")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["engine"] == "headless" and all(e["ok"] for e in s["expectations"].values())
    assert s["metrics"]["first_maneuver_state"] == "S3_ACCEL_LEAD_B" and s["lost_messages"] == {}
    assert (out / "report.png").stat().st_size > 10_000 and (out / "launch.json").is_file()
    recorded = commands_and_truth((t, m) for t, _, m in read_bag(str(out / "bag"), {"/control/cmd",
                                                                                     "/sim/ground_truth"}))
    eng = Engine("event_03")
    eng.run()
    passed = commands_and_truth((t, m) for t, _, m in eng.kept)
    assert len(recorded[0]) == 161 and recorded == passed
    assert any(isinstance(m, c.Passed) for _, _, m in eng.kept)      # the fast path was taken


def test_bad_input_is_refused_before_anything_starts(tmp_path, scenario_file):
    bad = scenario_file({"name": "x", "duration_s": 5.0, "road": {"lanes": 2, "lane_width_m": 3.7},
                         "ego": {"lane": 0, "v_mps": 20.0, "set_speed_mps": 25.0}, "driver": {"lane_change": "sideways"}})
    proc = headless("--scenario", str(bad), "--out", str(tmp_path / "a"))
    assert proc.returncode == 2 and "driver.lane_change" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "a").exists()
    delayed = scenario_file({"name": "y", "duration_s": 5.0, "road": {"lanes": 2, "lane_width_m": 3.7},
                             "ego": {"lane": 0, "v_mps": 20.0, "set_speed_mps": 25.0},
                             "faults": {"odom_delay_s": 0.05}}, "y.yaml")
    proc = headless("--scenario", str(delayed), "--out", str(tmp_path / "b"))
    assert proc.returncode == 2 and "odom_delay_s" in proc.stderr
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "f").write_text("x")
    proc = headless("--scenario", "event_03", "--out", str(tmp_path / "c"))
    assert proc.returncode == 2 and "not empty" in proc.stderr
    proc = headless("--scenario", "event_03", "--seed", "x")
    assert proc.returncode == 2 and "whole number" in proc.stderr


def test_a_collision_exits_1_as_run_highway_does(tmp_path, scenario_file):
    """A stationary car ahead, a driver who never changes lane and a set speed far above: lc_acc brakes, but
    from 30 m/s with 25 m the collision cannot be avoided."""
    sc = scenario_file({"name": "crash", "duration_s": 5.0, "road": {"lanes": 2, "lane_width_m": 3.7},
                        "ego": {"lane": 0, "v_mps": 30.0, "set_speed_mps": 30.0},
                        "vehicles": [{"lane": 0, "x_m": 25.0, "v_mps": 0.0}], "driver": {"lane_change": "never"}})
    proc = headless("--scenario", str(sc), "--out", str(tmp_path / "r"))
    assert proc.returncode == 1 and "COLLISION" in proc.stdout
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert s["collision"]["b"] == 1 and s["collision"]["t_s"] < 2.0


@pytest.mark.graph
def test_a_headless_bag_replays_through_the_real_nodes_to_the_same_outputs(tmp_path):
    """The recorded headless run fed to the five controller processes (replay_bag --through): every output they
    compute is the recorded one, over all 161 ticks of event_03."""
    out = tmp_path / "run"
    assert headless("--scenario", "event_03", "--out", str(out), "--record").returncode == 0
    proc = subprocess.run([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(out / "bag"), "--through",
                           "lc_perception,lc_maneuver,lc_planner,lc_mpc,lc_acc"], capture_output=True, text=True,
                          timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "outputs equal" in proc.stdout and "over 161 ticks" in proc.stdout
