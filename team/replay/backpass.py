"""Check the back-pass model (team.world.last_kick) against the referee's calls in a game log.

The rcg state bits say who kicked (KICK without KICK_FAULT) or tackled (the first cycle of a TACKLE without
TACKLE_FAULT); every goalie catch the referee judged (``goalie_catch_ball_X`` legal, ``back_pass_X`` not) is
compared with what :class:`LastKick` fed with those true kicks predicts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from team.replay import rcg as R
from team.replay.rcl import REFEREE, read_rcl
from team.world.last_kick import OURS, SELF, THEIRS, LastKick


@dataclass(frozen=True)
class CatchCall:
    """One catch the referee judged: cycle, the catching side, the call, and the model's prediction."""

    time: int
    side: str
    legal: bool
    predicted_legal: bool


def _calls(rcl: str | Path) -> dict[int, tuple[str, bool]]:
    out: dict[int, tuple[str, bool]] = {}
    for e in read_rcl(rcl, strict=False):
        if e.kind != REFEREE or e.referee is None:
            continue
        for name, legal in (("goalie_catch_ball_", True), ("back_pass_", False)):
            if e.referee.startswith(name):
                out[e.time] = (e.referee[len(name):len(name) + 1], legal)
    return out


def catch_calls(rcg: str | Path, rcl: str | Path) -> list[CatchCall]:
    """Every judged catch in the log with the model's prediction (both sides' goalies)."""
    calls = _calls(rcl)
    state = {"l": LastKick(), "r": LastKick()}
    out: list[CatchCall] = []
    prev_mode = None
    prev_bits = None
    for f in R.read_rcg(rcg, strict=False).frames():
        if f.stime:
            continue
        if f.time in calls:
            side, legal = calls[f.time]
            out.append(CatchCall(f.time, side, legal, state[side].catch_allowed()))
        if f.playmode != "play_on" and f.playmode != prev_mode:
            for s in state.values():
                s.reset()
        bits = f.state
        for i in range(22):
            b = int(bits[i])
            kick = b & R.STATE_KICK and not b & R.STATE_KICK_FAULT
            fresh = prev_bits is None or not int(prev_bits[i]) & R.STATE_TACKLE
            tackle = b & R.STATE_TACKLE and not b & R.STATE_TACKLE_FAULT and fresh
            if not (kick or tackle):
                continue
            side = "l" if i < 11 else "r"
            for s, lk in state.items():
                who = THEIRS if s != side else (SELF if b & R.STATE_GOALIE else OURS)
                lk.kicked(who, f.time)
        prev_mode, prev_bits = f.playmode, bits.copy()
    return out
