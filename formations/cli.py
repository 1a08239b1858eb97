"""Command line for formation files: ``python -m formations {show,check,convert,plot}``.

Exit status: 0 ok, 1 when ``check`` found an error-level problem (so it can gate CI), 2 for bad input
(missing or malformed file, bad numbers, unknown subcommand or flag), always with one line on stderr.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from formations.model import METHODS, PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, Formation, FormationError

PROG = "python -m formations"


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr (usage is available with --help)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _pixels(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number of pixels: {text!r}") from None
    if not 50 <= value <= 10000:
        raise argparse.ArgumentTypeError(f"picture size {value} px is outside 50..10000")
    return value


def _load(path: str, mirror: bool = False) -> Formation:
    from formations.io import load

    return load(path, mirror=mirror)


# ------------------------------------------------------------------------------------------ show
def hull_area(formation: Formation) -> float:
    """Area (m^2) of the convex hull of the sample balls; 0 for fewer than 3 or collinear samples."""
    balls = np.asarray(formation.balls, dtype=float).reshape(-1, 2)
    if balls.shape[0] < 3:
        return 0.0
    from scipy.spatial import ConvexHull, QhullError

    try:
        return float(ConvexHull(balls).volume)  # in 2-D, "volume" is the area
    except QhullError:
        return 0.0


def _cmd_show(args: argparse.Namespace) -> int:
    f = _load(args.file, args.mirror)
    print(f"file:    {args.file}")
    print(f"name:    {f.name}")
    print(f"method:  {f.method}" + (f"  options: {f.options}" if f.options else ""))
    if f.n_samples:
        pitch = 4 * PITCH_HALF_LENGTH * PITCH_HALF_WIDTH
        area = hull_area(f)
        line = f"samples: {f.n_samples}  hull area: {area:.1f} m^2 ({100 * area / pitch:.1f}% of the pitch)"
        if f.method == "delaunay":
            line += f"  triangles: {len(f.positioner().triangles)}"
        print(line)
    else:
        print("samples: 0")
    print()
    print(f"{'unum':>4}  {'name':<16} {'type':<4} {'side':<4} {'pair':>4}")
    for r in f.roles:
        print(f"{r.unum:>4}  {r.name:<16} {r.type:<4} {r.side:<4} {(r.pair or '-')!s:>4}")
    if f.sbsp:
        print()
        print(f"{'unum':>4}  {'home':>15} {'attraction':>12} {'x range':>15} {'y range':>15} behind")
        for j, p in enumerate(f.sbsp):
            print(
                f"{j + 1:>4}  {_pair(p.home, 15)} {_pair(p.attraction, 12)} {_pair(p.x_range, 15)} "
                f"{_pair(p.y_range, 15)} {'yes' if p.behind_ball else 'no'}"
            )
    if args.ball is not None:
        bx, by = args.ball
        pos = np.asarray(f.positions((bx, by)), dtype=float)
        print()
        print(f"positions for ball ({bx:g}, {by:g}):")
        for j, (x, y) in enumerate(pos):
            print(f"{j + 1:>4}  {f.roles[j].name:<16} {x:8.2f} {y:8.2f}")
    return 0


def _pair(v: tuple[float, float], width: int) -> str:
    return f"({v[0]:g}, {v[1]:g})".rjust(width)


# ----------------------------------------------------------------------------------------- check
def _threshold_flags() -> list[tuple[str, str, float, str]]:
    from formations.check import Thresholds

    return [
        (f.name, "--" + f.name.replace("_", "-"), f.default, f.metadata.get("help", ""))
        for f in dataclasses.fields(Thresholds)
    ]


def _cmd_check(args: argparse.Namespace) -> int:
    from formations.check import check, has_errors, summary

    f = _load(args.file, args.mirror)
    given = ((name, getattr(args, name)) for name, *_ in _threshold_flags())
    thresholds = {name: value for name, value in given if value is not None}
    findings = check(f, **thresholds)
    counts = {level: sum(summary(findings).get(level, {}).values()) for level in ("error", "warning", "info")}
    if args.json:
        out: dict[str, Any] = {
            "file": args.file,
            "samples": f.n_samples,
            "counts": counts,
            "summary": summary(findings),
            "findings": [x.to_dict() for x in findings],
        }
        print(json.dumps(out, indent=1))
    else:
        print(
            f"{args.file}: {counts['error']} errors, {counts['warning']} warnings, {counts['info']} infos "
            f"({f.n_samples} samples, method {f.method})"
        )
        shown: dict[tuple[str, str], int] = {}
        for x in findings:
            key = (x.level, x.kind)
            shown[key] = shown.get(key, 0) + 1
            if args.limit and shown[key] > args.limit:
                continue
            print(f"{x.level:<7} {x.kind:<13} {x.message}")
        for (level, kind), n in shown.items():
            if args.limit and n > args.limit:
                print(f"{level:<7} {kind:<13} ... {n - args.limit} more (use --limit 0 or --json for all)")
    return 1 if has_errors(findings) else 0


# --------------------------------------------------------------------------------------- convert
def _cmd_convert(args: argparse.Namespace) -> int:
    from formations.io import save

    f = _load(args.input, args.mirror)
    save(f, args.output, fmt=args.to)
    print(f"wrote {args.output} ({args.to or 'format from the extension'}, {f.n_samples} samples)")
    return 0


# ------------------------------------------------------------------------------------------ plot
def _cmd_plot(args: argparse.Namespace) -> int:
    from formations.plot import plot_compare, plot_formation

    f = _load(args.file, args.mirror)
    ball = tuple(args.ball)
    size = tuple(args.size) if args.size else None
    if args.map is not None:
        from formations.plot import plot_player_map

        plot_player_map(f, args.map, args.output, ball=ball, **({"size": size} if size else {}))
    elif args.compare:
        plot_compare([f, *args.compare], ball, args.output, **({"size": size} if size else {}))
    else:
        plot_formation(f, ball, args.output, **({"size": size} if size else {}))
    print(f"wrote {args.output}")
    return 0


# ------------------------------------------------------------------------------------------ main
def build_parser() -> argparse.ArgumentParser:
    """The argparse parser with the four subcommands."""
    p = _Parser(prog=PROG, description="Inspect, check, convert and draw formation files (any format).")
    sub = p.add_subparsers(dest="command", required=True, metavar="{show,check,convert,plot}",
                           parser_class=_Parser)

    s = sub.add_parser("show", help="name, method, roles, samples, hull; --ball prints the 11 positions")
    s.add_argument("file")
    s.add_argument("--ball", nargs=2, type=_finite, metavar=("X", "Y"), help="print the positions here")
    s.add_argument("--mirror", action="store_true", help="complete the y >= 0 half by mirroring")
    s.set_defaults(func=_cmd_show)

    c = sub.add_parser("check", help="find inconsistent samples; exit 1 on error-level findings")
    c.add_argument("file")
    c.add_argument("--json", action="store_true", help="all findings as JSON on stdout")
    c.add_argument("--mirror", action="store_true", help="check the mirrored formation")
    c.add_argument("--limit", type=_count, default=10, help="findings shown per kind (0: all; default 10)")
    for name, flag, default, text in _threshold_flags():
        c.add_argument(flag, dest=name, type=_finite, default=None, metavar="V",
                       help=f"{text} (default {default:g})")
    c.set_defaults(func=_cmd_check)

    v = sub.add_parser("convert", help="write the formation in another format")
    v.add_argument("input")
    v.add_argument("output")
    v.add_argument("--to", choices=("yaml", "json", "v3"), help="output format (default: OUT's extension)")
    v.add_argument("--mirror", action="store_true", help="complete the y >= 0 half by mirroring first")
    v.set_defaults(func=_cmd_convert)

    g = sub.add_parser("plot", help="PNG of the pitch, triangulation, samples and the 11 positions")
    g.add_argument("file")
    g.add_argument("--ball", nargs=2, type=_finite, metavar=("X", "Y"), required=True)
    g.add_argument("-o", "--output", required=True, help="PNG file to write")
    panels = g.add_mutually_exclusive_group()
    panels.add_argument("--compare", action="append", choices=[m for m in METHODS if m != "sbsp"],
                        help="add a panel with this method trained on the same samples (repeatable)")
    panels.add_argument("--map", type=int, metavar="UNUM",
                        help="instead: this player's map (ball triangles and their image; folds in red)")
    g.add_argument("--size", nargs=2, type=_pixels, metavar=("W", "H"), help="picture size in pixels")
    g.add_argument("--mirror", action="store_true", help="complete the y >= 0 half by mirroring first")
    g.set_defaults(func=_cmd_plot)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (argparse usage errors exit 2 via SystemExit)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except FormationError as exc:
        return _fail(str(exc))
    except BrokenPipeError:  # e.g. `... | head`: stop quietly, like a shell tool killed by SIGPIPE
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except (OSError, ValueError, RuntimeError) as exc:  # unwritable output, bad threshold, no matplotlib
        return _fail(f"{type(exc).__name__}: {exc}" if isinstance(exc, OSError) else str(exc))


def _fail(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return 2
