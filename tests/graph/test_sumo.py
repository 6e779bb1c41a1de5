"""Reactive traffic from SUMO (issue 18, lc_sim.sumo): the network is the road, SUMO's drivers react to the
ego and to the scripted vehicles, runs are deterministic, and SUMO's SSM device agrees with our TTC."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn
from lc_sim.sumo import netconvert, ssm_summary, start_speeds
from lc_sim.world import World

from harness import REPO, assert_headless_equals_graph, run_highway, summary_of

VEH = VehicleParams()


def test_the_network_is_the_road(tmp_path):
    """netconvert on our plain XML: lane k is centred at y = (k + 0.5) w over the whole length, as the map frame."""
    net = netconvert(tmp_path, 3, 3.7, -500.0, 4000.0, 40.0)
    lanes = {ln.get("index"): ln for ln in ET.parse(net).getroot().iter("lane") if ln.get("id").startswith("a_")}
    assert sorted(lanes) == ["0", "1", "2"]
    for k, ln in lanes.items():
        pts = [tuple(map(float, p.split(","))) for p in ln.get("shape").split()]
        assert [p[1] for p in pts] == pytest.approx([(int(k) + 0.5) * 3.7] * len(pts), abs=1e-2)
        assert pts[0][0] == pytest.approx(-500.0, abs=1.0) and pts[-1][0] == pytest.approx(4000.0, abs=1.0)
        assert float(ln.get("width")) == pytest.approx(3.7)


def test_the_on_ramp_joins_an_acceleration_lane_that_ends(tmp_path):
    """With an on-ramp: the acceleration lane is one lane more to the right (centre y = -w/2, our lane -1) from the
    merge for accel_lane_m; the ramp feeds it; it has no successor, so the ramp's vehicles must merge into lane 0."""
    net = netconvert(tmp_path, 2, 3.7, -500.0, 4000.0, 40.0, {"x_m": 400.0, "accel_lane_m": 250.0})
    root = ET.parse(net).getroot()
    shapes = {ln.get("id"): [tuple(map(float, p.split(","))) for p in ln.get("shape").split()]
              for ln in root.iter("lane")}
    assert {"a_0", "a_1", "b_0", "b_1", "b_2", "c_0", "c_1", "ramp_0"} <= set(shapes)
    for lane, y in (("b_0", -1.85), ("b_1", 1.85), ("b_2", 5.55), ("c_0", 1.85)):
        assert [p[1] for p in shapes[lane]] == pytest.approx([y] * len(shapes[lane]), abs=1e-2), lane
    # (the junctions at the merge and its end take a few metres)
    assert shapes["b_0"][0][0] == pytest.approx(400.0, abs=5.0) and shapes["b_0"][-1][0] == pytest.approx(650, abs=5.0)
    cons = {(c.get("from"), c.get("fromLane"), c.get("to"), c.get("toLane")) for c in root.iter("connection")
            if not c.get("from").startswith(":")}
    assert ("ramp", "0", "b", "0") in cons and not any(c[:2] == ("b", "0") for c in cons)
    assert {("a", "0", "b", "1"), ("a", "1", "b", "2"), ("b", "1", "c", "0"), ("b", "2", "c", "1")} <= cons


def _world(tmp_path, doc: dict) -> World:
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(doc))
    sc = scn.load(str(path))
    return World(sc, VEH, "bicycle", sc.seed, 0.05, str(tmp_path / "work"))


BASE = {"name": "sc", "duration_s": 12.0, "dt_s": 0.01, "seed": 3, "road": {"lanes": 2, "lane_width_m": 3.7},
        "driver": {"lane_change": "never"}}


