"""replay_bag: republish a recorded bag on its original topics, /clock included.

Messages go out as the serialized CDR bytes stored in the MCAP (no decoding), paced by
their log times divided by --rate, so any node started with use_sim_time (or a real
vehicle stack) can be driven from a recording.  A topic whose type is not installed here
(a foreign bag) is skipped with a warning.  --loop starts over at the end.
Runs on the shipped loopback DDS profile and the ROS domain of the environment.

``--through lc_perception,lc_maneuver,...`` instead feeds the recorded inputs to fresh
instances of those nodes in lock-step and compares their outputs with the recorded
ones (exit 1 on a difference): see :mod:`lc_run.through`.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from mcap.exceptions import McapError
from mcap.reader import make_reader

from lc_common.contract import QOS_PUB
from lc_common.rosnode import ros_environment

from lc_common import contract as c

from lc_record.bag import UnknownType, mcap_file, msg_class

SKIP = {c.READY.name, c.RECORDER_PROGRESS.name, c.ROSOUT}  # the recording run's own plumbing


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="replay_bag.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("bag", help="rosbag2 directory (or .mcap file) written by run_highway.py")
    ap.add_argument("--rate", type=float, default=1.0, help="playback speed factor (default 1.0)")
    ap.add_argument("--loop", action="store_true", help="start over at the end")
    ap.add_argument("--delay", type=float, default=1.0,
                    help="wall-clock wait before the first message, so that subscribers can match (default 1 s)")
    ap.add_argument("--topics", help="comma-separated topics to replay (default: all but plumbing)")
    ap.add_argument("--through", metavar="NODES",
                    help="comma-separated nodes (lc_perception, lc_maneuver, lc_planner, lc_mpc, lc_acc): run fresh "
                         "ones on the recorded inputs, compare their outputs with the recorded; exit 1 on a difference")
    ap.add_argument("--atol", type=float, default=1e-6, help="--through: absolute tolerance (default 1e-6)")
    ap.add_argument("--rtol", type=float, default=1e-6, help="--through: relative tolerance (default 1e-6)")
    ap.add_argument("--timeout-s", type=float, default=10.0,
                    help="--through: wall-clock wait for the answer to one tick (default 10 s)")
    ap.add_argument("--out", help="--through: directory for the nodes' logs and stats (default: a temp dir)")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    a = parse_args(argv)
    if a.through is not None:
        if a.loop or a.topics or a.rate != 1.0:
            print("replay_bag: --through runs in lock-step: --rate, --loop and --topics do not apply", file=sys.stderr)
            return 2
        if not (a.atol >= 0 and a.rtol >= 0 and a.timeout_s > 0):
            print("replay_bag: --atol and --rtol must be >= 0, --timeout-s > 0", file=sys.stderr)
            return 2
        from .through import run
        return run(a.bag, a.through, a.atol, a.rtol, a.timeout_s, a.out)
    if not a.rate > 0 or not 0 <= a.delay <= 3600:
        print("replay_bag: --rate must be > 0 and --delay 0..3600 s", file=sys.stderr)
        return 2
    try:
        f = mcap_file(Path(a.bag))
        with open(f, "rb") as fh:
            summary = make_reader(fh).get_summary()
    except (OSError, ValueError, McapError) as exc:
        print(f"replay_bag: cannot read {a.bag}: {exc}", file=sys.stderr)
        return 2
    if summary is None:
        print(f"replay_bag: cannot read {a.bag}: the MCAP has no summary (an unfinished recording: run_highway "
              f"salvages those)", file=sys.stderr)
        return 2
    classes = {}
    for ch in summary.channels.values():
        try:
            classes[ch.id] = msg_class(summary.schemas[ch.schema_id].name if ch.schema_id in summary.schemas
                                       else "")
        except UnknownType as exc:
            print(f"replay_bag: skipping {ch.topic}: {exc}", file=sys.stderr)
    wanted = set(a.topics.split(",")) if a.topics else None
    for k, v in ros_environment().items():
        os.environ.setdefault(k, v)
    import rclpy
    rclpy.init()
    node = rclpy.create_node("lc_replay")
    pubs = {}
    for ch in summary.channels.values():
        if ch.topic in SKIP or (wanted and ch.topic not in wanted) or ch.id not in classes:
            continue
        pubs[ch.id] = node.create_publisher(classes[ch.id], ch.topic, QOS_PUB)
    count, code = 0, 0
    try:
        time.sleep(a.delay)
        while True:
            t_wall0 = t_log0 = None
            with open(f, "rb") as fh:
                for _, channel, message in make_reader(fh).iter_messages(log_time_order=True):
                    pub = pubs.get(channel.id)
                    if pub is None:
                        continue
                    if t_log0 is None:
                        t_wall0, t_log0 = time.monotonic(), message.log_time
                    due = t_wall0 + (message.log_time - t_log0) * 1e-9 / a.rate
                    delay = due - time.monotonic()
                    if delay > 0:
                        time.sleep(delay)
                    pub.publish(message.data)   # serialized CDR, as recorded
                    count += 1
            if not a.loop:
                break
    except KeyboardInterrupt:
        pass
    except McapError as exc:     # damaged after its summary: what came before it was sent
        print(f"replay_bag: {f}: {exc}", file=sys.stderr)
        code = 2
    finally:
        # the publishers keep their history (transient-local): let a reader that matched late take it
        from rclpy.duration import Duration
        deadline = time.monotonic() + 5.0
        for pub in pubs.values():
            left = deadline - time.monotonic()
            if left <= 0 or not rclpy.ok():
                break
            pub.wait_for_all_acked(Duration(seconds=left))
        print(f"replay_bag: {count} messages on {len(pubs)} topics", file=sys.stderr)
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
