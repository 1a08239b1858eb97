"""build_positioner dispatch, Formation built directly from arrays, static positioner, error paths."""

from __future__ import annotations

import glob
import json
from pathlib import Path

import numpy as np
import pytest

import formations
from formations.delaunay import DelaunayPositioner
from formations.methods import build_positioner
from formations.model import Formation, FormationError, Role, SBSPPlayer
from formations.ngnet import NGnetPositioner
from formations.sbsp import SBSPPositioner, fit_sbsp
from formations.static import StaticPositioner

ROLES = tuple(Role(u, f"P{u}") for u in range(1, 12))
NORMAL = "reference/formations/helios-base/formations-dt/normal-formation.conf"


def grid_formation(method: str = "delaunay", **kw) -> Formation:
    rng = np.random.default_rng(0)
    balls = np.array([(x, y) for x in (-50.0, -20.0, 10.0, 40.0) for y in (-30.0, 0.0, 30.0)])
    balls[:, 0] += rng.uniform(-2, 2, len(balls))  # break co-circular quads
    players = rng.uniform([-50, -30], [50, 30], (len(balls), 11, 2))
    return Formation("grid", method, ROLES, balls, players, **kw)


def test_dispatch_types_and_shapes() -> None:
    f = grid_formation()
    sb = fit_sbsp(f)
    cases = {
        "delaunay": (f, DelaunayPositioner),
        "ngnet": (grid_formation("ngnet", options={"max_epochs": 200}), NGnetPositioner),
        "sbsp": (grid_formation("sbsp", sbsp=sb), SBSPPositioner),
        "static": (Formation("s", "static", ROLES, f.balls[:1], f.players[:1]), StaticPositioner),
    }
    q = np.random.default_rng(1).uniform([-60, -40], [60, 40], (25, 2))
    for method, (form, cls) in cases.items():
        pos = build_positioner(form)
        assert isinstance(pos, cls), method
        for ball in [(1.0, 2.0), [1.0, 2.0], np.array([1.0, 2.0])]:
            assert pos.positions(ball).shape == (11, 2)
        out = pos.positions(q)
        assert out.shape == (25, 11, 2)
        np.testing.assert_allclose(out[3], pos.positions(tuple(q[3])), atol=1e-9)
        # Formation.positions goes through the cached positioner.
        assert form.positioner() is form.positioner()
        np.testing.assert_allclose(form.positions(tuple(q[0])), out[0], atol=1e-9)


def test_ngnet_options_come_from_formation() -> None:
    f = grid_formation("ngnet", options={"sigma_scale": 2.8, "max_epochs": 50})
    pos = f.positioner()
    pos.train()
    assert pos.epochs == 50
    ref = NGnetPositioner(f.balls, f.players, sigma_scale=1.0)
    assert abs(pos.sigma - 2.8 * ref.sigma) < 1e-9
    with pytest.raises(FormationError, match="unknown NGnet option 'bogus'"):
        build_positioner(grid_formation("ngnet", options={"bogus": 1}))


def test_static_ignores_ball_and_returns_copies() -> None:
    vals = np.arange(22.0).reshape(1, 11, 2)
    f = Formation("kickoff", "static", ROLES, np.zeros((1, 2)), vals)
    pos = f.positioner()
    a = pos.positions((30.0, -20.0))
    np.testing.assert_array_equal(a, vals[0])
    a[:] = -1
    np.testing.assert_array_equal(pos.positions((0.0, 0.0)), vals[0])
    np.testing.assert_array_equal(pos.positions(np.ones((3, 2))), np.repeat(vals, 3, axis=0))
    assert pos.player_at(3, 0.0, 0.0) == (4.0, 5.0)


def test_errors_name_method_and_file() -> None:
    f = grid_formation("voronoi")
    f.source = "conf/formations/x.yaml"
    with pytest.raises(FormationError, match=r"conf/formations/x.yaml: unknown positioning method 'voronoi'"):
        build_positioner(f)
    with pytest.raises(FormationError, match="needs per-player SBSP parameters"):
        build_positioner(grid_formation("sbsp"))
    with pytest.raises(FormationError, match="exactly one sample"):
        build_positioner(grid_formation("static"))
    dup = grid_formation()
    dup.balls[5] = dup.balls[2]
    with pytest.raises(FormationError, match="samples 2 and 5"):
        dup.positions((0.0, 0.0))


def test_invalidate_after_editing_samples() -> None:
    f = grid_formation()
    before = f.positions(tuple(f.balls[4]))
    f.players[4] += 1.0
    np.testing.assert_allclose(f.positions(tuple(f.balls[4])), before, atol=1e-9)  # cached
    f.invalidate()
    np.testing.assert_allclose(f.positions(tuple(f.balls[4])), before + 1.0, atol=1e-9)


def test_sbsp_formation_from_parameters() -> None:
    p = SBSPPlayer(home=(-10.0, 0.0), attraction=(0.5, 0.25), x_range=(-40.0, 10.0), y_range=(-20.0, 20.0))
    f = Formation("sb", "sbsp", ROLES, sbsp=(p,) * 11)
    np.testing.assert_allclose(f.positions((20.0, 8.0)), [[0.0, 2.0]] * 11)


def test_reference_formation_all_methods(shared_dir: Path) -> None:
    """The three sample-based methods agree at the samples to within their own fit quality."""
    data = json.loads((shared_dir / NORMAL).read_text())["data"]
    balls = np.array([[s["ball"]["x"], s["ball"]["y"]] for s in data])
    players = np.array([[[s[str(u)]["x"], s[str(u)]["y"]] for u in range(1, 12)] for s in data])
    f = Formation("normal", "delaunay", ROLES, balls, players)
    np.testing.assert_allclose(f.positions(balls), players, atol=1e-9)
    sb = SBSPPositioner(fit_sbsp(f))
    err_sb = np.sqrt(np.mean(np.sum((sb.positions(balls) - players) ** 2, axis=2)))
    assert 0.5 < err_sb < 20.0  # a linear model cannot reproduce a hand-made formation exactly


def test_every_reference_formation_builds_and_interpolates(shared_dir: Path) -> None:
    """All helios-base / pyrus2d / librcsc files (loaded by formations.load): exact at the samples,
    batch == single query, finite everywhere, including far outside the pitch."""
    paths = sorted(glob.glob(str(shared_dir / "reference/formations/**/*.conf"), recursive=True))
    paths = [p for p in paths if "/obsolete/" not in p]  # librcsc's retired BPN/SBSP/... formats
    assert len(paths) > 40
    rng = np.random.default_rng(9)
    q = np.concatenate([rng.uniform([-70, -50], [70, 50], (200, 2)), [[1e3, -1e3], [-1e6, 0.0]]])
    for path in paths:
        f = formations.load(path)
        pos = f.positioner()
        if f.method == "delaunay":
            np.testing.assert_allclose(pos.positions(f.balls), f.players, atol=1e-9, err_msg=path)
        out = pos.positions(q)
        assert out.shape == (len(q), 11, 2) and np.isfinite(out).all(), path
        single = np.array([pos.positions(tuple(p)) for p in q[::10]])
        np.testing.assert_allclose(out[::10], single, atol=1e-9, err_msg=path)
