"""Hindsight: kicks re-valued on the true field (team.replay.hindsight, scripts/hindsight_report.py)."""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np
import pytest
from script_module import load_script

from team.replay import hindsight as hs
from team.replay import outcomes as oc
from team.replay import rcg as R
from team.replay.reference import snapshot_at
from team.tactics.decide import reason_receiver

HEADER = "2026-12-13 10:41:02,123 HELIOS_A-9 INFO team.agent: "
AGENT_FMT = "%s %s at (%.1f, %.1f): %s -> %s (%s; p %.2f)"


def _show(players: dict[tuple[str, int], tuple[float, float, float]], ball: tuple[float, float, float, float],
          width: float = 60.0, neck: float = 0.0) -> R.ShowFrame:
    """A show with the given players (x, y, body; absolute) on the pitch and everyone else off it."""
    floats = np.full((R.N_SLOTS, len(R.FLOAT_COLUMNS)), np.nan)
    ints = np.zeros((R.N_SLOTS, len(R.INT_COLUMNS)), dtype=np.int64)
    for (side, unum), (x, y, body) in players.items():
        i = R.slot_index(side, unum)
        floats[i, :6] = (x, y, 0.0, 0.0, body, neck)
        floats[i, R.FCOL["view_width"]] = width
        ints[i, R.T_STATE] = R.STATE_STAND
    return R.ShowFrame(1, 0, "play_on", "A", "B", 0, 0, ball, floats, ints)


@pytest.mark.parametrize(("x", "y", "body", "neck", "seen"), [
    (20.0, 20.0 * math.tan(math.radians(25.0)), 0.0, 0.0, True),  # 25 deg off: inside the 60 deg cone
    (20.0, 20.0 * math.tan(math.radians(35.0)), 0.0, 0.0, False),  # 35 deg off: outside
    (20.0, 20.0 * math.tan(math.radians(35.0)), 90.0, -55.0, True),  # the neck turns the cone onto it
    (-2.0, 0.5, 0.0, 0.0, True),  # behind him but within visible_distance
    (-5.0, 0.0, 0.0, 0.0, False),
])
def test_in_view(x: float, y: float, body: float, neck: float, seen: bool) -> None:
    f = _show({("l", 6): (0.0, 0.0, body)}, (0.0, 0.0, 0.0, 0.0), neck=neck)
    assert hs.in_view(f, R.slot_index("l", 6), x, y) is seen


def test_seen_before_any_show_of_the_window() -> None:
    away = _show({("l", 6): (0.0, 0.0, 180.0), ("r", 4): (15.0, 0.0, 0.0)}, (0.0, 0.0, 0.0, 0.0))
    facing = _show({("l", 6): (0.0, 0.0, 0.0), ("r", 4): (15.0, 0.0, 0.0)}, (0.0, 0.0, 0.0, 0.0))
    me, him = R.slot_index("l", 6), R.slot_index("r", 4)
    assert not hs.seen_before([away, None, away], me, him)
    assert hs.seen_before([away, facing, None], me, him)


@pytest.mark.parametrize(("reason", "unum"), [
    ("pass: 9 takes it @4.0, opp 7@7.0", 9),
    ("through: 11 takes it @10.0, no opp", 11),
    ("clear: nobody of ours reaches it, no opp", 0),
    ("hold: nearest opp 3 in 2.0", 0),
])
def test_receiver_from_the_logged_reason(reason: str, unum: int) -> None:
    assert reason_receiver(reason) == unum


def _first_reach(px: float, py: float, speed: float, radius: float, bx: float, by: float, vx: float,
                 vy: float, delay: float) -> int:
    """Brute force: the first cycle a player running straight at top speed after `delay` cycles is within
    `radius` of the freely rolling ball (decay 0.94)."""
    x, y = bx, by
    for t in range(1, 80):
        x, y = x + vx, y + vy
        vx, vy = vx * 0.94, vy * 0.94
        if math.hypot(x - px, y - py) <= radius + speed * max(0.0, t - delay):
            return t
    return 1000


