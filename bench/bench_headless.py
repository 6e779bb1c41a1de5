#!/usr/bin/env python3
"""The headless engine (issue 16) against the node graph, in the same run on this machine.

For each scenario: the graph through run_highway (lock-step, the default: recording on; its real-time factor is
lc_sim's, simulated time over the loop's wall time), then the headless engine in this process without a bag
(the sweeps' configuration) and with one (``--record``).  The ratio is headless RTF / graph RTF.  Then a
profile of one headless thesis_ch2: the CPU time of each node's steps and the functions that dominate.

Last stdout line: one JSON object {"scenarios": {name: {"graph_rtf", "headless_rtf", "headless_record_rtf",
"ratio", "node_cpu_s": {...}}}, "profile_top": [[function, tottime_s], ...]}.
"""
import cProfile
import io
import json
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = sys.argv[1:] or ["thesis_ch2", "event_03", "platoon"]


def graph_rtf(name: str) -> float:
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "run"
        subprocess.run([sys.executable, str(REPO / "bringup" / "run_highway.py"), "--scenario", name, "--out",
                        str(out), "--quiet"], check=True, capture_output=True, cwd=REPO)
        return json.loads((out / "summary.json").read_text())["real_time_factor"]


def headless_rtf(name: str, record: bool) -> tuple[float, dict]:
    from lc_run.headless import Engine
    with tempfile.TemporaryDirectory() as d:
        eng = Engine(name, record=Path(d) / "bag" if record else None)
        t0 = time.perf_counter()
        eng.run()
        wall = time.perf_counter() - t0
    return eng.world.t / wall, {n.name: round(n.cpu_s, 3) for n in eng.nodes}


def main() -> dict:
    res = {}
    for name in SCENARIOS:
        g = graph_rtf(name)
        h, cpu = headless_rtf(name, False)
        hr, _ = headless_rtf(name, True)
        res[name] = {"graph_rtf": round(g, 2), "headless_rtf": round(h, 1), "headless_record_rtf": round(hr, 1),
                     "ratio": round(h / g, 1), "node_cpu_s": cpu}
        print(name, res[name], file=sys.stderr)
    from lc_run.headless import Engine
    eng = Engine("thesis_ch2")
    prof = cProfile.Profile()
    prof.enable()
    eng.run()
    prof.disable()
    st = pstats.Stats(prof, stream=io.StringIO())
    top = sorted(((f"{Path(k[0]).name}:{k[1]}({k[2]})", v[2]) for k, v in st.stats.items()), key=lambda x: -x[1])[:12]
    return {"scenarios": res, "profile_top": [[n, round(t, 3)] for n, t in top]}


if __name__ == "__main__":
    print(json.dumps(main()))
