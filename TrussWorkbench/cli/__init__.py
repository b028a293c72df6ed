"""The command line, ``python3 -m TrussWorkbench solve | run | demo`` (``commands.py``)."""

from .commands import main  # noqa: F401
