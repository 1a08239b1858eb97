"""The immutable input (Snapshot) and output (Action) of the tactical decisions, and the WorldModel adapter.

Everything in OUR frame (we attack +x towards (52.5, 0), +y down, degrees clockwise positive).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from team.body import DEFAULT_BODY, BodyParams, body_params_from


@dataclass(frozen=True, slots=True)
class PlayerInfo:
    """Another player as the tactics see him: unum 0 = unknown; conf in [0, 1]; ptype -1 = unknown type."""

    unum: int
    x: float
    y: float
    conf: float = 1.0
    vx: float = 0.0
    vy: float = 0.0
    body: float | None = None
    goalie: bool = False
    ptype: int = -1


def _as_player(p: Any) -> PlayerInfo:
    """PlayerInfo from a PlayerInfo or a tuple in PlayerInfo field order (unum, x, y[, conf, vx, vy, ...])."""
    if isinstance(p, PlayerInfo):
        return p
    if isinstance(p, tuple | list) and 3 <= len(p) <= 9:
        q = PlayerInfo(int(p[0]), float(p[1]), float(p[2]), *p[3:])
        if not all(math.isfinite(v) for v in (q.x, q.y, q.conf, q.vx, q.vy)):
            raise ValueError(f"Snapshot: player entry {p!r} has a non-finite number")
        return q
    raise ValueError(f"Snapshot: player entry {p!r} is neither PlayerInfo nor (unum, x, y[, conf, ...])")


@dataclass(frozen=True, eq=False)
class Snapshot:
    """What a with-ball decision needs. Tuples (unum, x, y, conf) are accepted for teammates/opponents.

    ``types`` maps player-type ids to BodyParams (missing ids -> type 0 / v19 defaults). ``offside_line``
    and ``their_offside_line`` default to the values computed from the players and the ball
    (team.tactics.offside).
    """

    x: float
    y: float
    ball_x: float
    ball_y: float
    vx: float = 0.0
    vy: float = 0.0
    body: float = 0.0
    ball_vx: float = 0.0
    ball_vy: float = 0.0
    teammates: tuple[PlayerInfo, ...] = ()
    opponents: tuple[PlayerInfo, ...] = ()
    play_mode: str = "play_on"
    unum: int = 0
    ptype: int = 0
    types: Mapping[int, BodyParams] = field(default_factory=dict)
    offside_line: float | None = None
    their_offside_line: float | None = None
    goalie: bool = False

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "teammates", tuple(_as_player(p) for p in self.teammates))
        put(self, "opponents", tuple(_as_player(p) for p in self.opponents))
        for name in ("x", "y", "ball_x", "ball_y", "vx", "vy", "body", "ball_vx", "ball_vy"):
            v = getattr(self, name)
            if not math.isfinite(v):
                raise ValueError(f"Snapshot: {name}={v!r} is not a finite number")
        if self.offside_line is None:
            from team.tactics.offside import offside_line_for_us
            put(self, "offside_line", offside_line_for_us([p.x for p in self.opponents], self.ball_x))
        if self.their_offside_line is None:
            from team.tactics.offside import offside_line_for_them
            ours = [self.x, *(p.x for p in self.teammates)]
            put(self, "their_offside_line", offside_line_for_them(ours, self.ball_x))

    def params_of(self, ptype: int) -> BodyParams:
        """Movement/kick parameters of a player type (unknown -> type 0 defaults)."""
        return self.types.get(ptype) or self.types.get(0) or DEFAULT_BODY

    @property
    def me_params(self) -> BodyParams:
        """Our own player type's parameters."""
        return self.params_of(self.ptype)


@dataclass(frozen=True, slots=True)
class Action:
    """A with-ball decision. kind: "pass" | "through" | "dribble" | "shoot" | "clear" | "hold".

    target = where the kick aims (receive point, point in space, goal point, dribble point); speed = first
    ball speed (m/cycle) right after the kick, along `direction` (deg, our frame): what kick.plan_kick takes;
    receiver = teammate unum (0 if none or unknown); success = estimated probability that we keep the ball
    (score the goal); score = success * gain + (1 - success) * loss (what decide maximises); receive_at /
    receive_cycle = where and when (cycles from now) we expect to own the ball (the goal point and the
    line-crossing cycle for shots; NEVER = 10000 when nobody of ours gets it).
    """

    kind: str
    target: tuple[float, float]
    speed: float
    direction: float
    receiver: int = 0
    success: float = 0.0
    score: float = 0.0
    reason: str = ""
    receive_at: tuple[float, float] = (0.0, 0.0)
    receive_cycle: float = 0.0


def track_conf(track: Any) -> float:
    """Confidence of a world-model track: 1 when exact, towards 0 as its position sd grows to 5 m."""
    var = float(getattr(track, "pos_var", 0.0))
    return max(0.0, 1.0 - math.sqrt(max(var, 0.0)) / 5.0)


def players_of(tracks: Iterable[Any], types: Mapping[int, int] | None = None) -> tuple[PlayerInfo, ...]:
    """PlayerInfo of world-model tracks; ``types`` maps a unum to his player type where known."""
    kinds = types or {}
    return tuple(PlayerInfo(int(t.unum or 0), float(t.x), float(t.y), track_conf(t), float(t.vx), float(t.vy),
                            t.body, bool(t.goalie), kinds.get(int(t.unum or 0), -1)) for t in tracks)


def snapshot_from_world(world: Any) -> Snapshot:
    """Snapshot of a team.world.WorldModel (our frame); player types come from world.player_types."""
    types: dict[int, BodyParams] = {}
    for tid, pt in dict(getattr(world, "player_types", {}) or {}).items():
        types[int(tid)] = body_params_from(getattr(world, "server", None), pt)
    me = world.me
    types.setdefault(int(me.type_id), me.params)
    return Snapshot(
        x=world.x, y=world.y, vx=world.vx, vy=world.vy, body=world.body,
        ball_x=world.ball_x, ball_y=world.ball_y, ball_vx=world.ball_vx, ball_vy=world.ball_vy,
        teammates=players_of(world.teammates), opponents=players_of(world.opponents),
        play_mode=world.play_mode, unum=int(world.unum), ptype=int(me.type_id), types=types,
        goalie=bool(getattr(me, "goalie", False)),
    )