def _pair(rng: random.Random) -> tuple[dict, tuple[float, float, float, float], int]:
    """A left kicker at the origin passing along +x at 2 m/cycle, a receiver and one opponent placed at
    random near the path, both facing the ball's line: (players, ball, clear winner) where the winner is
    +1 when the receiver beats the opponent by 3+ cycles even running slowly and late against a fast and
    early opponent, -1 the other way round, 0 when the straight-line races do not agree (brute force)."""
    recv = (rng.uniform(6.0, 25.0), rng.uniform(-6.0, 6.0))
    opp = (rng.uniform(3.0, 28.0), rng.uniform(-8.0, 8.0))
    players = {("l", 6): (0.0, 0.0, 0.0), ("l", 9): (*recv, -90.0 if recv[1] > 0 else 90.0),
               ("r", 4): (*opp, -90.0 if opp[1] > 0 else 90.0), ("r", 1): (50.0, 0.0, 180.0)}
    ball = (0.6, 0.0, 2.0, 0.0)

    def race(who: tuple[float, float], fast: bool) -> int:
        speed, delay, radius = (1.05, 0.0, 1.0) if fast else (0.75, 2.0, 0.6)
        return _first_reach(*who, speed, radius, *ball, delay)

    if race(recv, False) + 3 <= race(opp, True) and race(recv, False) < 1000:
        return players, (0.6, 0.0, 0.0, 0.0), 1
    if race(opp, False) + 3 <= race(recv, True) and race(opp, False) < 1000:
        return players, (0.6, 0.0, 0.0, 0.0), -1
    return players, (0.6, 0.0, 0.0, 0.0), 0


def _success(players: dict, ball: tuple[float, float, float, float], side: str, vx: float) -> float:
    f = _show(players, ball)
    snap = snapshot_at(f, R.slot_index(side, 6), {}, [False] * R.N_SLOTS)
    k = 1.0 if side == "l" else -1.0
    return hs.success_of(snap, hs.candidate_for(snap, "pass", 9, k * vx, 0.0, 0.94))


def test_true_field_success_agrees_with_a_brute_force_race_where_it_is_clear() -> None:
    """Against straight-line races (an independent model): where the receiver wins clearly the pass is
    likelier kept than lost, where the opponent does likelier lost."""
    rng = random.Random(29)
    checked = {1: 0, -1: 0}
    for _ in range(600):
        players, ball, winner = _pair(rng)
        if winner == 0:
            continue
        p = _success(players, ball, "l", 2.0)
        assert (p > 0.5) == (winner > 0), (players, winner, p)
        checked[winner] += 1
    assert min(checked.values()) > 20


def test_true_field_success_is_the_same_for_the_mirrored_right_team() -> None:
    """The right team's kick in the mirrored show (x, y -> -x, -y, bodies turned by 180) is the same kick in
    its own frame: the same success."""
    rng = random.Random(5)
    for _ in range(20):
        players, ball, _ = _pair(rng)
        mirrored = {("r" if s == "l" else "l", u): (-x, -y, b + 180.0)
                    for (s, u), (x, y, b) in players.items()}
        p_l = _success(players, ball, "l", 2.0)
        p_r = _success(mirrored, (-ball[0], -ball[1], 0.0, 0.0), "r", -2.0)
        assert p_l == pytest.approx(p_r, abs=1e-9)


def test_candidate_for_rejects_slow_kicks_and_absent_receivers() -> None:
    f = _show({("l", 6): (0.0, 0.0, 0.0), ("l", 9): (10.0, 0.0, 180.0)}, (0.6, 0.0, 0.0, 0.0))
    snap = snapshot_at(f, R.slot_index("l", 6), {}, [False] * R.N_SLOTS)
    assert hs.candidate_for(snap, "pass", 9, 0.1, 0.0, 0.94) is None
    assert hs.candidate_for(snap, "pass", 7, 2.0, 0.0, 0.94) is None  # nobody 7 on the pitch
    c = hs.candidate_for(snap, "pass", 9, 2.0, 0.0, 0.94)
    assert c is not None and c.mate == 0 and c.tx == pytest.approx(0.6 + 2.0 / 0.06)
    assert math.isnan(hs.success_of(snap, None))


