"""Our own formation files in conf/formations/: valid, exactly symmetric, legal kick-off spots,
sensible shape, openable by fedit2, and equal to what scripts/make_formations.py generates."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formations import io
from formations.model import PITCH_HALF_LENGTH, PITCH_HALF_WIDTH

ROOT = Path(__file__).resolve().parent.parent
CONF = ROOT / "conf" / "formations"
DYNAMIC = ("normal", "offense", "defense", "setplay-our", "setplay-their", "kick-in-our", "kick-in-their",
           "goal-kick-our", "goal-kick-their", "goalie-catch-our")
CIRCLE = 9.15
# our restarts: defenders may leave the goal side of the ball
OUR_RESTARTS = ("setplay-our", "goal-kick-our", "goalie-catch-our")


@pytest.fixture(scope="module", params=DYNAMIC)
def dyn(request: pytest.FixtureRequest):  # type: ignore[no-untyped-def]
    return io.load(CONF / f"{request.param}.yaml")


def test_files_are_our_yaml() -> None:
    for name in (*DYNAMIC, "before-kick-off"):
        text = (CONF / f"{name}.yaml").read_text()
        assert io.detect_format(text) == "yaml"
        f = io.load(CONF / f"{name}.yaml")
        assert f.name == name and f.method == ("static" if name == "before-kick-off" else "delaunay")


def test_exactly_symmetric(dyn) -> None:  # type: ignore[no-untyped-def]
    """Every sample has its mirror: ball y flipped, partner's position with y flipped (or own, pair 0)."""
    partner = [r.pair - 1 if r.pair else r.unum - 1 for r in dyn.roles]
    for i in range(dyn.n_samples):
        bx, by = dyn.balls[i]
        j = np.nonzero((dyn.balls[:, 0] == bx) & (dyn.balls[:, 1] == -by))[0]
        assert j.size == 1, (bx, by)
        for u in range(11):
            px, py = dyn.players[i, partner[u]]
            assert dyn.players[j[0], u].tolist() == [px, -py], (i, u)


def test_samples_cover_the_field(dyn) -> None:  # type: ignore[no-untyped-def]
    balls = {tuple(b) for b in dyn.balls.tolist()}
    for sx in (-1, 1):
        for sy in (-1, 1):
            assert (sx * PITCH_HALF_LENGTH, sy * PITCH_HALF_WIDTH) in balls  # corners
            assert (sx * 36.0, sy * 20.16) in balls  # penalty-area corners
        assert (sx * 41.5, 0.0) in balls  # penalty spots
    assert 60 <= dyn.n_samples <= 128


def test_shape_rules_hold_in_every_sample(dyn) -> None:  # type: ignore[no-untyped-def]
    types = np.array([r.type for r in dyn.roles])
    goal = np.array([-PITCH_HALF_LENGTH, 0.0])
    for i in range(dyn.n_samples):
        p, b = dyn.players[i], dyn.balls[i]
        assert np.all(np.abs(p[:, 0]) <= PITCH_HALF_LENGTH) and np.all(np.abs(p[:, 1]) <= PITCH_HALF_WIDTH)
        mean = {t: p[types == t, 0].mean() for t in ("DF", "MF", "FW")}
        assert mean["DF"] < mean["MF"] < mean["FW"], (b, mean)
        d = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1)) + np.eye(11) * 99
        assert d.min() >= 2.5, (b, np.unravel_index(d.argmin(), d.shape))
        g = p[0]
        assert g[0] <= -36.0 and abs(g[1]) <= 20.16  # goalie inside our penalty area
        if b[0] > -50.0:  # on the goal-centre-to-ball line (perpendicular distance)
            v, w = b - goal, g - goal
            assert abs(v[0] * w[1] - v[1] * w[0]) / np.hypot(*v) <= 0.05, b
        if b[0] < 0.0 and dyn.name not in OUR_RESTARTS:  # defenders goal-side of a ball in our half
            assert p[types == "DF", 0].max() < b[0] or b[0] <= -47.0, b


def test_styles_differ_in_depth() -> None:
    depth = {n: io.load(CONF / f"{n}.yaml").players[:, 1:, 0].mean() for n in DYNAMIC}
    assert depth["defense"] < depth["normal"] < depth["offense"]
    assert depth["setplay-their"] < depth["normal"] < depth["setplay-our"]
    assert depth["goal-kick-their"] < depth["defense"] and depth["goal-kick-our"] > depth["offense"]


def test_before_kick_off_is_legal_for_both_kick_offs() -> None:
    f = io.load(CONF / "before-kick-off.yaml")
    assert f.method == "static" and f.n_samples == 1
    p = f.players[0]
    assert np.all(p[:, 0] < -0.3)  # own half (the server warns at x >= -0.3)
    assert np.all(np.hypot(p[:, 0], p[:, 1]) > CIRCLE + 0.3)  # outside the centre circle + clearance
    assert p[0, 0] <= -47.0 and abs(p[0, 1]) < 7.0  # goalie in its goal area


def test_fedit2_can_open_them(tmp_path: Path) -> None:
    for name in (*DYNAMIC, "before-kick-off"):
        f = io.load(CONF / f"{name}.yaml")
        io.save(f, tmp_path / f"{name}.conf")  # refuses what librcsc would refuse
        g = io.load(tmp_path / f"{name}.conf")
        assert np.array_equal(g.players, f.players) and g.roles == f.roles


def test_generator_reproduces_committed_files(tmp_path: Path) -> None:
    """conf/formations/*.yaml are the generator's output (re-run the script after changing rules)."""
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "make_formations.py"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    for name in (*DYNAMIC, "before-kick-off"):
        assert (tmp_path / f"{name}.yaml").read_text() == (CONF / f"{name}.yaml").read_text(), name
