#!/usr/bin/env python3
"""Sweep a scenario family with the headless engine on Ray; see --help and docs/scenarios.md."""
import sys

from lc_sweep.cli import main

if __name__ == "__main__":
    sys.exit(main())
