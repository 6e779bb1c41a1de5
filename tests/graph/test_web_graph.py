"""The process-starting tests of test_web.py (tests/unit/lc_web/test_web.py has the rest)."""
from __future__ import annotations


import pytest



def _cli(script, *args, timeout=60):
    import subprocess
    import sys

    from harness import REPO
    return subprocess.run([sys.executable, str(REPO / "bringup" / script), *args], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)


@pytest.mark.parametrize("args, says", [
    (("--scenario", "no_such_scenario"), "no such scenario file"),
    (("--port", "70000"), "not a TCP port"),
    (("--duration", "0.5"), "outside 1..3600"),
])
def test_drive_refuses_bad_arguments_before_anything_starts(args, says, tmp_path):
    r = _cli("drive.py", *args, "--out", str(tmp_path / "run"))
    assert r.returncode == 2 and says in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "run").exists()


def test_drive_refuses_a_port_in_use(tmp_path):
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        r = _cli("drive.py", "--port", str(s.getsockname()[1]), "--out", str(tmp_path / "run"))
    assert r.returncode == 2 and "in use on 127.0.0.1" in r.stderr


def test_a_person_scenario_is_refused_where_nobody_would_steer(tmp_path):
    import yaml

    from harness import REPO
    doc = yaml.safe_load((REPO / "bringup/scenarios/thesis_event3.yaml").read_text())
    doc["driver"] = {"lane_change": "person"}
    f = tmp_path / "person.yaml"
    f.write_text(yaml.safe_dump(doc))
    for script in ("run_highway.py", "run_headless.py"):
        r = _cli(script, "--scenario", str(f), "--out", str(tmp_path / script))
        assert r.returncode == 2 and "driver.lane_change: person" in r.stderr and "drive.py" in r.stderr, r.stderr


def test_view_refuses_what_is_not_a_bag(tmp_path):
    (tmp_path / "empty").mkdir()
    for path in (tmp_path / "empty", tmp_path / "nothing.mcap"):
        r = _cli("view.py", str(path))
        assert r.returncode == 2 and "not a bag" in r.stderr and "Traceback" not in r.stderr