def test_start_speeds_let_every_car_stop_behind_its_leader():
    """Krauss's safe speed, from the front of each lane back (b = 4.5 m/s^2, tau = 1 s, min gap 2.5 m):
    - the front car of a lane gets the desired speed; a given speed is kept;
    - at the equilibrium gap min_gap + v tau behind a car at v, the follower gets v (v tau + v^2/2b both sides);
    - behind a standing car with no more than the min gap, 0; and a car far behind a crawling one, not the
      desired speed but what it can stop from: -b tau + sqrt((b tau)^2 + 2 b g)."""
    b, tau, g0 = 4.5, 1.0, 2.5
    L = 4.8
    lane0 = [(0, 100.0, L, None), (0, 100.0 - L - g0 - 15.0 * tau, L, None)]
    out = start_speeds(lane0, 15.0, g0, tau, b)
    assert out == pytest.approx([15.0, 15.0])
    given_ = [(1, 50.0, L, 12.0), (1, 50.0 - L - g0 - 12.0 * tau, L, None), (1, -500.0, L, None)]
    out = start_speeds(given_, 30.0, g0, tau, b)
    gap = (50.0 - 12.0 * tau - L - g0 - 0.5 * L) - (-500.0 + 0.5 * L) - g0
    assert out[:2] == pytest.approx([12.0, 12.0])
    assert out[2] == pytest.approx(min(30.0, -b * tau + math.sqrt((b * tau) ** 2 + 144.0 + 2 * b * gap)))
    stop = [(0, 10.0, L, 0.0), (0, 10.0 - L - g0, L, None), (0, 10.0 - 2 * (L + g0) - 20.0, L, None)]
    out = start_speeds(stop, 30.0, g0, tau, b)
    assert out[1] == 0.0
    assert out[2] == pytest.approx(-b * tau + math.sqrt((b * tau) ** 2 + 2 * b * 20.0))
    # every follower can stop behind its leader: v tau + v^2/2b <= gap - g0 + vl^2/2b
    rng = np.random.default_rng(4)
    cars = [(int(rng.integers(0, 3)), float(x), L, None) for x in rng.uniform(-300, 800, 120)]
    cars = [c for i, c in enumerate(cars) if all(c[0] != d[0] or abs(c[1] - d[1]) >= L + g0 for d in cars[:i])]
    v = start_speeds(cars, 28.0, g0, tau, b)
    for lane in range(3):
        row = sorted((c[1], vi) for c, vi in zip(cars, v) if c[0] == lane)
        for (x, vf), (xl, vl) in zip(row[:-1], row[1:]):
            assert 0.0 <= vf <= 28.0
            assert vf * tau + vf * vf / (2 * b) <= (xl - x - L) - g0 + vl * vl / (2 * b) + 1e-9


def _family_run(index: int) -> dict:
    from lc_sweep.family import load
    return load("sumo_traffic").sample(index + 1, 0)[index][0]


@pytest.mark.parametrize("index", [7, 41])
def test_sumo_traffic_sweep_runs_that_ended_on_a_traffic_crash_now_run_their_30_s(index):
    """Runs 7 and 41 of the sumo_traffic sweep (seed 0) were 2 of its 23 invalid runs in 100, ended on "two
    traffic vehicles collided":
    - run 7 at 1.79 s, SUMO's own crash: t30 started at 18 m/s 12 m behind t31, which started at 1.5 m/s
      (each car's start speed came from its own gap alone); now t30 starts slow enough to stop behind it;
    - run 41 at 17.5 s, ours only: t26 and t27 over lane 1's centre 3.25 m apart sideways mid-change, counted as
      a crash because they were "in the same lane"; now footprints count.
    Headless (the same code as the graph), the whole 30 s, no collision of anyone."""
    from lc_run.headless import Engine
    doc = _family_run(index)
    e = Engine(scn.parse(doc, doc["name"]))
    e.run()
    assert e.world.collision is None and e.world.failure is None
    assert e.world.k == e.world.n_steps
    assert e.collision_figures()["traffic_collision"] is False


