"""Regression replay: a stored log of our own team, replayed through conf/formations/normal.yaml.

The golden file holds the normal formation's targets along the ball track of
``tests/data/regression/delaunayfc-vs-helios.rcg.gz`` (400 cycles, DelaunayFC left vs helios-base,
made by ``python -m team.match``). A formation or positioning change that moves any target by more
than 1 mm fails here; regenerate the golden (README, "Game logs") after an intended change.
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np
import pytest

import formations
from team.replay.__main__ import main as replay_main

DATA = Path(__file__).resolve().parent / "data" / "regression"
LOG = DATA / "delaunayfc-vs-helios.rcg.gz"
GOLDEN = DATA / "normal-golden.npz"
NORMAL = Path(__file__).resolve().parent.parent / "conf" / "formations" / "normal.yaml"


def _argv(formation: Path) -> list[str]:
    return ["positions", str(LOG), "--formation", str(formation), "--side", "l", "--golden", str(GOLDEN)]


def test_stored_log_matches_the_golden_targets(capsys: pytest.CaptureFixture[str]) -> None:
    assert replay_main(_argv(NORMAL)) == 0, capsys.readouterr().out


def test_golden_ball_track_is_the_logs_own_ball() -> None:
    """Independent of the replay code: the golden's balls are the rcg's play_on ball positions."""
    show = re.compile(r"^\(show (\d+) \(\(b\) (\S+) (\S+)")
    mode = "before_kick_off"
    balls: dict[int, tuple[float, float]] = {}
    with gzip.open(LOG, "rt", errors="replace") as f:
        for line in f:
            if line.startswith("(playmode "):
                mode = line.split()[2].rstrip(")")
            m = show.match(line)
            if m and mode == "play_on":
                balls.setdefault(int(m.group(1)), (float(m.group(2)), float(m.group(3))))
    golden = np.load(GOLDEN)
    got = {int(c[0]): tuple(b) for c, b in zip(golden["cycles"], golden["ball"], strict=True)}
    assert len(got) > 300
    for t, b in got.items():  # left side: our frame is the absolute frame
        assert b == pytest.approx(balls[t], abs=1e-6)


def test_golden_targets_are_the_formations_positions() -> None:
    golden = np.load(GOLDEN)
    f = formations.load(NORMAL)
    assert np.allclose(f.positions(golden["ball"]), golden["targets"], atol=1e-9)


def test_an_edited_formation_fails_the_regression(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = formations.load(NORMAL)
    i = int(np.argmin(np.hypot(*(f.balls - (10.0, 5.0)).T)))  # a midfield sample the ball passes near
    f.players[i, 6] += (3.0, 0.0)  # player 7 three metres further forward
    f.invalidate()
    edited = tmp_path / "edited.yaml"
    f.save(str(edited))
    assert replay_main(_argv(edited)) == 1
    assert "FAIL" in capsys.readouterr().out
