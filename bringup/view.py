#!/usr/bin/env python3
"""The driver's page on a recorded run (a time slider, play/pause); see --help."""
import sys

from lc_web.view import main

if __name__ == "__main__":
    sys.exit(main())
