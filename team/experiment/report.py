"""Tables 1 and 2 of the paper from a results file: mean (std) per sample set x method, with tests.

Table 1 is goals for / against per half, Table 2 successful passes / intercepts per half (our team's,
as counted by ``team.replay.stats``). Each cell is the mean and sample standard deviation (ddof = 1)
over the halves of one configuration with status ok (the last record per match id counts). For every
pair of methods in a row, Welch's t-test and the Mann-Whitney U test (two-sided, scipy.stats) say
whether the difference could be chance. Charts: grouped bars with std error bars (matplotlib, lazy).
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from itertools import combinations
from pathlib import Path
from typing import Any

import numpy as np

from team.experiment.positioning import METHODS
from team.experiment.runner import latest_records

SET_ORDER = ("all", "biased", "minimum")
METRICS = {"goals_for": "goals for", "goals_against": "goals against", "passes": "successful passes",
           "intercepts": "successful intercepts"}  # fmt: skip
TABLES = (("Table 1", "goals per half", ("goals_for", "goals_against")),
          ("Table 2", "passes and intercepts per half", ("passes", "intercepts")))  # fmt: skip
METHOD_LABEL = {"delaunay": "Delaunay", "ngnet": "NGnet", "sbsp": "SBSP"}
METHOD_COLOUR = {"delaunay": "#1f4fbf", "ngnet": "#d9822b", "sbsp": "#3a9a3a"}


@dataclass
class Cell:
    """mean, sample std (ddof 1; NaN below 2 halves) and n halves of one metric in one configuration."""

    mean: float
    std: float
    n: int
    values: list[float]

    @staticmethod
    def of(values: Sequence[float]) -> Cell:
        """From the per-half values."""
        v = np.asarray(values, dtype=float)
        mean = float(v.mean()) if v.size else math.nan
        std = float(v.std(ddof=1)) if v.size > 1 else math.nan
        return Cell(mean, std, int(v.size), [float(x) for x in v])

    def text(self) -> str:
        """``mean (std)`` with two decimals; ``-`` when empty."""
        if self.n == 0:
            return "-"
        std = f"{self.std:.2f}" if math.isfinite(self.std) else "n/a"
        return f"{self.mean:.2f} ({std})"


@dataclass
class Test:
    """Two-sided tests of one pair of cells: Welch's t (statistic, p) and Mann-Whitney U (statistic, p)."""

    a: str
    b: str
    welch_t: float
    welch_p: float
    mw_u: float
    mw_p: float
    note: str = ""

    def text(self) -> str:
        """``p_welch / p_mw`` (or the note why there is no test)."""
        if self.note:
            return self.note
        return f"{_p(self.welch_p)} / {_p(self.mw_p)}"


def _p(p: float) -> str:
    if not math.isfinite(p):
        return "n/a"
    return f"{p:.3f}" if p >= 0.001 else f"{p:.0e}"


def compare(a: Cell, b: Cell, names: tuple[str, str] = ("a", "b")) -> Test:
    """Welch's t-test and Mann-Whitney U (two-sided) of two cells' values."""
    from scipy import stats

    nan = math.nan
    if a.n < 2 or b.n < 2:
        return Test(*names, nan, nan, nan, nan, note="n<2")
    va, vb = np.array(a.values), np.array(b.values)
    if np.ptp(np.concatenate([va, vb])) == 0:
        return Test(*names, nan, nan, nan, nan, note="all equal")
    if a.std == 0 and b.std == 0:
        t, pt = (math.copysign(math.inf, a.mean - b.mean), 0.0)  # two different constants
    else:
        with warnings.catch_warnings():  # scipy warns about "precision loss" on one constant side
            warnings.simplefilter("ignore", RuntimeWarning)
            r = stats.ttest_ind(va, vb, equal_var=False)
        t, pt = float(r.statistic), float(r.pvalue)
    m = stats.mannwhitneyu(va, vb, alternative="two-sided")
    return Test(*names, t, pt, float(m.statistic), float(m.pvalue))


def _order(seen: Iterable[str], preferred: Sequence[str]) -> list[str]:
    seen = list(dict.fromkeys(seen))
    return [x for x in preferred if x in seen] + [x for x in seen if x not in preferred]


