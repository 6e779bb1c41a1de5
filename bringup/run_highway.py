#!/usr/bin/env python3
"""Run one highway scenario through the lc_* node graph; see --help and README.md."""
import sys

from lc_run.highway import main

if __name__ == "__main__":
    sys.exit(main())
