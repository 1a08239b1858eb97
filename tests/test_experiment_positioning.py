"""Positioning comparison and the paper sample sets, checked against affine oracles and the source file.

Barycentric interpolation reproduces any affine map exactly, and SBSP's per-coordinate least squares
reproduces a separable affine map exactly, so on such data the expected errors are known without
running the code under test.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formations import io as fio
from formations.model import Formation, Role
from formations.symmetry import symmetry_errors
from team.experiment import positioning as P

ROOT = Path(__file__).resolve().parent.parent
FORMS = ROOT / "conf" / "formations"
HOME = np.array([(-40.0 + 7 * j, -20.0 + 4 * j) for j in range(11)])
ATTR = np.array([(0.2 + 0.05 * j, 0.1 + 0.03 * j) for j in range(11)])


def affine_players(balls: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """Separable affine targets: home + scale * attraction * ball (componentwise)."""
    return HOME[None] + scale * ATTR[None] * balls[:, None, :]


def affine(balls: np.ndarray, name: str = "aff", scale: float = 1.0) -> Formation:
    roles = tuple(Role(u, f"P{u}") for u in range(1, 12))
    return Formation(name, "delaunay", roles, balls.copy(), affine_players(balls, scale))


def pitch_samples(nx: int = 7, ny: int = 5) -> np.ndarray:
    xs, ys = np.linspace(-52.5, 52.5, nx), np.linspace(-34.0, 34.0, ny)
    return np.array([(x, y) for x in xs for y in ys])


def test_grid_errors_are_zero_for_exact_methods_on_affine_data() -> None:
    sparse, dense = affine(pitch_samples(4, 3)), affine(pitch_samples(15, 11), "ref")
    balls = P.pitch_grid(3.0)
    for method in ("delaunay", "sbsp"):
        errs = P.grid_errors(P.method_formation(sparse, method), dense, balls)
        assert errs["all"].max < 1e-9, method
    ng = P.grid_errors(P.method_formation(sparse, "ngnet"), dense, balls)
    assert ng["all"].rms > 0.01  # NGnet does not reproduce an affine map


def test_constant_offset_gives_that_error_everywhere() -> None:
    f = affine(pitch_samples())
    moved = dataclasses.replace(f, players=f.players + np.array([2.0, 0.0]))
    moved.invalidate()
    errs = P.grid_errors(moved, f, P.pitch_grid(4.0))
    for region in ("all", "midfield", "penalty"):
        e = errs[region]
        assert e.n > 0 and e.rms == pytest.approx(2.0) and e.mean == pytest.approx(2.0)
        assert e.max == pytest.approx(2.0)


def test_regions() -> None:
    balls = np.array([(0.0, 30.0), (-24.9, 0.0), (25.0, 0.0), (40.0, 20.0), (40.0, 21.0), (-52.5, -5.0)])
    r = P.regions(balls)
    assert r["midfield"].tolist() == [True, True, False, False, False, False]
    assert r["penalty"].tolist() == [False, False, False, True, False, True]
    assert r["all"].all()


def test_leave_one_out_on_affine_data_with_a_planted_outlier() -> None:
    balls = pitch_samples(7, 5)  # 35 samples; index 17 = (0, 0) is interior
    f = affine(balls)
    interior = [i for i, (x, y) in enumerate(balls) if abs(x) < 52 and abs(y) < 33]
    for method in ("delaunay", "sbsp"):
        assert P.leave_one_out(f, method, indices=interior).max < 1e-9, method
    k = interior.index(17)
    planted = f.players.copy()
    planted[17] += np.array([0.0, 3.0])  # every player of sample 17 is 3 m off the affine map
    g = dataclasses.replace(f, players=planted)
    e = P.leave_one_out(g, "delaunay", indices=[17])
    assert e.n == 1 and e.mean == pytest.approx(3.0) and e.max == pytest.approx(3.0)
    # the outlier also spoils its neighbours' predictions, never by more than 3 m
    assert P.leave_one_out(g, "delaunay", indices=interior).max <= 3.0 + 1e-9
    assert k >= 0
    limited = P.leave_one_out(f, "delaunay", limit=5)
    assert limited.n == 5


def test_mobility_oracles() -> None:
    ref = affine(pitch_samples())
    assert P.mobility(ref, ref) == pytest.approx(1.0)
    half = affine(pitch_samples(), scale=0.5)
    assert P.mobility(half, ref) == pytest.approx(0.5)
    frozen = dataclasses.replace(ref, players=np.repeat(ref.players[:1], ref.n_samples, axis=0))
    frozen.invalidate()
    assert P.mobility(frozen, ref) == pytest.approx(0.0, abs=1e-12)


def test_method_formation_keeps_the_samples() -> None:
    f = fio.load(FORMS / "paper-minimum.yaml")
    for m in P.METHODS:
        g = P.method_formation(f, m, {"sigma_scale": 1.5} if m == "ngnet" else None)
        assert g.method == m and g.n_samples == 9
        assert np.array_equal(g.balls, f.balls)
        assert g.positions((0.0, 0.0)).shape == (11, 2)
    assert P.method_formation(f, "ngnet", {"sigma_scale": 1.5}).options == {"sigma_scale": 1.5}
    assert f.method == "delaunay" and f.sbsp is None  # the input is not modified
    with pytest.raises(ValueError, match="unknown method"):
        P.method_formation(f, "static")


# ------------------------------------------------------------------------------------------------
# the paper sets built from normal.yaml
# ------------------------------------------------------------------------------------------------


def _keyed(f: Formation) -> dict[tuple[float, float], np.ndarray]:
    return {
        (round(float(b[0]), 2), round(float(b[1]), 2)): p for b, p in zip(f.balls, f.players, strict=True)
    }


def test_sets_relate_to_the_source_as_documented() -> None:
    normal = _keyed(fio.load(FORMS / "normal.yaml"))
    full = _keyed(fio.load(FORMS / "paper-all.yaml"))
    assert full.keys() == normal.keys() and all(np.array_equal(full[k], normal[k]) for k in normal)
    biased = fio.load(FORMS / "paper-biased.yaml")
    assert not (np.abs(biased.balls[:, 0]) < 25).any()
    kept = {k for k in normal if abs(k[0]) >= 25}
    bk = _keyed(biased)
    assert kept <= bk.keys() and all(np.array_equal(bk[k], normal[k]) for k in kept)
    extra = bk.keys() - kept
    assert len(extra) == 30
    assert all(abs(x) >= 36 and abs(y) <= 20.16 for x, y in extra)  # all inside the penalty areas
    in_box = lambda keys: sum(1 for x, y in keys if abs(x) >= 36 and abs(y) <= 20.16)  # noqa: E731
    assert in_box(bk) == in_box(normal) + 30
    assert in_box(bk) / len(bk) > 0.7 > 0.4 > in_box(normal) / len(normal)  # dense in the boxes
    minimum = _keyed(fio.load(FORMS / "paper-minimum.yaml"))
    assert len(minimum) == 9 and minimum.keys() <= normal.keys()
    for name in ("all", "biased", "minimum"):
        assert symmetry_errors(fio.load(FORMS / f"paper-{name}.yaml")) == [], name


def test_extra_biased_samples_follow_the_full_formation() -> None:
    """Near a source sample the interpolated extra samples stay close to it (the formation is smooth)."""
    normal = fio.load(FORMS / "normal.yaml")
    biased = fio.load(FORMS / "paper-biased.yaml")
    bk, nk = _keyed(biased), _keyed(normal)
    for (x, y), players in bk.items():
        if (x, y) in nk:
            continue
        d = np.hypot(normal.balls[:, 0] - x, normal.balls[:, 1] - y)
        k = int(np.argmin(d))
        # each player moves at most ~1 m per metre of ball (ours are within 0.8 m/m plus rounding)
        assert np.abs(players - normal.players[k]).max() <= d[k] + 0.01


def test_generator_reproduces_the_committed_files(tmp_path: Path) -> None:
    subprocess.run([sys.executable, str(ROOT / "scripts" / "make_paper_sets.py"), "--out", str(tmp_path)],
                   check=True, capture_output=True)  # fmt: skip
    for name in ("all", "biased", "minimum"):
        assert (tmp_path / f"paper-{name}.yaml").read_text() == (FORMS / f"paper-{name}.yaml").read_text()


def test_generator_bad_source_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "x.yaml"
    bad.write_text("format: delaunay-fc-formation\n")
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_paper_sets.py"), "--source", str(bad),
                        "--out", str(tmp_path)], capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "x.yaml" in r.stderr


def test_ngnet_on_biased_barely_moves_in_midfield() -> None:
    """The paper's claim, measured: NGnet trained on the biased set is nearly frozen in midfield."""
    ref = fio.load(FORMS / "normal.yaml")
    biased = fio.load(FORMS / "paper-biased.yaml")
    assert P.mobility(P.method_formation(biased, "ngnet"), ref) < 0.2
    assert P.mobility(P.method_formation(biased, "delaunay"), ref) > 0.9


def test_positioning_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    from team.experiment.__main__ import main

    args = ["positioning", "--sets", f"min={FORMS / 'paper-minimum.yaml'}", "--grid-step", "5",
            "--loo-limit", "3", "-o", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "min      delaunay" in out
    for name in ("positioning.txt", "positioning.json", "midfield-tracks.png", "response.png",
                 "positions_44_8.png"):  # fmt: skip
        assert (tmp_path / name).stat().st_size > 0
    assert main(["positioning", "--sets", str(tmp_path / "none.yaml"), "-o", str(tmp_path)]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["positioning", "--methods", "kmeans", "-o", str(tmp_path)]) == 2
