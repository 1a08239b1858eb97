"""Who kicked the ball last, as the back-pass rule sees it: our goalie must never catch a back pass.

rcssserver (CatchRef in referee.cpp) remembers the last two players who *kicked or tackled* the ball since the
last stoppage; collisions do not count. A goalie's catch is a back pass (an indirect free kick for the other
side in our box: 16 goals in 20 such cases in 38 halves against helios) when the last kicker was a teammate,
or the goalie himself with no opponent's kick before him. Teammates announce their kicks with
``(say KICK_SAY)`` (heard within 50 m); opponents' kicks are seen as jumps of the ball velocity next to an
opponent; the goalie knows his own.
"""

from __future__ import annotations

from dataclasses import dataclass, field

KICK_SAY = "k"  # the say message of a teammate who has just kicked or tackled the ball
# ... followed by the receiver's unum when the kick is a pass or through pass ("k9"): the receiver goes for it
OURS, THEIRS, SELF = "ours", "theirs", "self"

OPP_REACH = 1.4  # m: an opponent this near the ball kicked it (kickable area about 1.1 m plus sight noise)
SETTLE = 3  # cycles after our kick in which an inferred opponent's kick is taken for the ball model settling
MIN_KICK_SPEED = 0.5  # m/cycle: slower after the jump is a collision or a stop, which the rule ignores


_ORDER = {THEIRS: 0, OURS: 1, SELF: 1}  # within one cycle the server's order is unknown: ours counts as later


def kick_call(message: str | None) -> int | None:
    """The receiver a kick announcement calls (0: a kick without a call), None when it is no announcement."""
    if message is None or not message.startswith(KICK_SAY):
        return None
    rest = message[len(KICK_SAY):]
    if not rest:
        return 0
    return int(rest) if rest.isdigit() and 1 <= int(rest) <= 11 else None


@dataclass
class LastKick:
    """The kickers since the last stoppage, oldest first, as (time, who) with who in OURS, THEIRS, SELF."""

    kicks: list[tuple[int, str]] = field(default_factory=list)
    _cleared: int | None = None  # the last cycle in which both teams kicked (nobody is the kicker)

    def reset(self) -> None:
        """A stoppage (any play mode but play_on) forgets every kicker, as the server does."""
        self.kicks.clear()
        self._cleared = None

    def kicked(self, who: str, time: int, exact: bool = True) -> None:
        """Record a kick by `who` at cycle `time`, in time order (an announcement can arrive after a later
        kick was seen). As in the server, the same player kicking again only moves his time, and kicks of
        both teams in one cycle leave nobody as the kicker. With ``exact=False`` (kicks inferred from what
        a player saw) such a clash counts as ours alone, and so does an opponent's kick inferred within
        SETTLE cycles after ours: the safe side for the goalie."""
        settling = any(w != THEIRS and 0 <= time - t <= SETTLE for t, w in self.kicks)
        if not exact and who == THEIRS and settling:
            # after our kick the believed ball velocity is reset and re-estimated: that second "jump" next to
            # their dribbler was taken for his kick and the goalie caught our tackle (a back pass)
            return
        clash = [k for k in self.kicks if k[0] == time and (k[1] == THEIRS) != (who == THEIRS)]
        if clash and exact:
            self.kicks = []
            self._cleared = time
            return
        if clash:
            if who == THEIRS:
                return
            self.kicks = [k for k in self.kicks if k not in clash]
        if time == self._cleared and exact:
            return
        self.kicks.append((time, who))
        self.kicks.sort(key=lambda k: (k[0], _ORDER[k[1]]))
        merged: list[tuple[int, str]] = []
        for t, w in self.kicks:
            if merged and merged[-1][1] == w == SELF:
                merged[-1] = (t, w)
            else:
                merged.append((t, w))
        self.kicks = merged[-3:]

    @property
    def last(self) -> str | None:
        """The last kicker, None when nobody kicked since the stoppage."""
        return self.kicks[-1][1] if self.kicks else None

    def catch_allowed(self) -> bool:
        """True unless catching now would be a back pass: the last kicker was an opponent (or nobody kicked
        since the stoppage), or it was our goalie right after an opponent."""
        if not self.kicks or self.last == THEIRS:
            return True
        return self.last == SELF and len(self.kicks) >= 2 and self.kicks[-2][1] == THEIRS


def kicker_of_jump(ball: tuple[float, float], speed_after: float,
                   opps: list[tuple[float, float]]) -> str | None:  # fmt: skip
    """THEIRS when a jump of the ball velocity at `ball` (its position before) had an opponent within reach
    and the ball left at kick speed, else None (a collision, a post, noise: the rule ignores those). Our own
    kicks are known from the announcements alone: a teammate next to their dribbler is no evidence (the
    goalie refused to catch helios' shots after such jumps)."""
    bx, by = ball
    if speed_after >= MIN_KICK_SPEED and any((x - bx) ** 2 + (y - by) ** 2 < OPP_REACH**2 for x, y in opps):
        return THEIRS
    return None
