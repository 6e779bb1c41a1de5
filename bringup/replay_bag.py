#!/usr/bin/env python3
"""Republish a recorded bag on its original topics with /clock; see --help."""
import sys

from lc_run.replay import main

if __name__ == "__main__":
    sys.exit(main())
