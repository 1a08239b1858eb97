"""Consistency checker: planted defects are found at the right samples/players, clean data is clean.

Oracles: a synthetic affine formation (positions = A_j * ball + b_j, mirror-symmetric by construction)
whose leave-one-out prediction is exact and whose maps never fold; planted defects whose size is known
(a swap moves a player by the known partner distance); finite-difference Jacobians of the Delaunay
positioner for the fold ratios; the helios-base file read with the json module.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formations.check import Finding, Thresholds, check, find_folds, has_errors, loo_errors, summary
from formations.delaunay import DelaunayPositioner
from formations.model import Formation, Role, SBSPPlayer

HELIOS_NORMAL = "reference/formations/helios-base/formations-dt/normal-formation.conf"

ROLES = (
    Role(1, "Goalie", "G", "C", 0),
    Role(2, "CenterBack", "DF", "L", 3),
    Role(3, "CenterBack", "DF", "R", 2),
    Role(4, "SideBack", "DF", "L", 5),
    Role(5, "SideBack", "DF", "R", 4),
    Role(6, "DefensiveHalf", "MF", "C", 0),
    Role(7, "OffensiveHalf", "MF", "L", 8),
    Role(8, "OffensiveHalf", "MF", "R", 7),
    Role(9, "SideForward", "FW", "L", 10),
    Role(10, "SideForward", "FW", "R", 9),
    Role(11, "CenterForward", "FW", "C", 0),
)
# Per player: x gain, y gain, offset; partners share gains and have mirrored offsets (symmetric).
GAIN = np.array([(0.05, 0.05), *[(0.3, 0.3)] * 4, *[(0.35, 0.3)] * 6])
OFFSET = np.array(
    [(-45, 0), (-30, -6), (-30, 6), (-28, -18), (-28, 18), (-15, 0), (-5, -10), (-5, 10), (10, -20),
     (10, 20), (15, 0)],
    dtype=float,
)
GRID_X = np.linspace(-50, 50, 9)
GRID_Y = np.linspace(-30, 30, 7)


def affine_positions(balls: np.ndarray) -> np.ndarray:
    """The synthetic formation's exact positions (N, 11, 2) for (N, 2) balls."""
    return balls[:, None, :] * GAIN[None] + OFFSET[None]


def affine_formation(balls: np.ndarray | None = None, name: str = "affine") -> Formation:
    """Mirror-symmetric affine formation on a 9 x 7 grid of ball samples (63 samples)."""
    if balls is None:
        xx, yy = np.meshgrid(GRID_X, GRID_Y)
        balls = np.stack([xx.ravel(), yy.ravel()], axis=1)
    return Formation(name, "delaunay", ROLES, balls.copy(), affine_positions(balls))


def index_of(f: Formation, x: float, y: float) -> int:
    return int(np.nonzero((f.balls[:, 0] == x) & (f.balls[:, 1] == y))[0][0])


def kinds(findings: list[Finding], kind: str) -> list[Finding]:
    return [x for x in findings if x.kind == kind]


def test_affine_preconditions_hold() -> None:
    """The clean fixture is clean: on the pitch, players >= 2 m apart, all maps orientation-positive."""
    f = affine_formation()
    p = f.players
    assert np.all(np.abs(p[..., 0]) <= 52.5) and np.all(np.abs(p[..., 1]) <= 34)
    d = np.linalg.norm(p[:, :, None] - p[:, None, :], axis=-1) + np.eye(11) * 99
    assert d.min() > 2.0
    assert np.all(GAIN.prod(axis=1) > 0)


def test_clean_affine_formation_has_no_error_or_warning() -> None:
    f = affine_formation()
    findings = check(f)
    assert not has_errors(findings)
    assert [x for x in findings if x.level != "info"] == []
    # Leave-one-out is exact in the interior: the 7 x 5 inner grid points; the 28 boundary ones are skipped.
    errs = loo_errors(f.balls, f.players)
    assert len(errs) == 7 * 5
    assert {i for i, _ in errs} == {
        i for i, (x, y) in enumerate(f.balls) if abs(x) < 50 and abs(y) < 30
    }
    assert max(float(e.max()) for _, e in errs) < 1e-9
    (skipped,) = kinds(findings, "skipped")
    assert skipped.value == 28


