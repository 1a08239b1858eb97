"""Possession values: the fit from game logs (team.replay.value_fit), the table valuation the with-ball
decision weighs with (team.tactics.valuation), its config entry and the fitting script."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from team.config import ConfigError, load_config
from team.replay import value_fit as vf
from team.replay.outcomes import Frame, read_frames
from team.replay.rcg import slot_index
from team.replay.synth import SynthLog
from team.tactics import Snapshot, decide_with_ball
from team.tactics.field_value import field_value
from team.tactics.tackle import danger_at
from team.tactics.valuation import (
    GOAL_GAIN,
    HAND,
    LOSS_WEIGHT,
    Grid,
    TableValuation,
    ValuationError,
    load_valuation,
    table_valuation,
)
from tests.script_module import load_script

XS = [-52.5, -20.0, 0.0, 10.0, 52.5]
YS = [-34.0, 0.0, 34.0]


def plane(a: float, b: float, c: float) -> Grid:
    return Grid(XS, YS, [[a + b * x + c * y for y in YS] for x in XS])


@settings(max_examples=200, deadline=None)
@given(st.floats(-1, 1), st.floats(-0.05, 0.05), st.floats(-0.05, 0.05),
       st.floats(-52.5, 52.5), st.floats(-34, 34))
def test_bilinear_reproduces_a_plane(a: float, b: float, c: float, x: float, y: float) -> None:
    # bilinear interpolation is exact for functions linear in x and y: the plane itself is the oracle
    assert plane(a, b, c)(x, y) == pytest.approx(a + b * x + c * y, abs=1e-9)


def test_grid_is_exact_at_nodes_and_clamped_outside() -> None:
    vals = [[float(10 * i + j) for j in range(len(YS))] for i in range(len(XS))]
    g = Grid(XS, YS, vals)
    for i, x in enumerate(XS):
        for j, y in enumerate(YS):
            assert g(x, y) == vals[i][j]
    assert g(-80.0, -50.0) == vals[0][0] and g(80.0, 50.0) == vals[-1][-1]


def flat_table(ours: float, theirs: float, slope: float = 0.0) -> dict:
    return {"format": vf.FORMAT, "version": 1, "horizon": 300, "x": XS, "y": YS,
            "ours": [[ours + slope * x for _ in YS] for x in XS],
            "theirs": [[theirs for _ in YS] for _ in XS]}


def test_table_valuation_scale_is_anchored_at_a_goal_and_the_centre_spot() -> None:
    v = table_valuation(flat_table(-0.2, 0.3, slope=0.004))
    assert v.goal == GOAL_GAIN
    assert v.gain(0.0, 0.0) == pytest.approx(field_value(0.0, 0.0))
    # affine in goals: a goal (1) maps to GOAL_GAIN, our ball (-0.2 + 0.004 x) and theirs (-0.3) alike
    b = (GOAL_GAIN - field_value(0.0, 0.0)) / (1.0 + 0.2)
    assert v.gain(30.0, 5.0) - v.gain(0.0, 0.0) == pytest.approx(b * 0.004 * 30.0)
    assert v.gain(0.0, 0.0) - v.loss(0.0, 0.0) == pytest.approx(b * (-0.2 + 0.3))
    # off the pitch the ball is theirs where it went out
    assert v.gain(60.0, 40.0) == pytest.approx(v.loss(52.5, 34.0))


def test_their_table_is_read_in_their_frame() -> None:
    t = flat_table(0.0, 0.0, slope=0.001)
    t["theirs"] = [[0.01 * x for _ in YS] for x in XS]  # worth more to them the nearer our goal (their +x)
    v = table_valuation(t)
    assert v.loss(-40.0, 5.0) < v.loss(40.0, 5.0)  # losing it in front of our goal is worse


def test_hand_valuation_is_the_field_value_and_weighted_danger() -> None:
    for x, y in ((-40.0, 3.0), (0.0, 0.0), (35.0, -12.0)):
        assert HAND.gain(x, y) == field_value(x, y)
        assert HAND.loss(x, y) == -LOSS_WEIGHT * danger_at(x, y)


def scene() -> Snapshot:
    """Ball at our feet at (0, 0): a free teammate 12 m sideways, one 20 m ahead with an opponent 3 m off
    the lane, so that the forward pass is the riskier one."""
    return Snapshot(x=-0.5, y=0.0, ball_x=0.0, ball_y=0.0, body=0.0,
                    teammates=((7, 0.0, 12.0), (9, 20.0, 0.0), (2, -25.0, -10.0)),
                    opponents=((5, 10.0, 3.0), (3, 30.0, 0.0), (1, 50.0, 0.0), (8, -3.0, -20.0)),
                    play_mode="play_on", unum=6)


def test_the_decision_follows_the_valuation() -> None:
    snap = scene()
    flat = table_valuation(flat_table(0.0, 0.05, slope=1e-5))  # nothing to gain forward, losing costs
    steep = table_valuation(flat_table(0.0, 0.0, slope=0.01))  # all in going forward, losing costs nothing
    a_flat = decide_with_ball(snap, val=flat)
    a_steep = decide_with_ball(snap, val=steep)
    assert a_steep.success < a_flat.success  # the steep table takes the riskier ball
    assert a_steep.receive_at[0] > a_flat.receive_at[0] + 5.0  # ... further forward


def test_load_valuation_errors_name_file_and_field(tmp_path: Path) -> None:
    bad = flat_table(0.0, 0.0)
    bad["ours"][2] = bad["ours"][2][:-1]
    p = tmp_path / "v.yaml"
    p.write_text(yaml.safe_dump(bad))
    with pytest.raises(ValuationError, match=r"v\.yaml: field 'ours\[2\]'"):
        load_valuation(p)
    p.write_text(yaml.safe_dump({**flat_table(0.0, 0.0), "x": [0.0, -1.0, 3.0, 4.0, 5.0]}))
    with pytest.raises(ValuationError, match="field 'x': nodes must increase"):
        load_valuation(p)
    p.write_text("format: something-else\n")
    with pytest.raises(ValuationError, match="field 'format'"):
        load_valuation(p)
    p.write_text("x: [1, 2\n")
    with pytest.raises(ValuationError, match="invalid YAML"):
        load_valuation(p)


def test_config_possession_value(tmp_path: Path) -> None:
    repo = Path(__file__).resolve().parent.parent
    base = yaml.safe_load((repo / "conf" / "team.yaml").read_text())
    base["formation_dir"] = str(repo / "conf" / "formations")
    cfg_path = tmp_path / "team.yaml"
    cfg_path.write_text(yaml.safe_dump({**base, "possession_value": "pv.yaml"}))
    with pytest.raises(ConfigError, match="field 'possession_value': file not found"):
        load_config(cfg_path)
    (tmp_path / "pv.yaml").write_text("format: nope\n")
    with pytest.raises(ConfigError, match=r"field 'possession_value': .*field 'format'"):
        load_config(cfg_path)
    (tmp_path / "pv.yaml").write_text(yaml.safe_dump(flat_table(0.0, 0.1)))
    assert load_config(cfg_path).possession_value == (tmp_path / "pv.yaml").resolve()
    cfg_path.write_text(yaml.safe_dump({**base, "possession_value": None}))
    assert load_config(cfg_path).possession_value is None


def test_shipped_table_loads_and_values_the_pitch_sensibly() -> None:
    path = Path(__file__).resolve().parent.parent / "conf" / "possession-value.yaml"
    v = load_valuation(path)
    assert isinstance(v, TableValuation)
    # fitted on real games: our ball is worth more in front of their goal than in front of ours, and theirs
    # hurts more in front of our goal than in front of theirs
    assert v.gain(45.0, 0.0) > v.gain(0.0, 0.0) > v.gain(-45.0, 0.0)
    assert v.loss(-45.0, 0.0) < v.loss(0.0, 0.0) < v.loss(45.0, 0.0)
    assert load_config(path.parent / "team.yaml").possession_value is None  # not used by default


# ------------------------------------------------------------------------------------------- fitting


def frame(t: int, mode: str, ball: tuple[float, float],
          at: dict[tuple[str, int], tuple[float, float]]) -> Frame:
    players = {(s, u): (60.0 + u, 40.0 if s == "l" else -40.0) for s in "lr" for u in range(1, 12)}
    players.update(at)
    return Frame(t, mode, ball, players)


def test_possession_samples_by_construction() -> None:
    frames = {}
    for t in range(1, 11):  # left 9 on the ball at (10, 5) ...
        frames[t] = frame(t, "play_on", (10.0, 5.0), {("l", 9): (10.3, 5.0)})
    for t in range(11, 21):  # ... then right 4 at (-20, -8); nobody near the ball in between keeps it theirs
        frames[t] = frame(t, "play_on", (-20.0, -8.0), {("r", 4): (-20.0, -8.5)})
    frames[21] = frame(21, "play_on", (0.0, 30.0), {})
    frames[30] = frame(30, "goal_r", (-52.6, 0.0), {})
    frames[31] = frame(31, "goal_r", (-52.6, 0.0), {})
    frames[400] = frame(400, "play_on", (0.0, 0.0), {("l", 10): (0.0, 0.5)})
    s = vf.possession_samples(frames, "l", horizon=25)
    assert vf.goal_times(frames) == [(30, "r")]
    assert len(s) == 22  # 21 play_on shows with a possessor (t = 21 keeps the right side's) + t = 400
    assert s.ours[:10].all() and not s.ours[10:21].any() and s.ours[21]
    assert (s.x[:10] == 10.0).all() and (s.y[:10] == 5.0).all()
    assert (s.x[10:20] == 20.0).all() and (s.y[10:20] == 8.0).all()  # the right side's frame
    # the right side's goal at 30 is within 25 cycles of t >= 5: -1 for the left, +1 for the right
    assert list(s.diff[:10]) == [0, 0, 0, 0, -1, -1, -1, -1, -1, -1]
    assert (s.diff[10:21] == 1.0).all() and s.diff[21] == 0.0


def test_fit_grid_constant_and_symmetric() -> None:
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-52, 52, 4000), rng.uniform(-33, 33, 4000)
    _, ys, g = vf.fit_grid(x, y, np.full(4000, 0.25))
    assert np.allclose(g, 0.25)
    v = np.where(y > 0, 1.0, 0.0) + 0.01 * x
    _, _, g = vf.fit_grid(x, y, v)
    assert np.allclose(g, g[:, ::-1])  # mirrored in y
    assert np.allclose(ys, -ys[::-1])


def test_fit_grid_recovers_a_smooth_trend_and_fills_empty_places_from_around() -> None:
    rng = np.random.default_rng(4)
    n = 60000
    x, y = rng.uniform(-52.5, 52.5, n), rng.uniform(-34, 34, n)
    truth = 0.004 * x  # linear in x: Gaussian smoothing leaves it unbiased away from the ends
    noisy = truth + rng.normal(0.0, 0.2, n)
    inner = None
    for prior in (0.0, vf.PRIOR_SHOWS):  # the prior's fallback (a broader fit) has the same trend inside
        xs, _, g = vf.fit_grid(x, y, noisy, prior=prior)
        inner = (xs > -35) & (xs < 35)
        assert np.abs(g[inner] - 0.004 * xs[inner, None]).max() < 0.02
    # no data in their half: nodes just beyond the data's edge take after it (~0 at x = 0) rather than the
    # pitch's mean (-0.105), and none carries the trend on (+0.2 at x = 51); far away the mean is left
    m = x < 0
    xs, _, g2 = vf.fit_grid(x[m], y[m], noisy[m])
    near = g2[np.argmin(np.abs(xs - 8.75))].mean()
    assert -0.07 < near < 0.0
    assert g2[-1].mean() == pytest.approx(noisy[m].mean(), abs=0.01)


def test_fit_table_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(5)
    n = 3000
    s = vf.ValueSamples(rng.random(n) < 0.5, rng.uniform(-50, 50, n), rng.uniform(-30, 30, n),
                        rng.integers(-1, 2, n).astype(float))
    t = vf.fit_table(s)
    p = tmp_path / "pv.yaml"
    vf.save_table(t, p, "a comment")
    assert p.read_text().startswith("# a comment")
    v = load_valuation(p)
    i, j = 10, 7
    assert v.ours(t["x"][i], t["y"][j]) == pytest.approx(t["ours"][i][j])
    shows = {"ours": int(s.ours.sum()), "theirs": int((~s.ours).sum())}
    assert yaml.safe_load(p.read_text())["shows"] == shows


def synth_game(path: Path) -> Path:
    """Left 'DelaunayFC' holds the ball at x = 30 for 40 cycles and scores; then right holds it at x = -10."""
    g = SynthLog("DelaunayFC", "Other")
    me, them = slot_index("l", 9), slot_index("r", 9)
    for _ in range(40):
        g.show(playmode="play_on", ball=(30.0, 0.0, 0.0, 0.0), moves={me: (30.2, 0.0)})
    g.show(playmode="goal_l", ball=(52.6, 0.0, 0.0, 0.0), score=(1, 0))
    for _ in range(40):
        g.show(playmode="play_on", ball=(10.0, 1.0, 0.0, 0.0), moves={me: (40.0, 20.0), them: (10.0, 1.3)})
    return g.write(path / "g.rcg")


def test_fit_script_end_to_end(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mod = load_script("fit_possession_value")
    rcg = synth_game(tmp_path)
    frames, _, _ = read_frames(rcg)
    assert vf.goal_times(frames)  # the synthetic goal is seen
    out = tmp_path / "pv.yaml"
    assert mod.main([str(tmp_path), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "1 games, 1 goals" in text
    t = yaml.safe_load(out.read_text())
    # ours: every sample is +1 (the goal within 300 cycles); theirs: every sample 0 -> the fit says so
    assert np.allclose(t["ours"], 1.0) and np.allclose(t["theirs"], 0.0)
    assert math.isclose(t["source"]["goals"], 1)


def test_fit_script_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mod = load_script("fit_possession_value")
    assert mod.main([str(tmp_path / "nothing"), "--out", str(tmp_path / "o.yaml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("fit_possession_value: error:") and "nothing" in err[-1]
    synth_game(tmp_path)
    assert mod.main([str(tmp_path), "--out", str(tmp_path / "o.yaml"), "--team", "Nobody"]) == 2
    assert "team 'Nobody' is not in this game" in capsys.readouterr().err
