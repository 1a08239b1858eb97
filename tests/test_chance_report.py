"""Forward chances (team.replay.reference.best_forward_pass / forward_chances, scripts/chance_report.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay.reference import best_forward_pass, forward_chances, logged_kicks
from team.tactics import Snapshot
from team.tactics.snapshot import PlayerInfo

KEEPER = PlayerInfo(1, 51.0, 0.0, goalie=True)


def _snap(mates: tuple[PlayerInfo, ...], opps: tuple[PlayerInfo, ...] = (KEEPER,)) -> Snapshot:
    return Snapshot(x=0.0, y=0.0, ball_x=0.6, ball_y=0.0, teammates=mates, opponents=opps, unum=6)


def test_a_free_teammate_ahead_is_a_chance_and_a_marked_one_less_of_one() -> None:
    free = best_forward_pass(_snap((PlayerInfo(9, 16.0, 0.0),)))
    marked = best_forward_pass(_snap((PlayerInfo(9, 16.0, 0.0),), (KEEPER, PlayerInfo(4, 15.0, 0.5))))
    assert free > 0.9
    assert marked < free


def test_no_teammate_far_enough_ahead_is_no_chance() -> None:
    behind = _snap((PlayerInfo(9, -10.0, 5.0),))  # passes to him go back (no through pass either) ...
    assert best_forward_pass(behind) == 0.0
    assert best_forward_pass(behind, ahead=-20.0) > 0.9  # ... and are there
    ahead = _snap((PlayerInfo(9, 4.0, 8.0),))  # to him: passes and through passes up to 16 m up the pitch
    assert best_forward_pass(ahead) > 0.9
    assert best_forward_pass(ahead, ahead=20.0) == 0.0


def test_reference_half_chances(shared_dir: Path) -> None:
    """On the reference half: one value per final kick in the band, each a probability; a pass that must be
    taken further up the pitch is never likelier (each kick's options only shrink)."""
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    band = (10.0, 20.0)
    near, far = forward_chances(rcg, band, 5.0), forward_chances(rcg, band, 12.0)
    assert set(near) == set(far) == {"HELIOS_A", "HELIOS_B"}
    _, kicks, *_ = logged_kicks(rcg)
    assert 0 < sum(len(v) for v in near.values()) <= sum(k.theirs != "prep" for k in kicks)
    for name, ps in near.items():
        assert len(far[name]) == len(ps)
        assert all(0.0 <= p <= 1.0 for p in ps)
        assert all(f <= n + 1e-12 for n, f in zip(ps, far[name], strict=True))


def test_cli_output_and_bad_input(shared_dir: Path, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    cr = load_script("chance_report")
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    assert cr.main([str(rcg), "--band", "15", "20"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [ln.split(":")[0] for ln in out] == ["HELIOS_A", "HELIOS_B"]
    for args, says in (([str(tmp_path / "nope")], "no such file"), ([str(tmp_path)], str(tmp_path)),
                       ([str(rcg), "--band", "20", "10"], "--band 20 10")):
        assert cr.main(args) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err[-1].startswith("chance_report: error:") and says in err[-1], err
