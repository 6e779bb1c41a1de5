#!/usr/bin/env python3
"""sha256 of the /control/cmd and /sim/ground_truth streams of catalogue runs, graph and headless --record.

A refactoring that must not move a bit (issue 27) is checked by running this before and after: the hashes
are over each topic's messages in log order, per topic (so the interleaving of two topics that share a log
time, which depends on which the recorder received first, does not enter).  Each message is hashed by its
fields (``repr`` of the deserialized message: every float exactly, the cloud's bytes), not by its CDR bytes:
the headless engine's serializer leaves the CDR alignment padding uninitialised, so two identical headless
runs differ in those bytes (seen: the two bytes after ``base_link``'s terminator), not in any value.  The bag is read with
the mcap library directly, not with the project's own reader, so the check does not depend on the code it
checks.  Last line: one JSON object {scenario: {graph|headless: {topic: sha256}}}.

    python bench/bag_hashes.py [--scenarios thesis_ch2,thesis_event3,cut_in,platoon,sumo_cutins]
"""
from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from geometry_msgs.msg import WrenchStamped
from mcap.reader import make_reader
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import PointCloud2

ROOT = Path(__file__).resolve().parents[1]
TOPICS = ("/control/cmd", "/sim/ground_truth")
TYPES = {"/control/cmd": WrenchStamped, "/sim/ground_truth": PointCloud2}
DEFAULT = "thesis_ch2,thesis_event3,cut_in,platoon,sumo_cutins"


def topic_hashes(bag_dir: Path) -> dict:
    (mcap,) = sorted(bag_dir.glob("*.mcap"))
    digests = {t: hashlib.sha256() for t in TOPICS}
    counts = dict.fromkeys(TOPICS, 0)
    with open(mcap, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(topics=list(TOPICS), log_time_order=True):
            msg = deserialize_message(message.data, TYPES[channel.topic])
            digests[channel.topic].update(repr(msg).encode())
            counts[channel.topic] += 1
    return {t: f"{digests[t].hexdigest()} ({counts[t]} messages)" for t in TOPICS}


def run(script: str, scenario: str, out: Path, *extra: str) -> Path:
    cmd = [sys.executable, str(ROOT / "bringup" / script), "--scenario", scenario, "--out", str(out), *extra]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode not in (0, 1):      # 1: a failed expectation still writes its bag
        sys.exit(f"{' '.join(cmd)} exited {done.returncode}:\n{done.stderr[-2000:]}")
    return out / "bag"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", default=DEFAULT, help=f"comma-separated catalogue names (default {DEFAULT})")
    ap.add_argument("--engines", default="graph,headless", help="graph, headless or both (default)")
    args = ap.parse_args()
    result = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.scenarios.split(","):
            result[name] = {}
            if "graph" in args.engines:
                result[name]["graph"] = topic_hashes(run("run_highway.py", name, Path(tmp) / f"{name}-graph", "--quiet"))
            if "headless" in args.engines:
                result[name]["headless"] = topic_hashes(run("run_headless.py", name, Path(tmp) / f"{name}-headless",
                                                            "--record"))
            print(name, result[name], flush=True)
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
