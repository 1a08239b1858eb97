"""Match-runner log readers, checked against the reference helios-vs-helios half and hand-made logs."""

from __future__ import annotations

import gzip
import re
import shutil
from pathlib import Path

import pytest

from team.match import MatchError, _format_command, _has_body_command, body_command_stats, final_score, main

REF = "reference/matches/helios-vs-helios-synch-half"


def unpacked(shared_dir: Path, tmp_path: Path, ext: str) -> Path:
    src = shared_dir / f"{REF}.{ext}.gz"
    if not src.exists():
        pytest.skip(f"{src} not found")
    dst = tmp_path / f"ref.{ext}"
    with gzip.open(src, "rb") as f, open(dst, "wb") as g:
        shutil.copyfileobj(f, g)
    return dst


def test_final_score_of_the_reference_half(shared_dir: Path, tmp_path: Path) -> None:
    # README.txt of the reference: "Result: HELIOS_A 0 - 2 HELIOS_B"
    assert final_score(unpacked(shared_dir, tmp_path, "rcg")) == ("HELIOS_A", "HELIOS_B", 0, 2)


def _rcg_body_counts(rcg: Path) -> dict[str, int]:
    """Executed body commands per player between the first and last show, from the server's counters."""
    first: dict[str, list[int]] = {}
    last: dict[str, list[int]] = {}
    player = re.compile(r"\(\(([lr]) (\d+)\) .*?\(c ([\d ]+)\)\)")
    with open(rcg) as f:
        for line in f:
            if not line.startswith("(show "):
                continue
            for m in player.finditer(line):
                c = [int(v) for v in m.group(3).split()]
                counts = [c[0], c[1], c[2], c[3], c[4], c[8]]  # kick dash turn catch move tackle
                key = f"{m.group(1)}{m.group(2)}"
                first.setdefault(key, counts)
                last[key] = counts
    return {k: sum(last[k]) - sum(first[k]) for k in last}


def test_body_command_share_agrees_with_the_servers_counters(shared_dir: Path, tmp_path: Path) -> None:
    rcl = unpacked(shared_dir, tmp_path, "rcl")
    rcg = unpacked(shared_dir, tmp_path, "rcg")
    stats = body_command_stats(rcl, last_cycle=3000)
    assert len(stats.per_player) == 22
    executed = _rcg_body_counts(rcg)
    for who, (cycles, missing) in stats.per_player.items():
        team, unum = who.rsplit("_", 1)
        key = ("l" if team == "HELIOS_A" else "r") + unum
        with_body = cycles - missing
        # the counters also include the few commands executed at T=1/before the first show; a body
        # command sent while frozen by a tackle is logged but not counted
        assert abs(with_body - executed[key]) <= 0.02 * cycles + 2, (who, with_body, executed[key])
    assert 0.0 <= stats.missing_share < 0.05


def test_body_command_stats_on_a_small_log(tmp_path: Path) -> None:
    rcl = tmp_path / "m.rcl"
    rcl.write_text(
        "0,1\tRecv A_1: (init A (version 19))\n"
        "0,2\tRecv A_1: (move -10 0)\n"  # before kick-off: not counted
        "0,3\t(referee kick_off_l)\n"
        "0,3\tRecv A_1: (turn 10)(done)\n"
        "0,3\tRecv B_1: (turn_neck 10)(done)\n"
        '1,0\tRecv A_1: (turn_neck 5)(say "(dash")(done)\n'
        "1,0\tRecv B_1: (dash (l 50 0) (r 50 0))(done)\n"
        "1,0\tRecv A_Coach: (done)\n"
        "1,7\t(referee kick_off_l)\n"  # a referee call alone in a key: no step, not a cycle
        "2,0\tRecv A_1: (dash 50)(done)\n"
        "2,0\tRecv B_1: (kick 50 0)\n"
        "3,0\tRecv A_1: (dash 50)(done)\n"
        "3,0\t(referee time_over)\n"
    )
    stats = body_command_stats(rcl, last_cycle=3)
    assert stats.per_player == {"A_1": (3, 1), "B_1": (3, 1)}
    assert stats.player_cycles == 6 and stats.missing == 2
    assert body_command_stats(rcl, teams=("A",)).per_player == {"A_1": (4, 1)}  # (3,0) is before time_over


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(dash 40)(turn_neck 3)(done)", True),
        ('(turn_neck 3)(say "(dash")(done)', False),
        ("(done)", False),
        ("(dash (l 50 0) (r 50 0))", True),
        ("(turn_neck 3)(move -1 2)", True),
        ("(catch 10)", True),
        ("(tackle 0 on)", True),
        ("(turn_neck 0)(change_view wide)(attentionto our 7)", False),
    ],
)
def test_has_body_command(text: str, expected: bool) -> None:
    assert _has_body_command(text) is expected


def test_team_command_placeholders() -> None:
    assert _format_command("run.sh -h {host} -p {port} -t {team}", host="h", port=5, team="T") == [
        "run.sh", "-h", "h", "-p", "5", "-t", "T",
    ]  # fmt: skip
    with pytest.raises(MatchError, match="unknown placeholder 'nope'"):
        _format_command("x {nope}", host="h")


def test_cli_errors_are_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                 monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    assert main(["--cycles", "0", "--log-dir", str(tmp_path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert main(["--cycles", "10", "--log-dir", str(tmp_path), "--right-name", "Way.Too.Long.Name.X"]) == 2
    assert "is not 1-15 characters" in capsys.readouterr().err
    monkeypatch.setenv("RCSSSERVER", str(tmp_path / "no-such-server"))
    assert main(["--cycles", "10", "--log-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no rcssserver found" in err and err.count("\n") == 1
