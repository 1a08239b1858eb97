"""The back-pass state (team.world.last_kick) against rcssserver's CatchRef rule, and its use by the agent.

Oracles: the rule as referee.cpp states it (the last two kickers or tacklers since a stoppage; both teams in
one cycle leave nobody; the goalie's own kick is fine only right after an opponent's) and, where
../shared is present, the referee's own calls in a real game log.
"""

from __future__ import annotations

import gzip
import logging
import re
from pathlib import Path

import numpy as np
import pytest

from team.agent import Agent, View
from team.messages import Hear
from team.replay.backpass import catch_calls, refusals
from team.tactics.snapshot import PlayerInfo
from team.world.last_kick import KICK_SAY, OURS, SELF, THEIRS, LastKick, kicker_of_jump
from team.world.world_model import WorldModel

HOME = np.zeros((11, 2))


class Linear:
    """A formation stand-in: every player at gain * ball."""

    def __init__(self, gain: float = 0.5) -> None:
        self.gain = gain

    def positions(self, ball: tuple[float, float]) -> np.ndarray:
        return HOME + self.gain * np.asarray(ball, dtype=float)


REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference" / "matches"


def kicks(*seq: tuple[str, int], exact: bool = True) -> LastKick:
    lk = LastKick()
    for who, t in seq:
        lk.kicked(who, t, exact=exact)
    return lk


@pytest.mark.parametrize(
    ("seq", "allowed"),
    [
        ((), True),  # nobody kicked since the stoppage
        (((THEIRS, 10),), True),  # their shot
        (((OURS, 10),), False),  # our pass
        (((THEIRS, 5), (OURS, 10)), False),  # our clearance after their attack
        (((OURS, 5), (THEIRS, 10)), True),  # they intercepted our pass
        (((SELF, 10),), False),  # the goalie's own free kick comes back untouched
        (((THEIRS, 5), (SELF, 10)), True),  # the goalie parried their shot, then catches
        (((OURS, 5), (SELF, 10)), False),  # the goalie stopped our pass, then catches
        (((THEIRS, 3), (SELF, 5), (SELF, 10)), True),  # the same goalie again: only his time moves
        (((OURS, 10), (THEIRS, 10)), True),  # both teams in one cycle: nobody
        (((OURS, 10), (THEIRS, 10), (SELF, 12)), False),  # ... then the goalie: nobody before him
        (((THEIRS, 10), (OURS, 8)), True),  # a late announcement of an earlier kick goes before it
    ],
)
def test_catch_allowed_follows_the_server_rule(seq: tuple[tuple[str, int], ...], allowed: bool) -> None:
    assert kicks(*seq).catch_allowed() is allowed


def test_inferred_clashes_count_as_ours_and_a_stoppage_forgets() -> None:
    lk = kicks((OURS, 10), (THEIRS, 10), exact=False)
    assert not lk.catch_allowed()  # we cannot tell the order: the safe side
    lk = kicks((THEIRS, 10), (OURS, 10), exact=False)
    assert not lk.catch_allowed()
    lk.reset()
    assert lk.catch_allowed() and lk.last is None
    # the ball model settling after our tackle looks like a kick by their dribbler next to it
    assert not kicks((OURS, 563), (THEIRS, 564), exact=False).catch_allowed()
    assert not kicks((OURS, 563), (THEIRS, 566), exact=False).catch_allowed()
    assert kicks((OURS, 563), (THEIRS, 567), exact=False).catch_allowed()
    assert kicks((OURS, 563), (THEIRS, 564)).catch_allowed()  # true kicks: theirs came last


def test_kicker_of_jump() -> None:
    ball = (-40.0, 0.0)
    assert kicker_of_jump(ball, 2.0, [(-40.3, 0.0)]) == THEIRS
    assert kicker_of_jump(ball, 0.2, [(-40.3, 0.0)]) is None  # a bounce off him: not a kick
    assert kicker_of_jump(ball, 2.0, [(-43.0, 0.0)]) is None  # nobody near: a post, noise


