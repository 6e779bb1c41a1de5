#!/usr/bin/env python3
"""Lock-step real-time factor of a scenario through the full graph, and the plant's step time.

Last stdout line: one JSON object {"scenario", "executor", "realtime", "rtf", "sim_s",
"wall_s", "step_ms", "late_answers", "messages_per_s", "cpu_s" (per node process,
start-up included), "latency_ms" (sensor-to-command: lc_sim sends a tick -> /control/cmd
of that stamp back, wall clock; p50/p99/max)}.  ``--realtime`` paces the run to the wall
clock (the latency a vehicle would see); ``--executor events`` runs every node on rclpy's
EventsExecutor.  Not a test: numbers depend on the machine.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def plant_step_ms(scenario: str, n: int = 5000) -> float:
    from lc_common.vehicle import VehicleParams
    from lc_sim import scenario as scn
    from lc_sim.world import World
    sc = scn.load(scenario)
    w = World(sc, VehicleParams(), "bicycle", 0)
    t0 = time.perf_counter()
    for _ in range(min(n, w.n_steps)):
        w.step(25.0 * w.s[3])
    return (time.perf_counter() - t0) / min(n, w.n_steps) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default="thesis_ch2")
    ap.add_argument("--no-record", action="store_true")
    ap.add_argument("--realtime", action="store_true")
    ap.add_argument("--executor", choices=("single", "events"), default="events")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        cmd = [sys.executable, str(REPO / "bringup" / "run_highway.py"), "--scenario", args.scenario,
               "--out", str(out), "--quiet", "--executor", args.executor] + (["--no-record"] if args.no_record else [])
        cmd += ["--realtime"] if args.realtime else []
        proc = subprocess.run(cmd, capture_output=True, text=True)
        print(proc.stdout.strip())
        s = json.loads((out / "summary.json").read_text())
    recorded = sum(v["recorded"] or 0 for v in s["message_counts"].values())
    result = {"scenario": s["scenario"], "executor": args.executor, "realtime": args.realtime,
              "rtf": s["real_time_factor"], "sim_s": s["sim_duration_s"],
              "wall_s": s["sim_wall_time_s"], "total_wall_s": s["wall_time_s"],
              "step_ms": plant_step_ms(args.scenario), "late_answers": s["late_answers"],
              "messages_recorded": recorded,
              "messages_per_s": recorded / s["sim_wall_time_s"] if s["sim_wall_time_s"] else None,
              "cpu_s": s.get("cpu_s"), "latency_ms": s.get("latency_ms"), "exit_code": proc.returncode}
    print(json.dumps(result))


if __name__ == "__main__":
    main()
