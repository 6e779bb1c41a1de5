#!/usr/bin/env python3
"""Drive a scenario yourself in the browser while the system controls the speed and advises; see --help."""
import sys

from lc_run.drive import main

if __name__ == "__main__":
    sys.exit(main())
