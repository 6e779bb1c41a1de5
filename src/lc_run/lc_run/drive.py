"""drive: a person drives a scenario in the browser while the system controls the speed and advises.

The scenario's driver model is replaced by the person (scenario ``driver: {lane_change: person}``, lc_sim.person):
the graph runs in lock-step paced to the wall clock (lc_sim's ``pace``: every tick waits for every answer and
lasts at least its 50 ms, so the bag replays exactly; a slow tick slows the drive instead of dropping a
command) with lc_web, the page's bridge, beside the controllers.  The page is
served on 127.0.0.1 only; the run starts (t = 0) when it connects.  Esc or "End the run" on the page, Ctrl-C
here, or the scenario's end finish the run with the usual run directory: the bag (which replays through the
nodes with replay_bag --through like any other), summary.json, report.png, and the scenario as it was
driven (scenario.yaml).  The scenario's ``expect`` block is dropped: a person is not a script.

Exit codes: those of run_highway (0 run complete, 1 collision or off the road, 2 bad input, 3 the graph did not
start); Ctrl-C ends the run as the page's quit does (not an interruption).
"""
from __future__ import annotations

import argparse
import signal
import socket
import sys
import threading
import time
from pathlib import Path

import yaml

from lc_sim import scenario as scn

from . import topology
from .config import BadInput, add_profile_arg, check_out, default_out, prepare, seed_arg
from .highway import run_graph
from .process import loopback_port_free

PAGE_WAIT_S = 600.0      # lc_sim waits this long for the page (its startup_timeout_s)


def _announce(port: int, line: str, timeout_s: float = PAGE_WAIT_S) -> None:
    """Print ``line`` (the URL) once lc_web's server accepts connections: a page opened on it never finds
    nothing there."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                print(line, flush=True)
                return
        except OSError:
            time.sleep(0.1)


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _bounded(kind: type, lo: float, hi: float, what: str):
    """An argparse type: a ``kind`` number within [lo, hi], else the reason."""
    def parse(text: str):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a {'whole number' if kind is int else 'number'}") \
                from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{v:g} is {what}")
        return v
    return parse


_port = _bounded(int, 0, 65535, "not a TCP port 0..65535")
_duration = _bounded(float, 1.0, 3600.0, "outside 1..3600 s")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="drive.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="thesis_event3", help="scenario NAME (bringup/scenarios) or PATH")
    ap.add_argument("--port", type=_port, default=8765, help="TCP port of the page on 127.0.0.1 (0: a free one)")
    ap.add_argument("--out", help="run directory (default runs/<scenario>-<timestamp>/)")
    ap.add_argument("--duration", type=_duration, help="seconds to drive (default: the scenario's duration_s)")
    ap.add_argument("--seed", type=seed_arg, default=-1, help="random seed 0..2^31-1 (default -1: the scenario's)")
    ap.add_argument("--no-mpc", action="store_true", help="without lc_mpc (lc_acc's fallback law in a change)")
    ap.add_argument("--quiet", action="store_true", help="print only the URL and the summary line")
    ap.add_argument("--executor", choices=("single", "events"), default="events", help="as run_highway's")
    add_profile_arg(ap, "regulation")
    return ap.parse_args(argv)


def person_scenario(name_or_path: str, duration_s: float | None) -> dict:
    """The scenario document with the person as the driver (and without its expectations)."""
    path = scn.resolve(name_or_path)
    if not path.is_file():
        raise BadInput(f"bad scenario: {path}: <file>: no such scenario file")
    try:
        doc = scn.read_yaml(path)
        scn.parse(doc, str(path))                  # refused as the scenario it is, before it is changed
    except scn.ScenarioError as exc:
        raise BadInput(f"bad scenario: {exc}") from None
    doc = dict(doc)
    doc["driver"] = {"lane_change": "person"}
    doc.pop("expect", None)
    if duration_s is not None:
        doc["duration_s"] = duration_s
    doc["description"] = f"{doc.get('description', '')} (driven by a person, bringup/drive.py)".strip()
    return doc


def main(argv: list[str] | None = None) -> int:
    signal.signal(signal.SIGINT, signal.default_int_handler)
    args = parse_args(argv)
    try:
        import aiohttp  # noqa: F401 - the page's server (lc_web); an optional extra
    except ImportError:
        print("drive: the page needs the web extra: pip install -e '.[web]'", file=sys.stderr)
        return 2
    try:
        doc = person_scenario(args.scenario, args.duration)
    except BadInput as exc:
        print(f"drive: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(str(doc.get("name", Path(args.scenario).stem)))
    bad = check_out(out)
    if bad:
        print(f"drive: {bad}", file=sys.stderr)
        return 2
    port = free_port() if args.port == 0 else args.port
    if not loopback_port_free(port, socket.SOCK_STREAM):
        print(f"drive: --port {port}: in use on 127.0.0.1 (another drive.py or view.py?); try --port 0",
              file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    path = out / "scenario.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    try:
        sc, sim, acc, shared = prepare(str(path), person=True, profile=args.profile)
    except BadInput as exc:
        print(f"drive: {exc}", file=sys.stderr)
        return 2
    announce = threading.Thread(target=_announce, args=(port, f"drive: open http://127.0.0.1:{port}/ in a browser: "
                                                          f"{sc.name} ({sc.duration_s:g} s) starts when the page "
                                                          "connects; Esc on the page or Ctrl-C here ends it"),
                                daemon=True)
    announce.start()
    opts = argparse.Namespace(realtime=False, no_record=False, seed=args.seed, quiet=args.quiet,
                              executor=args.executor, sumo_gui=False, no_mpc=args.no_mpc)
    extra = [(topology.WEB, {"port": port, "tick_s": sim.tick_s})]
    return run_graph(sc, sim, acc, shared, out, opts, prog="drive", extra=extra,
                     sim_overrides={"startup_timeout_s": PAGE_WAIT_S, "pace": True}, ctrl_c_ends=True)


if __name__ == "__main__":
    sys.exit(main())
