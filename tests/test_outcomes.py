"""team.replay.outcomes: decision-line parser, rcl matching, next-touch outcomes, shift fit, CLI errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from script_module import load_script

from team.replay import outcomes as oc

# The agent's format string (team/agent.py, Agent._with_ball), copied on purpose: the parser must follow it.
AGENT_FMT = "%s %s at (%.1f, %.1f): %s -> %s (%s; p %.2f)"
HEADER = "2026-12-13 10:41:02,123 DelaunayFC-10 INFO team.agent: "
REAL_LINE = ("2026-12-13 10:41:02,123 DelaunayFC-10 INFO team.agent: play_on 10 at (8.8, 21.5): dribble -> "
             "(kick 46.575 -141.433) (dribble: 10 takes it @6.0, opp 7@7.0; p 0.91)")


# ------------------------------------------------------------------------------------------------ parser


def test_parse_real_line() -> None:
    d = oc.parse_decision(REAL_LINE)
    assert d == oc.Decision("play_on", 10, 8.8, 21.5, "dribble", "(kick 46.575 -141.433)",
                            "dribble: 10 takes it @6.0, opp 7@7.0", 0.91)


@pytest.mark.parametrize("args", [
    ("play_on", 7, -12.34, 5.06, "pass", "(kick 80.5 -12.25)", "pass to 9 @4.0, opp 3@6.0", 0.6789),
    ("kick_in_l", 11, 0.0, -33.9, "clear", "(kick 100 0)", "clear", 1.0),
    ("play_on", 2, 40.04, -0.05, "hold", "(turn 30)", "hold: nearest opp 2 in 1.3", 0.004),
    ("play_on", 9, 1.0, 2.0, "shoot", "(kick 100 -3.5)", "shoot (left post); p 0.99 before", 0.5),
])
def test_parse_agent_format(args: tuple) -> None:
    line = HEADER + AGENT_FMT % args
    d = oc.parse_decision(line + "\n")
    mode, unum, x, y, kind, cmd, reason, p = args
    assert d is not None
    assert (d.mode, d.unum, d.kind, d.command, d.reason) == (mode, unum, kind, cmd, reason)
    assert d.x == float(f"{x:.1f}") and d.y == float(f"{y:.1f}") and d.p == float(f"{p:.2f}")


@given(st.floats(-60, 60), st.floats(-40, 40), st.floats(0, 1), st.integers(1, 11),
       st.sampled_from(["pass", "through", "dribble", "shoot", "clear", "hold"]),
       st.text(st.characters(blacklist_categories=("Cc", "Cs")), max_size=40))
def test_parse_agent_format_property(x: float, y: float, p: float, unum: int, kind: str, reason: str) -> None:
    cmd = f"(kick {abs(x) * 1.5:.3f} {y * 4:.3f})"
    d = oc.parse_decision(HEADER + AGENT_FMT % ("play_on", unum, x, y, kind, cmd, reason, p))
    assert d is not None
    assert (d.unum, d.kind, d.command, d.reason) == (unum, kind, cmd, reason)
    assert abs(d.x - x) <= 0.05 + 1e-9 and abs(d.y - y) <= 0.05 + 1e-9 and abs(d.p - p) <= 0.005 + 1e-9


@pytest.mark.parametrize("line", [
    "",
    "2026-12-13 10:40:46,759 DelaunayFC-10 INFO team.player: connected as DelaunayFC 10 on side l",
    "2026-12-13 10:44:20,401 DelaunayFC-10 INFO team.player.timing: decision timing: cycles=4268",
    REAL_LINE[:-12],  # truncated
    REAL_LINE.replace("team.agent", "team.coach"),
])
def test_parse_other_lines(line: str) -> None:
    assert oc.parse_decision(line) is None


# ------------------------------------------------------------------------------------------------ fit


def _draw(rng: np.random.Generator, n: int, delta: float, scale: float) -> tuple[list[float], list[bool]]:
    """Outcomes drawn from sigmoid(logit(p) - delta / scale), written out here (not via the module)."""
    ps = [float(v) for v in rng.uniform(0.05, 0.95, n)]
    kept = []
    for p in ps:
        q = 1.0 / (1.0 + math.exp(-(math.log(p / (1.0 - p)) - delta / scale)))
        kept.append(bool(rng.random() < q))
    return ps, kept


@pytest.mark.parametrize(("delta", "scale"), [(2.0, 1.0), (-1.0, 1.0), (3.0, 2.0), (0.0, 1.0)])
def test_fit_shift_recovers_known_shift(delta: float, scale: float) -> None:
    ps, kept = _draw(np.random.default_rng(20261213), 6000, delta, scale)
    assert abs(oc.fit_shift(ps, kept, scale) - delta) <= 0.3


def test_fit_shift_bad_input() -> None:
    with pytest.raises(ValueError, match="non-empty"):
        oc.fit_shift([], [], 1.0)
    with pytest.raises(ValueError, match="scale"):
        oc.fit_shift([0.5], [True], 0.0)


def test_calibrate_buckets_by_hand() -> None:
    rows = [(0.1, False), (0.3, True), (0.5, True), (0.8, False), (0.9, True), (1.0, True)]
    samples = [oc.Sample("pass", p, k, i, 7, "X", 1) for i, (p, k) in enumerate(rows)]
    (c,) = oc.calibrate(samples, 1.0, min_fit=100)
    assert c.kind == "pass" and c.n == 6 and c.shift is None
    assert c.mean_p == pytest.approx(3.6 / 6) and c.kept_rate == pytest.approx(4 / 6)
    assert c.brier == pytest.approx((0.01 + 0.49 + 0.25 + 0.64 + 0.01 + 0.0) / 6)
    assert [(b.n, b.kept_rate) for b in c.buckets] == [(2, 0.5), (1, 1.0), (1, 0.0), (2, 1.0)]
    table = oc.format_table([c], 1.0)
    assert table.splitlines()[1].startswith("pass")


# ------------------------------------------------------------------------------------------------ outcomes

US, THEM = "DelaunayFC", "Opp"
SIDES = {US: "l", THEM: "r"}
KICK = "(kick 50 0)"


def _frames(n: int, players: dict[int, dict[tuple[str, int], tuple[float, float]]],
            modes: dict[int, str] | None = None) -> dict[int, oc.Frame]:
    """Frames 100..100+n-1, ball at (0, 0); `players[t]` positions at cycle t (everyone else far away)."""
    modes = modes or {}
    return {t: oc.Frame(t, modes.get(t, "play_on"), (0.0, 0.0), players.get(t, {}))
            for t in range(100, 100 + n)}


def _run(kind: str, contacts: list[oc.Command], frames: dict[int, oc.Frame]) -> oc.MatchResult:
    d = oc.Decision("play_on", 7, 0.25, -0.5, kind, KICK, "test", 0.8)
    kicks = [(c.time, c.text) for c in contacts if (c.team, c.unum) == (US, 7) and c.text.startswith("(kick")]
    matched = oc.match_decisions([d], kicks)
    assert matched == [(d, 100)]
    return oc.outcomes(matched, oc.find_touches(contacts, frames, SIDES), frames, US, SIDES[US])


@pytest.mark.parametrize(("kicker_x", "used"), [(0.5, True), (1.25, True), (1.35, False), (14.0, False)])
def test_decision_without_the_ball_in_reach_is_counted_apart(kicker_x: float, used: bool) -> None:
    """A kick decision made with the real ball out of reach is a world-model error, not an outcome."""
    frames = _frames(10, {100: {("l", 7): (kicker_x, 0.0)}, 104: {("r", 3): (0.0, 1.0)}})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(104, THEM, 3, "(kick 20 0)")]
    r = _run("pass", contacts, frames)
    assert (len(r.samples), r.counts.no_ball) == ((1, 0) if used else (0, 1))
    assert r.counts.decisions == 1


def test_opponent_touch_next_is_not_kept() -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)},
                          102: {("l", 9): (4.0, 0.0)},  # kicks from 4 m: not a touch
                          104: {("r", 3): (0.0, 1.0)}})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(102, US, 9, "(kick 10 0)"),
                oc.Command(104, THEM, 3, "(kick 20 0)")]
    r = _run("pass", contacts, frames)
    assert [(s.kept, s.next_team, s.next_unum, s.kind) for s in r.samples] == [(False, THEM, 3, "pass")]
    assert (r.samples[0].x, r.samples[0].y) == (0.25, -0.5)  # the decision's logged position
    assert r.counts.samples == 1 and r.counts.decisions == 1


def test_teammate_touch_next_is_kept() -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}, 104: {("l", 9): (1.2, 0.0)},
                          106: {("r", 3): (0.0, 0.3)}})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(104, US, 9, "(tackle 0)"),
                oc.Command(106, THEM, 3, "(kick 20 0)")]
    r = _run("pass", contacts, frames)
    assert [(s.kept, s.next_unum) for s in r.samples] == [(True, 9)]


def test_contested_touch_is_not_kept() -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}, 103: {("l", 9): (0.5, 0.0), ("r", 4): (0.0, 0.5)}})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(103, US, 9, "(kick 10 0)"),
                oc.Command(103, THEM, 4, "(kick 10 180)")]
    r = _run("dribble", contacts, frames)
    assert [(s.kept, s.next_unum) for s in r.samples] == [(False, 4)]


@pytest.mark.parametrize("mode_at", [101, 104])
def test_mode_change_before_touch_is_skipped(mode_at: int) -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}, 104: {("l", 9): (0.5, 0.0)}}, {mode_at: "kick_in_r"})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(104, US, 9, "(kick 10 0)")]
    r = _run("clear", contacts, frames)
    assert r.samples == [] and r.counts.mode_change == 1


def test_mode_change_after_touch_is_used() -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}, 104: {("r", 2): (0.5, 0.0)}}, {105: "kick_in_l"})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(104, THEM, 2, "(kick 10 0)")]
    r = _run("clear", contacts, frames)
    assert [s.kept for s in r.samples] == [False]


@pytest.mark.parametrize(("again", "used"), [(101, False), (102, False), (103, True)])
def test_multi_kick_shot(again: int, used: bool) -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}, again: {("l", 7): (0.5, 0.0)}})
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(again, US, 7, "(kick 100 5)")]
    r = _run("shoot", contacts, frames)
    assert (len(r.samples), r.counts.multi_kick) == ((1, 0) if used else (0, 1))


def test_no_later_touch() -> None:
    frames = _frames(5, {100: {("l", 7): (0.5, 0.0)}})
    r = _run("pass", [oc.Command(100, US, 7, KICK)], frames)
    assert r.samples == [] and r.counts.no_touch == 1


def test_match_decisions_in_order() -> None:
    def dec(cmd: str) -> oc.Decision:
        return oc.Decision("play_on", 7, 0.0, 0.0, "pass", cmd, "", 0.5)

    kicks = [(10, "(kick 1 2)"), (12, "(kick 3 4)"), (15, "(kick 1 2)"), (20, "(kick 5 6)")]
    ds = [dec("(kick 1 2)"), dec("(kick 9 9)"), dec("(kick 3 4)"), dec("(kick 1 2)"), dec("(kick 3 4)")]
    assert [t for _, t in oc.match_decisions(ds, kicks)] == [10, None, 12, 15, None]


# ------------------------------------------------------------------------------------------------ I/O errors


def test_directory_errors(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no such directory"):
        oc.match_directory(tmp_path / "absent")
    with pytest.raises(ValueError, match=r"no \.rcg file"):
        oc.match_directory(tmp_path)
    (tmp_path / "a.rcg").write_text("ULG6\n")
    (tmp_path / "a.rcl").write_text("")
    with pytest.raises(ValueError, match=r"no player logs DelaunayFC-UNUM\.log"):
        oc.match_directory(tmp_path)
    (tmp_path / "DelaunayFC-7.log").write_text("2026-12-13 10:40:46,759 DelaunayFC-7 INFO team.player: hi\n")
    with pytest.raises(ValueError, match="--log-level INFO") as exc:
        oc.match_directory(tmp_path)
    assert str(tmp_path) in str(exc.value)


def _cli():
    return load_script("calibrate_actions")


def test_cli_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cli = _cli()
    assert cli.main([str(tmp_path / "absent")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no such directory" in err and "Traceback" not in err
    assert cli.main([str(tmp_path)]) == 2
    assert "no .rcg file" in capsys.readouterr().err


# ---------------------------------------------------------------------------------- decisions by x band


@given(st.lists(st.tuples(st.floats(-70, 70), st.sampled_from(["pass", "hold", "shoot"]),
                          st.sampled_from(["play_on", "kick_in_l"])), max_size=40))
def test_decisions_by_band_counts_each_play_on_decision_once(rows: list) -> None:
    """Every play_on decision lands in exactly one band, the one whose edges hold its x (clamped at the ends);
    other modes are left out. Oracle: a plain comparison per band."""
    ds = [oc.Decision(mode, 9, x, 0.0, kind, "(kick 1 0)", "r", 0.5) for x, kind, mode in rows]
    got = oc.decisions_by_band(ds)
    e = oc.BAND_EDGES
    for kind in ("pass", "hold", "shoot"):
        xs = [d.x for d in ds if d.kind == kind and d.mode == "play_on"]
        want = [sum(1 for x in xs if (i == 0 or x >= e[i]) and (i == len(e) - 2 or x < e[i + 1]))
                for i in range(len(e) - 1)]
        assert got.get(kind, [0] * (len(e) - 1)) == want


def test_attack_report_decision_table(shared_dir: Path, tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    """attack_report reads the player logs beside the rcg: two decisions in band 0..26.25, one at 30 (a
    match directory made of the reference half and a hand-written log)."""
    ar = load_script("attack_report")
    src = shared_dir / "reference" / "matches"
    for name in ("helios-vs-helios-synch-half.rcg.gz", "helios-vs-helios-synch-half.rcl.gz"):
        (tmp_path / name).symlink_to(src / name)
    lines = [HEADER + AGENT_FMT % ("play_on", 9, x, 1.0, kind, "(kick 50 0)", "why", 0.7)
             for x, kind in ((3.0, "pass"), (20.0, "pass"), (30.0, "shoot"))]
    lines.append(HEADER + AGENT_FMT % ("kick_in_l", 9, 3.0, 1.0, "pass", "(kick 50 0)", "why", 0.7))
    (tmp_path / "HELIOS_A-9.log").write_text("\n".join(lines) + "\n")
    assert ar.main([str(tmp_path), "--team", "HELIOS_A"]) == 0
    out = capsys.readouterr().out.splitlines()
    i = out.index("HELIOS_A: with-ball decisions a match (play_on) by x")
    rows = {ln.split()[0]: [float(v) for v in ln.split()[1:]] for ln in out[i + 2:i + 5]}
    assert rows == {"pass": [0.0, 0.0, 2.0, 0.0], "shoot": [0.0, 0.0, 0.0, 1.0], "all": [0.0, 0.0, 2.0, 1.0]}


def test_attack_report_leaves_out_logs_it_cannot_tell_apart(shared_dir: Path, tmp_path: Path,
                                                             caplog: pytest.LogCaptureFixture) -> None:
    """Two game logs in one directory with one set of player logs: whose decisions they are cannot be told, so
    the decision table reads none of them (and says so) instead of counting them into each match."""
    ar = load_script("attack_report")
    src = shared_dir / "reference" / "matches"
    for stem in ("a", "b"):
        for ext in ("rcg.gz", "rcl.gz"):
            (tmp_path / f"{stem}.{ext}").symlink_to(src / f"helios-vs-helios-synch-half.{ext}")
    (tmp_path / "HELIOS_A-9.log").write_text(
        HEADER + AGENT_FMT % ("play_on", 9, 3.0, 1.0, "pass", "(kick 50 0)", "why", 0.7) + "\n")
    with caplog.at_level("WARNING"):
        rep = ar.read_match(tmp_path / "a.rcg.gz", tmp_path / "a.rcl.gz", "HELIOS_A")
    assert rep.decisions == [] and "2 game logs" in caplog.text
    (tmp_path / "b.rcg.gz").unlink()  # the control: alone in its directory, the log is read
    rep = ar.read_match(tmp_path / "a.rcg.gz", tmp_path / "a.rcl.gz", "HELIOS_A")
    assert len(rep.decisions) == 1


def test_match_files_in_leaves_out_the_servers_incomplete_files(tmp_path: Path) -> None:
    """A running match's incomplete.rcg (a file) and an aborted one's (a dangling link) are no game logs;
    real ones, gzipped or not, are, sorted; other patterns are honoured."""
    for name in ("b.rcg", "a.rcg.gz", "incomplete.rcg", "x.rcl", "incomplete.rcl"):
        (tmp_path / name).write_text("")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "incomplete.rcg").symlink_to(tmp_path / "sub" / "gone.rcg")
    assert oc.match_files_in(tmp_path) == [tmp_path / "a.rcg.gz", tmp_path / "b.rcg"]
    assert oc.match_files_in(tmp_path, ("*.rcl",)) == [tmp_path / "x.rcl"]
    assert oc.match_files_in(tmp_path / "sub") == []
    with pytest.raises(ValueError, match=r"several \.rcg files"):
        oc.one_file(tmp_path, ("*.rcg", "*.rcg.gz"), ".rcg")


@pytest.mark.parametrize(("opp_at", "kept"), [(101, False), (102, False), (103, True), (None, True)])
def test_a_hold_is_lost_only_to_an_opponents_touch_within_its_cycles(opp_at: int | None, kept: bool) -> None:
    """A hold (a stop kick) is valued for the HOLD_CYCLES after it: the holder's own next kick is no outcome
    (with the next-touch rule every hold read as kept), an opponent's touch within them loses it, a later one
    does not."""
    from team.tactics.decide import HOLD_CYCLES

    assert HOLD_CYCLES == 2.0  # (the cases below are written for it)
    players = {100: {("l", 7): (0.5, 0.0)}, 101: {("l", 7): (0.5, 0.0)}}
    contacts = [oc.Command(100, US, 7, KICK), oc.Command(101, US, 7, "(kick 20 0)")]
    if opp_at is not None:
        players.setdefault(opp_at, {})[("r", 3)] = (0.0, 0.5)
        contacts.append(oc.Command(opp_at, THEM, 3, "(tackle 0)"))
    frames = _frames(10, players)
    r = _run("hold", sorted(contacts, key=lambda c: c.time), frames)
    assert [(s.kind, s.kept, s.next_team, s.next_unum) for s in r.samples] == [
        ("hold", kept, US if kept else THEM, 7 if kept else 3)]
    if opp_at != 101:  # the next-touch rule, for any other kind: the holder's own kick at 101 keeps it
        dribble = _run("dribble", sorted(contacts, key=lambda c: c.time), frames)
        assert [s.kept for s in dribble.samples] == [True]


def test_a_hold_when_play_stops_within_its_cycles_is_skipped() -> None:
    frames = _frames(10, {100: {("l", 7): (0.5, 0.0)}}, {102: "kick_in_r"})
    r = _run("hold", [oc.Command(100, US, 7, KICK)], frames)
    assert r.samples == [] and r.counts.mode_change == 1
