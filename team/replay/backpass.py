"""Check the back-pass model (team.world.last_kick) against the referee's calls in a game log.

The rcg state bits say who kicked (KICK without KICK_FAULT) or tackled (the first cycle of a TACKLE without
TACKLE_FAULT); every goalie catch the referee judged (``goalie_catch_ball_X`` legal, ``back_pass_X`` not) is
compared with what :class:`LastKick` fed with those true kicks predicts, and so is every catch our goalie
logged as refused (``no catch (back pass ...)`` lines of team.agent).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from team.replay import rcg as R
from team.replay.rcl import REFEREE, read_rcl
from team.world.last_kick import OURS, SELF, THEIRS, LastKick

_REFUSAL_RE = re.compile(r"team\.agent: \S+ \d+ at \([^)]*\) cycle (\d+): no catch \(back pass")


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


def team_sides(rcg: str | Path) -> dict[str, str]:
    """Team name -> 'l'/'r' from the log's first show that names a team (a name on both sides maps to 'l')."""
    for f in R.read_rcg(rcg, strict=False).frames():
        if f.team_l is not None or f.team_r is not None:
            return {n: s for n, s in ((f.team_r, "r"), (f.team_l, "l")) if n is not None}
    return {}


def catch_legality(rcg: str | Path) -> Iterator[tuple[int, dict[str, bool]]]:
    """(cycle, {side: would a catch now be legal}) for each cycle, from the true kicks before it."""
    state = {"l": LastKick(), "r": LastKick()}
    prev_mode = None
    prev_bits = None
    for f in R.read_rcg(rcg, strict=False).frames():
        if f.stime:
            continue
        yield f.time, {s: lk.catch_allowed() for s, lk in state.items()}
        if f.playmode != "play_on" and f.playmode != prev_mode:
            for lk in state.values():
                lk.reset()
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
                lk.kicked(THEIRS if s != side else (SELF if b & R.STATE_GOALIE else OURS), f.time)
        prev_mode, prev_bits = f.playmode, bits.copy()


def catch_calls(rcg: str | Path, rcl: str | Path) -> list[CatchCall]:
    """Every judged catch in the log with the model's prediction (both sides' goalies)."""
    calls = _calls(rcl)
    out = []
    for t, legal_now in catch_legality(rcg):
        if t in calls:
            side, legal = calls[t]
            out.append(CatchCall(t, side, legal, legal_now[side]))
    return out


def refusals(log: str | Path) -> list[int]:
    """Cycles at which a goalie's log says he did not catch because of the back-pass rule."""
    with Path(log).open(encoding="utf-8", errors="replace") as fh:
        return [int(m.group(1)) for m in map(_REFUSAL_RE.search, fh) if m]


def needless_refusals(rcg: str | Path, cycles: list[int], side: str) -> list[int]:
    """The refusals at cycles where the server would have allowed the catch (the goalie believed wrong)."""
    wanted = set(cycles)
    return [t for t, legal in catch_legality(rcg) if t in wanted and legal[side]]
