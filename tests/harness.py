"""Shared test helpers (imported by tests of both layers: ``from harness import ...``).  Graph tests start the
real processes through bringup, which claims a free ROS domain per run and uses the shipped loopback-only DDS
profile."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


RUN_HIGHWAY = REPO / "bringup" / "run_highway.py"


def run_highway(*args: str, timeout: float = 300.0, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run bringup/run_highway.py as a user would; returns the completed process."""
    e = dict(os.environ)
    e.pop("ROS_DOMAIN_ID", None)  # let every run claim its own domain
    e.update(env or {})
    return subprocess.run([sys.executable, str(RUN_HIGHWAY), *args], capture_output=True, text=True,
                          timeout=timeout, env=e, cwd=REPO)


def pids_with(*parts: str, exclude: str | None = None) -> list[int]:
    """Processes whose command line contains every one of ``parts`` (and not ``exclude``), from /proc."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if all(p in cmd for p in parts) and not (exclude and exclude in cmd):
                pids.append(int(d.name))
    return pids


def summary_of(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())


def params_with(tmp_path: Path, file: str, old: str, new: str) -> Path:
    """A copy of bringup/params in ``tmp_path``/params with ``old`` replaced by ``new`` in ``file`` (which must hold
    it): a run with one shipped parameter changed (``Engine(..., params_dir=...)``)."""
    import shutil
    d = tmp_path / "params"
    shutil.copytree(REPO / "bringup" / "params", d)
    f = d / file
    text = f.read_text()
    assert old in text, (file, old)
    f.write_text(text.replace(old, new))
    return d


def commands_and_truth(pairs) -> tuple[dict, dict]:
    """/control/cmd force by tick and the ground-truth rows' bytes by tick, from (topic, message) pairs (a bag's
    messages, or the headless engine's, whose object lists may be in-process samples)."""
    from lc_common import contract as c
    forces, truth = {}, {}
    for topic, msg in pairs:
        if topic == c.CONTROL_CMD.name:
            cmd = msg.value if isinstance(msg, c.Passed) else c.decode_command(msg)
            forces[cmd.t_ns] = cmd.force_n
        elif topic == c.TRUTH.name:
            rows = msg.value if isinstance(msg, c.Passed) else c.decode_truth(msg)
            truth[rows.t_ns] = rows.objects.tobytes()
    return forces, truth


def assert_headless_equals_graph(scenario: str, run_dir: Path, profile: str | None = None) -> int:
    """Issue 16's proof that the headless engine is the same system: its /control/cmd force sequence and its
    ground truth equal the graph's run (``run_dir``'s bag) bit for bit.  Returns the number of ticks compared."""
    from lc_record.bag import read_bag
    from lc_run.headless import Engine
    eng = Engine(scenario, profile=profile)
    eng.run()
    h_force, h_truth = commands_and_truth((t, m) for t, _, m in eng.kept)
    g_force, g_truth = commands_and_truth((t, m) for t, _, m in read_bag(str(run_dir / "bag"),
                                                                        {"/control/cmd", "/sim/ground_truth"}))
    assert sorted(h_force) == sorted(g_force), "the two answered different ticks"
    diff = [t for t in sorted(g_force) if g_force[t] != h_force[t]]
    assert not diff, f"force differs from t = {diff[0] * 1e-9:.2f} s: graph {g_force[diff[0]]!r}, " \
                     f"headless {h_force[diff[0]]!r} ({len(diff)} ticks)"
    assert sorted(h_truth) == sorted(g_truth)
    diff = [t for t in sorted(g_truth) if g_truth[t] != h_truth[t]]
    assert not diff, f"ground truth differs from t = {diff[0] * 1e-9:.2f} s ({len(diff)} ticks)"
    return len(g_force)


def claim_own_domain():
    """A free ROS domain and its lock for a harness in this process, whatever ROS_DOMAIN_ID says: a harness must
    never share a domain with another test's run (claim_domain takes a set ROS_DOMAIN_ID as the user's choice)."""
    from lc_run.process import claim_domain
    ambient = os.environ.pop("ROS_DOMAIN_ID", None)
    try:
        return claim_domain()
    finally:
        if ambient is not None:
            os.environ["ROS_DOMAIN_ID"] = ambient


def shutdown_ros(node, rclpy, saved_env: dict) -> None:
    """The end of a harness's ROS side: its node and rclpy down, and os.environ back as it was before the harness
    pointed it at its domain (even when the teardown raises)."""
    try:
        node.destroy_node()
        rclpy.shutdown()
    finally:
        os.environ.clear()
        os.environ.update(saved_env)