def test_goalie_catches_their_shot_next_to_our_defender() -> None:
    """A teammate beside their shooter is no evidence of our kick (the first version refused these)."""
    a = goalie()
    a.decide_view(view(time=100, ball=(-40.0, 0.0), teammates=(PlayerInfo(2, -40.8, 0.5),),
                       opponents=(PlayerInfo(9, -39.6, 0.0),)))  # fmt: skip
    names = roll_in(a, 100, teammates=(PlayerInfo(2, -40.8, 0.5),), opponents=(PlayerInfo(9, -39.6, 0.0),))
    assert any(n.startswith("(catch") for n in names)


def view(**kw: object) -> View:
    base = dict(play_mode="play_on", side="l", x=-48.0, y=0.0, vx=0.0, vy=0.0, body=0.0, neck=0.0,
                ball=(-40.0, 0.0), ball_vel=(0.0, 0.0), view_width="narrow")  # fmt: skip
    base.update(kw)
    return View(**base)  # type: ignore[arg-type]


def goalie() -> Agent:
    return Agent({"before_kick_off": Linear(0.0), "normal": Linear()}, unum=1, goalie=True,
                 positioning_only=False)  # fmt: skip


def roll_in(a: Agent, t0: int, **kw: object) -> list[str]:
    """The ball rolls from (-40, 0) to the goalie at (-48, 0); the first command of each cycle."""
    bx, vx, t = -40.0, -1.3, t0
    names = []
    while bx > -47.4:
        bx += vx
        vx *= 0.94
        t += 1
        names.append(a.decide_view(view(ball=(bx, 0.0), ball_vel=(vx, 0.0), time=t, **kw))[0])
    return names


def test_goalie_does_not_catch_after_a_heard_teammate_kick() -> None:
    """The passer is out of the goalie's sight: only his announcement tells."""
    a = goalie()
    a.decide_view(view(time=100))
    names = roll_in(a, 100, mate_kick_time=100)
    assert not any(n.startswith("(catch") for n in names)
    b = goalie()
    b.decide_view(view(time=100))
    assert any(n.startswith("(catch") for n in roll_in(b, 100))  # no announcement, no teammate: caught


def test_goalie_catches_after_an_opponent_intercepts_our_pass() -> None:
    a = goalie()
    a.decide_view(view(time=100, ball=(-30.0, 0.0)))
    a.decide_view(view(time=101, ball=(-31.0, 0.0), ball_vel=(-1.0, 0.0), mate_kick_time=100))
    opp = (PlayerInfo(9, -39.6, 0.0),)
    a.decide_view(view(time=110, ball=(-40.0, 0.0), ball_vel=(0.0, 0.0), opponents=opp, mate_kick_time=100))
    assert any(n.startswith("(catch") for n in roll_in(a, 110, opponents=opp, mate_kick_time=100))


def test_goalie_does_not_catch_the_ball_he_kicked_himself_after_a_stoppage() -> None:
    a = goalie()
    a.decide_view(view(play_mode="free_kick_l", time=200, ball=(-47.5, 0.0)))
    a._kicks.kicked(SELF, 200)  # his free kick; no opponent touches it afterwards
    assert not a._kicks.catch_allowed()
    a.decide_view(view(play_mode="goal_kick_l", time=300, ball=(-47.5, 0.0)))
    assert a._kicks.catch_allowed()  # the stoppage forgot it


def test_field_players_announce_their_kicks() -> None:
    a = Agent({"before_kick_off": Linear(0.0), "normal": Linear()}, unum=5, goalie=False,
              positioning_only=False)  # fmt: skip
    cmds = a.decide_view(view(x=0.0, y=0.0, ball=(0.5, 0.0), time=10))
    assert cmds[0].startswith("(kick") and f'(say "{KICK_SAY}")' == cmds[-1]
    cmds = a.decide_view(view(x=0.0, y=0.0, ball=(20.0, 0.0), time=11))
    assert not any(c.startswith("(say") for c in cmds)


def test_world_model_keeps_the_latest_teammate_announcement() -> None:
    w = WorldModel("DelaunayFC", side="l", unum=1)
    w.update_hear(Hear(120, "our", 30.0, 5, KICK_SAY, True))
    w.update_hear(Hear(118, "our", 30.0, 4, KICK_SAY, True))  # an older one does not move it back
    w.update_hear(Hear(130, "opp", 30.0, None, KICK_SAY, True))  # their "k" is not ours
    w.update_hear(Hear(131, "our", 30.0, 1, KICK_SAY, True))  # our own say echoed: not a teammate's
    assert w.mate_kick_time == 119  # said in cycle 119, delivered at the end of it stamped 120 (audio.cpp v8)


