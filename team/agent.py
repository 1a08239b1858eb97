"""The per-cycle decision: world model -> list of command strings (at most one body command per cycle).

Positioning only, for now: in ``before_kick_off`` / ``goal_*`` every player moves to its kick-off spot
(own half, outside the centre circle when the other side kicks off) and turns to face the ball; in all
other modes it goes to ``formation.positions(predicted ball)[unum - 1]`` and keeps its head on the ball.
The goalie stays near its goal. Every cycle carries exactly one body command (``(turn 0)`` when idle).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from team.body import DEFAULT_BODY, BodyParams
from team.geometry import DEG, RAD, clamp, normalize_angle
from team.skills.move_to import move_to

BALL_DECAY = 0.94
PREDICT_CYCLES = 3  # how far ahead the ball is extrapolated for positioning
ARRIVE_TOLERANCE = 0.7  # m: move_to's "arrived" radius
MOVE_TOLERANCE = 0.5  # m: re-`move` in before_kick_off when farther than this from the kick-off spot
CIRCLE_CLEARANCE = 9.15 + 0.6  # m from (0,0) for the side that does not kick off
SETPLAY_CLEARANCE = 9.15 + 0.6  # m from the ball at the other side's set plays
FACE_TOLERANCE = 3.0  # deg: below this the body counts as facing the ball
NECK_MIN, NECK_MAX = -89.9, 89.9  # inside the server limits of +-90 after rounding
MAX_NECK_MOMENT = 180.0
GOALIE_X = (-52.0, -42.0)  # goalie stays in this band in front of its goal line ...
GOALIE_Y = (-9.0, 9.0)  # ... and within the goal-area width (+ margin)
OWN_HALF_X = -0.5  # keep x <= this while the clock is stopped before a kick-off

_MOVE_MODES = ("before_kick_off", "goal_")
_SETPLAYS = ("free_kick_", "kick_in_", "corner_kick_", "goal_kick_", "indirect_free_kick_")


class View(NamedTuple):
    """What the decision reads from the world model, in our frame (we attack +x, +y down; degrees)."""

    play_mode: str  # raw server mode string, e.g. "play_on", "kick_off_l", "goal_r_2"
    side: str  # "l" or "r"
    x: float
    y: float
    vx: float
    vy: float
    body: float  # body direction
    neck: float  # neck angle relative to the body
    ball: tuple[float, float] | None  # None when the ball position is unknown
    ball_vel: tuple[float, float]
    stamina: float = 8000.0
    effort: float = 1.0
    params: BodyParams | None = None  # own player type's movement parameters (None: the agent's default)


BALL_LOST_CONF = 0.2  # below this world-model ball confidence the ball counts as unknown (neck scans)


def view_of(world: Any) -> View:
    """Snapshot of the WorldModel attributes the agent uses (the only place that knows their names)."""
    ball = world.ball
    if ball.known and world.ball_conf >= BALL_LOST_CONF:
        ball_pos: tuple[float, float] | None = (ball.x, ball.y)
        ball_vel = (ball.vx, ball.vy)
    else:
        ball_pos, ball_vel = None, (0.0, 0.0)
    return View(
        world.play_mode, world.side, world.x, world.y, world.vx, world.vy, world.body, world.neck,
        ball_pos, ball_vel, world.stamina, world.effort, world.body_params,
    )  # fmt: skip


def _fmt(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def predict_ball(
    ball: tuple[float, float], vel: tuple[float, float], cycles: int = PREDICT_CYCLES
) -> tuple[float, float]:
    """Ball position after ``cycles`` steps of free rolling (velocity decays by ball_decay each step)."""
    k = (1.0 - BALL_DECAY**cycles) / (1.0 - BALL_DECAY)
    return (ball[0] + vel[0] * k, ball[1] + vel[1] * k)


def _restart_side(rest: str, side: str) -> bool | None:
    """Is the side suffix of a mode ("l", "r", "our", "their", "l_2") ours? None when there is none."""
    if rest.startswith("our"):
        return True
    if rest.startswith("their"):
        return False
    if rest[:1] in ("l", "r"):
        return rest[:1] == side
    return None


def mode_kind(play_mode: str, side: str) -> tuple[str, bool | None]:
    """(kind, ours) of a raw ("kick_off_l") or normalised ("kick_off_our") play mode.

    kind is move / kick_off / setplay / play / over; ``ours`` says whether our side takes the restart
    (for move modes: whether our side kicks off next: left first, else the side that conceded).
    """
    if play_mode == "before_kick_off":
        return "move", side == "l"
    if play_mode.startswith("goal_") and not play_mode.startswith("goal_kick"):
        scored = _restart_side(play_mode[5:], side)
        return "move", (not scored) if scored is not None else False
    if play_mode.startswith("kick_off_"):
        return "kick_off", _restart_side(play_mode[9:], side)
    for prefix in _SETPLAYS:
        if play_mode.startswith(prefix):
            return "setplay", _restart_side(play_mode[len(prefix) :], side)
    if play_mode == "time_over":
        return "over", None
    return "play", None


def keep_out(x: float, y: float, cx: float, cy: float, radius: float) -> tuple[float, float]:
    """(x, y) pushed radially out of the circle of ``radius`` around (cx, cy) (backwards if at its centre)."""
    dx, dy = x - cx, y - cy
    d = math.hypot(dx, dy)
    if d >= radius:
        return (x, y)
    if d < 1e-6:
        dx, dy, d = -1.0, 0.0, 1.0
    return (cx + dx * radius / d, cy + dy * radius / d)


def kick_off_spot(x: float, y: float, kicking: bool) -> tuple[float, float]:
    """A legal kick-off position near (x, y): own half, and outside the circle unless our side kicks off."""
    x = min(x, OWN_HALF_X)
    if not kicking:
        x, y = keep_out(x, y, 0.0, 0.0, CIRCLE_CLEARANCE)
        x = min(x, OWN_HALF_X)
    return (x, y)


def load_formations(cfg: Any) -> dict[str, Any]:
    """Formation per situation from a TeamConfig (each distinct file loaded once; empty -> normal)."""
    import formations
    from team.config import SITUATIONS

    loaded: dict[Any, Any] = {}
    out: dict[str, Any] = {}
    for situation in SITUATIONS:
        path = cfg.formation_path(situation)
        if path not in loaded:
            loaded[path] = formations.load(str(path))
            loaded[path].positions((0.0, 0.0))  # build the positioner now (up to ~0.5 s)
        out[situation] = loaded[path]
    return out


class Agent:
    """Positioning agent of one player; ``decide(world)`` returns this cycle's commands.

    ``formations`` maps situation ("before_kick_off", "normal", "offense", "defense", "setplay") to
    objects with ``positions((x, y)) -> (11, 2)``; missing situations fall back to "normal".
    """

    def __init__(
        self,
        formations: dict[str, Any],
        unum: int,
        goalie: bool = False,
        body: BodyParams = DEFAULT_BODY,
    ) -> None:
        if not 1 <= unum <= 11:
            raise ValueError(f"uniform number must be 1..11, got {unum}")
        self.unum = unum
        self.row = unum - 1
        self.goalie = goalie
        self.body = body
        self._p = body  # this cycle's movement parameters (the world model's, once known)
        self.normal = formations["normal"]
        self.formations = {k: (v if v is not None else self.normal) for k, v in formations.items()}
        for formation in {id(f): f for f in self.formations.values()}.values():
            formation.positions((0.0, 0.0))  # builds the positioner now, not in the first timed cycle
        kick_off = self.formations.get("before_kick_off", self.normal)
        kx, ky = kick_off.positions((0.0, 0.0))[self.row]
        self.kick_off_home = (float(kx), float(ky))
        self._cache_key: tuple[int, float, float] | None = None
        self._cache_target = (0.0, 0.0)
        self._scan = 1.0  # neck sweep direction while the ball is unknown
        self._moves_pending = 0  # cycles to wait for a sent move to show up in the world model
        self.last_ball = (0.0, 0.0)

    # -- targets -------------------------------------------------------------------------------------

    def formation_for(self, kind: str, ours: bool | None, ball: tuple[float, float]) -> Any:
        """Which formation to use in this situation (setplay/offense/defense fall back to normal)."""
        if kind == "setplay":
            return self.formations.get("setplay", self.normal)
        if ball[0] > 0.0:
            return self.formations.get("offense", self.normal)
        return self.formations.get("defense", self.normal)

    def target(self, formation: Any, ball: tuple[float, float]) -> tuple[float, float]:
        """This player's formation target for a ball position (cached while the ball stays put)."""
        key = (id(formation), round(ball[0], 1), round(ball[1], 1))
        if key != self._cache_key:
            tx, ty = formation.positions(ball)[self.row]
            self._cache_key = key
            self._cache_target = (float(tx), float(ty))
        return self._cache_target

    # -- commands ------------------------------------------------------------------------------------

    def _turn_to(self, v: View, px: float, py: float) -> tuple[str, float]:
        """(turn command facing (px, py), expected body angle afterwards); ``(turn 0)`` when facing it."""
        want = math.atan2(py - v.y, px - v.x) * RAD
        diff = normalize_angle(want - v.body)
        if abs(diff) < FACE_TOLERANCE:
            return "(turn 0)", v.body
        speed = math.hypot(v.vx, v.vy)
        scale = 1.0 + self._p.inertia_moment * speed
        moment = clamp(diff * scale, -self._p.max_moment, self._p.max_moment)
        return f"(turn {_fmt(moment)})", normalize_angle(v.body + moment / scale)

    def _neck(self, v: View, body_after: float) -> str | None:
        """``(turn_neck A)`` pointing the head at the ball (sweeping when unknown); None if aligned."""
        if v.ball is None:
            want = v.neck + 60.0 * self._scan
            if want > NECK_MAX or want < NECK_MIN:
                self._scan = -self._scan
                want = v.neck + 60.0 * self._scan
            want = clamp(want, NECK_MIN, NECK_MAX)
        else:
            ang = math.atan2(v.ball[1] - v.y, v.ball[0] - v.x) * RAD
            want = clamp(normalize_angle(ang - body_after), NECK_MIN, NECK_MAX)
        delta = want - v.neck
        if abs(delta) < 1.0:
            return None
        return f"(turn_neck {_fmt(delta)})"

    def _body_after(self, v: View, cmd: str) -> float:
        if cmd.startswith("(turn "):
            moment = float(cmd[6:-1])
            return normalize_angle(v.body + moment / (1.0 + self._p.inertia_moment * math.hypot(v.vx, v.vy)))
        return v.body

    def decide(self, world: Any) -> list[str]:
        """This cycle's commands for the world model's current state (a body command first)."""
        return self.decide_view(view_of(world))

    def decide_view(self, v: View) -> list[str]:
        """Pure decision on a View snapshot: [body command, optional (turn_neck A)]."""
        self._p = v.params or self.body
        ball = v.ball if v.ball is not None else self.last_ball
        if v.ball is not None:
            self.last_ball = v.ball
        kind, ours = mode_kind(v.play_mode, v.side)
        if kind == "move":
            body_cmd, body_after = self._kick_off_position(v, bool(ours), ball)
        elif kind == "over":
            body_cmd, body_after = "(turn 0)", v.body
        else:
            self._moves_pending = 0
            body_cmd, body_after = self._position(v, kind, ours, ball)
        neck = self._neck(v, body_after)
        return [body_cmd, neck] if neck is not None else [body_cmd]

    def _kick_off_position(self, v: View, kicking: bool, ball: tuple[float, float]) -> tuple[str, float]:
        hx, hy = self.kick_off_home
        if self.goalie:
            hx, hy = clamp(hx, *GOALIE_X), clamp(hy, *GOALIE_Y)
        tx, ty = kick_off_spot(hx, hy, kicking)
        if self._moves_pending > 0:
            self._moves_pending -= 1
        elif math.hypot(tx - v.x, ty - v.y) > MOVE_TOLERANCE:
            self._moves_pending = 2  # a move takes effect at once, but our belief lags a cycle or two
            return f"(move {_fmt(tx)} {_fmt(ty)})", v.body
        return self._turn_to(v, ball[0], ball[1])

    def _position(
        self, v: View, kind: str, ours: bool | None, ball: tuple[float, float]
    ) -> tuple[str, float]:
        bp = predict_ball(ball, v.ball_vel) if v.ball is not None else ball
        tx, ty = self.target(self.formation_for(kind, ours, bp), bp)
        if self.goalie:
            tx, ty = clamp(tx, *GOALIE_X), clamp(ty, *GOALIE_Y)
        elif kind == "kick_off":
            tx, ty = kick_off_spot(tx, ty, bool(ours))
        elif kind == "setplay" and ours is False:
            tx, ty = keep_out(tx, ty, ball[0], ball[1], SETPLAY_CLEARANCE)
        cmd = move_to(
            v.x, v.y, v.vx, v.vy, v.body, tx, ty,
            stamina=v.stamina, effort=v.effort, p=self._p, tolerance=ARRIVE_TOLERANCE,
        )  # fmt: skip
        if cmd is None:
            return self._turn_to(v, ball[0], ball[1])
        return cmd, self._body_after(v, cmd)


__all__ = ["DEG", "Agent", "View", "kick_off_spot", "load_formations", "mode_kind", "predict_ball", "view_of"]
