"""Issue 8's faults through the real processes: the ego stays collision-free and every
fault shows in /diagnostics counts and summary.json."""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from harness import REPO, RUN_HIGHWAY, pids_with, run_highway, summary_of

pytestmark = pytest.mark.graph


def test_killing_the_mpc_mid_change_hands_the_change_to_the_fallback(tmp_path):
    """thesis_event3 paced to the wall clock; lc_mpc is SIGKILLed 1.6 s in (the change began at
    0.95 s).  lc_acc stops waiting for /mpc/cmd after its grace period (lost:mpc), its fallback
    finishes the change, no collision, and the run says it was degraded."""
    out = tmp_path / "run"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    p = subprocess.Popen([sys.executable, str(RUN_HIGHWAY), "--scenario", "thesis_event3", "--out", str(out),
                          "--realtime"], cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    log = out / "logs" / "lc_sim.log"
    deadline = time.time() + 90
    while time.time() < deadline and not (log.exists() and "graph connected" in log.read_text()):
        time.sleep(0.05)
    time.sleep(1.6)
    pids = pids_with("lc_mpc.node", str(out))
    assert pids
    pid = pids[0]
    os.kill(pid, signal.SIGKILL)
    text, _ = p.communicate(timeout=180)
    s = summary_of(out)
    assert s["collision"] is None and s["sim_exit_code"] == 0, text.decode()[-1500:]
    assert s["node_failures"]["lc_mpc"]["exit_code"] == -signal.SIGKILL
    assert "degraded: lc_mpc" in s["headline"]
    acc = s["diagnostics"]["lc_acc"]
    assert acc["lost:mpc"] == 1 and acc["arbiter"] > 10       # the fallback drove the rest of the change
    (lc,) = s["metrics"]["lane_changes"]
    assert lc["end_s"] is not None and lc["to_lane"] == 1


def test_nan_detections_are_refused_and_the_ego_stays_safe(tmp_path):
    """follow_short with 10 % of the detections NaN: lc_perception refuses those frames (its
    tracks coast), lc_acc still follows vehicle a, every refusal is counted."""
    doc = yaml.safe_load((REPO / "bringup" / "scenarios" / "follow_short.yaml").read_text())
    doc["name"] = "follow_short_nan"
    doc["sensor"] = {**doc.get("sensor", {}), "nan_p": 0.1}
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "run"
    # the headless engine (issue 28): the nodes' sessions and the contract's decoders, as through the processes
    # (tests/graph/test_hostile_graph.py refuses bad messages through the real nodes)
    from lc_run.headless import run_headless
    code = run_headless(str(path), out)
    s = summary_of(out)
    assert code == 0, s["headline"]
    refused = s["diagnostics"]["lc_perception"]["bad_objects"]
    assert 30 < refused < 200                            # ~ 1 - 0.9^2 of 501 frames with 2 vehicles
    assert s["metrics"]["acc_states"][-1] == "FOLLOW" and s["metrics"]["min_gap_m"] > 20.0


def _with_faults(tmp_path, base: str, name: str, faults: dict, drop_expect: tuple = ()) -> Path:
    doc = yaml.safe_load((REPO / "bringup" / "scenarios" / f"{base}.yaml").read_text())
    doc["name"], doc["faults"] = name, faults
    for key in drop_expect:
        del doc["expect"][key]
    path = tmp_path / "sc.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


CONTROLLERS = ("lc_perception", "lc_maneuver", "lc_planner", "lc_mpc", "lc_acc")


def test_dropped_object_messages_skip_their_tick_everywhere_and_the_ego_still_follows(tmp_path):
    """follow_short, lock-step, 20 % of /sensing/objects messages not sent: nobody can answer
    those ticks, lc_sim holds the last force for them instead of waiting, and every controller
    reports each skipped tick; the ego still settles behind vehicle a."""
    out = tmp_path / "run"
    proc = run_highway("--scenario", str(_with_faults(tmp_path, "follow_short", "drop", {"drop_objects_p": 0.2})),
                       "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, s["headline"]
    dropped = s["faults_injected"]["objects_dropped"]
    assert 0.14 * 501 < dropped < 0.26 * 501
    assert s["diagnostics"]["lc_sim"]["fault:objects_dropped"] == dropped
    for n in CONTROLLERS:
        assert s["diagnostics"][n]["skipped_tick"] == dropped, n
    assert set(s["late_answers"].values()) == {0}               # the skipped ticks were not waited for
    assert s["message_counts"]["/control/cmd"]["published"] == 501 - dropped
    m = s["metrics"]
    assert m["acc_states"][-1] == "FOLLOW" and m["min_gap_m"] > 20.0


def test_a_50_ms_odometry_delay_and_dropped_objects_in_real_time_are_reported_and_safe(tmp_path):
    """thesis_event3 paced to the wall clock with /vehicle/odom 50 ms late (one tick) and 20 %
    of the object messages dropped: every node reports its late odometry, the commands come one
    tick late (late answers, latency > 50 ms), and the lane change still completes safely.
    Comfort suffers: a late command means the previous force is held one tick more, and the
    next one, rate-limited against lc_mpc's own previous output, then steps by up to two
    moves, so the jerk bound (5.1 m/s^3 in the file) may be exceeded, by at most 2x."""
    out = tmp_path / "run"
    faults = {"drop_objects_p": 0.2, "odom_delay_s": 0.05}
    # paced to the wall clock, how many of the first ticks are in time depends on the machine: on a slow one
    # (p99 latency 300-450 ms seen) vehicle a is confirmed only after the change began, so the ACC states before
    # it (CRUISE, APPROACH, FOLLOW on a fast machine) are not the scenario's; the change and its end are checked
    path = _with_faults(tmp_path, "thesis_event3", "faults", faults, drop_expect=("max_jerk_mps3", "acc_states"))
    proc = run_highway("--scenario", str(path), "--out", str(out), "--realtime")
    s = summary_of(out)
    assert proc.returncode == 0, s["headline"]
    assert s["collision"] is None
    ticks = s["message_counts"]["/clock"]["published"]
    assert s["faults_injected"]["odom_delayed"] >= ticks - 2
    for n in CONTROLLERS:
        assert s["diagnostics"][n]["late:odom"] > 0.9 * s["faults_injected"]["odom_delayed"], n
    assert s["latency_ms"]["p50"] > 50.0 and s["late_answers"]["/control/cmd"] > 0.5 * ticks
    (lc,) = s["metrics"]["lane_changes"]
    assert lc["end_s"] is not None and lc["to_lane"] == 1
    assert s["metrics"]["acc_states"][-2:] == ["LANE_CHANGE", "CRUISE"]
    # each tick a command comes late the plant holds the previous force, and the next command, rate-limited
    # against its own previous output, then steps by one move more: with one late tick (a fast machine) 2 x
    # 5.1 m/s^3; on a slow one commands came up to 7 ticks late (max latency 352 ms seen, 10.6 m/s^3 measured)
    late_ticks = max(1, math.ceil(s["latency_ms"]["max"] / 50.0) - 1)
    assert s["metrics"]["max_jerk_mps3"] <= (1 + late_ticks) * 5.1


def test_an_odometry_delay_needs_real_time(tmp_path):
    path = _with_faults(tmp_path, "follow_short", "delay", {"odom_delay_s": 0.05})
    proc = run_highway("--scenario", str(path), "--out", str(tmp_path / "run"))
    assert proc.returncode == 2 and "faults.odom_delay_s" in proc.stderr and "--realtime" in proc.stderr
    assert not (tmp_path / "run").exists()


def test_a_dead_recorder_fails_the_run_and_its_bag_is_salvaged(tmp_path):
    """Issue 15: SIGKILL of lc_recorder 2.7 s into a run gave exit 0 "ok" and a bag no reader opens (no
    metadata.yaml, no MCAP summary).  Now the run fails naming it, and what the file holds is rewritten."""
    from rosbags.highlevel import AnyReader
    out = tmp_path / "run"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    p = subprocess.Popen([sys.executable, str(RUN_HIGHWAY), "--scenario", "thesis_ch2", "--out", str(out)],
                         cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 120
    mcap = out / "bag" / "bag_0.mcap"
    while time.time() < deadline and not (mcap.exists() and mcap.stat().st_size > 800_000):
        time.sleep(0.05)                      # a few complete 1 MB chunks are on disk
    pids = pids_with("lc_record.recorder", str(out))
    assert pids and mcap.exists()
    os.kill(pids[0], signal.SIGKILL)
    text, _ = p.communicate(timeout=180)
    s = summary_of(out)
    assert p.returncode == 1, text.decode()[-1500:]
    assert s["nodes_died"]["lc_recorder"]["exit_code"] == -signal.SIGKILL and "lc_recorder" in s["headline"]
    saved = s["bag_salvaged"]["messages"]
    assert saved > 1000
    with AnyReader([out / "bag"]) as reader:      # an independent reader opens it
        assert sum(1 for _ in reader.messages()) == saved
    assert (out / "bag" / "bag_0.mcap.damaged").exists()


def test_a_garbled_readiness_message_does_not_kill_the_simulator(tmp_path):
    """Issue 15: a /lockstep/ready that is not JSON killed lc_sim (JSONDecodeError in an unguarded callback)."""
    import rclpy
    from std_msgs.msg import String
    from harness import claim_own_domain
    from lc_common.contract import READY
    from lc_common.rosnode import ros_environment
    domain, lock = claim_own_domain()
    saved = dict(os.environ)
    os.environ.update(ros_environment() | {"ROS_DOMAIN_ID": str(domain)})
    out = tmp_path / "run"
    rclpy.init()
    matched = 0
    try:
        node = rclpy.create_node("garbled_publisher")
        pub = node.create_publisher(READY.msg, READY.name, READY.pub_qos)
        # event_03 (8 s): the shipped DDS profile's 40 start-up announcements 0.1 s apart match this publisher
        # with lc_sim's reader within a second (before them, an 8 s run once ended before the match: follow_short's
        # 25 s were used instead); the assertion on ``matched`` below still says when nothing was tested
        p = subprocess.Popen([sys.executable, str(RUN_HIGHWAY), "--scenario", "event_03", "--out", str(out)],
                             cwd=REPO, env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        end = time.time() + 90
        while p.poll() is None and time.time() < end:
            pub.publish(String(data="{this is not json"))
            matched = max(matched, pub.get_subscription_count())
            rclpy.spin_once(node, timeout_sec=0.1)
        text, _ = p.communicate(timeout=120)
    finally:
        rclpy.shutdown()
        os.environ.clear()
        os.environ.update(saved)
        lock.close()
    s = summary_of(out)
    assert p.returncode == 0, text.decode()[-1500:]
    assert matched >= 1, "the garbled publisher never matched a reader: nothing was tested"
    assert s["diagnostics"]["lc_sim"]["bad_ready"] >= 1 and s["node_exit_codes"]["lc_sim"] == 0


def test_a_teardown_that_hangs_after_the_work_is_done_ends_with_the_nodes_code_and_its_stacks():
    """rosnode's teardown watchdog (a DDS teardown was seen to hang after a node had written its stats; the
    launcher then killed it and failed the run): the hang here is a sleep where destroy_node would be.  The
    process ends by itself after TEARDOWN_TIMEOUT_S + 1 s with the node's exit code, the Python stacks and the
    reason in its stderr."""
    from lc_common.rosnode import TEARDOWN_TIMEOUT_S
    code = ("import time; from lc_common.rosnode import _teardown_watchdog\n"
            "_teardown_watchdog(3)\ntime.sleep(60)\n")
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30)
    took = time.monotonic() - t0
    assert proc.returncode == 3 and TEARDOWN_TIMEOUT_S < took < TEARDOWN_TIMEOUT_S + 10
    # faulthandler's dump at 5 s names where the main thread hung (the sleep, line 3 of the script)
    assert "Timeout (0:00:05)!" in proc.stderr and 'File "<string>", line 3 in <module>' in proc.stderr
    assert "DDS teardown did not finish within 6 s; exiting with 3" in proc.stderr


def test_a_node_killed_in_its_teardown_after_writing_its_stats_counts_as_stopped_cleanly(tmp_path, capsys):
    """The launcher's side of the watchdog above: a teardown that hangs holding the GIL stops rosnode's watchdog
    thread too (seen once: rclpy's _logging_fini; run_stack then failed with "node died: lc_maneuver (exit -9)").
    A process that wrote its stats after the SIGINT and then hangs is killed after the timeout and counts as
    stopped cleanly, with a line saying so; one that never wrote them is a death by SIGKILL, as before."""
    from lc_run.process import Graph
    g = Graph(tmp_path, dict(os.environ))
    hang = ("import signal, sys, time, pathlib\nsignal.signal(signal.SIGINT, lambda *a: None)\n"
            "print('up', flush=True)\ntime.sleep(0.5)\n"
            "if sys.argv[1] == 'done':\n    pathlib.Path(sys.argv[2]).mkdir(exist_ok=True)\n"
            "    pathlib.Path(sys.argv[2], sys.argv[3] + '.json').write_text('{}')\ntime.sleep(60)\n")
    for name, how in (("worker", "done"), ("stuck", "never")):
        g.procs[name] = subprocess.Popen([sys.executable, "-c", hang, how, str(tmp_path / "stats"), name],
                                         stdout=subprocess.PIPE, text=True)
        assert g.procs[name].stdout.readline() == "up\n"
    g.stop("worker", "stuck", timeout=2.0)
    assert g.exited() == {"worker": 0, "stuck": -signal.SIGKILL}
    err = capsys.readouterr().err
    assert "worker: killed 2 s after SIGINT in its DDS teardown; its work was done" in err and "stuck:" not in err
