"""Thin entry point: ``python cli.py ...`` is the same program as ``geomgen ...``."""
import sys

from geomgen.cli import main

if __name__ == "__main__":
    sys.exit(main())