def test_swapped_players_give_fold_and_top_loo_outlier_at_that_sample() -> None:
    f = affine_formation()
    k = index_of(f, 12.5, -10.0)
    f.players[k, [6, 7]] = f.players[k, [7, 6]]  # players 7 and 8 swapped at sample k
    gap = float(np.linalg.norm(affine_positions(f.balls[[k]])[0, 6] - affine_positions(f.balls[[k]])[0, 7]))
    findings = check(f)
    loo = kinds(findings, "loo_outlier")
    top = loo[0]
    assert top.samples == (k,) and set(top.players) == {7, 8} and top.level == "error"
    assert top.value == pytest.approx(gap, abs=1e-6)  # the others predict the unswapped positions exactly
    assert all(x.value <= top.value for x in loo)
    folds = kinds(findings, "fold")
    assert folds, "a 20 m swap inside a ~4 m star must invert some triangle"
    assert all(k in x.samples and set(x.players) <= {7, 8} for x in folds)
    assert {p for x in folds for p in x.players} == {7, 8}
    # Folded-area share: every grid triangle has area 12.5 * 10 / 2 of the 100 x 60 m hull.
    share = {x.players[0]: x for x in kinds(findings, "fold_area")}
    assert set(share) == {7, 8}
    for unum, x in share.items():
        n_folded = sum(1 for y in folds if y.players == (unum,))
        assert x.value == pytest.approx(n_folded * 62.5 / 6000.0)
    # The swap also breaks mirror symmetry between k and its mirror sample.
    km = index_of(f, 12.5, 10.0)
    asym = {x.samples[0]: set(x.players) for x in kinds(findings, "asymmetry")}
    assert asym == {k: {7, 8}, km: {7, 8}}


def test_duplicated_ball_is_found_with_both_indices() -> None:
    f = affine_formation()
    k = index_of(f, 0.0, 10.0)
    n = f.n_samples
    f.balls = np.vstack([f.balls, f.balls[k] + (0.2, 0.0)])
    f.players = np.concatenate([f.players, f.players[[k]]])
    (dup,) = kinds(check(f), "duplicate")
    assert dup.samples == (k, n) and dup.level == "error"
    assert dup.value == pytest.approx(0.2)
    # Above the threshold it is not reported.
    assert kinds(check(f, duplicate_distance=0.1), "duplicate") == []


def test_exact_duplicate_does_not_crash_and_reports_triangulation() -> None:
    f = affine_formation()
    f.balls = np.vstack([f.balls, f.balls[[5]]])
    f.players = np.concatenate([f.players, f.players[[5]]])
    findings = check(f)
    (dup,) = kinds(findings, "duplicate")
    assert dup.samples == (5, f.n_samples - 1) and dup.value == 0.0
    assert [x.level for x in kinds(findings, "triangulation")] == ["error"]


def test_players_on_top_of_each_other() -> None:
    f = affine_formation()
    k = index_of(f, -25.0, 0.0)
    f.players[k, 6] = f.players[k, 7] + (0.3, 0.0)
    close = kinds(check(f), "close_players")
    assert [(x.samples, x.players) for x in close] == [((k,), (7, 8))]
    assert close[0].value == pytest.approx(0.3) and close[0].level == "error"


def test_off_pitch_position() -> None:
    f = affine_formation()
    k = index_of(f, 37.5, -20.0)
    f.players[k, 8] = (20.0, -37.0)  # 3 m beyond the touch line
    off = kinds(check(f), "off_pitch")
    assert [(x.samples, x.players) for x in off] == [((k,), (9,))]
    assert off[0].value == pytest.approx(3.0)
    assert kinds(check(f, pitch_margin=3.5), "off_pitch") == []


def test_asymmetric_mirror_pair() -> None:
    f = affine_formation()
    k = index_of(f, -12.5, -20.0)
    km = index_of(f, -12.5, 20.0)
    f.players[k, 3] += (0.0, 2.0)  # player 4 moved; its partner 5 in the mirror sample is not
    asym = kinds(check(f), "asymmetry")
    assert {x.samples[0]: x.players for x in asym} == {k: (4,), km: (5,)}
    assert all(x.value == pytest.approx(2.0) for x in asym)
    assert kinds(check(f, symmetry_tolerance=2.5), "asymmetry") == []


def test_bad_thresholds_are_rejected() -> None:
    f = affine_formation()
    with pytest.raises(ValueError, match="unknown threshold"):
        check(f, nonsense=1.0)
    with pytest.raises(ValueError, match="player_distance"):
        check(f, player_distance=-1.0)
    with pytest.raises(ValueError, match="loo_error"):
        Thresholds(loo_warning=5.0, loo_error=1.0)


def sbsp_formation(players: list[SBSPPlayer]) -> Formation:
    return Formation("sbsp", "sbsp", ROLES, sbsp=tuple(players))


def spread_sbsp() -> list[SBSPPlayer]:
    """11 SBSP players on a 10 m ladder, moving with the ball at 0.3 and clamped to the pitch."""
    return [
        SBSPPlayer((-45.0 + 9 * j, -25.0 + 5 * j), (0.3, 0.3), (-52.0, 52.0), (-33.0, 33.0))
        for j in range(11)
    ]


