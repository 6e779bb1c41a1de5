"""Process control of a graph run: one child process per node, a free ROS domain per run.

Every node is its own process (``python -m <module> --ros-args ...``) in its own session, so a Ctrl-C reaches
only the launcher, which then stops the graph in order: the simulator first (it publishes its final state), the
controllers, and the recorder last (it drains what is in flight and closes the bag).  Children get SIGTERM if
the launcher dies (PR_SET_PDEATHSIG), so no orphan is left.
"""
from __future__ import annotations

import ctypes
import fcntl
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import topology
from .config import ros_value


DOMAIN_LOCK_DIR = Path(tempfile.gettempdir()) / "lc_highway_domains"


STOP_TIMEOUT_S = 15.0


def _pdeathsig() -> None:  # runs in the child between fork and exec
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def loopback_port_free(port: int, kind: int = socket.SOCK_DGRAM) -> bool:
    """``port`` (UDP, or TCP with ``kind`` SOCK_STREAM) can be bound on 127.0.0.1."""
    with socket.socket(socket.AF_INET, kind) as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def _domain_port_free(domain: int) -> bool:
    """Fast DDS unicast metatraffic port of participant 0 in ``domain`` is free on loopback."""
    return loopback_port_free(7400 + 250 * domain + 10)


def claim_domain() -> tuple[int, object | None]:
    """ROS_DOMAIN_ID from the environment, or a free one held by a lock file for this run."""
    if os.environ.get("ROS_DOMAIN_ID"):
        raw = os.environ["ROS_DOMAIN_ID"]
        if not (raw.isdigit() and 0 <= int(raw) <= 232):
            raise ValueError(f"ROS_DOMAIN_ID={raw[:20]!r}: must be a whole number 0..232")
        return int(raw), None
    DOMAIN_LOCK_DIR.mkdir(exist_ok=True)
    start = random.SystemRandom().randrange(1, 101)
    for i in range(100):
        d = 1 + (start + i) % 100
        fh = open(DOMAIN_LOCK_DIR / f"{d}.lock", "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        if _domain_port_free(d):
            return d, fh
        fh.close()
    raise RuntimeError("no free ROS domain in 1..100")


class Graph:
    """The child processes of one run."""

    def __init__(self, out: Path, env: dict[str, str]):
        self.out, self.env = out, env
        self.procs: dict[str, subprocess.Popen] = {}
        self.killed_in_teardown: set[str] = set()   # killed after SIGINT, but their work was done (stats written)
        (out / "logs").mkdir(parents=True, exist_ok=True)

    def start(self, spec: topology.NodeSpec, overrides: dict[str, object], shared: dict[str, Path] | None = None,
              params_dir: Path | None = None) -> None:
        """``shared``: the files of the shared descriptions (road, vehicle) this run uses; ``params_dir``: where
        the node's params file is (default bringup/params)."""
        cmd = [sys.executable, "-m", spec.module, "--ros-args"]
        params_file = spec.params_file if params_dir is None else params_dir / spec.params_file.name
        if params_file.exists():
            cmd += ["--params-file", str(params_file)]
        files = {"road": topology.ROAD_PARAMS, "vehicle": topology.VEHICLE_PARAMS} | (shared or {})
        for name in spec.shared:
            cmd += ["--params-file", str(files[name])]
        for k, v in overrides.items():
            cmd += ["-p", f"{k}:={ros_value(v)}"]
        log = open(self.out / "logs" / f"{spec.name}.log", "w")
        self.procs[spec.name] = subprocess.Popen(cmd, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                                 stdin=subprocess.DEVNULL, start_new_session=True,
                                                 preexec_fn=_pdeathsig)

    def stop(self, *names: str, timeout: float = STOP_TIMEOUT_S) -> int | None:
        """SIGINT to all ``names`` at once, then wait for each (SIGKILL after ``timeout``)."""
        named = [(n, self.procs[n]) for n in names if n in self.procs]
        t_sigint = time.time()
        for _, p in named:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        end = time.monotonic() + timeout
        for n, p in named:
            try:
                p.wait(max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
                if self._work_done(n, t_sigint):
                    # its stats were written after the SIGINT, so only DDS's teardown was left: a hang there
                    # that holds the GIL stops rosnode's own watchdog thread too (seen once: rclpy's
                    # _logging_fini); nothing is lost, the log has the stacks
                    self.killed_in_teardown.add(n)
                    print(f"{n}: killed {timeout:g} s after SIGINT in its DDS teardown; its work was done (stats "
                          f"written), so it counts as stopped cleanly; its log has the stacks", file=sys.stderr)
        return self.exited().get(named[-1][0]) if named else None

    def _work_done(self, name: str, t_sigint: float) -> bool:
        """``name`` wrote its stats (LcNode.finish, after every sample was acknowledged) since ``t_sigint``."""
        f = self.out / "stats" / f"{name}.json"
        try:
            return f.stat().st_mtime >= t_sigint - 1.0
        except OSError:
            return False

    def shutdown(self, controllers) -> None:
        """The end of a run: the controllers (SIGINT, all at once), then the recorder (it drains what is in
        flight), then SIGKILL for anything left."""
        self.stop(*(c.name for c in controllers))
        self.stop(topology.RECORDER.name)
        self.kill_all()

    def exited(self) -> dict[str, int]:
        return {n: 0 if n in self.killed_in_teardown else p.returncode for n, p in self.procs.items()
                if p.poll() is not None}

    def kill_all(self) -> None:
        for p in self.procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