def _reference_dir(shared_dir: Path, tmp_path: Path) -> tuple[list[oc.Command], hs.MatchShows, list]:
    src = shared_dir / "reference" / "matches"
    for name in ("helios-vs-helios-synch-half.rcg.gz", "helios-vs-helios-synch-half.rcl.gz"):
        (tmp_path / name).symlink_to(src / name)
    contacts = oc.read_contacts(tmp_path / "helios-vs-helios-synch-half.rcl.gz")
    shows = hs.MatchShows(tmp_path / "helios-vs-helios-synch-half.rcg.gz")
    fc = shows.collector
    touches = oc.find_touches(contacts, fc.frames, {fc.left: "l", fc.right: "r"})
    return contacts, shows, touches


def test_match_hindsight_on_the_reference_half(shared_dir: Path, tmp_path: Path) -> None:
    """Decision lines written for HELIOS_A's first play_on kicks of the reference half that went to another
    player, and two the kicker touched next himself: those two are left out, every other one is re-valued,
    kept as outcomes says, with probabilities (most rebuilt); the taker's sight is known for lost kicks
    only."""
    contacts, shows, touches = _reference_dir(shared_dir, tmp_path)
    frames = shows.collector.frames
    lines: dict[int, list[str]] = {}
    own_next = 0
    for c in contacts:
        after = shows.by_time.get(c.time + 1)
        if (c.team != "HELIOS_A" or not c.text.startswith("(kick") or frames.get(c.time) is None
                or frames[c.time].playmode != "play_on" or after is None
                or math.hypot(*after.ball[2:]) < 1.0):
            continue
        nxt = next((t for t in touches if t.time > c.time), None)
        if nxt is None or ((nxt.team, nxt.unum) == (c.team, c.unum) and own_next >= 2):
            continue
        own_next += (nxt.team, nxt.unum) == (c.team, c.unum)  # two kicks he touched next himself: no passes
        recv = nxt.unum if nxt.team == "HELIOS_A" else (c.unum % 10) + 2
        lines.setdefault(c.unum, []).append(HEADER + AGENT_FMT % (
            "play_on", c.unum, 0.0, 0.0, "pass", c.text, f"pass: {recv} takes it @5.0, no opp", 0.7))
        if sum(map(len, lines.values())) >= 16 and own_next >= 2:
            break
    for unum, ls in lines.items():
        (tmp_path / f"HELIOS_A-{unum}.log").write_text("\n".join(ls) + "\n")
    fc = shows.collector
    samples = oc.match_directory(tmp_path, "HELIOS_A", (fc.frames, fc.left, fc.right)).samples
    passes = [s for s in samples if not (s.kept and s.next_unum == s.unum)]
    rows = hs.match_hindsight(tmp_path, "HELIOS_A")
    assert own_next == 2 and len(samples) == len(passes) + 2
    assert len(rows) == len(passes) > 8
    assert sorted(r.kept for r in rows) == sorted(s.kept for s in passes)
    for r in rows:
        assert r.received == r.kept  # the lines name the teammate who touched next as the receiver
        assert r.logged == pytest.approx(0.7)
        assert all(math.isnan(p) or 0.0 <= p <= 1.0 for p in (r.planned, r.actual))
        assert (r.taker_seen is None) == r.kept
    rebuilt = [r for r in rows if math.isfinite(r.planned) and math.isfinite(r.actual)]
    assert len(rebuilt) > len(rows) // 2
    out = load_script("hindsight_report").format_report(rows).splitlines()
    kept = sum(r.kept for r in rebuilt) / len(rebuilt)
    assert out[2].split()[:3] == ["pass", str(len(rebuilt)), f"{kept:.2f}"]


def test_report_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    report = load_script("hindsight_report")
    assert report.main([str(tmp_path / "absent")]) == 2
    assert "absent" in capsys.readouterr().err


def test_candidate_for_a_shot_aims_where_the_ball_crosses_their_goal_line() -> None:
    f = _show({("l", 9): (40.0, -6.0, 0.0)}, (40.5, -6.0, 0.0, 0.0))
    snap = snapshot_at(f, R.slot_index("l", 9), {}, [False] * R.N_SLOTS)
    c = hs.candidate_for(snap, "shoot", 0, 2.4, 1.0, 0.94)
    assert c is not None and c.kind == "shoot" and c.tx == 52.5
    assert c.ty == pytest.approx(-6.0 + 12.0 * 1.0 / 2.4)  # 12 m to the line, 1 m across per 2.4 m along
    assert c.speed == pytest.approx(math.hypot(2.4, 1.0))
    assert hs.candidate_for(snap, "shoot", 0, -2.0, 1.0, 0.94) is None  # away from their goal


