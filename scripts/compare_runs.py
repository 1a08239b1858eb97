"""Compare bench_play.py runs: goals a half per run, and whether the runs differ more than chance says.

Usage: python scripts/compare_runs.py RUN.out [...] [--against their|ours] [--permutations N] [--plot PNG]
Each argument is the saved stdout of one `scripts/bench_play.py` run (its `half N: A-B ...` lines). Prints
each run's halves and mean, the pooled mean, the variance-to-mean ratio (1 for Poisson-like counts), the
one-way F statistic of the run means and a permutation p-value (the share of random regroupings of the same
halves whose run means spread at least as much), and for two runs Welch's t. With no difference between
runs the p-value is uniform: a small one across many runs says runs (or the code in them) matter.
``--plot PNG`` draws each run's halves (goals scored and conceded, one dot a half) with its mean and standard
error (matplotlib, the ``plot`` extra).
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from team.replay.report_cli import run_report

HALF_RE = re.compile(r"^half (\d+): (\d+)-(\d+)\b", re.M)


def read_scores(path: Path) -> list[tuple[int, int]]:
    """(scored, conceded) of each half of one run, in half order; ValueError if the file has none."""
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise ValueError(f"{path}: cannot read: {exc.strerror or exc}") from None
    halves = [(int(m.group(2)), int(m.group(3))) for m in HALF_RE.finditer(text)]
    if not halves:
        raise ValueError(f"{path}: no 'half N: A-B' lines (not a bench_play.py output?)")
    return halves


def read_run(path: Path, against: bool = True) -> list[int]:
    """Goals a half of one run: conceded (`against`) or scored, in half order; ValueError if none."""
    return [b if against else a for a, b in read_scores(path)]


def standard_error(v: np.ndarray) -> float:
    """Standard error of a run's mean (0 for a single half)."""
    return float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else 0.0


def plot_runs(runs: list[tuple[str, list[tuple[int, int]]]], out: Path) -> None:
    """Draw each named run's goals a half, scored and conceded side by side: one dot a half (jittered), the
    mean as a bar, the standard error as its whisker; written to ``out`` (PNG)."""
    from team.replay.pictures import pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(4.0, 1.6 * len(runs) + 1.5), 4.0))
    rng = np.random.default_rng(0)
    for k, (what, colour, dx) in enumerate((("scored", "tab:blue", -0.2), ("conceded", "tab:red", 0.2))):
        for i, (_, halves) in enumerate(runs):
            v = np.array([h[k] for h in halves], dtype=float)
            x = i + dx
            ax.bar(x, v.mean(), width=0.36, color=colour, alpha=0.35, label=what if i == 0 else None,
                   gid=f"{what}-{i}")
            ax.errorbar(x, v.mean(), yerr=standard_error(v), color=colour, capsize=4)
            ax.scatter(x + rng.uniform(-0.12, 0.12, len(v)), v, s=9, color=colour, zorder=3)
    ax.set_xticks(range(len(runs)), [f"{name}\n({len(h)} halves)" for name, h in runs])
    ax.set_ylabel("goals a half")
    ax.legend(loc="upper left")
    ax.set_title("dots: halves; bars: means; whiskers: one standard error", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def between_ss(groups: list[np.ndarray]) -> float:
    """Sum over groups of size * (group mean - grand mean)^2."""
    allv = np.concatenate(groups)
    g = allv.mean()
    return float(sum(len(v) * (v.mean() - g) ** 2 for v in groups))


def f_statistic(groups: list[np.ndarray]) -> float:
    """One-way ANOVA F of the groups (nan when it is undefined)."""
    k, n = len(groups), sum(len(v) for v in groups)
    within = sum(float(((v - v.mean()) ** 2).sum()) for v in groups)
    if k < 2 or n <= k or within == 0.0:
        return math.nan
    return (between_ss(groups) / (k - 1)) / (within / (n - k))


def permutation_p(groups: list[np.ndarray], n: int, seed: int = 1) -> float:
    """Share of n random regroupings (same sizes) whose between-run sum of squares reaches the observed."""
    rng = np.random.default_rng(seed)
    allv = np.concatenate(groups)
    sizes = np.cumsum([len(v) for v in groups])[:-1]
    obs = between_ss(groups)
    hits = sum(between_ss(np.split(rng.permutation(allv), sizes)) >= obs - 1e-12 for _ in range(n))
    return (hits + 1) / (n + 1)


def welch_t(a: np.ndarray, b: np.ndarray) -> float:
    """Welch's t of two samples' means (nan when a variance term is zero)."""
    se2 = a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b)
    return float((a.mean() - b.mean()) / math.sqrt(se2)) if se2 > 0 else math.nan


def main(argv: list[str] | None = None) -> int:
    """Read the runs, print the table and the tests; 2 on bad input."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN.out", help="saved output of a bench_play.py run")
    ap.add_argument("--against", choices=("their", "ours"), default="their",
                    help="whose goals: 'their' (conceded, the default) or 'ours' (scored)")
    ap.add_argument("--permutations", type=int, default=10000, help="random regroupings (default 10000)")
    ap.add_argument("--plot", metavar="PNG", type=Path, help="also draw the runs' goals a half into PNG")
    args = ap.parse_args(argv)
    if args.permutations < 1:
        ap.error(f"--permutations {args.permutations}: must be at least 1")

    def body() -> None:
        scores = [(Path(p), read_scores(Path(p))) for p in args.runs]  # each file read once
        side = 1 if args.against == "their" else 0
        runs = [(p, np.array([h[side] for h in halves], dtype=float)) for p, halves in scores]
        what = "conceded" if args.against == "their" else "scored"
        for p, v in runs:
            print(f"  {p.name:24s} {len(v):3d} halves  {what} {v.mean():5.2f} a half  "
                  f"({', '.join(str(int(g)) for g in v)})")
        groups = [v for _, v in runs]
        allv = np.concatenate(groups)
        mean, sd = allv.mean(), allv.std(ddof=1) if len(allv) > 1 else 0.0
        ratio = sd * sd / mean if mean > 0 else math.nan
        print(f"pooled: {len(allv)} halves, {what} {mean:.2f} a half (std {sd:.2f}, standard error "
              f"{standard_error(allv):.2f}); variance / mean {ratio:.2f} (1 for Poisson counts)")
        if len(groups) >= 2:
            print(f"runs: F = {f_statistic(groups):.2f} over {len(groups)} runs; permutation p = "
                  f"{permutation_p(groups, args.permutations):.3f} ({args.permutations} regroupings)")
        if len(groups) == 2:
            print(f"Welch t (first - second) = {welch_t(*groups):.2f}")
        if args.plot is not None:
            plot_runs([(p.stem, halves) for p, halves in scores], args.plot)
            print(f"picture: {args.plot}")

    return run_report("compare_runs", body)


if __name__ == "__main__":
    sys.exit(main())
