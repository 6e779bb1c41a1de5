"""lc_mpc in the lock-step graph (issue 7): the Table 4.1 / 4.2 situations through the real
processes, the driver steering faster (shipped, gain 1.2) and slower (0.8) than planned.

Everything is measured from the bag, not from lc_mpc's own account: the plan of the
change (/maneuver/request phase start: v_Ef), the look-up reference lc_mpc tracked
(/mpc/reference), the true ego state (/sim/ground_truth), the commands (/mpc/cmd).
"""
import numpy as np
import pytest
import yaml

from lc_record.bag import read_bag
from lc_common.cloud import decode
from lc_common.contract import TRUTH_FIELDS
from lc_common.contract import stamp_ns

from lc_run.headless import run_headless

from harness import REPO, assert_headless_equals_graph, run_highway, summary_of

pytestmark = pytest.mark.graph

SCENARIOS = REPO / "bringup" / "scenarios"


def change_of(bag) -> dict:
    """The tracked change as the bag shows it."""
    ego, ref, cmd, v_ef, errors = {}, {}, {}, None, 0
    for topic, _, msg in read_bag(str(bag), {"/sim/ground_truth", "/mpc/reference", "/mpc/cmd", "/maneuver/request",
                                             "/maneuver/advice"}):
        if topic == "/maneuver/advice":
            errors += msg.level == b"\x02"
            continue
        if topic == "/maneuver/request":
            v = {kv.key: kv.value for kv in msg.values}
            if v.get("phase") == "start":
                v_ef = float(v["v_ef"])
            continue
        t = stamp_ns(msg.header.stamp)
        if topic == "/sim/ground_truth":
            r = decode(msg, TRUTH_FIELDS)
            e = r[r["id"] == 0][0]
            ego[t] = (float(e["x"]), float(e["vx"]))
        elif topic == "/mpc/reference":
            ref[t] = msg.point.x
        elif msg.header.frame_id == "base_link":
            cmd[t] = msg.wrench.force.x
    ticks = sorted(cmd)
    last = max(ref)
    return {"v_ef": v_ef, "ticks": ticks, "force": np.array([cmd[t] for t in ticks]),
            "err_end": ego[last][0] - ref[last], "v_end": ego[last][1],
            "v": np.array([ego[t][1] for t in ticks]), "error_advice": errors}


def run(tmp_path, name: str, gain: float):
    """The scenario with the driver's steer gain: thesis_event3 at 1.2 (the shipped file) through the real
    processes, compared with the headless engine bit for bit; the others through the headless engine with its
    bag (issue 28: the same system, a second instead of fifteen)."""
    doc = yaml.safe_load((SCENARIOS / f"{name}.yaml").read_text())
    doc["driver"]["steer_gain"] = gain
    doc["name"] = f"{name}_gain{gain}"
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "run"
    if (name, gain) == ("thesis_event3", 1.2):
        proc = run_highway("--scenario", str(path), "--out", str(out))
        assert assert_headless_equals_graph(str(path), out) == 201
        return proc.returncode, summary_of(out), out
    return run_headless(str(path), out, record=True, report=False), summary_of(out), out


@pytest.mark.parametrize("name", ["thesis_event3", "thesis_event11"])
def test_over_steering_driver_is_handed_back_within_a_second_and_stays_safe(name, tmp_path):
    """Shipped files (gain 1.2): the driver reaches the target lane 0.8 T into the plan, with the ego behind the
    look-up reference (thesis_event3: 9.8 m).  Catching up would take the ego above v_Ef, which the set-speed
    governor forbids (D39), so lc_mpc does not wait for the plan's end state: it hands back 1 s after the
    lateral end (D32, issue 17 item 7), at v_Ef (thesis_event3) or faster (thesis_event11, the driver's pace
    ahead of the plan).  Safe all the same: no collision, a time gap of 0.5 s or more to the plan's neighbours,
    eq. 5.2.1 on every command, the driver never told "unsafe"."""
    code, s, out = run(tmp_path, name, 1.2)
    assert code == 0, s["headline"]
    assert s["late_answers"] == {"/control/cmd": 0, "/maneuver/advice": 0}
    (lc,) = s["metrics"]["lane_changes"]
    assert lc["mpc"]["how"] in ("settled", "timeout")
    assert lc["mpc"]["release_s"] - lc["mpc"]["lateral_end_s"] <= 1.0 + 1e-6
    c = change_of(out / "bag")
    assert c["v_end"] >= c["v_ef"] - 0.5
    assert all(n["min_time_gap_s"] is None or n["min_time_gap_s"] >= 0.5 for n in lc["neighbours"].values())
    assert np.abs(c["force"]).max() <= 10000.0 + 1e-6
    assert np.abs(np.diff(c["force"])).max() <= 3000.0 + 1e-6
    assert c["v"].max() <= 40.0
    # the driver only follows the advice: never told "unsafe" (the indicator still on after
    # the change is not a new request)
    assert c["error_advice"] == 0


@pytest.mark.parametrize("name", ["thesis_event3", "thesis_event11"])
def test_under_steering_driver_ends_on_the_plan_and_stays_safe(name, tmp_path):
    """Gain 0.8: read literally the look-up asks for a slower ego (dx_ref/dt = v dtau/dt); in
    thesis_event3 that let the faster b close in and the ego ended 8.9 m off the reference.
    With lc_mpc's pace bound (D35: x_ref never slower than the plan's pace) the ego ends, at
    the hand-back on the plan's end state, within 1 m of the reference lc_mpc tracks and
    within 0.5 m/s of v_Ef (settled, within the 1 s D32 allows).  Also: no collision, the MPC in charge through
    the change, its bounds on every command, the time gap to every lead above the MPC's h_min."""
    code, s, out = run(tmp_path, name, 0.8)
    assert code == 0, s["headline"]
    assert s["collision"] is None
    c = change_of(out / "bag")
    assert len(c["ticks"]) > 40                                  # the MPC drove the change
    assert np.abs(c["force"]).max() <= 10000.0 + 1e-6
    assert np.abs(np.diff(c["force"])).max() <= 3000.0 + 1e-6
    assert s["metrics"]["min_time_gap_s"] > 0.5
    assert abs(c["err_end"]) < 1.0
    assert abs(c["v_end"] - c["v_ef"]) < 0.5
