"""Small pieces every team process (player, coach) shares: its log handler and signal handling."""

from __future__ import annotations

import logging
import signal
import sys
from pathlib import Path


def setup_logging(level: str, log_dir: str | None, name: str) -> None:
    """Route the root logger to ``LOG_DIR/NAME.log`` (or stderr), each line tagged with ``name``.

    Raises ValueError naming the level when it is not a logging level, so a CLI can report one line.
    """
    lvl = getattr(logging, str(level).upper(), None)
    if not isinstance(lvl, int):
        raise ValueError(f"--log-level: unknown level {level!r}")
    root = logging.getLogger()
    for h in list(root.handlers):
        root.removeHandler(h)
    if log_dir:
        Path(log_dir).mkdir(parents=True, exist_ok=True)
        handler: logging.Handler = logging.FileHandler(Path(log_dir) / f"{name}.log", mode="w")
    else:
        handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(f"%(asctime)s {name} %(levelname)s %(name)s: %(message)s"))
    root.addHandler(handler)
    root.setLevel(lvl)


def _interrupt(signum: int, frame: object) -> None:
    """Raise KeyboardInterrupt for the first signal only, then ignore SIGINT/SIGTERM.

    A second signal (the launcher's SIGTERM after its SIGINT, on a loaded machine) must not cut the
    clean-up short: it would stop the (bye) in the player's ``finally``. SIGKILL stays the hard stop.
    """
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


def stop_on_signals() -> None:
    """Turn the first SIGTERM or SIGINT into KeyboardInterrupt (even where SIGINT was ignored at start)."""
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)
