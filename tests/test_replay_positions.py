"""Formation replay: a stub formation on a scripted log (exact targets known), golden files, the CLI,
and the real helios formation on the reference half (helios used that formation in that match)."""

from __future__ import annotations

import numpy as np
import pytest

from team.replay import positions as P
from team.replay.__main__ import main
from team.replay.rcg import read_rcg, slot_index
from team.replay.synth import SynthLog

HOME = np.array([(-40.0 + 4 * j, -15.0 + 3 * j) for j in range(11)])


class StubFormation:
    """Targets = home + ball * 0.5 in the team's own frame (the documented positions() API)."""

    def __init__(self, shift: dict[int, float] | None = None) -> None:
        self.home = HOME.copy()
        for unum, dx in (shift or {}).items():
            self.home[unum - 1, 0] += dx

    def positions(self, ball):
        b = np.asarray(ball, dtype=float)
        if b.ndim == 1:
            return self.home + 0.5 * b
        return self.home[None, :, :] + 0.5 * b[:, None, :]


BALLS = [(0.0, 0.0), (10.0, 5.0), (-20.0, -8.0), (30.5, 12.25), (-45.0, 20.0)]


def scripted(offset_index: int | None = None) -> SynthLog:
    """Left players exactly on the stub's targets, right players on the mirrored targets, in play_on.
    Shows in free_kick_l put everybody 30 m away (they must be ignored)."""
    g = SynthLog()
    for k, (bx, by) in enumerate(BALLS):
        left = HOME + 0.5 * np.array([bx, by])
        right = -(HOME + 0.5 * np.array([-bx, -by]))
        moves = {slot_index("l", j + 1): tuple(left[j]) for j in range(11)}
        moves.update({slot_index("r", j + 1): tuple(right[j]) for j in range(11)})
        if offset_index == k:
            x, y = moves[slot_index("l", 3)]
            moves[slot_index("l", 3)] = (x, y + 2.0)
        g.show(playmode="play_on", ball=(bx, by, 0.0, 0.0), moves=moves)
        if k == 2:
            far = {i: (50.0, 30.0) for i in range(22)}
            g.show(playmode="free_kick_l", moves=far)
    return g


def test_exact_targets_both_sides(tmp_path) -> None:
    game = read_rcg(scripted().write(tmp_path / "s.rcg"))
    for side in ("l", "r"):
        track = P.ball_track(game, side)
        assert len(track.cycles) == len(BALLS)
        errs = P.player_errors(P.formation_targets(StubFormation(), track), track)
        assert max(e.max for e in errs) == pytest.approx(0.0, abs=1e-9)


def test_error_stats_and_worst_cycle(tmp_path) -> None:
    game = read_rcg(scripted(offset_index=3).write(tmp_path / "s.rcg"))
    track = P.ball_track(game, "l")
    errs = P.player_errors(P.formation_targets(StubFormation(), track), track)
    e3 = errs[2]
    assert e3.max == pytest.approx(2.0) and e3.mean == pytest.approx(2.0 / len(BALLS))
    assert e3.worst_cycle == (5, 0)  # the 4th play_on show: T 4 is the free kick
    assert e3.p95 == pytest.approx(np.percentile([0, 0, 0, 2.0, 0], 95))
    assert all(e.max == pytest.approx(0.0, abs=1e-9) for e in errs if e.unum != 3)


@pytest.mark.parametrize("ext", [".npz", ".json"])
def test_golden_roundtrip(tmp_path, ext: str) -> None:
    game = read_rcg(scripted().write(tmp_path / "s.rcg"))
    track = P.ball_track(game, "r")
    targets = P.formation_targets(StubFormation(), track)
    path = P.write_golden(tmp_path / f"g{ext}", track, targets, {"note": "test"})
    golden = P.read_golden(path)
    assert np.allclose(golden["targets"], StubFormation().positions(-track.ball))  # stored in own frame
    assert P.compare_golden(golden, track, targets, 1e-6).ok
    shifted = P.formation_targets(StubFormation({5: 0.01}), track)
    res = P.compare_golden(golden, track, shifted, 1e-3)
    assert not res.ok and res.worst_unum == 5 and res.max_error == pytest.approx(0.01)
    assert P.compare_golden(golden, track, shifted, 0.02).ok
    other = P.ball_track(game, "l")
    assert "side" in P.compare_golden(golden, other, P.formation_targets(StubFormation(), other), 1).reason


def test_bad_golden_and_shape(tmp_path) -> None:
    bad = tmp_path / "bad.npz"
    bad.write_text("nope")
    with pytest.raises(ValueError, match=r"bad\.npz: not a golden file"):
        P.read_golden(bad)
    with pytest.raises(ValueError, match="no such golden file"):
        P.read_golden(tmp_path / "none.json")

    class Wrong:
        def positions(self, ball):
            return np.zeros((3, 2))

    game = read_rcg(scripted().write(tmp_path / "s.rcg"))
    with pytest.raises(ValueError, match="shape"):
        P.formation_targets(Wrong(), P.ball_track(game, "l"))


def test_cli_golden_exit_codes(tmp_path, monkeypatch, capsys) -> None:
    import formations

    log = str(scripted().write(tmp_path / "s.rcg"))
    monkeypatch.setattr(formations, "load", lambda path, **kw: StubFormation())
    gold = str(tmp_path / "g.npz")
    assert main(["positions", log, "--formation", "stub", "--side", "r", "--write-golden", gold]) == 0
    assert main(["positions", log, "--formation", "stub", "--side", "r", "--golden", gold]) == 0
    assert "OK" in capsys.readouterr().out
    monkeypatch.setattr(formations, "load", lambda path, **kw: StubFormation({7: 0.5}))
    assert main(["positions", log, "--formation", "stub", "--side", "r", "--golden", gold]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "player 7" in out
    assert main(["positions", log, "--formation", "stub", "--side", "r", "--golden", gold,
                 "--tolerance", "0.6"]) == 0
    assert main(["positions", log, "--formation", "stub", "--golden", str(tmp_path / "none.npz")]) == 2
    assert "no such golden file" in capsys.readouterr().err


def test_cli_bad_formation_file(tmp_path, capsys) -> None:
    log = str(scripted().write(tmp_path / "s.rcg"))
    bad = tmp_path / "f.conf"
    bad.write_text("this is not a formation\n")
    assert main(["positions", log, "--formation", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "f.conf" in err


def test_reference_helios_formation(shared_dir) -> None:
    """helios-base played this half with formations-dt: its play_on positions should follow the file's
    targets far better than chance, on both sides once the right side is mirrored."""
    import formations

    conf = shared_dir / "reference/formations/helios-base/formations-dt/normal-formation.conf"
    formation = formations.load(conf)
    game = read_rcg(shared_dir / "reference/matches/helios-vs-helios-synch-half.rcg.gz")
    means = {}
    for side in ("l", "r"):
        track = P.ball_track(game, side)
        targets = P.formation_targets(formation, track)
        means[side] = np.mean([e.mean for e in P.player_errors(targets, track)])
        # the wrong mirror (targets in the other side's frame) must be much worse
        wrong = -targets
        means[side + "_wrong"] = np.mean([e.mean for e in P.player_errors(wrong, track)])
    assert means["l"] < 10 and means["r"] < 10
    assert means["l_wrong"] > 2 * means["l"] and means["r_wrong"] > 2 * means["r"]
