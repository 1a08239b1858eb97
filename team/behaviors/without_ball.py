"""Play without the ball: who reaches the ball first, chasing it, marking, the offside cap, tackling.

Reach times come from team.skills.intercept for everyone (own type and effort for us, each teammate's type
when a ``mate_model`` lookup is given, else the default type, and the default type with a slightly longer
reach for opponents). Pure functions on plain numbers and PlayerInfo tuples.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

from team.skills import intercept as ic
from team.tactics.mark import danger, mark_point
from team.tactics.offside import cap_at_offside, offside_line_for_us
from team.tactics.tackle import tackle_decision

MIN_CONF = 0.3  # teammates/opponents with a lower track confidence are ignored for the race
REACH_HORIZON = 60  # cycles searched for teammates/opponents
MARK_RADIUS = 18.0  # m around a defender's formation target in which he looks for an opponent to mark
MARK_DIST = 1.5
HOLDER_DIST = 2.0  # m: the opponent this near the ball is on it (not marked, see assign_marks)
OFFSIDE_MARGIN = 1.0
LOSE_LEAD = 2  # cycles: a held 'our ball' (held_ball) is given up when they get there this much sooner
FORWARD_LINE_GAP = 1.5  # m behind our offside line where forwards wait while we have the ball
TACKLE_DIST = 2.0
PRESS_GOAL_SIDE = 0.5  # m: a presser is at least this much nearer our goal line than the ball ...
BYLINE_X = -36.0  # ... or, with the ball behind this x (level with our box), nearer our goal centre


class Race(NamedTuple):
    """Reach cycles of the ball: ours (self), the best teammate's and the best opponent's (NEVER if none)."""

    me: int
    mate: int
    opp: int
    mate_unum: int

    @property
    def our_ball(self) -> bool:
        """Our side gets there first (ties count as theirs: the safe assumption)."""
        return min(self.me, self.mate) < self.opp


class TypeModels:
    """MoveModels of player types, each built once per BodyParams object (type changes are rare, cycles not).

    ``lookup(types, mate_types)`` gives race()'s ``mate_model``: unum -> the model of his type id in
    ``mate_types`` (unknown unum or id -> type 0 of ``types``, else the built-in default type).
    """

    def __init__(self) -> None:
        self._cache: dict[int, tuple[Any, ic.MoveModel]] = {}

    def model(self, params: Any) -> ic.MoveModel:
        """The MoveModel of one type's parameters at its effort_max (None -> the default type)."""
        if params is None:
            return ic.DEFAULT_MODEL
        hit = self._cache.get(id(params))
        if hit is None or hit[0] is not params:
            if len(self._cache) > 64:
                self._cache.clear()
            hit = self._cache[id(params)] = (params, ic.build_move_model(params))
        return hit[1]

    def lookup(self, types: Mapping[int, Any],
               mate_types: Mapping[int, int]) -> Callable[[int], ic.MoveModel]:
        """unum -> MoveModel of that teammate's type (for race's ``mate_model``)."""
        default = types.get(0)

        def mate_model(unum: int) -> ic.MoveModel:
            return self.model(types.get(mate_types.get(unum, -1), default))

        return mate_model


def race(ball: tuple[float, float], vel: tuple[float, float], me: tuple[float, float, float, float, float],
         params: Any, effort: float, mates: Sequence[Any], opps: Sequence[Any],
         mate_model: Callable[[int], ic.MoveModel] | None = None) -> Race:
    """Reach cycles of the ball for self (x, y, vx, vy, body), the teammates and the opponents.

    ``mate_model(unum)`` gives a teammate's movement model (e.g. TypeModels.lookup); None = the default type
    for all of them. Opponents always get the default type (their types are hidden).
    """
    mm = ic.move_model(params, effort)
    x, y, vx, vy, body = me
    mine = ic.intercept_cycle(ball, vel, (x, y), (vx, vy), body, mm, margin=ic.SELF_MARGIN,
                              max_cycle=ic.MAX_CYCLE)
    best_mate, unum = ic.NEVER, 0
    horizon = min(REACH_HORIZON, mine + 2)
    for t in mates:
        if t.conf < MIN_CONF:
            continue
        tm = ic.DEFAULT_MODEL if mate_model is None else mate_model(t.unum)
        n = ic.intercept_cycle(ball, vel, (t.x, t.y), (t.vx, t.vy), t.body, tm,
                               max_cycle=min(horizon, best_mate))
        if n < best_mate:
            best_mate, unum = n, t.unum
    best_opp = ic.NEVER
    horizon = REACH_HORIZON
    for t in opps:
        if t.conf < MIN_CONF:
            continue
        n = ic.intercept_cycle(ball, vel, (t.x, t.y), (t.vx, t.vy), t.body, ic.DEFAULT_MODEL,
                               margin=ic.OPPONENT_MARGIN, max_cycle=min(horizon, best_opp))
        if n < best_opp:
            best_opp = n
    return Race(mine, best_mate, best_opp, unum)


def held_ball(r: Race, held: bool) -> bool:
    """Whose ball, with memory: ours when we get there first, theirs when they get there ``LOSE_LEAD`` cycles
    sooner, else what it was. The bare race flips on ties while our man dribbles or a pass runs (self-play:
    our forwards counted 60 % of the cycles of our own possession as ours, in runs of 5 cycles), and the
    forwards, sent up to the offside line only while it says ours, never got there."""
    if r.our_ball:
        return True
    if r.opp + LOSE_LEAD <= min(r.me, r.mate):
        return False
    return held


