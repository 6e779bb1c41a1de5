"""Deprecated: the former bringup package, split by job into lc_run, lc_record and lc_sweep (issue 27).

Kept for one release as a thin alias so that code written against it still imports: ``lc_bringup.<module>`` is
the module that now holds that job (``lc_bringup.launch`` -> ``lc_run.highway``, ``lc_bringup.bag`` ->
``lc_record.bag``, ``lc_bringup.sweep`` -> ``lc_sweep``, ...).  New code imports the new packages.
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

#: old module -> the module that holds it now
MOVED = {
    "launch": "lc_run.highway", "graph": "lc_run.topology", "headless": "lc_run.headless", "stack": "lc_run.stack",
    "drive": "lc_run.drive", "replay": "lc_run.replay", "through": "lc_run.through",
    "bag": "lc_record.bag", "recorder": "lc_record.recorder", "summary": "lc_record.summary",
    "lanechanges": "lc_record.lanechanges", "report": "lc_record.report", "report_lc": "lc_record.report_lc",
    "compare": "lc_record.compare", "family": "lc_sweep.family", "sweep": "lc_sweep",
}


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """``import lc_bringup.X`` gives the module that holds X now (the same module object)."""

    def find_spec(self, fullname, path=None, target=None):
        pkg, _, name = fullname.partition(".")
        if pkg == __name__ and name in MOVED:
            return importlib.util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec):
        return importlib.import_module(MOVED[spec.name.partition(".")[2]])

    def exec_module(self, module):
        pass


if not any(isinstance(f, _Alias) for f in sys.meta_path):
    sys.meta_path.insert(0, _Alias())