def _frames(n: int, **changes: tuple[int, object]) -> dict[int, R.ShowFrame]:
    """Shows 100..100+n of an empty pitch with the right goalie at (51, 0); ``changes`` name a field and
    (first cycle, value) it has from then on: score_l, playmode, catch (the goalie's catch count)."""
    out = {}
    for t in range(100, 101 + n):
        f = _show({("r", 1): (51.0, 0.0, 180.0)}, (40.0, 0.0, 0.0, 0.0))
        f.time = t
        for name, (since, value) in changes.items():
            if t < since:
                continue
            if name == "catch":
                f.ints[R.slot_index("r", 1), R.C_CATCH] = value
                f.ints[R.slot_index("r", 1), R.T_STATE] |= R.STATE_CATCH
            else:
                setattr(f, name, value)
        out[t] = f
    return out


@pytest.mark.parametrize(("changes", "outcome"), [
    ({"score_l": (108, 1), "playmode": (108, "goal_l_1")}, "goal"),
    ({"catch": (106, 1), "playmode": (107, "free_kick_r")}, "caught"),
    ({"playmode": (110, "goal_kick_r")}, "out"),
    ({}, "on"),
    ({"playmode": (140, "goal_kick_r")}, "on"),  # a stoppage later than STOP_WITHIN is not the shot's
])
def test_shot_outcome(changes: dict, outcome: str) -> None:
    assert hs.shot_outcome(_frames(80, **changes), 100, "l") == outcome


def test_a_right_side_shot_counts_the_left_goalie_and_score() -> None:
    frames = _frames(40, score_l=(108, 1))
    assert hs.shot_outcome(frames, 100, "r") == "on"  # the left side's goal is not the right side's


def test_match_shot_hindsight_on_the_reference_half(shared_dir: Path, tmp_path: Path) -> None:
    """Decision lines written for HELIOS_B's on-target shots of the reference half (the right side; the
    shots and their goals as team.replay.shots finds them on its own): each is found as a final kick, a goal
    exactly when the shot module says so, with a true-field P(goal); the report's table counts them."""
    from team.replay.shots import match_shots

    contacts, _, _ = _reference_dir(shared_dir, tmp_path)
    shots = [s for s in match_shots(tmp_path / "helios-vs-helios-synch-half.rcg.gz") if s.team == "HELIOS_B"]
    kicks = {(c.unum, c.time): c.text for c in contacts
             if c.team == "HELIOS_B" and c.text.startswith("(kick")}
    lines: dict[int, list[str]] = {}
    want = []
    for s in shots:
        unum = next((u for (u, t) in kicks if t == s.time), None)
        assert unum is not None, s
        lines.setdefault(unum, []).append(HEADER.replace("HELIOS_A", "HELIOS_B") + AGENT_FMT % (
            "play_on", unum, 40.0, 0.0, "shoot", kicks[unum, s.time], "shot crosses the line in 8", 0.6))
        want.append(s.goal)
    for unum, ls in lines.items():
        (tmp_path / f"HELIOS_B-{unum}.log").write_text("\n".join(ls) + "\n")
    rows = hs.match_shot_hindsight(tmp_path, "HELIOS_B")
    assert len(shots) >= 3 and any(want)
    assert len(rows) == len(shots) and all(r.final for r in rows)
    assert sorted(r.outcome == "goal" for r in rows) == sorted(want)
    assert all(r.logged == pytest.approx(0.6) and r.speed > 1.0 for r in rows)
    assert sum(math.isfinite(r.actual) and math.isfinite(r.planned) for r in rows) >= 2
    assert all(0.0 <= r.actual <= 1.0 for r in rows if math.isfinite(r.actual))
    out = load_script("hindsight_report").format_shots(rows).splitlines()
    assert out[0].startswith(f"shots: {len(rows)} final kicks (0 first kicks")
    assert f"goal {sum(want)}," in out[0]
