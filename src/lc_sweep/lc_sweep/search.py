"""The search for failures: falsification by the cross-entropy method over a family's continuous parameters."""
from __future__ import annotations

import numpy as np


# -- the search for failures (cross-entropy method) ------------------------------------------------
def search(fam, n: int, seed: int, runner, elite_frac: float = 0.2) -> tuple[list[dict], dict, dict]:
    """Falsification by the cross-entropy method over the family's continuous parameters: batches drawn from a
    Gaussian on [0, 1]^d (mapped to each parameter's range), the robustness margin (min TTC and min time gap
    relative to their thresholds; a collision is -1) of each run, and the Gaussian refitted to the lowest
    ``elite_frac`` of the runs so far.  ``n`` runs in all; the first failure's run number is reported.
    Returns the rows, the figures and the documents by run number (runs 100000 on)."""
    space = fam.continuous()
    keys = list(space)
    lo = np.array([space[k][0] for k in keys], dtype=float)
    hi = np.array([space[k][1] for k in keys], dtype=float)
    rng = np.random.default_rng([seed, 0xCE])
    mu, sd = np.full(len(keys), 0.5), np.full(len(keys), 0.3)
    batch = max(8, n // 10)
    rows: list[dict] = []
    us: list[np.ndarray] = []
    by_run: dict[int, dict] = {}
    first = None
    it = 0
    while len(rows) < n:
        k = min(batch, n - len(rows))
        u = np.clip(rng.normal(mu, sd, size=(k, len(keys))), 0.0, 1.0)
        fixed = [{key: float(lo[j] + u[i, j] * (hi[j] - lo[j])) for j, key in enumerate(keys)} for i in range(k)]
        docs = fam.sample(k, seed, start=100000 + len(rows), fixed=fixed)
        items = [(100000 + len(rows) + i, doc, drawn) for i, (doc, drawn) in enumerate(docs)]
        by_run.update({i: doc for i, doc, _ in items})
        got = runner.run(items, fam.failure, total=None)
        for i, r in enumerate(got):
            r["search_iteration"] = it
            if r["failure"] and first is None:
                first = len(rows) + i + 1
        rows += got
        us += list(u)
        m = np.array([r["margin"] for r in rows])
        elite = np.argsort(m, kind="stable")[: max(2, int(elite_frac * len(rows)))]
        U = np.array(us)[elite]
        mu, sd = U.mean(axis=0), np.maximum(U.std(axis=0), 0.02)
        it += 1
    return rows, {"method": "cross-entropy", "runs": len(rows), "batch": batch, "iterations": it,
                  "first_failure_run": first, "failures": int(sum(r["failure"] for r in rows)),
                  "least_margin": float(min(r["margin"] for r in rows)),
                  "parameters": keys}, by_run
