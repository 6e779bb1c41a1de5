"""view: the driver's page on a recording, with a time slider and play/pause (no Foxglove needed).

``python bringup/view.py runs/<run>/bag [--port P]`` reads the bag, decodes its messages with the contract and
builds the frames the live page would have shown (lc_web.scene, the same code), one per tick, with every
message of that tick in it; then serves the page on 127.0.0.1 until Ctrl-C.  The road comes from the run's
params/road.yaml (next to the bag), else from the ground truth's lanes.  A path that is not a bag is refused
(exit 2) before anything starts.
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
from pathlib import Path

from lc_common import contract as c

from .scene import TOPICS, Frames

TICK_S = 0.05


def road_of(bag: Path) -> tuple[int, float] | None:
    """(lanes, lane width) of the run the bag is in (its params/road.yaml), or None."""
    f = bag.parent / "params" / "road.yaml"
    if not f.is_file():
        return None
    from lc_common.params import build, load_yaml
    from lc_common.road import RoadParams
    doc = load_yaml(str(f), "/**")
    road = build(RoadParams, (doc or {}).get("road", {}), owner=str(f))
    return road.lanes, road.lane_width_m


def frames_of(messages, lanes: int | None = None, lane_width_m: float = 3.7, tick_s: float = TICK_S) -> list[dict]:
    """The frames of (topic, log time, message) triples in bag order: one per ground-truth tick, built once every
    message of that tick (its log time: the recorder writes a tick's messages at its stamp, in no set order
    among topics) is in.  A message the contract refuses is left out, as the nodes refuse it."""
    by_name = {t.name: t for t in TOPICS}
    frames: list[dict] = []
    builder: Frames | None = None
    group: list = []
    group_t = None

    def flush() -> None:
        nonlocal builder
        truth = next((sp for tp, sp in group if tp is c.TRUTH), None)
        if builder is None and truth is not None:
            n = lanes if lanes is not None else int(truth.objects["lane"].max()) + 1
            builder = Frames(max(n, 1), lane_width_m, tick_s)
        if builder is None:
            return
        for tp, sp in group:
            builder.add(tp, sp)
        if truth is not None:
            frames.append(builder.frame())

    for topic, t_log, msg in messages:
        t = by_name.get(topic)
        if t is None:
            continue
        try:
            sample = c.decoder(t)(msg)
        except c.Refused:
            continue
        if t_log != group_t:
            flush()
            group, group_t = [], t_log
        group.append((t, sample))
    flush()
    return frames


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="view.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("bag", help="a run's bag directory (runs/<run>/bag) or its .mcap file")
    ap.add_argument("--port", type=int, default=8766, help="TCP port on 127.0.0.1 (0: a free one)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    bag = Path(args.bag)
    mcaps = sorted(bag.glob("*.mcap")) if bag.is_dir() else ([bag] if bag.suffix == ".mcap" and bag.is_file() else [])
    if not mcaps:
        print(f"view: {bag}: not a bag (a directory with an .mcap file, or an .mcap file)", file=sys.stderr)
        return 2
    if not 0 <= args.port <= 65535:
        print(f"view: --port {args.port}: not a TCP port 0..65535", file=sys.stderr)
        return 2
    try:
        from .server import PageServer
    except ImportError:
        print("view: the page needs the web extra: pip install -e '.[web]'", file=sys.stderr)
        return 2
    from lc_record.bag import read_bag
    bag_dir = bag if bag.is_dir() else bag.parent
    try:
        road = road_of(bag_dir)
    except Exception as exc:  # noqa: BLE001 - a damaged params file: fall back to the ground truth's lanes
        print(f"view: {bag_dir.parent / 'params' / 'road.yaml'}: {exc}; the lanes come from the ground truth",
              file=sys.stderr)
        road = None
    try:
        frames = frames_of(read_bag(str(bag), {t.name for t in TOPICS}),
                           *(road if road is not None else (None, 3.7)))
    except Exception as exc:  # noqa: BLE001 - an unreadable bag is refused, not a traceback
        print(f"view: {bag}: cannot read the bag: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    if not frames:
        print(f"view: {bag}: no /sim/ground_truth in the bag: nothing to show", file=sys.stderr)
        return 2
    server = PageServer(args.port, {"mode": "view", "title": bag_dir.parent.name, "road": frames[0]["road"]},
                        frames=frames)
    try:
        url = server.start()
    except OSError as exc:
        print(f"view: --port {args.port}: {exc}", file=sys.stderr)
        return 2
    print(f"view: {len(frames)} frames ({frames[0]['t']:g}-{frames[-1]['t']:g} s) at {url} (Ctrl-C ends)", flush=True)
    done = threading.Event()
    signal.signal(signal.SIGINT, lambda *a: done.set())
    signal.signal(signal.SIGTERM, lambda *a: done.set())
    done.wait()
    server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
