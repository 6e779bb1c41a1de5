"""Running many: batches of documents on Ray (a local instance with K workers, or a cluster), or in this
process one after the other (bench_sweep's baseline); the rows ordered by run whatever the workers."""
from __future__ import annotations

import sys
import time

from .row import run_one


# -- running many (Ray) ---------------------------------------------------------------------------
class Runner:
    """Runs batches of documents on Ray and reports progress (runs/s, failures so far) on stderr."""

    def __init__(self, workers: int, address: str | None, quiet: bool = False):
        try:
            import ray
        except ImportError:
            raise RuntimeError("Ray is not installed: pip install -e '.[sweep]'") from None
        self.ray, self.quiet = ray, quiet
        if address:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        else:
            # a local instance on this machine only: 127.0.0.1, no dashboard
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False,
                     _node_ip_address="127.0.0.1", object_store_memory=200 * 1024 * 1024)
        self.remote = ray.remote(num_cpus=1, max_retries=0)(run_one)
        self.done = self.failures = 0
        self.t0 = time.perf_counter()

    def run(self, items: list[tuple[int, dict, dict]], failure: dict, total: int | None = None) -> list[dict]:
        ray = self.ray
        pending = [self.remote.remote(i, doc, drawn, failure) for i, doc, drawn in items]
        rows = []
        last = 0.0
        while pending:
            ready, pending = ray.wait(pending, num_returns=min(len(pending), 8), timeout=1.0)
            for r in ray.get(ready):
                rows.append(r)
                self.done += 1
                self.failures += r["failure"]
            now = time.perf_counter()
            # on a terminal one line, redrawn; in a log a line every 10 s
            every = 0.5 if sys.stderr.isatty() else 10.0
            if not self.quiet and (now - last > every or not pending):
                last = now
                rate = self.done / max(now - self.t0, 1e-9)
                of = f"/{total}" if total else ""
                tty = sys.stderr.isatty()
                print(f"{chr(13) if tty else ''}sweep: {self.done}{of} runs, {rate:.2f} runs/s, {self.failures} "
                      "failures", end="" if pending and tty else "\n", file=sys.stderr, flush=True)
        return sorted(rows, key=lambda r: r["run"])

    def close(self) -> None:
        self.ray.shutdown()


class LocalRunner:
    """The same runs in this process, one after the other, without Ray (bench_sweep's baseline)."""

    def run(self, items: list[tuple[int, dict, dict]], failure: dict, total: int | None = None) -> list[dict]:
        return [run_one(i, doc, drawn, failure) for i, doc, drawn in items]

    def close(self) -> None:
        pass