def test_sumo_drivers_react_to_the_ego_they_are_pushed_into(tmp_path):
    """A SUMO car 40 m behind the ego in its lane wants 30 m/s; the ego (our plant, pushed into SUMO every tick)
    drives 20 m/s.  Without reacting it would hit the ego after 4 s.  It brakes or changes lane: no collision,
    and while it stays in the ego's lane it never closes to less than 2 m."""
    doc = {**BASE, "ego": {"lane": 0, "x_m": 0.0, "v_mps": 20.0, "set_speed_mps": 20.0},
           "vehicles": [{"lane": 0, "x_m": -40.0, "v_mps": 30.0, "driven_by": "sumo"}],
           "traffic": {"engine": "sumo", "density_veh_per_km_lane": 1.0, "ahead_m": 0.0, "behind_m": 0.0,
                       "desired_speed_mps": 30.0, "speed_dev": 0.0, "lc_speed_gain": 0.0}}
    w = _world(tmp_path, doc)
    tr, j = w.traffic, 0
    assert tr.n == 1 and tr.ids[0] == 1 and tr.x[0, 0] == pytest.approx(-40.0, abs=0.01)
    gaps = []
    while not w.done:
        w.step(VEH.damping_n_s_per_m * w.s[3])        # the ego holds its speed (eq. 2.1.1: F = b v)
        k = w.k
        if tr.lane[k, j] == 0:
            gaps.append(w.s[0] - 0.5 * VEH.length_m - (tr.x[k, j] + 0.5 * tr.length[j]))
    w.close()
    assert w.collision is None and w.failure is None
    assert tr.v[:w.k, j].max() > 20.5                  # it was faster ...
    assert min(gaps) > 2.0                              # ... and kept off the ego


def test_scripted_vehicles_are_in_sumo_too(tmp_path):
    """A scripted car at 15 m/s in lane 0, a SUMO car 30 m behind it at 25 m/s that may not change lanes: SUMO
    sees the scripted car where its script puts it (the script is kept exactly) and its driver follows it
    (IDM: down to its speed, never through it)."""
    doc = {**BASE, "duration_s": 15.0, "ego": {"lane": 1, "x_m": -200.0, "v_mps": 20.0, "set_speed_mps": 20.0},
           "vehicles": [{"lane": 0, "x_m": 100.0, "v_mps": 15.0},
                        {"lane": 0, "x_m": 65.0, "v_mps": 25.0, "driven_by": "sumo"}],
           "traffic": {"engine": "sumo", "density_veh_per_km_lane": 1.0, "ahead_m": 0.0, "behind_m": 0.0,
                       "desired_speed_mps": 25.0, "speed_dev": 0.0, "lc_speed_gain": 0.0}}
    w = _world(tmp_path, doc)
    gaps = []
    while not w.done:
        w.step(VEH.damping_n_s_per_m * w.s[3])
        tr = w.traffic
        gaps.append(tr.x[w.k, 0] - tr.x[w.k, 1] - 4.8)
    w.close()
    tr, k = w.traffic, w.k
    assert w.collision is None and list(tr.ids) == [1, 2]
    np.testing.assert_allclose(tr.x[:k, 0], 100.0 + 15.0 * np.arange(k) * 0.01, atol=1e-9)   # the script, exactly
    assert tr.lane[:k, 1].max() == 0 and min(gaps) > 2.0
    assert abs(tr.v[k - 1, 1] - 15.0) < 0.5 and tr.a[:k, 1].min() < -1.0      # it braked to the leader's speed


SHORT = {**yaml.safe_load((REPO / "bringup" / "scenarios" / "sumo_dense_3lane.yaml").read_text()),
         "name": "sumo_short", "duration_s": 8.0}


