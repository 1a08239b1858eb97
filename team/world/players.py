"""Other players: tracks with side and uniform number where known; unnamed sightings are matched to tracks by
predicted position; tracks are forgotten when unseen too long.
"""

from __future__ import annotations

import math

from team.geometry import DEG, normalize_angle
from team.world.ball import velocity_from_change
from team.world.localization import MOVING_STEP, distance_estimate

FORGET_NAMED = 50  # cycles
FORGET_ANON = 15


class PlayerTrack:
    """One other player in our frame. side is "our", "their" or None (unknown); unum None when not read."""

    __slots__ = ("body", "goalie", "kicked", "last_seen", "pos_var", "side", "tackling", "unum",
                 "vx", "vy", "x", "y")

    def __init__(self, side: str | None, unum: int | None, goalie: bool, x: float, y: float,
                 time: int, pos_var: float) -> None:
        self.side = side
        self.unum = unum
        self.goalie = goalie
        self.x, self.y = x, y
        self.vx = self.vy = 0.0
        self.body: float | None = None
        self.last_seen = time
        self.pos_var = pos_var
        self.kicked = False
        self.tackling = False

    def age(self, now: int) -> int:
        """Cycles since this player was last seen."""
        return now - self.last_seen

    def __repr__(self) -> str:
        return (f"PlayerTrack({self.side}, {self.unum}, x={self.x:.2f}, y={self.y:.2f}, "
                f"v=({self.vx:.2f},{self.vy:.2f}), seen={self.last_seen})")


class PlayersModel:
    """All other players. `our_team` is our team name, used to tell teammates from opponents.

    Times passed in are the world model's cycle counter (it advances even while the server clock stands).
    """

    __slots__ = ("anon", "decay", "named", "our_team", "their_team")

    def __init__(self, our_team: str, decay: float = 0.4) -> None:
        self.our_team = our_team
        self.their_team: str | None = None
        self.decay = decay
        self.named: dict[tuple[str, int], PlayerTrack] = {}
        self.anon: list[PlayerTrack] = []

    # ---- queries --------------------------------------------------------------------------
    def all(self) -> list[PlayerTrack]:
        """Every track (named first)."""
        return [*self.named.values(), *self.anon]

    def side_tracks(self, side: str | None) -> list[PlayerTrack]:
        """Tracks of one side ("our" or "their"; None: side not known), named and anonymous."""
        return [t for t in self.all() if t.side == side]

    # ---- updates --------------------------------------------------------------------------
    def predict(self, now: int) -> None:
        """One cycle: move by velocity, decay it, grow uncertainty, drop stale tracks."""
        d = self.decay
        for t in self.named.values():
            t.x += t.vx
            t.y += t.vy
            t.vx *= d
            t.vy *= d
            t.pos_var += 0.36
        for t in self.anon:
            t.x += t.vx
            t.y += t.vy
            t.vx *= d
            t.vy *= d
            t.pos_var += 0.36
        stale = [k for k, t in self.named.items() if now - t.last_seen > FORGET_NAMED]
        for k in stale:
            del self.named[k]
        self.anon = [t for t in self.anon if now - t.last_seen <= FORGET_ANON]

    def _side_of(self, team: str | None) -> str | None:
        if team is None:
            return None
        if team == self.our_team:
            return "our"
        if self.their_team is None:
            self.their_team = team
        return "their"

    def observe(self, time: int, sx: float, sy: float, head: float, svx: float, svy: float,
                self_var: float, players: list) -> None:
        """Apply the players of one see (team.messages.SeenPlayer list) seen from pose (sx, sy, head)."""
        used: set[int] = set()
        pending: list[tuple[str | None, float, float, float]] = []
        for p in players:
            d, sd = distance_estimate(p.dist, MOVING_STEP)
            a = head + p.dir
            ca, sa = math.cos(a * DEG), math.sin(a * DEG)
            x, y = sx + d * ca, sy + d * sa
            var = sd * sd + (d * 0.29 * DEG) ** 2 + self_var + 1e-3
            side = self._side_of(p.team)
            if side is not None and p.unum is not None:
                key = (side, p.unum)
                t = self.named.get(key)
                if t is None:
                    t = self._adopt_anon(side, x, y, var, time)
                    t = t or PlayerTrack(side, p.unum, p.goalie, x, y, time, var)
                    t.unum = p.unum
                    self.named[key] = t
                t.x, t.y, t.pos_var, t.last_seen = x, y, var, time
                t.goalie = t.goalie or p.goalie
                used.add(id(t))
                if p.distchg is not None and p.dirchg is not None:
                    t.vx, t.vy = velocity_from_change(p.dist, d, a, p.distchg, p.dirchg, svx, svy)
                if p.body is not None:
                    t.body = normalize_angle(p.body + head)
                t.kicked, t.tackling = p.kick, p.tackle
            else:
                pending.append((side, x, y, var))
        candidates = self.all() if pending else []
        for side, x, y, var in pending:
            t = self._match(candidates, side, x, y, time, used)
            if t is None:
                t = PlayerTrack(side, None, False, x, y, time, var)
                self.anon.append(t)
            else:
                if t.side is None:
                    t.side = side
                t.x, t.y, t.pos_var, t.last_seen = x, y, var, time
            used.add(id(t))

    def _adopt_anon(self, side: str, x: float, y: float, var: float, time: int) -> PlayerTrack | None:
        """Remove and return the anonymous track of `side` (or unknown side) that is nearest to (x, y)."""
        best = None
        best_d = 0.0
        for t in self.anon:
            if t.side not in (side, None):
                continue
            gate = 2.0 + 1.0 * (time - t.last_seen) + 3.0 * math.sqrt(t.pos_var)
            d = math.hypot(t.x - x, t.y - y)
            if d <= gate and (best is None or d < best_d):
                best, best_d = t, d
        if best is not None:
            self.anon.remove(best)
            best.side = side
        return best

    def _match(self, candidates: list[PlayerTrack], side: str | None, x: float, y: float, time: int,
               used: set[int]) -> PlayerTrack | None:
        """Nearest not-yet-updated track compatible with `side` within its gate."""
        best = None
        best_d = 0.0
        for t in candidates:
            if id(t) in used:
                continue
            if side is not None and t.side is not None and t.side != side:
                continue
            gate = 2.0 + 1.0 * (time - t.last_seen) + 3.0 * math.sqrt(t.pos_var)
            d = math.hypot(t.x - x, t.y - y)
            if d <= gate and (best is None or d < best_d):
                best, best_d = t, d
        return best
