"""rcl reader: a hand-written snippet, the reference half (against plain text counts), command splitting."""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from team.replay.rcg import LogError
from team.replay.rcl import COACH, PLAYER, REFEREE, TRAINER, parse_who, read_rcl, split_commands

DATA = Path(__file__).parent / "data"
REF = "reference/matches/helios-vs-helios-synch-half.rcl.gz"


def test_snippet_entries() -> None:
    es = list(read_rcl(DATA / "snippet.rcl"))
    assert len(es) == 12  # 13 lines, one blank
    e = es[0]
    assert (e.time, e.stoppage, e.kind, e.team, e.unum) == (0, 5, PLAYER, "Alpha", 1)
    assert e.commands == ("(init Alpha (version 19) (goalie))",)
    assert (es[1].team, es[1].unum) == ("Beta-2", 1)
    assert (es[2].kind, es[2].team, es[2].unum) == (COACH, "Alpha", 0)
    assert (es[3].kind, es[3].team) == (TRAINER, None)
    assert (es[4].kind, es[4].referee, es[4].commands) == (REFEREE, "kick_off_l", ("(referee kick_off_l)",))
    assert es[5].commands == ("(dash 100)", "(turn_neck 30)", '(say "a)(b c")', "(done)")
    assert es[5].command_names() == ("dash", "turn_neck", "say", "done")
    assert es[6].commands == ("(kick 50 -30.5)", "(turn_neck -10)")  # a space between commands
    assert es[7].commands == ('(say (freeform "hello (world)"))',)
    assert [(e.time, e.stoppage, e.referee) for e in es if e.kind == REFEREE] == [
        (0, 6, "kick_off_l"), (2, 0, "foul_charge_r"), (2, 1, "yellow_card_r_10"), (2, 31, "free_kick_l")]
    assert es[-1].line == 13 and es[-1].commands == ("(catch -45)",)


def test_reference_against_text_counts(shared_dir) -> None:
    path = shared_dir / REF
    with gzip.open(path, "rt") as fh:
        text = fh.read()
    lines = text.splitlines()
    es = list(read_rcl(path))
    assert len(es) == len(lines) == 81593
    assert sum(e.command_names().count("kick") for e in es) == text.count("(kick ")
    assert sum(e.command_names().count("dash") for e in es) == text.count("(dash ")
    refs = [(e.time, e.referee) for e in es if e.kind == REFEREE]
    assert len(refs) == text.count("(referee ")
    assert [r for r in refs if r[1].startswith("goal_")] == [(1140, "goal_r_1"), (2472, "goal_r_2")]
    assert refs[-1] == (3000, "time_over")
    # the sample.txt excerpt, line 32327
    e = es[32326]
    assert (e.time, e.stoppage, e.team, e.unum) == (1139, 0, "HELIOS_B", 10)
    assert e.commands == ("(dash 77.057)", "(turn_neck 0)", "(attentionto our 11)", "(done)")


def test_bad_lines(tmp_path) -> None:
    path = tmp_path / "bad.rcl"
    path.write_text("1,0\tRecv A_1: (dash 10)\n2,0\tRecv A_1: (dash 10\n"
                    "3,0\tgarbage\n4,0\tRecv A_2: (turn 5)\n")
    with pytest.raises(LogError, match=r"bad.rcl:2: unbalanced"):
        list(read_rcl(path))
    assert [e.time for e in read_rcl(path, strict=False)] == [1, 4]
    with pytest.raises(LogError, match="no such file"):
        read_rcl(tmp_path / "none.rcl")
    notlog = tmp_path / "x.rcl"
    notlog.write_text("ULG6\n")
    with pytest.raises(LogError, match=r"x.rcl:1: not an rcl text log"):
        list(read_rcl(notlog))


def test_gzip_truncated(tmp_path) -> None:
    data = gzip.compress((DATA / "snippet.rcl").read_bytes())
    path = tmp_path / "t.rcl.gz"
    path.write_bytes(data[:-12])
    with pytest.raises(LogError, match="truncated gzip"):
        list(read_rcl(path))


def test_parse_who() -> None:
    assert parse_who("HELIOS_A_11") == (PLAYER, "HELIOS_A", 11)
    assert parse_who("my_team_Coach") == (COACH, "my_team", 0)
    assert parse_who("Coach") == (TRAINER, None, 0)
    with pytest.raises(ValueError):
        parse_who("nobody")


_atom = st.text(alphabet="abcdefghijklmnopqrstuvwxyz0123456789_.-", min_size=1, max_size=8)
_quoted = st.text(alphabet="ab() ,.", max_size=8).map(lambda s: f'"{s}"')
_cmd = st.builds(lambda name, args: "(" + " ".join([name, *args]) + ")", _atom,
                 st.lists(st.one_of(_atom, _quoted, _atom.map(lambda a: f"({a} 1)")), max_size=4))


@given(st.lists(_cmd, min_size=1, max_size=6), st.sampled_from(["", " "]))
def test_split_commands_roundtrip(cmds: list[str], sep: str) -> None:
    assert split_commands(sep.join(cmds)) == cmds


def test_split_commands_rejects() -> None:
    assert split_commands("(a))") is None
    assert split_commands("(a") is None
    assert split_commands("(a) junk") is None
    assert split_commands('(say "open)') is None
    assert split_commands("(done)\x00") == ["(done)"]