@dataclass
class Report:
    """All cells and tests of a results file."""

    sets: list[str]
    methods: list[str]
    cells: dict[tuple[str, str, str], Cell]  # (set, method, metric)
    tests: dict[tuple[str, str, str, str], Test]  # (set, metric, method a, method b)
    ok: int
    failed: int

    def cell(self, set_name: str, method: str, metric: str) -> Cell:
        """The cell (empty when that configuration has no ok half)."""
        return self.cells.get((set_name, method, metric), Cell.of([]))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for report.json (NaN -> None)."""

        def clean(x: Any) -> Any:
            if isinstance(x, float):
                return x if math.isfinite(x) else None
            if isinstance(x, dict):
                return {k: clean(v) for k, v in x.items()}
            if isinstance(x, list):
                return [clean(v) for v in x]
            return x

        cells = [{"set": s, "method": m, "metric": k, **asdict(c)} for (s, m, k), c in self.cells.items()]
        tests = [{"set": s, "metric": k, **asdict(t)} for (s, k, _, _), t in self.tests.items()]
        return clean({"sets": self.sets, "methods": self.methods, "ok": self.ok, "failed": self.failed,
                      "cells": cells, "tests": tests})  # fmt: skip


def build_report(records: Iterable[dict[str, Any]]) -> Report:
    """Cells and tests from result records (the last record per id; only status ok halves count)."""
    latest = list(latest_records(records).values())
    ok = [r for r in latest if r.get("status") == "ok"]
    sets = _order((r["set"] for r in ok), SET_ORDER)
    methods = _order((r["method"] for r in ok), METHODS)
    cells: dict[tuple[str, str, str], Cell] = {}
    for s in sets:
        for m in methods:
            rows = [r for r in ok if r["set"] == s and r["method"] == m]
            if not rows:
                continue
            for k in METRICS:
                cells[(s, m, k)] = Cell.of([float(r[k]) for r in rows if r.get(k) is not None])
    tests = {}
    for s in sets:
        for k in METRICS:
            for a, b in combinations(methods, 2):
                if (s, a, k) in cells and (s, b, k) in cells:
                    tests[(s, k, a, b)] = compare(cells[(s, a, k)], cells[(s, b, k)], (a, b))
    return Report(sets, methods, cells, tests, len(ok), len(latest) - len(ok))


def format_tables(rep: Report) -> str:
    """The paper's layout: per table, rows = sample sets (one line per metric), columns = methods."""
    w0, w1, wc = 9, 24, 22
    out = []
    for title, what, metrics in TABLES:
        head = f"{'set':<{w0}}{'':<{w1}}" + "".join(f"{METHOD_LABEL.get(m, m):>{wc}}" for m in rep.methods)
        head += f"{'n halves':>10}"
        out += [f"{title}: {what}, mean (std)", head, "-" * len(head)]
        for s in rep.sets:
            for i, k in enumerate(metrics):
                cells = [rep.cell(s, m, k) for m in rep.methods]
                ns = sorted({c.n for c in cells if c.n})
                out.append(f"{(s if i == 0 else ''):<{w0}}{METRICS[k]:<{w1}}"
                           + "".join(f"{c.text():>{wc}}" for c in cells)
                           + f"{'/'.join(map(str, ns)):>10}")  # fmt: skip
        out.append("")
        pairs = list(combinations(rep.methods, 2))
        if pairs:
            head = f"{'set':<{w0}}{'':<{w1}}" + "".join(
                f"{METHOD_LABEL.get(a, a) + ' vs ' + METHOD_LABEL.get(b, b):>{wc}}" for a, b in pairs
            )
            out += [f"{title}: two-sided p, Welch's t / Mann-Whitney U", head, "-" * len(head)]
            for s in rep.sets:
                for i, k in enumerate(metrics):
                    texts = [
                        rep.tests[(s, k, a, b)].text() if (s, k, a, b) in rep.tests else "-" for a, b in pairs
                    ]
                    out.append(f"{(s if i == 0 else ''):<{w0}}{METRICS[k]:<{w1}}"
                               + "".join(f"{t:>{wc}}" for t in texts))  # fmt: skip
            out.append("")
    out.append(f"{rep.ok} halves ok, {rep.failed} failed (failed halves are left out)")
    return "\n".join(out)


def plot_table(rep: Report, metrics: Sequence[str], title: str, path: str | Path) -> Any:
    """Grouped bars (x = sample sets, one bar per method) with std error bars, one panel per metric."""
    from formations.plot import DPI, _mpl

    mpl = _mpl()
    fig = mpl.figure.Figure(figsize=(6.0 * len(metrics), 4.5), dpi=DPI)
    x = np.arange(len(rep.sets))
    width = 0.8 / max(1, len(rep.methods))
    for p, k in enumerate(metrics):
        ax = fig.add_subplot(1, len(metrics), p + 1)
        for i, m in enumerate(rep.methods):
            cells = [rep.cell(s, m, k) for s in rep.sets]
            means = [c.mean if c.n else math.nan for c in cells]  # no bar for a missing configuration
            stds = [c.std if c.n > 1 and math.isfinite(c.std) else 0.0 for c in cells]
            ax.bar(x + (i - (len(rep.methods) - 1) / 2) * width, means, width, yerr=stds, capsize=4,
                   color=METHOD_COLOUR.get(m), label=METHOD_LABEL.get(m, m), gid=f"bars-{m}")  # fmt: skip
        ax.set_xticks(x, rep.sets)
        ax.set_title(METRICS[k])
        ax.set_ylabel("per half (mean ± std)")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(str(path), format="png", facecolor="white")
    return fig


def write_report(rep: Report, out_dir: str | Path) -> list[Path]:
    """tables.txt, report.json, table1-goals.png and table2-passes.png in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "tables.txt", out / "report.json"]
    written[0].write_text(format_tables(rep) + "\n", encoding="utf-8")
    written[1].write_text(json.dumps(rep.to_dict(), indent=1) + "\n", encoding="utf-8")
    if rep.sets:
        for (title, what, metrics), name in zip(
            TABLES, ("table1-goals.png", "table2-passes.png"), strict=True
        ):
            plot_table(rep, metrics, f"{title}: {what}", out / name)
            written.append(out / name)
    return written
