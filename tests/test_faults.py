"""Issue 8's faults through the real processes: the ego stays collision-free and every
fault shows in /diagnostics counts and summary.json."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import REPO, RUN_HIGHWAY, run_highway, summary_of

pytestmark = pytest.mark.graph


def _pid_of(module: str, out: Path) -> int | None:
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if module in cmd and str(out) in cmd:
                return int(d.name)
    return None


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
    pid = _pid_of("lc_mpc.node", out)
    assert pid is not None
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
    proc = run_highway("--scenario", str(path), "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, s["headline"]
    refused = s["diagnostics"]["lc_perception"]["bad_objects"]
    assert 30 < refused < 200                            # ~ 1 - 0.9^2 of 501 frames with 2 vehicles
    assert s["metrics"]["acc_states"][-1] == "FOLLOW" and s["metrics"]["min_gap_m"] > 20.0
