"""rcg reader: the real reference half, hand-written snippets and edited synthetic logs for edge cases."""

from __future__ import annotations

import gzip
import itertools
import json
import math
import random
from pathlib import Path

import numpy as np
import pytest

from team.replay.rcg import (
    C_KICK,
    FCOL,
    ICOL,
    LogError,
    read_rcg,
    slot_index,
    slot_player,
)
from team.replay.rcl import read_rcl
from team.replay.synth import SynthLog

DATA = Path(__file__).parent / "data"
REF = "reference/matches/helios-vs-helios-synch-half"


def small_log() -> SynthLog:
    g = SynthLog("Alpha", "Beta")
    g.show(playmode="kick_off_l")
    g.show(playmode="play_on", ball=(0.5, 0.25, 0.4, 0.2), kicks=[slot_index("l", 10)])
    g.show(ball=(0.9, 0.45, 0.376, 0.188), moves={slot_index("r", 9): (20.5, -3.25)})
    g.show(playmode="foul_charge_l")  # stoppage: the same T repeats
    g.show()
    g.show(playmode="free_kick_r")
    g.show(stamina={slot_index("r", 2): 4321.5})
    return g


# ------------------------------------------------------------------------------------ reference log

@pytest.fixture(scope="module")
def ref_frames(shared_dir):
    game = read_rcg(shared_dir / f"{REF}.rcg.gz")
    return game, list(game)


def test_reference_header(ref_frames) -> None:
    game, frames = ref_frames
    assert game.version == 6 and game.compressed
    assert len(game.player_types) == 18 and sorted(game.player_types) == list(range(18))
    assert game.player_types[0]["player_speed_max"] == 1.05 and game.player_types[1]["kick_rand"] == 0.152501
    assert game.server_param["ball_decay"] == 0.94 and game.server_param["half_time"] == 300
    assert game.player_param["allow_mult_default_type"] == 0
    assert len(frames) == 3280  # README.txt: 3280 show lines, T 1..3000
    assert frames[0].time == 1 and frames[-1].time == 3000
    assert (frames[-1].team_l, frames[-1].team_r, frames[-1].score_l, frames[-1].score_r) == \
        ("HELIOS_A", "HELIOS_B", 0, 2)
    assert game.messages == [(3000, 1, "(result 202612130403 HELIOS_A_0-vs-HELIOS_B_2)")]
    goals = [(t, m) for t, m in game.playmode_changes if m.startswith("goal_")]
    assert goals == [(1140, "goal_r"), (2472, "goal_r")]


def test_reference_values_from_sample_txt(ref_frames) -> None:
    """Numbers copied by hand from helios-vs-helios-synch-half.rcg.sample.txt lines 24 and 1718."""
    _, frames = ref_frames
    f = frames[0]
    assert f.playmode == "kick_off_l" and f.ball == (0.0, 0.0, 0.0, 0.0)
    g = f.player_state("l", 1)
    assert (g.type, g.state, g.x, g.y, g.body, g.neck) == (0, 0x9, -49.0, 0.0, -172.799, 90.0)
    assert g.stamina == 8000.0
    assert g.view_width == 180 and g.counts == (0, 0, 145, 0, 1, 146, 1, 1, 0, 0, 1, 0)
    p = f.player_state("l", 2)
    assert (p.type, p.state, p.x, p.y, p.vx, p.vy, p.body, p.neck) == (3, 1, -24.3453, -4.872, 0.2274, 0.0445,
                                                                      7.791, 10.0)
    assert (p.stamina, p.effort, p.recovery, p.capacity) == (7941.46, 0.967041, 1.0, 130559.0)
    assert p.focus == ("l", 1) and p.counts == (0, 1, 124, 0, 1, 126, 1, 0, 0, 0, 1, 0)
    [f1500] = [x for x in frames if x.time == 1500]
    assert f1500.ball == (-6.0512, 30.6522, -0.6706, -0.0349)
    assert f1500.player_state("l", 2).capacity == 84540.4


def test_reference_stoppage_against_rcl(ref_frames, shared_dir) -> None:
    """The rcl stoppage index of the call ending a pause equals the number of shows at that T."""
    _, frames = ref_frames
    calls = {(e.time, e.referee): e.stoppage for e in read_rcl(shared_dir / f"{REF}.rcl.gz")
             if e.kind == "referee"}
    assert sum(1 for f in frames if f.time == 1140) == calls[(1140, "kick_off_l")] == 51
    assert sum(1 for f in frames if f.time == 547) == calls[(547, "free_kick_l")] == 31
    assert sum(1 for f in frames if f.time == 2472) == calls[(2472, "kick_off_l")]
    at547 = [(f.stime, f.playmode) for f in frames if f.time == 547]
    assert at547 == [(0, "play_on")] + [(i, "foul_charge_r") for i in range(1, 31)]
    # stime restarts at 0 for every new T, and T never goes back
    for a, b in itertools.pairwise(frames):
        assert (b.time == a.time and b.stime == a.stime + 1) or (b.time > a.time and b.stime == 0)


