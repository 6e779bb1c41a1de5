"""A run's results: summary.json, report.png and the headline line, the same for every way of running."""
from __future__ import annotations

import json
from pathlib import Path


def write_results(out: Path, sc, acc, series: dict | None, summary: dict, prog: str,
                  report: bool = True) -> int:
    """summary.json and, with a series and ``report``, report.png; prints the headline; the exit code."""
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    if report and summary["series_ok"]:
        from .report import write_report
        write_report(series, out / "report.png", sc, summary, time_gap_s=acc.time_gap_s,
                     accel_bounds_mps2=(acc.a_max_mps2, acc.a_min_mps2))
    code = summary["exit_code"]
    print(f"{prog}: {summary['headline']} (exit {code}); {out}")
    return code
