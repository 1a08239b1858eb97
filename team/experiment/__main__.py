"""``python -m team.experiment run|plan|report|positioning``: the paper's comparison of positioning methods.

run EXP.yaml [--out RESULTS.jsonl] [--jobs N] [--executor local|threads|inline|dask://HOST:PORT]
plan EXP.yaml                      list the configurations and the number of halves, validate only
report RESULTS.jsonl [-o DIR]      Tables 1 and 2 (mean (std), p-values) and bar charts
positioning [--sets ...] -o DIR    positioning-only comparison (no matches): errors and pictures
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from formations.model import FormationError

ROOT = Path(__file__).resolve().parent.parent.parent
DEFAULT_SETS = [str(ROOT / "conf" / "formations" / f"paper-{n}.yaml") for n in ("all", "biased", "minimum")]
DEFAULT_REFERENCE = str(ROOT / "conf" / "formations" / "normal.yaml")


def build_parser() -> argparse.ArgumentParser:
    """The command-line interface."""
    p = argparse.ArgumentParser(prog="python -m team.experiment", description=__doc__.splitlines()[0])
    p.add_argument("--log-level", default="WARNING", help="logging level (default WARNING)")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="play the experiment's halves (resumable)")
    r.add_argument("experiment", help="experiment file (conf/experiments/*.yaml)")
    r.add_argument("--out", default=None, help="results file (default results/EXPERIMENT.jsonl)")
    r.add_argument("--jobs", type=int, default=None,
                   help="matches at once (default 1 locally; 0 = all at once on dask)")  # fmt: skip
    r.add_argument(
        "--executor", default="local", help="local (process pool), threads, inline or dask://HOST:PORT"
    )
    r.add_argument("--log-root", default=None, help="match log directories (default RESULTS.logs/)")
    r.add_argument("--retry-failed", action="store_true", help="play again the halves recorded as failed")
    pl = sub.add_parser("plan", help="validate an experiment file and list what it would play")
    pl.add_argument("experiment")
    rep = sub.add_parser("report", help="Tables 1 and 2 from a results file")
    rep.add_argument("results", help="results file (JSON lines)")
    rep.add_argument(
        "-o", "--out", default=None, help="also write tables.txt, report.json and PNG charts here"
    )
    pos = sub.add_parser("positioning", help="positioning-only comparison of the methods (no matches)")
    pos.add_argument("--sets", nargs="+", default=DEFAULT_SETS, metavar="[NAME=]FILE",
                     help="sample sets (default the three paper sets; NAME defaults to the file name "
                          "without 'paper-')")  # fmt: skip
    pos.add_argument("--reference", default=DEFAULT_REFERENCE, help="dense reference formation (normal.yaml)")
    pos.add_argument("--methods", nargs="+", default=["delaunay", "ngnet", "sbsp"])
    pos.add_argument("--grid-step", type=float, default=1.0, help="reference grid spacing in metres")
    pos.add_argument(
        "--loo-limit", type=int, default=0, help="leave out at most this many samples per set (0 = all)"
    )
    pos.add_argument("--no-pictures", action="store_true", help="tables only")
    pos.add_argument("-o", "--out", required=True, help="output directory")
    return p


def _fail(msg: str) -> int:
    print(f"team.experiment: {msg}", file=sys.stderr)
    return 2


def _cmd_run(args: argparse.Namespace) -> int:
    from team.experiment.config import load_experiment
    from team.experiment.executors import parse_executor
    from team.experiment.runner import run_experiment

    kind, _ = parse_executor(args.executor)
    jobs = args.jobs if args.jobs is not None else (0 if kind == "dask" else 1)
    if jobs < 0 or (jobs == 0 and kind != "dask"):
        return _fail(f"--jobs must be >= 1 (0 only with a dask executor), got {jobs}")
    exp = load_experiment(args.experiment)
    out = Path(args.out) if args.out else ROOT / "results" / f"{exp.name}.jsonl"
    n_conf = len(exp.configurations)
    print(f"{exp.name}: {n_conf} configurations x {exp.halves} halves of {exp.cycles} cycles -> {out}",
          file=sys.stderr)  # fmt: skip
    s = run_experiment(exp, out, jobs=jobs, executor=args.executor, log_root=args.log_root,
                       retry_failed=args.retry_failed)  # fmt: skip
    print(f"done: {s.ok} ok, {s.failed} failed, {s.skipped} skipped (already recorded) in {s.seconds:.0f} s",
          file=sys.stderr)  # fmt: skip
    if s.failed:
        print(f"failed: {', '.join(s.failed_ids[:10])}{' ...' if s.failed > 10 else ''} (see their log_dir; "
              "--retry-failed plays them again)", file=sys.stderr)  # fmt: skip
    return 1 if s.failed else 0


def _cmd_plan(args: argparse.Namespace) -> int:
    from team.experiment.config import load_experiment

    exp = load_experiment(args.experiment)
    opp = exp.opponent_label
    print(f"{exp.name}: {exp.halves} halves x {exp.cycles} cycles ({'synch' if exp.synch else 'real-time'}), "
          f"seeds {exp.seed}..{exp.seed + exp.halves - 1}, opponent {opp}")  # fmt: skip
    for c in exp.configurations:
        print(f"  {c.name:<18} {c.method:<9} set {c.set} ({exp.sets[c.set].n_samples} samples)")
    print(f"{len(exp.configurations) * exp.halves} halves in total")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from team.experiment.report import build_report, format_tables, write_report
    from team.experiment.runner import read_results

    path = Path(args.results)
    if not path.is_file():
        return _fail(f"{path}: no such results file")
    records = read_results(path)
    if not records:
        return _fail(f"{path}: no result records")
    rep = build_report(records)
    print(format_tables(rep))
    if args.out:
        for p in write_report(rep, args.out):
            print(f"wrote {p}")
    return 0


def _parse_sets(items: list[str]) -> dict[str, Path]:
    out: dict[str, Path] = {}
    for item in items:
        name, sep, file = item.partition("=")
        if not sep:
            file, name = item, Path(item).stem.removeprefix("paper-")
        if not name or name in out:
            raise ValueError(f"--sets: {item!r}: set name {name!r} is empty or given twice")
        out[name] = Path(file)
    return out


def _cmd_positioning(args: argparse.Namespace) -> int:
    import formations
    from team.experiment import positioning as P

    for m in args.methods:
        if m not in P.METHODS:
            return _fail(f"--methods: {m!r} is not one of {', '.join(P.METHODS)}")
    if not args.grid_step > 0:
        return _fail(f"--grid-step must be > 0, got {args.grid_step}")
    try:
        files = _parse_sets(args.sets)
    except ValueError as exc:
        return _fail(str(exc))
    sets = {}
    for name, file in files.items():
        if not file.is_file():
            return _fail(f"--sets: {file}: no such file")
        sets[name] = formations.load(file)
    reference = formations.load(args.reference)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = P.compare(sets, reference, args.methods, grid_step=args.grid_step, loo_limit=args.loo_limit)
    table = P.format_table(rows)
    print(table)
    (out / "positioning.txt").write_text(
        table + "\n\nerrors in metres against the reference "
        f"{args.reference} (grid step {args.grid_step:g} m); midfield |x| < {P.MIDFIELD_X:g}, penalty areas "
        f"|x| >= {P.BOX_X:g} and |y| <= {P.BOX_Y:g}; LOO = leave-one-out at the set's own samples; "
        "mobility = median ratio of the players' motion to the reference's per 1 m ball step "
        "across the midfield\n",
        encoding="utf-8",
    )
    (out / "positioning.json").write_text(json.dumps([r.to_dict() for r in rows], indent=1) + "\n")
    print(f"wrote {out / 'positioning.txt'}, {out / 'positioning.json'}")
    if not args.no_pictures:
        for ball in P.PICTURE_BALLS:
            path = out / f"positions_{ball[0]:g}_{ball[1]:g}.png"
            P.plot_positions(sets, reference, ball, path, args.methods)
            print(f"wrote {path}")
        path = out / "midfield-tracks.png"
        P.plot_tracks(sets, reference, path, args.methods)
        print(f"wrote {path}")
        path = out / "response.png"
        P.plot_response(sets, reference, path, args.methods)
        print(f"wrote {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point; domain errors give one line on stderr and exit status 2."""
    from team.experiment.config import ExperimentError
    from team.experiment.executors import ExecutorError

    args = build_parser().parse_args(argv)
    logging.basicConfig(level=getattr(logging, str(args.log_level).upper(), logging.WARNING),
                        format="%(levelname)s %(name)s: %(message)s")  # fmt: skip
    commands = {"run": _cmd_run, "plan": _cmd_plan, "report": _cmd_report, "positioning": _cmd_positioning}
    try:
        return commands[args.command](args)
    except (ExperimentError, ExecutorError, FormationError) as exc:
        return _fail(str(exc))
    except ImportError as exc:
        return _fail(str(exc))
    except BrokenPipeError:  # e.g. `report ... | head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print(
            "team.experiment: interrupted; finished matches are recorded, re-run to resume", file=sys.stderr
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