def test_reference_slots_and_arrays(ref_frames) -> None:
    _, frames = ref_frames
    f = frames[100]
    assert f.floats.shape == (22, 15) and f.ints.shape == (22, 17)
    assert f.pos.shape == (22, 2) and np.all(np.abs(f.pos[:, 0]) < 60)
    assert all(f.player(i).side == slot_player(i)[0] for i in range(22))
    assert np.all(f.state != 0)  # all 22 connected
    assert frames[-1].ints[:, C_KICK].sum() > 0


# ------------------------------------------------------------------------------------ formats

@pytest.mark.parametrize("version", [4, 5, 6, -1])
@pytest.mark.parametrize("compress", [False, True])
def test_formats_agree(tmp_path, version: int, compress: bool) -> None:
    g = small_log()
    path = g.write(tmp_path / "x.rcg", version=version, compress=compress)
    game = read_rcg(path)
    assert game.version == version and game.compressed == compress
    assert game.server_param["ball_decay"] == 0.94
    frames = list(game)
    assert [(f.time, f.stime, f.playmode) for f in frames] == [
        (1, 0, "kick_off_l"), (2, 0, "play_on"), (3, 0, "play_on"), (4, 0, "foul_charge_l"),
        (4, 1, "foul_charge_l"), (5, 0, "free_kick_r"), (6, 0, "free_kick_r")]
    f = frames[2]
    assert f.ball == (0.9, 0.45, 0.376, 0.188)
    assert tuple(f.pos[slot_index("r", 9)]) == (20.5, -3.25)
    assert frames[1].state[slot_index("l", 10)] & 0x2 and not frames[2].state[slot_index("l", 10)] & 0x2
    assert frames[1].ints[slot_index("l", 10), ICOL["kick"]] == 1
    assert frames[-1].floats[slot_index("r", 2), FCOL["stamina"]] == 4321.5
    cap = frames[0].floats[:, FCOL["capacity"]]
    assert np.all(np.isnan(cap)) if version == 4 else np.all(cap == 130600)
    change_focus = frames[0].ints[:, ICOL["change_focus"]]
    assert np.all(change_focus == (-1 if version in (4, 5) else 0))
    assert (f.team_l, f.team_r) == ("Alpha", "Beta")


def test_snippet_arm_focus_penalties_msg() -> None:
    game = read_rcg(DATA / "v6_snippet.rcg")
    assert game.server_param["landmark_file"] == "~/x.xml"
    frames = list(game)
    p = frames[1].player_state("l", 2)
    assert p.arm == (10.0, -5.0) and p.focus == ("r", 3) and not p.view_high and p.view_width == 60
    assert (p.type, p.state, p.neck, p.capacity) == (7, 0x401, -30.0, 120000.0)
    assert p.counts == (1, 4, 2, 0, 0, 3, 1, 5, 0, 1, 2, 1)
    assert frames[1].floats[slot_index("l", 2), FCOL["focus_dist"]] == 12.5
    assert frames[0].player_state("l", 2).arm is None
    assert frames[1].penalties == (3, 2, 4, 1) and (frames[1].score_l, frames[1].score_r) == (1, 1)
    assert frames[1].team_r == "Beta-2"
    assert game.messages[0] == (2, 2, '(say \\"hi (there)\\")')


def test_json_players_in_any_order_and_arm(tmp_path) -> None:
    text = small_log().json_text()
    recs = json.loads(text)
    rnd = random.Random(3)
    for r in recs:
        if "show" in r:
            rnd.shuffle(r["show"]["players"])
            for p in r["show"]["players"]:
                if (p["side"], p["unum"]) == ("r", 4):
                    p.update(px=1.5, py=-2.5, fside="l", fnum=9)
    path = tmp_path / "j.rcg"
    path.write_text(json.dumps(recs))  # one line: the reader must not depend on line layout
    frames = list(read_rcg(path))
    assert len(frames) == 7
    p = frames[3].player_state("r", 4)
    assert p.arm == (1.5, -2.5) and p.focus == ("l", 9)
    assert frames[4].stime == 1
    ref = list(read_rcg(small_log().write(tmp_path / "t.rcg", 6)))
    for a, b in zip(frames, ref, strict=True):
        assert np.array_equal(a.floats[:, :6], b.floats[:, :6])


# ------------------------------------------------------------------------------------ bad input

def _lines(tmp_path: Path) -> list[str]:
    return small_log().text(6).splitlines(keepends=True)


def test_malformed_show_strict_and_lenient(tmp_path, caplog) -> None:
    lines = _lines(tmp_path)
    i = next(k for k, line in enumerate(lines) if line.startswith("(show 3 "))
    lines[i] = lines[i].replace("((r 9) 0 0x1 20.5", "((r 9) 0 0x1 2x0.5")
    path = tmp_path / "bad.rcg"
    path.write_text("".join(lines))
    with pytest.raises(LogError) as err:
        list(read_rcg(path))
    assert str(err.value).startswith(f"{path}:{i + 1}: malformed show record")
    game = read_rcg(path, strict=False)
    frames = list(game)
    assert len(frames) == 6 and game.warnings == 1 and 3 not in [f.time for f in frames]
    assert "skipped" in caplog.text