def i_chase(r: Race, unum: int, called: bool = False) -> bool:
    """True when we should go for the ball: no teammate is faster (a tie goes to the lower unum), or a
    teammate's pass was announced to us (``called``) and nobody of ours has it at his feet."""
    if r.me >= ic.NEVER:
        return False
    if r.mate == 0 and r.me > 0:
        return False  # a teammate has it at his feet
    if called or r.me < r.mate:
        return True
    return r.me == r.mate and (r.mate_unum == 0 or unum < r.mate_unum)


def chase(ball: tuple[float, float], vel: tuple[float, float], me: tuple[float, float, float, float, float],
          params: Any, effort: float) -> str | None:
    """The chase command (turn or dash) toward the interception point; None when in reach or unreachable."""
    x, y, vx, vy, body = me
    return ic.chase_command(ball, vel, (x, y), (vx, vy), body, ic.move_model(params, effort),
                            margin=ic.SELF_MARGIN)


def on_the_line(tx: float, ty: float, opps: Sequence[Any], ball_x: float,
                gap: float = FORWARD_LINE_GAP) -> tuple[float, float]:
    """A forward's waiting target pushed up to ``gap`` m behind our offside line (never pulled back): from
    there a through ball behind their defence is on, and their back line is pushed towards its goal."""
    return (max(tx, our_offside_line(opps, ball_x) - gap), ty)


def goal_side(x: float, y: float, ball: tuple[float, float]) -> bool:
    """A player is goal-side of the ball (and may press it): PRESS_GOAL_SIDE nearer our goal line, or, with
    the ball level with our box, that much nearer our goal centre. helios dribbled along our goal line and
    cut inside to shoot with none of ours pressing: at the byline nobody can be nearer the line."""
    if x < ball[0] - PRESS_GOAL_SIDE:
        return True
    nearer = math.hypot(x + 52.5, y) < math.hypot(ball[0] + 52.5, ball[1]) - PRESS_GOAL_SIDE
    return ball[0] < BYLINE_X and nearer


def offside_cap(tx: float, ty: float, opps: Sequence[Any], ball_x: float) -> tuple[float, float]:
    """A waiting target moved back behind our offside line (from the opponents we know and the ball)."""
    return cap_at_offside(tx, ty, our_offside_line(opps, ball_x), OFFSIDE_MARGIN)


def our_offside_line(opps: Sequence[Any], ball_x: float) -> float:
    """The offside line our attackers must stay behind, from the opponents known well enough and the ball."""
    return offside_line_for_us([o.x for o in opps if o.conf >= MIN_CONF], ball_x)


def assign_marks(targets: Sequence[tuple[float, float]], markers: Sequence[int], opps: Sequence[Any],
                 ball: tuple[float, float]) -> dict[int, tuple[float, float]]:
    """Marker row -> the point goal-side of his man (see mark_assignments)."""
    return {r: pt for r, (pt, _man) in mark_assignments(targets, markers, opps, ball).items()}


def mark_assignments(targets: Sequence[tuple[float, float]], markers: Sequence[int], opps: Sequence[Any],
                     ball: tuple[float, float]) -> dict[int, tuple[tuple[float, float], tuple[float, float]]]:
    """Marker row -> (point goal-side of his man, the man's position). Marking by danger: the opponents
    nearest our goal (team.tactics.mark.danger, field players known
    well enough, not far beyond the ball) are taken in order, each by the free marker whose formation
    target is nearest him (within MARK_RADIUS), who goes goal-side of him. The opponent on the ball is left
    to the chaser and the pressers: marking him too drew our centre backs out to the wing while helios
    cut the ball back to a free man in our box (9 goals of a half). Every player computes the same
    assignment from (nearly) the same picture."""
    holder = min(opps, key=lambda o: math.hypot(o.x - ball[0], o.y - ball[1]), default=None)
    if holder is not None and math.hypot(holder.x - ball[0], holder.y - ball[1]) > HOLDER_DIST:
        holder = None
    ranked = sorted(
        (o for o in opps if o.conf >= MIN_CONF and not o.goalie and o.x < ball[0] + 15.0 and o.x < 10.0
         and o is not holder),
        key=lambda o: -danger(o.x, o.y, ball[0], ball[1]),
    )
    free = list(markers)
    out: dict[int, tuple[tuple[float, float], tuple[float, float]]] = {}
    for o in ranked:
        if not free:
            break
        best = min(free, key=lambda r: math.hypot(targets[r][0] - o.x, targets[r][1] - o.y))
        tx, ty = targets[best]
        if math.hypot(tx - o.x, ty - o.y) > MARK_RADIUS:
            continue
        free.remove(best)
        out[best] = (mark_point(o.x, o.y, MARK_DIST), (o.x, o.y))
    return out


def mark_point_of(x: float, y: float, dist: float = MARK_DIST) -> tuple[float, float]:
    """The point ``dist`` m goal-side of (x, y) (towards the centre of our goal)."""
    return mark_point(x, y, dist)


def tackle_command(x: float, y: float, body: float, ball: tuple[float, float], opps: Sequence[Any],
                   kickable: float, we_first: bool) -> str | None:
    """`(tackle D)` pushing the ball towards their goal when an opponent controls it and it is worth it."""
    bx, by = ball
    if math.hypot(bx - x, by - y) > TACKLE_DIST:
        return None
    near = [(o.x, o.y, getattr(o, "body", None)) for o in opps if o.conf >= MIN_CONF]
    if not tackle_decision(x, y, body, bx, by, near, kickable, we_first)[0]:
        return None
    want = math.degrees(math.atan2(-by, 52.5 - bx)) - body
    want = (want + 180.0) % 360.0 - 180.0
    want = max(-90.0, min(90.0, want))
    return f"(tackle {round(want):d})"
