"""The shell the match reports (scripts/*_report.py, calibrate_*.py, goalie_replay, compare_runs,
fit_possession_value) share: their argument parser, the game logs their arguments name, the progress line
per match read, and one line and exit status 2 for input they cannot use, never a traceback.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TypeVar

from team.replay.outcomes import match_files_in

T = TypeVar("T")
TEAM = "DelaunayFC"


class ReportError(ValueError):
    """Input a report cannot use (no usable rows, a bad option): printed as one line after "PROG: error:"."""


def report_parser(doc: str | None, inputs: str = "dirs", team: bool = True) -> argparse.ArgumentParser:
    """A parser described by the docstring's first line, with the positional inputs ("dirs": match
    directories made with --log-dir; "matches": a match directory or an .rcg file) and --team."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0] if doc else None)
    if inputs == "dirs":
        ap.add_argument("dirs", nargs="+", metavar="DIR", help="match directory made with --log-dir")
    else:
        ap.add_argument(inputs, nargs="+", metavar="DIR_OR_RCG", help="match directory or .rcg file")
    if team:
        ap.add_argument("--team", default=TEAM, help=f"our team name (default {TEAM})")
    return ap


def rcg_paths(args: Sequence[str]) -> list[Path]:
    """The game logs the arguments name: a file itself, or a directory's .rcg files and those one level down
    (bench_play's half*/; an aborted half's dangling incomplete.rcg link left out); FileNotFoundError naming
    the argument that holds none."""
    out: list[Path] = []
    for arg in args:
        p = Path(arg)
        if p.is_dir():
            subdirs = sorted(q for q in p.iterdir() if q.is_dir())
            found = [rcg for d in (p, *subdirs) for rcg in match_files_in(d)]
            if not found:
                raise FileNotFoundError(f"{arg}: no .rcg in this directory or its subdirectories")
            out.extend(found)
        elif p.is_file():
            out.append(p)
        else:
            raise FileNotFoundError(f"{arg}: no such file or directory")
    return out


def reading(items: Sequence[T]) -> Iterator[T]:
    """The items, with "reading i/n: item" on stderr before each (a report over 10 halves takes minutes)."""
    for i, item in enumerate(items, 1):
        print(f"reading {i}/{len(items)}: {item}", file=sys.stderr)
        yield item


def run_report(prog: str, body: Callable[[], None]) -> int:
    """Run a report's body with warnings logged: 0 when it printed its tables, 2 with "PROG: error: ..." on
    stderr when its input is unusable (ValueError, which the log readers' LogError is, or OSError) or a
    picture cannot be drawn (the ``plot`` extra missing); a closed pipe (``| head``) ends it quietly."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    from formations.plot import PlotUnavailable

    try:
        body()
    except BrokenPipeError:
        sys.stderr.close()
    except (ValueError, OSError, PlotUnavailable) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0