def test_bad_number_inside_valid_syntax(tmp_path) -> None:
    lines = _lines(tmp_path)
    i = next(k for k, line in enumerate(lines) if line.startswith("(show 2 "))
    lines[i] = lines[i].replace("(s 8000 1 1 130600)", "(s 8000 1.2.3 1 130600)", 1)
    path = tmp_path / "bad.rcg"
    path.write_text("".join(lines))
    with pytest.raises(LogError, match=rf"{path.name}:{i + 1}: malformed show record"):
        list(read_rcg(path))


def test_truncated_last_line_and_streaming(tmp_path) -> None:
    text = small_log().text(6)
    cut = text[: text.rindex("(show 6 ") + 900]
    path = tmp_path / "cut.rcg"
    path.write_text(cut)
    game = read_rcg(path)
    it = iter(game)
    assert next(it).time == 1  # frames stream before the bad line is reached
    with pytest.raises(LogError, match="truncated show record"):
        list(it)
    assert len(list(read_rcg(path, strict=False))) == 6


def test_truncated_gzip(tmp_path) -> None:
    data = gzip.compress(small_log().text(6).encode())
    path = tmp_path / "t.rcg.gz"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(LogError, match="truncated gzip"):
        list(read_rcg(path))
    game = read_rcg(path, strict=False)
    assert len(list(game)) < 7 and game.warnings == 1


def test_truncated_json(tmp_path) -> None:
    text = small_log().json_text()
    path = tmp_path / "t.json"
    path.write_text(text[: len(text) - 3000])
    with pytest.raises(LogError, match="truncated"):
        list(read_rcg(path))
    frames = list(read_rcg(path, strict=False))
    assert 0 < len(frames) < 7


def test_malformed_json_record_lenient(tmp_path) -> None:
    lines = small_log().json_text().splitlines(keepends=True)
    i = next(k for k, line in enumerate(lines) if '"show"' in line and '"time":3' in line)
    lines[i] = lines[i].replace('"x":', '"x":--', 1)  # -- is not JSON
    path = tmp_path / "m.json"
    path.write_text("".join(lines))
    with pytest.raises(LogError, match=rf"{path.name}:{i + 1}: malformed"):
        list(read_rcg(path))
    game = read_rcg(path, strict=False)
    assert [f.time for f in game] == [1, 2, 4, 4, 5, 6] and game.warnings == 1


@pytest.mark.parametrize(("content", "message"), [
    (b"ULG7\n(show 1)\n", "unsupported rcg version header 'ULG7'"),
    (b"ULG\x03\x00\x01binary", "binary rcg version 3 is not supported"),
    (b"hello world\n", "not an rcg game log"),
    (b"", "not an rcg game log"),
    (b"\x1f\x8bnot really gzip", "gzip"),
])
def test_not_a_log(tmp_path, content: bytes, message: str) -> None:
    path = tmp_path / "x.rcg"
    path.write_bytes(content)
    with pytest.raises(LogError, match=message) as err:
        read_rcg(path)
    assert "\n" not in str(err.value) and str(path) in str(err.value)


def test_missing_file(tmp_path) -> None:
    with pytest.raises(LogError, match="no such file"):
        read_rcg(tmp_path / "nope.rcg")


def test_unknown_record_strict(tmp_path) -> None:
    lines = _lines(tmp_path)
    lines.insert(6, "(frobnicate 1 2)\n")
    path = tmp_path / "u.rcg"
    path.write_text("".join(lines))
    with pytest.raises(LogError, match=r":7: unknown record"):
        list(read_rcg(path))
    assert len(list(read_rcg(path, strict=False))) == 7


def test_player_state_enabled_and_nan_defaults(tmp_path) -> None:
    frames = list(read_rcg(small_log().write(tmp_path / "a.rcg", 5)))
    p = frames[0].player_state("r", 11)
    assert p.enabled and p.arm is None and p.focus is None
    assert math.isnan(frames[0].floats[0, FCOL["focus_dist"]])  # ULG5: no (fp ...)


def test_stray_bytes_in_messages(tmp_path) -> None:
    """rcssserver 19 with record_messages logs garbage after '(start)': bytes that are not UTF-8 and raw
    control characters inside JSON strings. Both must still read."""
    text = small_log().text(6).encode()
    text = text.replace(b'(msg ', b'(msg 0 2 "Recv Coach: (start)X\xfc\x7f\x01")\n(msg ', 1)
    path = tmp_path / "s.rcg"
    path.write_bytes(text)
    game = read_rcg(path)
    assert len(list(game)) == 7 and game.messages[0][2].startswith("Recv Coach: (start)X")
    js = small_log().json_text().encode()
    msg = b'{"msg":{"time":0,"board":2,"message":"(start)X\xfc\x01"}},\n'
    js = js.replace(b'{"version"', msg + b'{"version"', 1)  # before the headers: they must still be read
    jpath = tmp_path / "s.json"
    jpath.write_bytes(js)
    game = read_rcg(jpath)
    assert game.server_param["ball_decay"] == 0.94 and game.json_info["version"] == "19.0.0"
    assert len(list(game)) == 7 and game.messages[0][2].startswith("(start)X")
