#!/usr/bin/env python3
"""Run the controller nodes for a vehicle or another simulator (no lc_sim); see --help and docs/interfaces.md."""
import sys

from lc_run.stack import main

if __name__ == "__main__":
    sys.exit(main())
