#!/usr/bin/env python3
"""Run one highway scenario in one process, without DDS (the same sessions as the node graph); see --help."""
import sys

from lc_run.headless import main

if __name__ == "__main__":
    sys.exit(main())
