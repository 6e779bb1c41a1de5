"""The real processes: bringup, lock-step, recorder, isolation, determinism, shutdown."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from lc_record.bag import read_bag
from lc_record.summary import load_series

from harness import assert_headless_equals_graph, REPO, RUN_HIGHWAY, pids_with, run_highway, summary_of

pytestmark = pytest.mark.graph


def _check_bag_with_rosbags(bag: Path) -> dict:
    """Read the bag with the independent rosbags library; returns counts per topic."""
    from rosbags.highlevel import AnyReader
    counts = {}
    with AnyReader([bag]) as reader:
        for conn, _, raw in reader.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/sim/ground_truth" and counts[conn.topic] == 1:
                msg = reader.deserialize(raw, conn.msgtype)
                assert [f.name for f in msg.fields][:3] == ["id", "x", "y"]
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]
            if t["message_count"]} == counts
    return counts


def test_follow_short_end_to_end_and_nothing_lost(follow_short_run):
    out = follow_short_run
    s = summary_of(out)
    assert s["collision"] is None and set(s["late_answers"].values()) == {0}
    assert s["metrics"]["acc_states"] == ["CRUISE", "APPROACH", "FOLLOW"]
    # the recorder loses nothing: per-topic counts in the bag equal the published counts
    counts = s["message_counts"]
    for topic in ("/clock", "/vehicle/odom", "/sensing/objects", "/sim/ground_truth", "/driver/input",
                  "/control/cmd", "/acc/state", "/viz/scene", "/lockstep/ready"):
        assert counts[topic]["published"] > 0 and counts[topic]["recorded"] == counts[topic]["published"], topic
    assert s["lost_messages"] == {}
    ticks = int(round(25.0 / 0.05)) + 1  # ticks at 0, 0.05 .. 24.95 s plus the final state at 25 s
    assert counts["/sim/ground_truth"]["published"] == ticks
    assert counts["/control/cmd"]["published"] == ticks  # lc_acc answered every one
    rb = _check_bag_with_rosbags(out / "bag")
    assert rb["/sim/ground_truth"] == ticks
    assert (out / "report.png").stat().st_size > 10_000


def _run_twice_at_once(scenario: str, tmp_path: Path) -> list[Path]:
    """Two runs of ``scenario`` started together, each on its own domain; both must exit 0."""
    outs = [tmp_path / "a", tmp_path / "b"]
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    procs = [subprocess.Popen([sys.executable, str(RUN_HIGHWAY), "--scenario", scenario, "--out", str(o),
                               "--quiet"], cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
             for o in outs]
    for p in procs:
        out, _ = p.communicate(timeout=300)   # drain the pipe: wait() on a full pipe deadlocks
        assert p.returncode == 0, out.decode()
    return outs


def test_parallel_runs_are_isolated_and_identical(tmp_path):
    """Two runs at once never see each other's topics, and the same scenario gives the same bag."""
    outs = _run_twice_at_once("event_03", tmp_path)        # 8 s: issue 28 (it was follow_short's 25 s)
    sa, sb = summary_of(outs[0]), summary_of(outs[1])
    assert sa["ros_domain_id"] != sb["ros_domain_id"]
    for s in (sa, sb):  # a run that heard the other would have recorded twice as much
        assert s["message_counts"]["/sim/ground_truth"]["recorded"] == 161
    streams = []
    for o in outs:
        msgs = {"/sim/ground_truth": [], "/control/cmd": []}
        for topic, t, msg in read_bag(str(o / "bag"), set(msgs)):
            msgs[topic].append((t, bytes(msg.data) if topic == "/sim/ground_truth" else msg.wrench.force.x))
        streams.append(msgs)
    assert streams[0] == streams[1]


def _sockets_of(pid: int) -> list[str]:
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addrs = []
    for table in ("udp", "udp6", "tcp", "tcp6"):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            cols = line.split()
            if cols[9] in inodes:
                addrs.append(cols[1].split(":")[0])
    return addrs