def test_sbsp_is_checked_on_a_ball_grid() -> None:
    n_grid = len(np.arange(-52.5, 52.5 + 1e-9, 2.5)) * len(np.arange(-34, 34 + 1e-9, 2.5))
    clean = check(sbsp_formation(spread_sbsp()))
    assert [(x.level, x.kind) for x in clean] == [("info", "skipped")]
    assert clean[0].value == n_grid
    players = spread_sbsp()
    players[7] = dataclasses.replace(players[6])  # 8 copies 7: together at every ball
    players[9] = SBSPPlayer((58.0, 0.0), (0.0, 0.0), (50.0, 60.0), (-5.0, 5.0))  # 5.5 m behind the line
    findings = check(sbsp_formation(players))
    (close,) = kinds(findings, "close_players")
    assert close.players == (7, 8) and close.value == 0.0 and close.details["balls"] == n_grid
    (off,) = kinds(findings, "off_pitch")
    assert off.players == (10,) and off.value == pytest.approx(5.5) and off.details["balls"] == n_grid
    assert has_errors(findings)


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(6, 40),
)
def test_random_affine_maps_never_fold_and_loo_is_exact(seed: int, n: int) -> None:
    """Orientation-preserving affine players (det A > 0) on random balls: no folds, zero LOO error."""
    rng = np.random.default_rng(seed)
    balls = rng.uniform((-50, -32), (50, 32), size=(n, 2))
    d = np.linalg.norm(balls[:, None] - balls[None], axis=-1) + np.eye(n) * 99
    if d.min() < 0.5:
        return
    angle = rng.uniform(-np.pi, np.pi, 11)
    scale = rng.uniform(0.1, 1.0, (11, 2))
    rot = np.stack([np.cos(angle), -np.sin(angle), np.sin(angle), np.cos(angle)], axis=1).reshape(11, 2, 2)
    a = rot * scale[:, None, :]  # rotation times positive diagonal: det > 0
    b = rng.uniform(-20, 20, (11, 2))
    players = np.einsum("jkl,nl->njk", a, balls) + b
    roles = tuple(Role(j + 1, f"P{j + 1}") for j in range(11))
    f = Formation("random", "delaunay", roles, balls, players)
    findings = check(f, pitch_margin=1e6, player_distance=0.0)
    assert kinds(findings, "fold") == []
    for _, err in loo_errors(balls, players):
        assert float(err.max()) < 1e-7


# ------------------------------------------------------------------------------ helios-base file
@pytest.fixture(scope="module")
def helios(shared_dir):  # type: ignore[no-untyped-def]
    from formations.io import load

    path = shared_dir / HELIOS_NORMAL
    raw = json.loads(path.read_text())
    return load(path), raw


def test_helios_normal_findings(helios) -> None:  # type: ignore[no-untyped-def]
    f, raw = helios
    assert f.n_samples == len(raw["data"]) == 115
    findings = check(f)
    assert not has_errors(findings)
    counts = summary(findings)
    assert counts["warning"]["fold"] > 0 and counts["warning"]["asymmetry"] > 0
    # Sample 2 (ball on the centre spot): the centre forward stands off the axis: its mirror is off by 2|y|.
    s2 = raw["data"][2]
    assert (s2["ball"]["x"], s2["ball"]["y"]) == (0.0, 0.0)
    asym = {x.samples[0]: x for x in kinds(findings, "asymmetry")}
    assert 11 in asym[2].players
    assert asym[2].value == pytest.approx(2 * abs(s2["11"]["y"]), abs=1e-9)


def test_helios_fold_ratios_match_finite_difference_jacobians(helios) -> None:  # type: ignore[no-untyped-def]
    """Each triangle's area ratio is the determinant of the player's map there (checked numerically)."""
    f, _ = helios
    pos = DelaunayPositioner(f.balls, f.players)
    tris = np.asarray(pos.triangles)
    folds = find_folds(f.balls, f.players, tris, fold_tolerance=0.01, degenerate_ratio=0.0)
    flagged = {(x.samples, x.players[0]): x.value for x in folds}
    h = 1e-4
    for t in tris[:: max(1, len(tris) // 40)]:
        c = f.balls[t].mean(axis=0)
        p0 = pos.positions(c)
        jx = (pos.positions(c + np.array([h, 0.0])) - p0) / h
        jy = (pos.positions(c + np.array([0.0, h])) - p0) / h
        det = jx[:, 0] * jy[:, 1] - jx[:, 1] * jy[:, 0]
        key = tuple(int(i) for i in t)
        for j in range(11):
            if det[j] < -0.01 - 1e-6:
                assert flagged[(key, j + 1)] == pytest.approx(det[j], abs=1e-5)
            elif det[j] > -0.01 + 1e-6:
                assert (key, j + 1) not in flagged


def test_loo_prediction_agrees_with_delaunay_positioner(helios) -> None:  # type: ignore[no-untyped-def]
    """The checker's own leave-one-out interpolation equals DelaunayPositioner built without the sample."""
    f, _ = helios
    errs = dict(loo_errors(f.balls, f.players))
    n = f.n_samples
    for i in sorted(errs)[::20]:
        keep = np.arange(n) != i
        predicted = DelaunayPositioner(f.balls[keep], f.players[keep]).positions(f.balls[i])
        expected = np.linalg.norm(predicted - f.players[i], axis=1)
        np.testing.assert_allclose(errs[i], expected, atol=1e-9)
