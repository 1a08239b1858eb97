"""``python -m formations`` (and the ``delaunay-formations`` script): see formations.cli."""

from __future__ import annotations

import sys

from formations.cli import main

__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
