"""``python -m team.replay``: stats output, pictures, and one-line errors with exit status 2."""

from __future__ import annotations

import gzip
import json
import subprocess
import sys

import numpy as np
import pytest

from team.replay.__main__ import main
from team.replay.pictures import find_frame
from team.replay.rcg import LogError, read_rcg, slot_index
from team.replay.synth import SynthLog

PNG = b"\x89PNG\r\n\x1a\n"


def tiny(tmp_path):
    g = SynthLog("Ants", "Bees")
    g.show(playmode="kick_off_l")
    for t in range(2, 30):
        x = -10.0 + 0.4 * t
        g.show(playmode="play_on", ball=(x + 0.5, 1.0, 0.2, 0.0), moves={slot_index("l", 7): (x, 1.0)},
               kicks=[slot_index("l", 7)] if t % 5 == 0 else [])
    return g.write(tmp_path / "tiny.rcg")


def test_stats_table_and_json(tmp_path, capsys) -> None:
    log = str(tiny(tmp_path))
    assert main(["stats", log]) == 0
    out = capsys.readouterr().out
    assert "Ants 0 - 0 Bees" in out and "passes" in out and "l7" in out
    assert main(["stats", log, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["left"]["kicks"] == 5 and d["players"][slot_index("l", 7)]["distance"] == pytest.approx(27 * 0.4)


def test_stats_with_rcl(tmp_path, capsys) -> None:
    log = str(tiny(tmp_path))
    rcl = tmp_path / "tiny.rcl"
    rcl.write_text("4,0\tRecv Ants_7: (kick 20 0)\n4,0\tRecv Ants_7: (turn 10)\n"
                   "5,0\t(referee foul_charge_r)\n")
    assert main(["stats", log, "--rcl", str(rcl), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["left"]["kick_commands"] == 1 and d["right"]["referee"] == {"foul_charge": 1}
    assert d["players"][slot_index("l", 7)]["commands"] == {"kick": 1, "turn": 1}


@pytest.mark.parametrize(("content", "needle"), [
    (None, "no such file"),
    (b"0,1\tRecv A_1: (dash 1)\n", "not an rcg game log"),
    (b"ULG9\n", "unsupported rcg version header 'ULG9'"),
    ("truncated-gzip", "truncated gzip"),
])
def test_bad_input_one_line_exit_2(tmp_path, capsys, content, needle: str) -> None:
    path = tmp_path / "x.rcg"
    if content == "truncated-gzip":
        data = gzip.compress(tiny(tmp_path).read_bytes())
        path.write_bytes(data[: len(data) - 20])
    elif content is not None:
        path.write_bytes(content)
    assert main(["stats", str(path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_bad_flag_is_one_line_via_subprocess(tmp_path) -> None:
    r = subprocess.run([sys.executable, "-m", "team.replay", "stats", "--nope", "x"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--nope" in r.stderr
    r = subprocess.run([sys.executable, "-m", "team.replay", "heatmap", str(tiny(tmp_path)), "--side", "l",
                        "--unum", "12", "-o", str(tmp_path / "h.png")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--unum must be 1..11" in r.stderr


def test_picture_and_heatmap(tmp_path, capsys) -> None:
    log = str(tiny(tmp_path))
    out = tmp_path / "p.png"
    assert main(["picture", log, "--cycle", "10", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == PNG and out.stat().st_size > 10_000
    hm = tmp_path / "h.png"
    assert main(["heatmap", log, "--side", "l", "--unum", "7", "-o", str(hm)]) == 0
    assert hm.read_bytes()[:8] == PNG
    assert main(["picture", log, "--cycle", "999", "-o", str(out)]) == 2
    assert "no show at cycle 999" in capsys.readouterr().err


def test_picture_with_formation(tmp_path, monkeypatch) -> None:
    import formations

    class Stub:
        def positions(self, ball):
            return np.tile(np.asarray(ball, dtype=float), (11, 1)) + np.arange(11)[:, None]

    monkeypatch.setattr(formations, "load", lambda path, **kw: Stub())
    out = tmp_path / "f.png"
    assert main(["picture", str(tiny(tmp_path)), "--cycle", "5", "--formation", "x", "--side", "r",
                 "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == PNG


def test_find_frame(tmp_path) -> None:
    game = read_rcg(tiny(tmp_path))
    assert find_frame(game, 7).time == 7
    with pytest.raises(LogError, match="stoppage 3"):
        find_frame(game, 7, 3)
