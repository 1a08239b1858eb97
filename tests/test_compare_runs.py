"""scripts/compare_runs.py: reading bench outputs, the F statistic and Welch's t against scipy, the
permutation test's extremes, one-line errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from tests.script_module import load_script

cr = load_script("compare_runs")


def bench_out(path: Path, scores: list[tuple[int, int]]) -> Path:
    lines = ["reading...", *(f"half {i + 1}: {a}-{b}  shots 0-3 passes 60  field run min/mean 900/1000 m"
                             for i, (a, b) in enumerate(scores)), "opponent: helios, ..."]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_read_run_takes_either_side(tmp_path: Path) -> None:
    p = bench_out(tmp_path / "a.out", [(0, 3), (1, 2), (0, 0)])
    assert cr.read_run(p) == [3, 2, 0]
    assert cr.read_run(p, against=False) == [0, 1, 0]


def test_f_and_welch_agree_with_scipy() -> None:
    rng = np.random.default_rng(0)
    groups = [rng.poisson(lam, n).astype(float) for lam, n in ((2.0, 10), (2.5, 7), (3.5, 12))]
    assert cr.f_statistic(groups) == pytest.approx(stats.f_oneway(*groups).statistic)
    t = stats.ttest_ind(groups[0], groups[1], equal_var=False).statistic
    assert cr.welch_t(groups[0], groups[1]) == pytest.approx(t)


def test_permutation_p_extremes() -> None:
    same = [np.array([1.0, 3.0, 2.0, 2.0]), np.array([2.0, 2.0, 3.0, 1.0])]
    assert cr.permutation_p(same, 500) > 0.9  # identical runs: nothing is more alike
    apart = [np.zeros(10), np.full(10, 5.0)]
    assert cr.permutation_p(apart, 500) < 0.01  # only the observed grouping (and its mirror) is this far


def test_main_prints_and_fails_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = bench_out(tmp_path / "a.out", [(0, 3), (0, 1), (0, 2)])
    b = bench_out(tmp_path / "b.out", [(1, 2), (0, 4)])
    assert cr.main([str(a), str(b), "--permutations", "200"]) == 0
    out = capsys.readouterr().out
    assert "pooled: 5 halves, conceded 2.40 a half" in out and "Welch t" in out and "permutation p" in out
    empty = tmp_path / "e.out"
    empty.write_text("nothing here\n")
    assert cr.main([str(a), str(empty)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "e.out: no 'half N: A-B' lines" in err[0]
    assert cr.main([str(tmp_path / "missing.out")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_plot_draws_each_runs_means_from_its_halves(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    a = bench_out(tmp_path / "ours.out", [(0, 3), (1, 1), (0, 2)])
    b = bench_out(tmp_path / "helios.out", [(2, 2), (4, 0)])
    saved = []
    monkeypatch.setattr(plt, "close", lambda fig: saved.append(fig))  # keep the figure to look at it
    out = tmp_path / "runs.png"
    assert cr.main([str(a), str(b), "--permutations", "50", "--plot", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (ax,) = saved[0].axes
    bars = {p.get_gid(): p.get_height() for p in ax.patches}
    # run 0 scored 1/3 and conceded 6/3, run 1 scored 6/2 and conceded 2/2 (the halves written above)
    assert bars == pytest.approx({"scored-0": 1 / 3, "conceded-0": 2.0, "scored-1": 3.0, "conceded-1": 1.0})
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels == ["ours\n(3 halves)", "helios\n(2 halves)"]


def test_plot_to_an_unwritable_place_fails_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    a = bench_out(tmp_path / "a.out", [(0, 3)])
    assert cr.main([str(a), "--plot", str(tmp_path / "no" / "such" / "dir.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("compare_runs: error:")


def test_plot_without_matplotlib_names_the_extra_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys

    from formations.plot import INSTALL_HINT

    for name in list(sys.modules):
        if name == "matplotlib" or name.startswith("matplotlib."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # makes "import matplotlib" raise ImportError
    a = bench_out(tmp_path / "a.out", [(0, 3)])
    assert cr.main([str(a), "--plot", str(tmp_path / "runs.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"compare_runs: error: {INSTALL_HINT}"]
    assert not (tmp_path / "runs.png").exists()
