"""SBSP positioner against the paper's formula written out per player, and fit_sbsp against lstsq."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formations.model import Formation, FormationError, Role, SBSPPlayer
from formations.sbsp import SBSPPositioner, fit_sbsp

ROLES = tuple(Role(u, f"P{u}") for u in range(1, 12))


def make_params(rng: np.random.Generator, behind_every: int = 3) -> tuple[SBSPPlayer, ...]:
    out = []
    for j in range(11):
        hx, hy = rng.uniform(-40, 40), rng.uniform(-25, 25)
        x0, y0 = hx - rng.uniform(5, 20), hy - rng.uniform(5, 15)
        out.append(
            SBSPPlayer(
                home=(hx, hy),
                attraction=(rng.uniform(0, 1), rng.uniform(0, 1)),
                x_range=(x0, x0 + rng.uniform(5, 40)),
                y_range=(y0, y0 + rng.uniform(5, 30)),
                behind_ball=(j % behind_every == 1),
            )
        )
    return tuple(out)


def oracle(params, ball):
    """Paper Fig. 1, one player at a time: home + attraction * ball, clamp, then behind-ball cap."""
    bx, by = ball
    out = []
    for p in params:
        x = p.home[0] + p.attraction[0] * bx
        y = p.home[1] + p.attraction[1] * by
        x = p.x_range[0] if x < p.x_range[0] else p.x_range[1] if x > p.x_range[1] else x
        y = p.y_range[0] if y < p.y_range[0] else p.y_range[1] if y > p.y_range[1] else y
        if p.behind_ball and x > bx:
            x = bx
        out.append((x, y))
    return np.array(out)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_single_and_batch_match_formula(seed: int) -> None:
    rng = np.random.default_rng(seed)
    params = make_params(rng)
    pos = SBSPPositioner(params)
    balls = rng.uniform([-60, -40], [60, 40], (50, 2))
    want = np.array([oracle(params, b) for b in balls])
    np.testing.assert_allclose(pos.positions(balls), want, rtol=0, atol=1e-12)
    for b, w in zip(balls[:10], want[:10], strict=True):
        np.testing.assert_allclose(pos.positions(tuple(b)), w, rtol=0, atol=1e-12)
        for unum in (1, 2, 11):
            np.testing.assert_allclose(pos.player_at(unum, *b), w[unum - 1], rtol=0, atol=1e-12)


def test_behind_ball_caps_x_and_fresh_arrays() -> None:
    p = SBSPPlayer(
        home=(0.0, 0.0), attraction=(1.0, 0.5), x_range=(-50, 50), y_range=(-30, 30), behind_ball=True
    )
    pos = SBSPPositioner([p] * 11)
    out = pos.positions((-10.0, 4.0))
    np.testing.assert_allclose(out, [[-10.0, 2.0]] * 11)
    deep = SBSPPlayer(
        home=(-20.0, 0.0), attraction=(0.0, 0.0), x_range=(-30, 0), y_range=(-5, 5), behind_ball=True
    )
    assert SBSPPositioner([deep] * 11).positions((-40.0, 0.0))[0, 0] == -40.0  # the cap wins over the region
    out[:] = 99
    np.testing.assert_allclose(pos.positions((-10.0, 4.0)), [[-10.0, 2.0]] * 11)


def test_bad_parameters() -> None:
    p = SBSPPlayer(home=(0.0, 0.0), attraction=(1.0, 1.0), x_range=(5.0, -5.0), y_range=(-1, 1))
    with pytest.raises(FormationError, match="min > max"):
        SBSPPositioner([p])
    with pytest.raises(FormationError, match="at least one"):
        SBSPPositioner([])
    ok = SBSPPlayer(home=(0.0, 0.0), attraction=(1.0, 1.0), x_range=(-5.0, 5.0), y_range=(-1, 1))
    with pytest.raises(FormationError, match="not finite"):
        SBSPPositioner([ok]).positions((float("nan"), 0.0))


def test_fit_recovers_exact_linear_samples() -> None:
    rng = np.random.default_rng(1)
    home = rng.uniform(-30, 30, (11, 2))
    attr = rng.uniform(0, 1, (11, 2))
    balls = rng.uniform([-50, -30], [50, 30], (40, 2))
    players = home[None] + balls[:, None, :] * attr[None]
    f = Formation("lin", "delaunay", ROLES, balls, players)
    fit = fit_sbsp(f)
    for j, p in enumerate(fit):
        np.testing.assert_allclose(p.home, home[j], atol=1e-9)
        np.testing.assert_allclose(p.attraction, attr[j], atol=1e-12)
        assert p.x_range == (players[:, j, 0].min(), players[:, j, 0].max())
        assert not p.behind_ball
    # Within the region the fitted SBSP reproduces every sample.
    np.testing.assert_allclose(SBSPPositioner(fit).positions(balls), players, atol=1e-9)


def test_fit_is_least_squares_on_noisy_samples() -> None:
    rng = np.random.default_rng(2)
    balls = rng.uniform([-50, -30], [50, 30], (60, 2))
    players = rng.uniform(-40, 40, (60, 11, 2))
    fit = fit_sbsp(Formation("noise", "delaunay", ROLES, balls, players))
    for j, p in enumerate(fit):
        for c in range(2):
            design = np.c_[np.ones(60), balls[:, c]]
            (h, a), *_ = np.linalg.lstsq(design, players[:, j, c], rcond=None)
            assert abs(p.home[c] - h) < 1e-9 and abs(p.attraction[c] - a) < 1e-9


def test_fit_constant_ball_coordinate_and_empty() -> None:
    balls = np.array([[0.0, 5.0], [10.0, 5.0], [20.0, 5.0]])
    players = np.random.default_rng(3).uniform(-10, 10, (3, 11, 2))
    fit = fit_sbsp(Formation("row", "delaunay", ROLES, balls, players))
    for j, p in enumerate(fit):
        assert p.attraction[1] == 0.0
        assert abs(p.home[1] - players[:, j, 1].mean()) < 1e-12
    with pytest.raises(FormationError, match="no samples"):
        fit_sbsp(Formation("empty", "delaunay", ROLES))