@pytest.mark.graph
def test_two_sumo_runs_give_identical_bags(tmp_path):
    """Lock-step and one seed: SUMO's traffic and the controllers' answers are the same, message for message on
    each topic.  Per topic: two topics that share a log time (a tick's ground truth and its command) are in the
    bag in the order the recorder received them, which the machine's load decides (issue 28: one fresh clone
    failed on that order while every topic's messages were identical)."""
    from lc_record.bag import read_bag
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    runs = []
    for i in range(2):
        out = tmp_path / f"run{i}"
        proc = run_highway("--scenario", str(path), "--out", str(out))
        s = summary_of(out)
        assert proc.returncode == 0, s["headline"]
        assert s["traffic"]["engine"] == "sumo" and s["traffic"]["vehicles"] > 40
        streams = {"/sim/ground_truth": [], "/control/cmd": []}
        for topic, t, msg in read_bag(str(out / "bag"), set(streams)):
            streams[topic].append((t, msg))
        runs.append(streams)
    assert all(len(s) > 150 for s in runs[0].values()) and runs[0] == runs[1]
    # issue 16/18: the headless engine runs the same SUMO traffic (forces and ground truth bit for bit)
    assert assert_headless_equals_graph(str(path), tmp_path / "run1") > 150


@pytest.mark.graph
def test_sumo_ssm_ttc_agrees_with_ours_when_the_ego_closes_on_a_slower_car(tmp_path):
    """SUMO's SSM device on the ego is an independent second opinion.  Here they must agree: the ego (28 m/s)
    closes on a scripted car at 20 m/s in its lane, nothing else near.  TTC = bumper gap / closing speed in
    both (SUMO: the leader's back to the ego's front; ours from /sim/ground_truth); SUMO sees the ego where it
    was pushed at the start of the tick, so they agree to a tick's change of TTC (0.05 s) plus 2 %."""
    doc = {**BASE, "duration_s": 15.0,
           "ego": {"lane": 0, "x_m": 0.0, "v_mps": 28.0, "set_speed_mps": 28.0},
           "vehicles": [{"lane": 0, "x_m": 60.0, "v_mps": 20.0}],
           "traffic": {"engine": "sumo", "density_veh_per_km_lane": 1.0, "ahead_m": 0.0, "behind_m": 0.0}}
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "run"
    proc = run_highway("--scenario", str(path), "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, s["headline"]
    ours, sumo = s["metrics"]["min_ttc_s"], s["traffic"]["ssm"]
    assert sumo["conflicts"] >= 1 and sumo["min_ttc_with"] == "s1"
    assert math.isfinite(ours) and abs(sumo["min_ttc_s"] - ours) <= 0.05 + 0.02 * ours, (ours, sumo)
    assert ssm_summary(out / "sumo" / "ssm.xml") == sumo


def _run_headless(tmp_path, name):
    """A shipped SUMO scenario through the headless engine with its bag (issue 28): the same system as the
    graph (test_two_sumo_runs_give_identical_bags runs the graph twice on SUMO traffic and compares it with the
    headless engine bit for bit); in this layer because SUMO's netconvert is a process."""
    from lc_record.summary import load_series
    from lc_run.headless import run_headless
    out = tmp_path / "run"
    code = run_headless(name, out, record=True, report=False)
    s = summary_of(out)
    assert code == 0 and s["exit_code"] == 0, (s["headline"], s["expectations"])
    assert s["traffic"]["engine"] == "sumo" and s["traffic"]["steps"] > 100
    return s, load_series(out / "bag")


def _entries_ahead(series, within_m=80.0):
    """Vehicles that came into the ego's lane ahead of it (within ``within_m``) from another lane, after t = 0."""
    e, seen = series["ego"], set()
    for vid, o in series["others"].items():
        here = (o["lane"] == e["lane"]) & (o["x"] > e["x"]) & (o["x"] - e["x"] < within_m)
        came = here[1:] & (o["lane"][:-1] != e["lane"][:-1]) & (e["lane"][1:] == e["lane"][:-1])
        if came.any():
            seen.add(vid)
    return seen


@pytest.mark.graph
def test_sumo_onramp_vehicles_merge_in_front_of_the_ego(tmp_path):
    """Ramp vehicles (off the road, lane -1, at the start) merge into lane 0, some in front of the ego, which stays
    in lane 0; the time-gap floor's 0.5 s and the emergency bound hold (the file's expectations)."""
    s, series = _run_headless(tmp_path, "sumo_onramp")
    ramp = [vid for vid, o in series["others"].items() if o["lane"][0] < 0]
    merged = [vid for vid in ramp if series["others"][vid]["lane"][-1] >= 0]
    assert len(ramp) == 10 and len(merged) >= 5
    assert _entries_ahead(series) & set(ramp), "no ramp vehicle merged in front of the ego"
    assert s["metrics"]["min_time_gap_s"] >= 0.5


@pytest.mark.graph
def test_sumo_cutins_are_answered_within_the_floor(tmp_path):
    """Assertive SUMO drivers cut in ahead of the ego; it keeps 0.5 s to every lead, changes lanes on the advice."""
    s, series = _run_headless(tmp_path, "sumo_cutins")
    assert len(_entries_ahead(series)) >= 1
    assert s["metrics"]["min_time_gap_s"] >= 0.5 and len(s["metrics"]["lane_changes"]) >= 1


@pytest.mark.graph
def test_the_floor_keeps_half_a_second_to_a_sumo_car_braking_ahead_of_the_new_lane(tmp_path):
    """Issue 30's class 4 (sumo_traffic run 512): the ego enters the new lane behind a SUMO car that brakes; the
    floor, aimed 0.05 s above 0.5 s, brakes earlier than it did (0.494 s at -5.57 m/s^2 aimed at 0.5 s) and the
    time gap stays above the floor.  The closed loop without the margin: tests/unit/lc_acc/test_acc_control.py."""
    s, _ = _run_headless(tmp_path, "sumo_floor_braking_lead")
    m = s["metrics"]
    assert len(m["lane_changes"]) == 1 and m["min_time_gap_s"] >= 0.5 and m["min_accel_mps2"] > -5.5


@pytest.mark.graph
def test_sumo_dense_traffic_the_ego_changes_lanes_among_reacting_drivers(tmp_path):
    s, series = _run_headless(tmp_path, "sumo_dense_3lane")
    m = s["metrics"]
    assert len(m["lane_changes"]) >= 1 and m["min_time_gap_s"] >= 0.5
    speeds = np.array([o["vx"] for o in series["others"].values()])
    assert np.nanstd(speeds[:, -1]) > 0.5 and np.nanmin(np.diff(speeds, axis=1)) < -0.02   # they brake, not a script


def test_a_sumo_scenario_without_sumo_installed_is_refused_before_anything_starts(tmp_path):
    """README line 1 installs no SUMO: a SUMO scenario is refused with exit 2 and the install command, before a
    node starts (here SUMO's package is hidden from the launcher's interpreter)."""
    import subprocess
    import sys
    code = ("import sys; sys.modules['sumo'] = None\n"
            "from lc_run.highway import main\n"
            f"sys.exit(main(['--scenario', 'sumo_cutins', '--out', {str(tmp_path / 'run')!r}]))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "sumo_cutins.yaml: traffic.engine: " in proc.stderr and "pip install -e '.[sumo]'" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "run").exists()


@pytest.mark.graph
def test_a_car_merging_from_the_lane_beyond_turns_the_advice_to_abort(tmp_path):
    """sumo_merge_from_beyond (D45; sumo_traffic run 10, where the ego entered lane 1 at a 0.25 s time gap behind
    a SUMO car that merged into it from lane 2 at the same time): the left change is aborted before the ego's
    centre leaves lane 0, the time gap never goes below 1 s, and the ERROR comes after the indicator, while the
    car is still in lane 2 by its centre (its centre crosses 7.4 m at 14.6 s)."""
    s, series = _run_headless(tmp_path, "sumo_merge_from_beyond")
    m = s["metrics"]
    assert m["min_time_gap_s"] > 1.0 and m["final_lane"] == 0
    hows = [(lc["from_lane"], lc["to_lane"], lc["mpc"]["how"] if lc.get("mpc") else None) for lc in m["lane_changes"]]
    assert (0, 0, "abort") in hows, hows
    errors = [t for t, level, _ in series["advice"] if level == "ERROR" and 12.0 < t < 15.0]
    assert errors and 13.0 < errors[0] < 14.0
