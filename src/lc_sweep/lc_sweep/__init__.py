"""Scenario sweeps (bringup/sweep.py): families of scenarios, one row per run built in one place, failures by
kind, Ray runner, the search for failures, statistics, plots and the command line.

    family   the family files (bringup/families): distributions over a base scenario's keys
    row      one run through the headless engine -> its row
    failures what makes a row a failure, of which kind
    runner   Ray (local or a cluster) or in-process
    search   the cross-entropy search for failures
    stats    rates, bounds, aggregates
    plot     sweep.png
    cli      bringup/sweep.py
"""
from __future__ import annotations

from .failures import DEFAULT_FAILURE, HANDED_TOLERANCE_S, envelope, failure_kinds, handed_gap, invalid, limits, margin
from .row import outcome, probe, run_one
from .runner import LocalRunner, Runner
from .search import search
from .stats import aggregates, kinds_count, upper_bound
from .cli import main, write_failures, write_table

__all__ = ["DEFAULT_FAILURE", "HANDED_TOLERANCE_S", "LocalRunner", "Runner", "aggregates", "envelope",
           "failure_kinds", "handed_gap", "invalid", "kinds_count", "limits", "main", "margin", "outcome", "probe",
           "run_one", "search", "upper_bound", "write_failures", "write_table"]
