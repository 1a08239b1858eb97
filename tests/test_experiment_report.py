"""Tables 1 and 2 on a small synthetic results file: hand-computed means/stds, scipy cross-checks."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from scipy import stats

from team.experiment.report import Cell, build_report, compare, format_tables
from team.experiment.runner import read_results

# (set, method) -> per-half (goals_for, goals_against, passes, intercepts)
DATA = {
    ("all", "delaunay"): [(1, 0, 10, 4), (2, 1, 12, 5), (3, 0, 11, 3), (0, 1, 15, 6)],
    ("all", "ngnet"): [(0, 2, 8, 2), (1, 1, 9, 2), (0, 3, 7, 1), (1, 2, 8, 3)],
    ("all", "sbsp"): [(1, 1, 9, 3), (1, 1, 9, 3), (1, 1, 9, 3)],  # constant
    ("biased", "delaunay"): [(2, 0, 10, 4), (1, 0, 10, 4), (2, 1, 10, 4)],
    ("biased", "ngnet"): [(0, 4, 3, 0), (0, 5, 4, 1), (1, 3, 2, 0)],
}


def _records() -> list[dict]:
    recs = []
    for (s, m), halves in DATA.items():
        for k, (gf, ga, p, i) in enumerate(halves):
            recs.append({"id": f"{m}-{s}-{k:03d}", "set": s, "method": m, "status": "ok", "goals_for": gf,
                         "goals_against": ga, "passes": p, "intercepts": i})  # fmt: skip
    # a failed half and a superseded failure of a half that later succeeded: neither counts
    recs.append({"id": "ngnet-biased-099", "set": "biased", "method": "ngnet", "status": "failed"})
    recs.insert(0, {"id": "delaunay-all-000", "set": "all", "method": "delaunay", "status": "failed"})
    return recs


def _write(tmp_path: Path) -> Path:
    p = tmp_path / "r.jsonl"
    p.write_text("".join(json.dumps(r) + "\n" for r in _records()))
    return p


def test_cells_match_hand_computed_means_and_stds() -> None:
    rep = build_report(_records())
    assert rep.sets == ["all", "biased"] and rep.methods == ["delaunay", "ngnet", "sbsp"]
    assert (rep.ok, rep.failed) == (17, 1)
    # delaunay/all goals for: 1, 2, 3, 0 -> mean 1.5; squared deviations .25+.25+2.25+2.25 = 5, /3
    c = rep.cell("all", "delaunay", "goals_for")
    assert c.n == 4 and c.mean == 1.5 and c.std == pytest.approx(math.sqrt(5 / 3), abs=1e-12)
    # delaunay/all passes: 10, 12, 11, 15 -> mean 12; deviations 4+0+1+9 = 14, /3
    c = rep.cell("all", "delaunay", "passes")
    assert c.mean == 12.0 and c.std == pytest.approx(math.sqrt(14 / 3), abs=1e-12)
    # ngnet/biased goals against: 4, 5, 3 -> mean 4, std 1
    c = rep.cell("biased", "ngnet", "goals_against")
    assert c.mean == 4.0 and c.std == pytest.approx(1.0, abs=1e-12)
    assert rep.cell("all", "sbsp", "intercepts").std == 0.0
    assert rep.cell("biased", "sbsp", "goals_for").n == 0  # no such configuration


def test_tests_agree_with_scipy_on_the_same_numbers() -> None:
    rep = build_report(_records())
    a = [r[2] for r in DATA[("all", "delaunay")]]
    b = [r[2] for r in DATA[("all", "ngnet")]]
    t = rep.tests[("all", "passes", "delaunay", "ngnet")]
    w = stats.ttest_ind(a, b, equal_var=False)
    u = stats.mannwhitneyu(a, b, alternative="two-sided")
    assert t.welch_t == pytest.approx(float(w.statistic), rel=1e-12)
    assert t.welch_p == pytest.approx(float(w.pvalue), rel=1e-12)
    assert t.mw_u == float(u.statistic) and t.mw_p == pytest.approx(float(u.pvalue), rel=1e-12)
    # Welch's t by hand: (12 - 8) / sqrt(s1^2/4 + s2^2/4) with s1^2 = 14/3, s2^2 = 2/3
    assert t.welch_t == pytest.approx(4 / math.sqrt((14 / 3 + 2 / 3) / 4), rel=1e-12)


def test_degenerate_pairs() -> None:
    rep = build_report(_records())
    # delaunay/biased passes are 10, 10, 10 and ngnet/biased 3, 4, 2: one constant side is still testable
    t = rep.tests[("biased", "passes", "delaunay", "ngnet")]
    with pytest.warns(RuntimeWarning):  # scipy: "precision loss" on the constant side
        w = stats.ttest_ind([10, 10, 10], [3, 4, 2], equal_var=False)
    assert t.welch_p == pytest.approx(float(w.pvalue), rel=1e-12)
    same = compare(Cell.of([1, 1, 1]), Cell.of([1, 1]))
    assert same.note == "all equal" and same.text() == "all equal"
    two_constants = compare(Cell.of([1, 1, 1]), Cell.of([2, 2, 2]))
    assert two_constants.welch_p == 0.0 and two_constants.welch_t == -math.inf  # scipy's limit too
    assert compare(Cell.of([1]), Cell.of([2, 3])).note == "n<2"


def test_table_layout() -> None:
    text = format_tables(build_report(_records()))
    lines = text.splitlines()
    assert lines[0] == "Table 1: goals per half, mean (std)"
    assert "Delaunay" in lines[1] and "NGnet" in lines[1] and "SBSP" in lines[1]
    row = next(ln for ln in lines if ln.startswith("all") and "goals for" in ln)
    assert "1.50 (1.29)" in row and "0.50 (0.58)" in row and "1.00 (0.00)" in row
    assert row.rstrip().endswith("3/4")  # n halves per configuration in the row
    assert any(ln.startswith("Table 2: passes and intercepts per half") for ln in lines)
    assert any("Delaunay vs NGnet" in ln for ln in lines)
    assert lines[-1] == "17 halves ok, 1 failed (failed halves are left out)"


def test_write_report_and_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    from team.experiment.__main__ import main

    path = _write(tmp_path)
    assert len(read_results(path)) == 19
    out = tmp_path / "rep"
    assert main(["report", str(path), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "Table 1" in printed and "wrote" in printed
    for name in ("tables.txt", "report.json", "table1-goals.png", "table2-passes.png"):
        assert (out / name).stat().st_size > 0
    data = json.loads((out / "report.json").read_text())
    cell = next(
        c for c in data["cells"] if (c["set"], c["method"], c["metric"]) == ("all", "ngnet", "passes")
    )
    assert cell["mean"] == 8.0 and cell["n"] == 4
    assert (out / "table1-goals.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bar_heights_are_the_means(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from team.experiment.report import plot_table

    rep = build_report(_records())
    fig = plot_table(rep, ("goals_for", "goals_against"), "t", tmp_path / "t.png")
    ax = fig.axes[0]
    bars = [p for p in ax.patches if p.get_gid() == "bars-delaunay"]
    heights = [b.get_height() for b in bars]
    assert heights == pytest.approx([1.5, 5 / 3])  # delaunay goals for on all, biased


def test_cli_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from team.experiment.__main__ import main

    assert main(["report", str(tmp_path / "none.jsonl")]) == 2
    assert "no such results file" in capsys.readouterr().err
    empty = tmp_path / "e.jsonl"
    empty.write_text("not json\n")
    assert main(["report", str(empty)]) == 2
    assert "no result records" in capsys.readouterr().err