def test_the_rule_agrees_with_the_referee_in_a_real_game() -> None:
    rcg = REFERENCE / "helios-vs-helios-synch-half.rcg.gz"
    if not rcg.exists():
        pytest.skip(f"{REFERENCE} not present (../shared beside the project)")
    calls = catch_calls(rcg, REFERENCE / "helios-vs-helios-synch-half.rcl.gz")
    text = "\n".join(rcl_referee(REFERENCE / "helios-vs-helios-synch-half.rcl.gz"))
    expected = len(re.findall(r"goalie_catch_ball_|back_pass_", text))
    assert len(calls) == expected >= 4
    assert all(c.predicted_legal == c.legal for c in calls), calls


def rcl_referee(path: Path) -> list[str]:
    with gzip.open(path, "rt", encoding="utf-8", errors="replace") as fh:
        return [line for line in fh if "(referee " in line]


def test_a_refused_catch_is_logged_with_its_cycle(caplog: pytest.LogCaptureFixture, tmp_path: Path) -> None:
    """The log line team.replay.backpass.refusals reads back (so that needless refusals can be counted)."""
    a = goalie()
    a.decide_view(view(time=100))
    with caplog.at_level(logging.INFO, logger="team.agent"):
        roll_in(a, 100, mate_kick_time=100)
    log = tmp_path / "DelaunayFC-1.log"
    log.write_text("".join(f"2026-12-13 12:00:00,000 DelaunayFC-1 INFO {r.name}: {r.getMessage()}\n"
                           for r in caplog.records))  # fmt: skip
    cycles = refusals(log)
    assert cycles and all(101 <= t <= 110 for t in cycles)


def field_player() -> Agent:
    return Agent({"before_kick_off": Linear(0.0), "normal": Linear()}, unum=4, goalie=False,
                 positioning_only=False)  # fmt: skip


@pytest.mark.parametrize("moved", [True, False])
def test_a_tackle_is_announced_next_cycle_only_if_it_moved_the_ball(moved: bool) -> None:
    """A failed tackle does not count for the back-pass rule (referee.cpp: tackleTaken only on success)."""
    a = field_player()
    opp = (PlayerInfo(9, -29.5, 0.0),)  # their dribbler has the ball in front of us
    here = dict(x=-31.2, y=0.0, body=0.0, opponents=opp)
    first = a.decide_view(view(ball=(-30.0, 0.0), ball_vel=(0.3, 0.0), time=50, **here))
    assert first[0].startswith("(tackle") and not any(c.startswith("(say") for c in first)
    vel = (2.0, 0.5) if moved else (0.3 * 0.94, 0.0)
    nxt = a.decide_view(view(ball=(-29.7, 0.0), ball_vel=vel, time=51, **here))
    assert any(c.startswith("(say") for c in nxt) is moved


def test_a_pass_names_its_receiver_in_the_kick_announcement() -> None:
    """A pass (a teammate free 12 m ahead, nobody else about) says KICK_SAY + his unum; the world model
    takes any such message as a teammate's kick, and as a call when it names us."""
    a = Agent({"before_kick_off": Linear(0.0), "normal": Linear()}, unum=5, goalie=False,
              positioning_only=False)  # fmt: skip
    mate = PlayerInfo(9, 12.0, 0.0, 1.0)
    cmds = a.decide_view(view(x=0.0, y=0.0, ball=(0.5, 0.0), time=10, teammates=(mate,)))
    assert a.last_action in ("pass", "through"), a.last_action
    assert cmds[0].startswith("(kick") and cmds[-1] == f'(say "{KICK_SAY}9")'
    for me, called in ((9, 9), (8, -1)):
        w = WorldModel("DelaunayFC", side="l", unum=me)
        w.update_hear(Hear(11, "our", 30.0, 5, f"{KICK_SAY}9", True))
        assert w.mate_kick_time == 10 and w.called_time == (10 if called > 0 else -1)
    w = WorldModel("DelaunayFC", side="l", unum=9)
    for junk in ("k99", "kx", "hi", "k0"):
        w.update_hear(Hear(20, "our", 30.0, 5, junk, True))
    assert w.mate_kick_time == -1 and w.called_time == -1
