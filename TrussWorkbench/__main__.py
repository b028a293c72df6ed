"""``python3 -m TrussWorkbench solve|run|demo ...`` (see TrussWorkbench/cli/commands.py)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