def test_loopback_only_ctrl_c_readable_bag_no_orphans(tmp_path):
    out = tmp_path / "run"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    # started as a shell starts a background job (SIGINT ignored): Ctrl-C must still stop it
    p = subprocess.Popen([sys.executable, str(RUN_HIGHWAY), "--scenario", "thesis_ch2", "--out", str(out),
                          "--realtime"], cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    deadline = time.time() + 60
    log = out / "logs" / "lc_sim.log"
    while time.time() < deadline and not (log.exists() and "graph connected" in log.read_text()):
        time.sleep(0.2)
    time.sleep(3.0)  # the graph is running now, in real time
    kids = pids_with(str(out), exclude="run_highway.py")
    from lc_run import topology as graph
    assert len(kids) == len(graph.CONTROLLERS) + 2  # + lc_sim and lc_recorder
    addrs = [a for pid in kids for a in _sockets_of(pid)]
    assert addrs, "the nodes should have UDP sockets"
    assert set(addrs) <= {"0100007F", "00000000000000000000000001000000"}, addrs  # 127.0.0.1 / ::1 only
    p.send_signal(signal.SIGINT)
    try:
        out_text, _ = p.communicate(timeout=60)   # drain the pipe: wait() on a full pipe deadlocks
    except subprocess.TimeoutExpired:
        p.kill()
        logs = {f.name: f.read_text()[-800:] for f in (out / "logs").glob("*.log")}
        pytest.fail(f"run_highway did not stop within 60 s of SIGINT; {p.communicate()[0].decode()[-2000:]}; {logs}")
    assert p.returncode == 1, out_text.decode()  # interrupted: not a complete run
    assert not pids_with(str(out), exclude="run_highway.py")  # no orphan left
    s = summary_of(out)
    assert s["interrupted"] and s["lost_messages"] == {}
    counts = _check_bag_with_rosbags(out / "bag")
    assert 20 < counts["/sim/ground_truth"] < 200  # a few seconds at 20 Hz


def test_thesis_ch2_default_scenario(tmp_path):
    """Issue 3's acceptance on the default scenario, through the processes."""
    out = tmp_path / "run"
    proc = run_highway("--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    s = summary_of(out)
    m = s["metrics"]
    assert m["acc_states"] == ["CRUISE", "APPROACH", "FOLLOW", "LANE_CHANGE", "CRUISE"]
    # issue 16: the headless engine is the same system (2001 ticks of forces and ground truth bit for bit)
    assert assert_headless_equals_graph("thesis_ch2", out) == 2001
    assert m["max_speed_mps"] <= 25.2 and m["final_speed_mps"] == pytest.approx(25.0, abs=0.05)
    assert m["max_accel_mps2"] <= 2.0 + 1e-6 and m["min_accel_mps2"] >= -3.5 - 1e-6
    ser = load_series(out / "bag")
    t, ego = ser["t"], ser["ego"]
    jerk = np.abs(np.diff(ego["ax"]) / np.diff(t))
    v_mid = 0.5 * (ego["vx"][1:] + ego["vx"][:-1])
    limit = np.interp(v_mid, [5.0, 20.0], [5.0, 2.5])
    # ISO 15622's jerk bound binds lc_acc's own laws; while lc_mpc drives the change its
    # force-rate bound does (m * 5 m/s^3 * dT per step, bringup/params/lc_mpc.yaml, D31)
    mpc = json.loads((out / "stats" / "lc_mpc.json").read_text())["changes"]
    # D32: lc_mpc lets go on the plan's end state or 1 s after the lateral end, whichever comes first
    assert len(mpc) == 1 and mpc[0]["how"] in ("settled", "timeout") and abs(mpc[0]["final_error_m"]) < 1.0
    assert mpc[0]["release_s"] - mpc[0]["lateral_end_s"] <= 1.0 + 1e-6
    by_mpc = (t[1:] > mpc[0]["start_s"]) & (t[1:] <= mpc[0]["release_s"] + 0.05)
    assert by_mpc.sum() > 40
    assert np.all(jerk[~by_mpc] <= limit[~by_mpc] + 0.05)
    assert np.all(jerk[by_mpc] <= 5.0 + 0.05)
    # steady following (the 10 s before the lane change): gap within 1 m of h*v, speed within V_tol
    fol = (t > 50.0) & (t < 60.0)
    assert np.all(np.abs(ser["gap"][fol] - 1.5 * ego["vx"][fol]) < 1.0)
    assert np.all(np.abs(ego["vx"][fol] - ser["v_lead"][fol]) < 0.4)
    assert m["final_lane"] == 1
    # issue 4: with sensor noise on, lc_perception tracks vehicle a within 0.3 m/s RMS, never losing it
    assert m["tracking"]["lead_speed_rms_error_mps"] < 0.3
    assert m["tracking"]["lead_track_switches"] == 0 and m["tracking"]["lead_track_coverage"] > 0.99


def test_every_recorded_message_decodes_with_its_embedded_schema(follow_short_run):
    """What Foxglove does: parse each channel's ros2msg schema and decode the CDR with it."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    out = follow_short_run
    mcap_file = next((out / "bag").glob("*.mcap"))
    seen = {}
    with open(mcap_file, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            seen[channel.topic] = decoded
    assert seen["/vehicle/odom"].child_frame_id == "base_link"
    assert seen["/viz/scene"].markers[0].ns == "road"
    assert seen["/control/cmd"].header.frame_id == "base_link"


def test_collision_ends_the_run_with_exit_1(tmp_path, scenario_file):
    """The driver steers left in front of a much faster car coming from behind, ignoring the advice to steer
    back (D41; the ACC, looking ahead, cannot help): the plant detects the contact on the true rectangles."""
    sc = scenario_file({
        "name": "crash", "duration_s": 15.0, "road": {"lanes": 2, "lane_width_m": 3.7},
        "ego": {"lane": 0, "x_m": 0.0, "v_mps": 20.0, "set_speed_mps": 20.0},
        "vehicles": [{"lane": 1, "x_m": -50.0, "v_mps": 30.0}],
        "driver": {"lane_change": "at_time", "at_s": 1.0, "direction": "left", "signal_s": 0.0,
                   "abort_on_advice": False},
        "expect": {"no_collision": True}})
    out = tmp_path / "run"
    proc = run_highway("--scenario", str(sc), "--out", str(out))
    assert proc.returncode == 1
    assert "COLLISION" in proc.stdout and "between ego and vehicle 1" in proc.stdout
    s = summary_of(out)
    assert s["collision"]["a"] == 0 and s["collision"]["b"] == 1
    assert 3.0 < s["collision"]["t_s"] < 6.0
    assert s["lost_messages"] == {}


def test_a_run_with_an_mpc_lane_change_is_reproducible(tmp_path):
    """Issue 8's determinism with the whole chain in charge: thesis_event3 (advice, plan, MPC,
    hand-back) run twice at once gives the same truth, command and decision streams."""
    outs = _run_twice_at_once("thesis_event3", tmp_path)
    for o in outs:     # a late lock-step answer would make the runs differ by design
        s = summary_of(o)
        assert set(s["late_answers"].values()) == {0} and s["lost_messages"] == {}, (s["late_answers"], s["lost_messages"])
    topics = ("/sim/ground_truth", "/control/cmd", "/mpc/cmd", "/maneuver/state", "/planner/trajectory")
    streams = []
    for o in outs:
        msgs = {t: [] for t in topics}
        for topic, t, msg in read_bag(str(o / "bag"), set(topics)):
            if topic == "/sim/ground_truth":
                v = bytes(msg.data)
            elif topic in ("/control/cmd", "/mpc/cmd"):
                v = (msg.header.frame_id, msg.wrench.force.x)
            elif topic == "/maneuver/state":
                t, v = None, msg.data   # no header: its log time is when the recorder heard it
            else:
                v = [(q.transforms[0].translation.x, q.transforms[0].translation.y) for q in msg.points]
            msgs[topic].append((t, v))
        streams.append(msgs)
    assert sum(f == "base_link" for _, (f, _) in streams[0]["/mpc/cmd"]) > 40     # the MPC drove the change
    for topic in topics:
        assert streams[0][topic] == streams[1][topic], topic
