"""The per-cycle decision: world model -> list of command strings (exactly one body command per cycle).

Every cycle: classify the play mode (team.behaviors.situation), then
* before_kick_off / goal_*: ``move`` to the kick-off spot, face the ball;
* the goalie: catch what is catchable, else guard the ball-goal line (team.behaviors.goalie);
* ball kickable: the tactics choose pass / dribble / shot / clear / hold, the kick planner kicks
  (team.behaviors.with_ball); in our restarts only the taker kicks, once, after a short wait;
* otherwise the fastest teammate (reach times for everybody) chases; when their ball is clearly theirs,
  the one of ours first on their dribbler's path to our goal heads him off there (team.tactics.block);
  the others take the situation's formation target (markers goal-side of dangerous opponents, capped at
  the offside line) and may tackle.
The neck keeps the ball in view (narrow view near the ball), scanning when it is lost; a chaser with time
and a holder also look at the opponents they know least near the ball (the ones who cut out passes). With
``positioning_only`` (or env DELAUNAY_POSITIONING_ONLY=1) nobody kicks or chases: the formation test mode.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Mapping
from typing import Any, Literal, NamedTuple

from team.behaviors import goalie as gk
from team.behaviors import setplay as sp
from team.behaviors import situation as sit
from team.behaviors import with_ball as wb
from team.behaviors import without_ball as nb
from team.body import DEFAULT_BODY, BodyParams, max_dash_power
from team.geometry import DEG, RAD, clamp, normalize_angle
from team.landmarks import GOAL_HALF_WIDTH, PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
from team.skills import intercept as ic
from team.skills.move_to import move_to
from team.skills.neck import body_relative
from team.tactics import block as bk
from team.tactics import get_open as go
from team.tactics.snapshot import Action, PlayerInfo, players_of
from team.tactics.valuation import HAND, Valuation
from team.world.last_kick import KICK_SAY, OURS, SELF, LastKick, kicker_of_jump

log = logging.getLogger(__name__)

BALL_DECAY = 0.94
OWN_KICK_MARGIN = 0.2  # m beyond the kickable area: the goalie's kick command still counts as his touch
JUMP_SPEED = 0.5  # m/cycle: a change of the ball velocity this large (beyond its decay) is somebody's kick
GOAL_LINE_X = 52.5
PREDICT_CYCLES = 3  # how far ahead the ball is extrapolated for positioning
ARRIVE_TOLERANCE = 0.7  # m: move_to's "arrived" radius
MOVE_TOLERANCE = 0.5  # m: re-`move` in before_kick_off when farther than this from the kick-off spot
CIRCLE_CLEARANCE = 9.15 + 0.6  # m from (0,0) for the side that does not kick off
SETPLAY_CLEARANCE = 9.15 + 0.6  # m from the ball at the other side's set plays
FACE_TOLERANCE = 3.0  # deg: below this the body counts as facing the ball
NECK_MIN, NECK_MAX = -89.9, 89.9  # inside the server limits of +-90 after rounding
# Neck angles a player without the ball cycles through, one a cycle: a normal (120 deg) view then covers
# body +-150 deg within three sees. The old sweep (+-60 a step, reversed before passing the limit) was stuck
# at +-30: a player running to his place saw only his front while the ball lay behind him (helios halves:
# searches of 10+ cycles with the ball within 15 m were half of all search cycles).
SEARCH_NECKS = (0.0, NECK_MAX, NECK_MIN)
SEARCH_BODY_TURN = 30.0  # deg: a body turning this much a cycle does the search sweep alone (neck ahead)
SEARCH_RUN = 4  # cycles a player without the ball runs to his place before turning round to look for it
VIEW_HALF = {"narrow": 30.0, "normal": 60.0, "wide": 90.0}  # half view angle (deg), synch-see widths
WATCH_MARGIN = 5.0  # deg kept inside the view cone's edge for the ball and a marker's man
WATCH_BALL_DIST = 8.0  # m: nearer than this a marker only watches the ball
LOOK_ROUND: Literal["round"] = "round"  # a gaze (Agent._gaze): the neck sweeps, the view is normal
# A gaze: the neck at the teammate known least (helios-base's Neck_TurnToLowConfTeammate), while he holds the
# ball: the hold skill keeps it in his kickable area, inside visible_distance, so it is seen in every see
# whatever the neck does. Freeing the neck whenever the ball was within 2 m (session 20's "scan") also took
# the eyes off balls still rolling in, and kick-off passes were lost; a hold has the ball under control.
LOOK_MATES: Literal["mates"] = "mates"
LOW_CONF = 0.9  # players known better than this need no look (LOOK_MATES, LOOK_FIELD)
# A gaze: a chaser with the ball still SCAN_FROM cycles away and seen this cycle looks once at the opponent
# known least (below LOW_CONF) within SCAN_RADIUS of his take point, the next cycle at the ball again; a
# holder alternates that look (round the ball) with LOOK_MATES' (team.replay.hindsight, session 29: the
# opponent who cut out a lost pass had been in the kicker's view in the last three sees 54 times of 151,
# the receiver having watched only the ball coming to him; with the chaser's look alone 68 of 160)
LOOK_FIELD: Literal["field"] = "field"
SCAN_FROM = 3
SCAN_RADIUS = 20.0
Gaze = Literal["round", "mates", "field"] | tuple[float, float] | None
MAX_NECK_MOMENT = 180.0
GOALIE_X = (-52.0, -42.0)  # goalie stays in this band in front of its goal line ...
GOALIE_Y = (-9.0, 9.0)  # ... and within the goal-area width (+ margin)
OWN_HALF_X = -0.5  # keep x <= this while the clock is stopped before a kick-off
# Our kick-off taker waits beside the ball, facing our half and sweeping his neck: running up from his
# formation spot facing their half he had seen none of ours behind him at the first kick-off of every half,
# and kicked the ball (p 0.00, "nobody of ours reaches it") to helios at the circle (session 20: 20 of 20).
KICK_OFF_TAKER_SPOT = (OWN_HALF_X, 0.0)
NARROW_DIST = 20.0  # m: narrow view (a see every cycle) when the ball is nearer than this
MARKER_ROLE_X = -15.0  # rows whose kick-off spot lies behind this x mark (defenders)
POSITIONING_ENV = "DELAUNAY_POSITIONING_ONLY"
URGENT_BALL_DIST = 20.0  # m: players nearer the ball than this run at full power
URGENT_X = -25.0  # markers and the goalie run at full power while the ball is behind this x
STAMINA_FREE = 6000.0  # above this stamina every move may use full power
# Urgent moves use full power down to RESERVE stamina, then less and less, down to what the stamina recovers
# per cycle (stamina_inc_max) at the recovery threshold: defenders who ran flat out whenever the ball was near
# hovered at the threshold from cycle ~400 on and crawled at 0.1-0.2 m/cycle while helios scored.
RESERVE = 4000.0
# Non-urgent moves spend at most this share of the dash budget per remaining cycle ((capacity + stamina above
# the threshold) / cycles left: about 45 at kick-off), keeping the rest for chases and defending: players that
# walked to their spots at full power had spent 60 % of the capacity by cycle 1300 and were paced to 33.
CALM_SHARE = 0.6
RECOVER_GAP = 3.0  # m: a defender this far in front of his spot runs back urgently (ball in our half)
# Ball behind this x: formation moves forward of defenders and midfielders are calm even near the ball.
# Those runs took a fifth of their dash power above the recovery rate (helios halves, session 8); the holding
# midfielder then spent 64 % of the half below 4000 stamina (where urgent runs taper), 15-17 % without them,
# and helios scored 2.90 a half instead of 4.15 (10 and 20 halves).
FWD_CALM_X = 0.0
CALM_MIN = 20.0
MAX_TOLERANCE = 2.5  # m: arrive radius far from the ball (no dithering around a drifting target)
TOLERANCE_DIST = 12.0  # m of ball distance per extra metre of arrive radius (formation moves)
URGENT_GAP = 2.5  # m: near the ball, a formation move farther than this is a run (full power)
KICK_PRED_CYCLES = 10  # cycles our own kick's prediction replaces an unseen ball
# a field player leaves a ball our goalie may catch to him (or one at his feet to a nearer teammate,
# with_ball.leave_to_mate) at most this many cycles in a row (the other's picture may differ from his: then
# nobody would play it)
LEAVE_MAX = 2
CALL_CYCLES = 20  # cycles a pass announced to us keeps us chasing it
HOLD_MAX = 3  # after this many holds in a row the ball must be played (holding on gives pressers time)
DRIBBLE_FOLLOW = 2  # cycles after a dribble kick spent running after the ball, not kicking it
FOLLOW_AHEAD = 2  # ... towards where it will be this many cycles later
INTENT_OPP_RADIUS = 2.0  # m: an opponent this near the ball ends a dribbler's run after the ball
# kicks one multi-kick action may take; its last is a single kick whatever the plan says (a replanned shot
# went round the shooter's body for 8 cycles in front of the goal, self-play 2026-12-21)
INTENT_MAX_KICKS = 3
LOW_STAMINA_MARGIN = 50.0  # stamina this near the recovery threshold counts as exhausted
LOW_POWER = 25.0  # dash power of exhausted players (the policy would allow 0): slow, but no standstill
LOW_POWER_URGENT = 45.0
PACE_FREE = 40.0  # energy per remaining cycle above which nothing is paced ((130600 + 5600) / 3000 = 45.4)
PACE_MIN = 30.0  # paced power never below this
PACE_URGENT_FREE = 25.0  # urgent moves are paced only below this budget per remaining cycle
SMALL_TURN = 20.0  # deg: a chase turn smaller than this becomes a dash in that direction
GOALIE_RUSH = 4.0  # m: the goalie goes for balls in his area he reaches first, or this near and 1 cycle late
PRESSERS = 2  # their ball in our half: the chaser and the next nearest field player close the ball down
PRESS_X = 0.0
PRESS_DIST = 1.2  # m goal-side of the ball
PRESS_RADIUS = 12.0  # m: only players this near the ball press
BLOCK_LEAD = 3  # their ball by this many cycles (and we are more than this away): head the dribbler off
BLOCK_RADIUS = 20.0  # m: field players this near where they get the ball may be the blocker
BLOCK_KEEP = 5  # cycles a block point is kept while the new one stays within BLOCK_KEEP_DIST of it
BLOCK_KEEP_DIST = 2.0
# ... and only those goal-side of it (without_ball.goal_side)
MARK_X = 20.0  # markers mark while the ball is behind this x
FORWARD_LINE_BALL_X = -25.0  # our ball beyond this x: the forwards wait on the offside line
DEEP_MARK_X = -20.0  # ball behind this x: the midfielders mark too (helios' shooters in our box were free)

_MOVE_MODES = ("before_kick_off", "goal_")
_SETPLAYS = ("free_kick_", "kick_in_", "corner_kick_", "goal_kick_", "indirect_free_kick_")
_NO_PLAYERS: tuple[PlayerInfo, ...] = ()


class View(NamedTuple):
    """What the decision reads from the world model, in our frame (we attack +x, +y down; degrees)."""

    play_mode: str  # raw server mode string, e.g. "play_on", "kick_off_l", "goal_r_2" (or normalised)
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
    teammates: tuple[PlayerInfo, ...] = _NO_PLAYERS  # without ourselves
    opponents: tuple[PlayerInfo, ...] = _NO_PLAYERS
    view_width: str = "normal"
    ball_seen_ago: int = 0
    capacity: float = 1e9  # remaining stamina capacity of the half (v19; 0 = the stamina no longer recovers)
    half_left: int = 3000  # cycles left in the current half (for pacing the capacity)
    types: Mapping[int, BodyParams] | None = None  # all known player types by id (None: own type only)
    ptype: int = 0  # own player type id
    mate_types: Mapping[int, int] | None = None  # teammates' type ids by unum (change_player_type)
    time: int = 0  # game time (cycle) of this view
    mate_kick_time: int = -1  # cycle of the latest kick a teammate announced (team.world.last_kick)
    frozen: int = 0  # cycles our body stays frozen (after a tackle or a charged foul: turns and dashes void)
    half: int = 1  # 1, 2 the normal halves, 3+ extra (who kicks off: left in odd halves, right in even ones)
    called_time: int = -1  # cycle of the latest pass a teammate announced to us (KICK_SAY + our unum)


UNKNOWN_NEAR = 4.0  # m: unnamed players this near count as opponents (see _opponents_of)
BALL_LOST_CONF = 0.2  # below this world-model ball confidence the ball counts as unknown (neck scans)


def view_of(world: Any) -> View:
    """Snapshot of the WorldModel attributes the agent uses (the only place that knows their names)."""
    ball = world.ball
    if ball.known and world.ball_conf >= BALL_LOST_CONF:
        ball_pos: tuple[float, float] | None = (ball.x, ball.y)
        ball_vel = (ball.vx, ball.vy)
    else:
        ball_pos, ball_vel = None, (0.0, 0.0)
    mates = getattr(world, "teammate_types", None)
    return View(
        world.play_mode, world.side, world.x, world.y, world.vx, world.vy, world.body, world.neck,
        ball_pos, ball_vel, world.stamina, world.effort, world.body_params,
        players_of(world.teammates, mates), players_of(_opponents_of(world)), world.view_width,
        world.ball_seen_ago,
        float(getattr(world, "capacity", 1e9)), _half_left(world),
        getattr(world, "type_params", None), int(getattr(world.me, "type_id", 0)), mates,
        int(world.time), int(getattr(world, "mate_kick_time", -1)), int(getattr(world.me, "frozen", 0)),
        int(getattr(world, "half", 1)), int(getattr(world, "called_time", -1)),
    )  # fmt: skip


def _opponents_of(world: Any) -> list[Any]:
    """Opponent tracks plus the players of unknown side right next to us: the server names nobody it shows
    only because he is within visible_distance (3 m) outside the view cone, and such a player behind the
    ball holder is the one who tackles him; counting him as an opponent is the safe guess."""
    opps = list(world.opponents)
    players = getattr(world, "players", None)
    if players is not None and hasattr(players, "side_tracks"):
        for t in players.side_tracks(None):
            if math.hypot(t.x - world.x, t.y - world.y) < UNKNOWN_NEAR:
                opps.append(t)
    return opps


def _half_left(world: Any) -> int:
    """Cycles left in the current normal half (at least 1)."""
    game = getattr(world, "game", None)
    hc = int(getattr(game, "half_cycles", 3000) or 3000)
    return max(1, hc - int(world.time) % hc)


def goes_in(ball: tuple[float, float], vel: tuple[float, float]) -> bool:
    """True when the freely rolling ball crosses their goal line between the posts (a shot that scores
    unless an opponent stops it)."""
    vx, vy = vel
    if vx <= 0.0:
        return False
    gap = GOAL_LINE_X - ball[0]
    reach = vx / (1.0 - BALL_DECAY)  # x distance the ball still rolls
    if gap <= 0.0 or reach <= gap:
        return False
    return abs(ball[1] + vy / vx * gap) < GOAL_HALF_WIDTH - 0.2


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


def mode_kind(play_mode: str, side: str, half: int = 1) -> tuple[str, bool | None]:
    """(kind, ours) of a raw ("kick_off_l") or normalised ("kick_off_our") play mode.

    kind is move / kick_off / setplay / play / over; ``ours`` says whether our side takes the restart
    (for move modes: whether our side kicks off next: left in odd halves, right in even ones (doc §6), else
    the side that conceded).
    """
    if play_mode == "before_kick_off":
        return "move", (side == "l") == (half % 2 == 1)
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
    """Formation per situation from a TeamConfig (each file loaded once; None: not configured).

    Every file is loaded and its positioner built here, before the player connects: loading a set-play
    file at its first use cost ~0.1 s in the middle of a game, and with all 22 players meeting the same
    free kick at once a real-time match lost 15 cycles (1.2 % of player-cycles without a body command)."""
    import formations
    from team.config import SITUATIONS

    loaded: dict[Any, Any] = {}
    out: dict[str, Any] = {}
    for situation in SITUATIONS:
        path = cfg.formation_path(situation) if situation in ("normal", "before_kick_off") \
            else cfg.formations.get(situation)  # fmt: skip
        if path is None:
            out[situation] = None
            continue
        if path not in loaded:
            loaded[path] = formations.load(str(path))
            loaded[path].positions((0.0, 0.0))  # build the positioner now (up to ~0.5 s)
        out[situation] = loaded[path]
    return out


def positioning_only_from_env() -> bool:
    """True when the environment asks for the no-kick formation test mode."""
    return os.environ.get(POSITIONING_ENV, "") not in ("", "0", "false", "no")


class Intent(NamedTuple):
    """A multi-kick action under way: the action, the cycle its next kick is due and the kicks taken."""

    action: Action
    cycle: int
    kicks: int


class Agent:
    """The agent of one player; ``decide(world)`` returns this cycle's commands.

    ``formations`` maps situation (see team.behaviors.situation: "before_kick_off", "normal", "offense",
    "defense", "setplay", "setplay_our", ...) to objects with ``positions((x, y)) -> (11, 2)``; missing or
    None situations fall back (situation.FALLBACK) to "normal".
    """

    def __init__(
        self,
        formations: dict[str, Any],
        unum: int,
        goalie: bool = False,
        body: BodyParams = DEFAULT_BODY,
        positioning_only: bool | None = None,
        valuation: Valuation = HAND,
    ) -> None:
        if not 1 <= unum <= 11:
            raise ValueError(f"uniform number must be 1..11, got {unum}")
        self.unum = unum
        self.valuation = valuation  # what the with-ball decision weighs (team.tactics.valuation)
        self.row = unum - 1
        self.goalie = goalie
        self.body = body
        self.positioning_only = positioning_only_from_env() if positioning_only is None else positioning_only
        self._p = body  # this cycle's movement parameters (the world model's, once known)
        self._type_models = nb.TypeModels()  # teammates' movement models, built once per type
        self.normal = formations["normal"]
        self.formations = {k: v for k, v in formations.items() if v is not None}
        for formation in {id(f): f for f in self.formations.values()}.values():
            formation.positions((0.0, 0.0))  # builds the positioner now, not in the first timed cycle
        kick_off = self.formations.get("before_kick_off", self.normal)
        spots = kick_off.positions((0.0, 0.0))
        kx, ky = spots[self.row]
        self.kick_off_home = (float(kx), float(ky))
        field = [(math.hypot(float(p[0]), float(p[1])), i + 1) for i, p in enumerate(spots) if i != 0]
        self.kick_off_taker = min(field)[1]
        self.marker_rows = tuple(i for i, p in enumerate(spots) if i != 0 and float(p[0]) < MARKER_ROLE_X)
        roles = getattr(kick_off, "roles", ())
        self.forward_rows = tuple(i for i, r in enumerate(roles) if i != 0 and r.type == "FW")
        mids = {i for i, r in enumerate(roles) if i != 0 and r.type == "MF"}
        self.deep_marker_rows = tuple(sorted(set(self.marker_rows) | mids))
        self.open_rows = tuple(sorted(set(self.forward_rows) | mids))  # they get open for a pass
        self._open_offset = 0  # the get_open offset chosen last cycle
        self._cache_key: tuple[int, float, float] | None = None
        self._cache_target = (0.0, 0.0)
        self._cache_all: Any = None
        self._scan_at = (0.0, 0.0)  # the chaser's take point, round which a LOOK_FIELD gaze looks
        self._scan = 0  # step of the neck's search pattern while the ball is unknown (SEARCH_NECKS)
        self._searching = 0  # cycles in a row without the ball (search)
        self._moves_pending = 0  # cycles to wait for a sent move to show up in the world model
        self.last_ball = (0.0, 0.0)
        self._mode = ""
        self._mode_age = 0  # decisions since the play mode changed
        self._catch_ban = 0  # cycles left of the catch ban
        self._goalie_ball = False  # the current free kick follows our goalie's catch
        self._catch_moved = False  # ... and the goalie has moved with the ball to his kick spot
        self._around_side = 0  # the way round the ball's circle taken at their restart (setplay.around_side)
        self._held_ours = False  # whose ball in play, with memory (without_ball.held_ball)
        self._kicks = LastKick()  # the kickers since the last stoppage, for the back-pass rule (goalie)
        self._mate_kick_seen = -1  # the latest teammate announcement already recorded in _kicks
        self._prev_ball_vel = (0.0, 0.0)
        self._prev_ball_pos: tuple[float, float] | None = None
        self._kick_pred: tuple[tuple[float, float], tuple[float, float]] | None = None
        self._intent: Intent | None = None  # the multi-kick action under way
        self._call = 0  # this cycle's pass receiver, announced with our kick (0: none)
        self._holds = 0  # consecutive with-ball decisions that held the ball
        self._follow_until = -1  # after a dribble kick: run after the ball until this cycle
        # this cycle's wish for the head, set by the body behaviour and read by _neck / _view_cmd: None = the
        # ball, LOOK_ROUND = sweep with a normal view (our restart takers), LOOK_MATES = the teammate known
        # least (the holder), a point = a marker's man
        self._gaze: Gaze = None
        self._kick_pred_age = 0
        self._tackle_time = -10  # game time of our last tackle (announced next cycle if it moved the ball)
        self._own_kick_time = -10  # game time of our last kick (the back-pass state)
        self._left_to_goalie = 0  # cycles in a row this field player has left the ball to our goalie
        self._left_to_mate = 0  # cycles in a row this player has left the ball at his feet to a teammate
        self._block: tuple[int, tuple[float, float]] | None = None  # (cycle, point) of the current block
        self._cycle = 0
        self.last_action = ""  # short tag of the last decision (logs and tests)
        self.last_target = (0.0, 0.0)  # where the last positioning decision went

    # -- targets -------------------------------------------------------------------------------------

    def formation_for(self, kind: str, ours: bool | None, ball: tuple[float, float]) -> Any:
        """Positioning-only formation choice (kept for the formation test mode)."""
        if kind == "setplay":
            return self.formations.get("setplay", self.normal)
        if kind == "kick_off":
            return self.normal
        if ball[0] > 0.0:
            return self.formations.get("offense", self.normal)
        return self.formations.get("defense", self.normal)

    def target(self, formation: Any, ball: tuple[float, float]) -> tuple[float, float]:
        """This player's formation target for a ball position (cached while the ball stays put)."""
        self._targets(formation, ball)
        return self._cache_target

    def _targets(self, formation: Any, ball: tuple[float, float]) -> Any:
        key = (id(formation), round(ball[0], 1), round(ball[1], 1))
        if key != self._cache_key:
            allp = formation.positions(ball)
            tx, ty = allp[self.row]
            self._cache_key = key
            self._cache_all = allp
            self._cache_target = (float(tx), float(ty))
        return self._cache_all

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
        """``(turn_neck A)`` for this cycle's gaze: the ball (a marker's man too, the teammate known least
        while holding; sweeping when the ball is unknown or looking round); None if aligned."""
        gaze = self._gaze
        if v.ball is None or gaze == LOOK_ROUND:
            if abs(normalize_angle(body_after - v.body)) >= SEARCH_BODY_TURN:
                want = 0.0  # the body sweeps (a view width a see); a moving neck as well would alias with it
            else:
                want = self._sweep_neck()
        else:
            bx, by = v.ball[0] + v.ball_vel[0], v.ball[1] + v.ball_vel[1]
            want = clamp(self._seen_from_next(v, body_after, bx, by), NECK_MIN, NECK_MAX)
            if isinstance(gaze, tuple) and math.hypot(bx - v.x, by - v.y) > WATCH_BALL_DIST:
                want = self._watch_neck(v, body_after, want, gaze)
            elif gaze == LOOK_MATES:
                opp = None if self._cycle % 2 else self._least_known_neck(v, body_after, (bx, by))
                want = self._low_conf_neck(v, body_after) if opp is None else opp
            elif gaze == LOOK_FIELD:
                opp = self._least_known_neck(v, body_after, self._scan_at)
                want = want if opp is None else opp
        delta = want - v.neck
        if abs(delta) < 1.0:
            return None
        return f"(turn_neck {_fmt(delta)})"

    def _low_conf_neck(self, v: View, body_after: float) -> float:
        """Neck angle at the field teammate known least (conf below LOW_CONF) that the neck can bring into
        view; the search sweep when all of them are known well."""
        half = VIEW_HALF.get(v.view_width, 30.0)
        best, want = LOW_CONF, None
        for t in v.teammates:
            if t.goalie or t.conf >= best:
                continue
            rel = self._seen_from_next(v, body_after, t.x, t.y)
            if abs(rel) <= NECK_MAX + half:
                best, want = t.conf, clamp(rel, NECK_MIN, NECK_MAX)
        return self._sweep_neck() if want is None else want

    def _least_known_neck(self, v: View, body_after: float, around: tuple[float, float]) -> float | None:
        """Neck angle at the opponent known least (conf below LOW_CONF) within SCAN_RADIUS of `around` that
        the neck can bring into view; None when there is none."""
        half = VIEW_HALF.get(v.view_width, 30.0)
        best, want = LOW_CONF, None
        for o in v.opponents:
            if o.conf >= best or math.hypot(o.x - around[0], o.y - around[1]) > SCAN_RADIUS:
                continue
            rel = self._seen_from_next(v, body_after, o.x, o.y)
            if abs(rel) <= NECK_MAX + half:
                best, want = o.conf, clamp(rel, NECK_MIN, NECK_MAX)
        return want

    @staticmethod
    def _seen_from_next(v: View, body_after: float, px: float, py: float) -> float:
        """Neck angle (unclamped) at (px, py) from where we are next cycle, with the body after this cycle."""
        return body_relative(px, py, v.x + v.vx, v.y + v.vy, body_after)

    def _sweep_neck(self) -> float:
        """The next neck angle of the search sweep (SEARCH_NECKS, one a cycle)."""
        self._scan += 1
        return SEARCH_NECKS[(self._scan - 1) % len(SEARCH_NECKS)]

    def _watch_neck(self, v: View, body_after: float, ball_neck: float, man_at: tuple[float, float]) -> float:
        """A marker's neck: the ball and his man in one look when both fit in the view cone, else each every
        other cycle. Looking only at the ball, markers lost track of their men (at helios' goals the
        shooter in our box had none of ours within 4-11 m)."""
        man_neck = clamp(self._seen_from_next(v, body_after, *man_at), NECK_MIN, NECK_MAX)
        half = VIEW_HALF.get(v.view_width, 30.0) - WATCH_MARGIN
        if abs(normalize_angle(man_neck - ball_neck)) <= 2.0 * half:
            return clamp(ball_neck + normalize_angle(man_neck - ball_neck) / 2.0, NECK_MIN, NECK_MAX)
        return man_neck if self._cycle % 2 else ball_neck

    def _view_cmd(self, v: View) -> str | None:
        """``(change_view W)`` when the wanted width differs: narrow near a known ball, normal otherwise."""
        if self.positioning_only:
            return None
        near = (v.ball is not None and math.hypot(v.ball[0] - v.x, v.ball[1] - v.y) < NARROW_DIST
                and self._gaze != LOOK_ROUND)
        want = "narrow" if near and v.ball_seen_ago <= 2 else "normal"
        return None if want == v.view_width else f"(change_view {want})"

    def _body_after(self, v: View, cmd: str) -> float:
        if cmd.startswith("(turn ") and not v.frozen:
            moment = float(cmd[6:-1])
            return normalize_angle(v.body + moment / (1.0 + self._p.inertia_moment * math.hypot(v.vx, v.vy)))
        return v.body

    def decide(self, world: Any) -> list[str]:
        """This cycle's commands for the world model's current state (a body command first)."""
        return self.decide_view(view_of(world))

    def decide_view(self, v: View) -> list[str]:
        """Pure decision on a View snapshot: [body command, optional (turn_neck A), optional change_view]."""
        self._p = v.params or self.body
        self._cycle += 1
        self._gaze = None
        self._call = 0
        v = self._with_own_kick(v)
        if v.ball is not None:
            self._searching = 0
        if self._catch_ban > 0:
            self._catch_ban -= 1
        ball = v.ball if v.ball is not None else self.last_ball
        if v.ball is not None:
            self.last_ball = v.ball
        if v.play_mode != self._mode:
            base0, ours0 = sit.split(v.play_mode, v.side)
            if base0 == "goalie_catch_ball":
                self._goalie_ball = bool(ours0)
            elif base0 != "free_kick" or not ours0:
                self._goalie_ball = False
            elif ball is not None and gk.in_our_area(ball[0], ball[1]):
                # the server says goalie_catch_ball and free_kick in the same cycle: often only the free kick
                # is heard. Our free kick in our own box is the goalie's (a field player took it from our
                # goal line and helios cut it out in front of our goal)
                self._goalie_ball = True
            self._catch_moved = False
            self._around_side = 0
            self._mode, self._mode_age = v.play_mode, 0
            if v.play_mode != "play_on":
                self._kicks.reset()  # the server forgets the kickers at every stoppage
        else:
            self._mode_age += 1
        kind, ours = mode_kind(v.play_mode, v.side, v.half)
        # everyone keeps the back-pass state before deciding: the goalie to refuse back passes, field players
        # to leave him the balls he may catch (gk.leave_to_goalie); last cycle's kicks are known by now
        jump = self._ball_jump(v)
        self._track_kicks(v, jump)
        if kind == "move":
            body_cmd, body_after = self._kick_off_position(v, bool(ours), ball)
        elif kind == "over":
            body_cmd, body_after = "(turn 0)", v.body
        elif self.positioning_only:
            self._moves_pending = 0
            body_cmd, body_after = self._position(v, kind, ours, ball)
        else:
            self._moves_pending = 0
            body_cmd = self._play(v, ball)
            body_after = self._body_after(v, body_cmd)
        self._track_own_kick(v, body_cmd)
        if body_cmd.startswith("(kick ") and v.ball is not None:
            self._kick_pred = wb.kick_effect(v.x, v.y, v.body, v.ball, v.ball_vel, body_cmd, self._p)
            self._kick_pred_age = 0
        if log.isEnabledFor(logging.DEBUG):
            where = None if v.ball is None else f"({v.ball[0]:.1f}, {v.ball[1]:.1f})"
            log.debug("%s %s cycle %d pos (%.1f, %.1f) ball %s: %s %s", v.play_mode, self.unum, v.time, v.x,
                      v.y, where, self.last_action, body_cmd)
        out = [body_cmd]
        neck = self._neck(v, body_after)
        if neck is not None:
            out.append(neck)
        view = self._view_cmd(v)
        if view is not None:
            out.append(view)
        if not self.goalie and self._announce(v, body_cmd, jump):
            # our goalie must not catch what we kicked (back-pass rule). Quoted: the server takes an unquoted
            # say message to the end of the datagram, and the neck, view and (done) after it were lost
            call = self._call if body_cmd.startswith("(kick") else 0
            out.append(f'(say "{KICK_SAY}{call or ""}")')
        return out

    def _with_own_kick(self, v: View) -> View:
        """The view with the ball moved by our own last kick while the ball has not been seen since (the
        world model learns of our kicks only from the next sighting: without this we kick thin air)."""
        pred = self._kick_pred
        if pred is None:
            return v
        (px, py), (pvx, pvy) = pred
        self._kick_pred_age += 1
        if (v.ball is not None and v.ball_seen_ago == 0) or self._kick_pred_age > KICK_PRED_CYCLES:
            self._kick_pred = None
            return v
        self._kick_pred = ((px + pvx, py + pvy), (pvx * BALL_DECAY, pvy * BALL_DECAY))
        return v._replace(ball=(px, py), ball_vel=(pvx, pvy), ball_seen_ago=0)

    def _kick_off_position(self, v: View, kicking: bool, ball: tuple[float, float]) -> tuple[str, float]:
        """Before a kick-off: `move` to our spot, then face the ball (our taker: beside it, looking round)."""
        hx, hy = self.kick_off_home
        if self.goalie:
            hx, hy = clamp(hx, *GOALIE_X), clamp(hy, *GOALIE_Y)
        taker = kicking and not self.goalie and self.unum == self.kick_off_taker
        tx, ty = KICK_OFF_TAKER_SPOT if taker else kick_off_spot(hx, hy, kicking)
        if self._moves_pending > 0:
            self._moves_pending -= 1
        elif math.hypot(tx - v.x, ty - v.y) > MOVE_TOLERANCE:
            self._moves_pending = 2  # a move takes effect at once, but our belief lags a cycle or two
            return f"(move {_fmt(tx)} {_fmt(ty)})", v.body
        if taker:
            self._gaze = LOOK_ROUND
            self.last_action = "look_round"
            return self._turn_to(v, -PITCH_HALF_LENGTH, 0.0)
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
        cmd = self._go(v, tx, ty)
        if cmd is None:
            return self._turn_to(v, ball[0], ball[1])
        return cmd, self._body_after(v, cmd)

    # -- playing -------------------------------------------------------------------------------------

    def _go(self, v: View, tx: float, ty: float, tolerance: float = ARRIVE_TOLERANCE,
            sprint: bool = False) -> str | None:
        return move_to(
            v.x, v.y, v.vx, v.vy, v.body, tx, ty,
            stamina=v.stamina, effort=v.effort, p=self._p, tolerance=tolerance, sprint=sprint,
        )  # fmt: skip

    def _go_or_face(self, v: View, tx: float, ty: float, ball: tuple[float, float], tag: str,
                    sprint: bool = False) -> str:
        """Walk/run to (tx, ty) (power by urgency and stamina), else face the ball."""
        bd = math.hypot(ball[0] - v.x, ball[1] - v.y)
        # recovery runs: a defender whose spot lies behind him runs back at full power while the ball is in
        # our half (at the goals conceded against helios none of our field players was goal-side of the ball)
        back = self.row in self.marker_rows and ball[0] < 0.0 and tx < v.x - RECOVER_GAP
        forward_run = (tag == "formation" and self.row not in self.forward_rows and ball[0] < FWD_CALM_X
                       and tx > v.x + URGENT_GAP)
        # near the ball only real runs are urgent: small corrections of a target that drifts with the ball
        # are calm (our players dashed in 80 % of the cycles and had spent the capacity's share by ~1000)
        holding = tag in ("mark", "guard")  # a marker's / the goalie's spot: tight and, near our goal, urgent
        near = bd < URGENT_BALL_DIST or (ball[0] < URGENT_X and holding)
        gap = math.hypot(tx - v.x, ty - v.y)
        urgent = sprint or back or (near and not forward_run and (gap > URGENT_GAP or holding))
        power = self._power_for(v, urgent)
        power = min(power, self._pace_cap(v, urgent))
        # off the pitch the loose radius far from the ball let a player stop 0.5 m outside the touchline for
        # 82 cycles (a set-play detour had taken him there and his spot inside was within 1.6 m)
        off = abs(v.x) > PITCH_HALF_LENGTH or abs(v.y) > PITCH_HALF_WIDTH
        tight = sprint or holding or off
        tol = ARRIVE_TOLERANCE if tight else min(MAX_TOLERANCE, ARRIVE_TOLERANCE + bd / TOLERANCE_DIST)
        # Once the stamina capacity of the half is spent the stamina never climbs back over the recovery
        # threshold and the policy would forbid every dash: move on at a low power instead of freezing.
        low = v.capacity <= 1.0 and v.stamina <= self._p.stamina_threshold + LOW_STAMINA_MARGIN
        if low:
            power = min(power, LOW_POWER_URGENT if urgent else LOW_POWER)
        cmd = move_to(v.x, v.y, v.vx, v.vy, v.body, tx, ty, stamina=v.stamina, effort=v.effort, p=self._p,
                      tolerance=tol, max_power=power, sprint=low)
        self.last_action = tag
        self.last_target = (tx, ty)
        if cmd is None:
            return self._turn_to(v, ball[0], ball[1])[0]
        return cmd

    def _ball_jump(self, v: View) -> tuple[float, float] | None:
        """Where the ball was when its velocity jumped (somebody kicked it last cycle), else None."""
        if v.ball is None:
            return None
        pvx, pvy = self._prev_ball_vel
        prev = self._prev_ball_pos
        self._prev_ball_vel, self._prev_ball_pos = v.ball_vel, v.ball
        if prev is None or v.ball_seen_ago > 0:
            return None
        if math.hypot(v.ball_vel[0] - pvx * BALL_DECAY, v.ball_vel[1] - pvy * BALL_DECAY) < JUMP_SPEED:
            return None
        return prev

    def _track_kicks(self, v: View, jump: tuple[float, float] | None) -> None:
        """Keep the back-pass state of the server (team.world.last_kick): teammates' announced kicks and jumps
        of the ball velocity next to an opponent (our own kicks: _track_own_kick)."""
        if v.mate_kick_time > self._mate_kick_seen:
            self._mate_kick_seen = v.mate_kick_time
            self._kicks.kicked(OURS, v.mate_kick_time, exact=False)
        if jump is not None and self._own_kick_time != v.time - 1:
            who = kicker_of_jump(jump, math.hypot(*v.ball_vel), [(o.x, o.y) for o in v.opponents])
            if who is not None:
                self._kicks.kicked(who, v.time - 1, exact=False)

    def _track_own_kick(self, v: View, body_cmd: str) -> None:
        """Our own kick of this cycle (sent with the ball kickable) in the back-pass state."""
        reach = self._p.kickable_area + OWN_KICK_MARGIN
        if body_cmd.startswith("(kick") and v.ball is not None and math.hypot(v.ball[0] - v.x,
                                                                             v.ball[1] - v.y) <= reach:
            self._own_kick_time = v.time
            self._kicks.kicked(SELF if self.goalie else OURS, v.time, exact=False)

    def _announce(self, v: View, body_cmd: str, jump: tuple[float, float] | None) -> bool:
        """Whether a field player says KICK_SAY this cycle: at every kick, and the cycle after a tackle if it
        moved the ball (or the ball was not seen): a failed tackle does not count for the back-pass rule, and
        announcing those made the goalie refuse catches the server would have allowed."""
        tackled = self._tackle_time == v.time - 1
        if body_cmd.startswith("(tackle"):
            self._tackle_time = v.time
        if body_cmd.startswith("(kick"):
            return True
        return tackled and (jump is not None or v.ball is None or v.ball_seen_ago > 0)

    def _play(self, v: View, ball: tuple[float, float]) -> str:
        base, ours = sit.split(v.play_mode, v.side)
        kind = sit.kind_of(base)
        mode = sit.normalised(v.play_mode, v.side)
        me = (v.x, v.y, v.vx, v.vy, v.body)
        p = self._p
        kickable = p.kickable_area
        dist = math.hypot(ball[0] - v.x, ball[1] - v.y)
        known = v.ball is not None
        if kind in ("pause", "setplay", "kick_off"):
            # a restart says whose ball it is when play resumes (held_ball's memory starts from it)
            self._held_ours = sit.ours_next(base, ours) if kind == "pause" else bool(ours)
        if not known and kind == "kick_off":
            ball, known = (0.0, 0.0), True  # the kick-off spot is known without seeing the ball
            dist = math.hypot(v.x, v.y)
            v = v._replace(ball=ball, ball_vel=(0.0, 0.0))
        if not known:
            # ball lost: turn on the spot (the neck scans as well) unless far from our place; running there,
            # the neck sees body +-150 deg only, so after SEARCH_RUN cycles he turns round (a ball behind
            # him stayed unseen for 10+ cycles while he ran away from it)
            self.last_action = "search"
            self._searching += 1
            tx, ty = self.target(sit.resolve(self.formations, "normal"), ball)
            if math.hypot(tx - v.x, ty - v.y) > 5.0 and self._searching <= SEARCH_RUN:
                return self._go_or_face(v, tx, ty, ball, "search")
            return "(turn 60)"
        if kind == "pause":
            return self._positioning(v, ball, base, ours, our_ball=self._held_ours)  # set above
        if kind == "penalty":
            return self._penalty(v, ball, base, ours, dist, mode)
        # the goalie catches in play_on
        if self.goalie and kind == "play" and self._catch_ban == 0 and gk.in_our_area(ball[0], ball[1], 0.3):
            d = gk.catch_dir(v.x, v.y, v.body, ball)
            if d is not None and not self._kicks.catch_allowed():
                log.info("%s %s at (%.1f, %.1f) cycle %d: no catch (back pass; kicks %s)", mode, self.unum,
                         v.x, v.y, v.time, self._kicks.kicks)  # fmt: skip
                d = None
            if d is not None:
                log.info("%s %s at (%.1f, %.1f) cycle %d: catch (kicks %s)", mode, self.unum, v.x, v.y,
                         v.time, self._kicks.kicks)  # fmt: skip
                self._catch_ban = gk.CATCH_BAN
                self.last_action = "catch"
                return f"(catch {_fmt(d)})"
        if kind in ("setplay", "kick_off"):
            if ours:
                return self._our_restart(v, ball, base, dist, mode)
            return self._positioning(v, ball, base, ours, our_ball=False)
        # play_on / drop_ball
        mid_plan = self._intent is not None and self._intent.cycle == self._cycle
        if not self.goalie and not mid_plan and goes_in(ball, v.ball_vel):
            # our shot on its way in: nobody of ours touches it (teammates used to chase and stop our shots)
            cmd = self._positioning(v, ball, base, ours, our_ball=True)
            self.last_action = "let_in"
            return cmd
        if dist <= kickable:
            if (not self.goalie and self._left_to_goalie < LEAVE_MAX
                    and gk.leave_to_goalie(ball, v.teammates, self._kicks.catch_allowed())):
                self._left_to_goalie += 1
                self.last_action = "leave_to_goalie"
                return self._turn_to(v, ball[0], ball[1])[0]
            self._left_to_goalie = 0
            self._held_ours = True
            mate = 0 if mid_plan or self._left_to_mate >= LEAVE_MAX else wb.leave_to_mate(
                v.x, v.y, ball, self.unum, v.teammates, v.opponents, kickable)
            if mate:
                self._left_to_mate += 1
                self.last_action = "leave_to_mate"
                log.info("%s %s at (%.1f, %.1f) cycle %d: ball left to %d", mode, self.unum, v.x, v.y, v.time,
                         mate)
                return self._turn_to(v, ball[0], ball[1])[0]
            self._left_to_mate = 0
            return self._with_ball(v, ball, mode, single=False)
        self._left_to_goalie = 0
        self._left_to_mate = 0
        # field players race among themselves: the goalie only leaves his line for balls in his area
        mates = v.teammates if self.goalie else tuple(t for t in v.teammates if not t.goalie)
        mm = self._type_models.lookup(v.types, v.mate_types) if v.types and v.mate_types else None
        r = nb.race(ball, v.ball_vel, me, p, v.effort, mates, v.opponents, mate_model=mm)
        self._held_ours = nb.held_ball(r, self._held_ours)
        path = gk.shot_path(ball, v.ball_vel) if self.goalie else None
        if self.goalie:
            if path is not None:  # a shot on target: dash (no turn) to where he can catch it
                block = gk.block_dash(v.x, v.y, v.vx, v.vy, v.body, path, v.effort, self._p)
                if block is not None:
                    self.last_action = "block"
                    return block[0]
            n = min(r.me, 40)
            fx = ball[0] + v.ball_vel[0] * (1 - BALL_DECAY**n) / (1 - BALL_DECAY)
            fy = ball[1] + v.ball_vel[1] * (1 - BALL_DECAY**n) / (1 - BALL_DECAY)
            first = r.me < r.opp or (dist < GOALIE_RUSH and r.me <= r.opp + 1)
            chaser = first and gk.in_our_area(fx, fy, 1.0)
        else:
            chaser = nb.i_chase(r, self.unum, self._called(v))
        if not self.goalie and r.opp <= r.me:
            # before chasing: the chaser is the one who usually gets within tackling range of a dribbler
            # (he never tackled: 3 tackles of ours in a half while helios dribbled through our middle)
            tk = nb.tackle_command(v.x, v.y, v.body, ball, v.opponents, kickable, we_first=False)
            if tk is not None:
                self.last_action = "tackle"
                return tk
        if not self.goalie and r.me > BLOCK_LEAD and r.me >= r.opp + BLOCK_LEAD:
            pt = self._block_point(v, ball, r, me, mm)
            if pt is not None:
                return self._go_or_face(v, pt[0], pt[1], ball, "head_off", sprint=True)
        if chaser:
            cmd = self._chase_cmd(v, ball, v.ball_vel)
            self.last_action = "chase"
            if r.me >= SCAN_FROM and v.ball_seen_ago == 0 and not self.goalie:
                self._scan_at = predict_ball(ball, v.ball_vel, min(r.me, 40))
                self._gaze = LOOK_FIELD
            if cmd is not None:
                return cmd
            return self._go_or_face(v, ball[0], ball[1], ball, "chase", sprint=True)
        if path is not None:  # the goalie and a shot on target he cannot reach in time: into its path
            self.last_action = "block"
            tx, ty = gk.block_point(v.x, v.y, path)
            cmd = self._go(v, tx, ty, tolerance=0.3, sprint=True)
            if cmd is not None:
                return cmd
        return self._positioning(v, ball, base, ours, our_ball=r.our_ball, attack=self._held_ours)

    def _block_point(self, v: View, ball: tuple[float, float], r: nb.Race,
                     me: tuple[float, float, float, float, float],
                     mate_model: Any) -> tuple[float, float] | None:
        """Where we head the dribbler off when we are the blocker (team.tactics.block), else None. A point
        that moves less than BLOCK_KEEP_DIST is kept for BLOCK_KEEP cycles (no zig-zag after noisy sights)."""
        start = ic.ball_at(ball, v.ball_vel, min(r.opp, ic.MAX_CYCLE))
        if math.hypot(v.x - start[0], v.y - start[1]) > BLOCK_RADIUS:
            return None
        mm = ic.move_model(self._p, v.effort)
        cands = [bk.Blocker(self.unum, *me, mm.reach, mm.radius)]
        for t in v.teammates:
            if t.goalie or t.conf < nb.MIN_CONF or math.hypot(t.x - start[0], t.y - start[1]) > BLOCK_RADIUS:
                continue
            tm = ic.DEFAULT_MODEL if mate_model is None else mate_model(t.unum)
            cands.append(bk.Blocker(t.unum, t.x, t.y, t.vx, t.vy, t.body, tm.reach, tm.radius))
        best = bk.best_blocker(start, r.opp, cands)
        if best is None or best[0] != self.unum:
            self._block = None
            return None
        pt = best[1]
        if self._block is not None and self._cycle - self._block[0] <= BLOCK_KEEP:
            old = self._block[1]
            if math.hypot(pt[0] - old[0], pt[1] - old[1]) < BLOCK_KEEP_DIST:
                return old
        self._block = (self._cycle, pt)
        return pt

    def _with_ball(self, v: View, ball: tuple[float, float], mode: str, single: bool) -> str:
        if self._follow_until >= self._cycle and not single and not self._opponent_near(v, ball):
            # we have just dribbled: run after the ball instead of kicking it again at once (a fresh
            # decision every cycle sent the ball back and forth in front of the dribbler)
            fx, fy = predict_ball(ball, v.ball_vel, FOLLOW_AHEAD)
            cmd = self._go(v, fx, fy, tolerance=0.3, sprint=True)
            if cmd is not None:
                self.last_action = "dribble_run"
                return cmd
        intent = self._intended(single)
        action, done = intent if intent is not None else (self._choose(v, ball, mode), 0)
        return self._carry_out(v, ball, mode, action, single, done)

    def _choose(self, v: View, ball: tuple[float, float], mode: str) -> Action:
        """The best with-ball action for this cycle's view (no command sent)."""
        mates = wb.pass_targets(v.teammates)
        snap = wb.snapshot(v.x, v.y, v.vx, v.vy, v.body, ball, v.ball_vel, mates, v.opponents, mode,
                           self.unum, self._p, self.goalie, types=v.types, ptype=v.ptype,
                           mate_types=v.mate_types)
        # the goalie never holds: he plays the ball away at once (see candidates.generate)
        return wb.choose(snap, allow_hold=self._holds < HOLD_MAX and not self.goalie, val=self.valuation)

    def _carry_out(self, v: View, ball: tuple[float, float], mode: str, action: Action, single: bool,
                   done: int = 0) -> str:
        """The command that carries out ``action`` (logged with its reason and success); ``done`` = kicks
        the action has already taken (its last allowed one is a single kick)."""
        self.last_action = action.kind
        self._holds = self._holds + 1 if action.kind == "hold" else 0
        if action.kind == "hold" and action.score > -1.0:  # (-1: no legal kick, the clear below)
            self._gaze = LOOK_MATES
        if action.kind in ("pass", "through") and action.receiver > 0:
            self._call = action.receiver
        self._intent = None
        if action.score <= -1.0 and action.kind == "hold":
            cmd = wb.clear_kick(v.x, v.y, v.body, ball, v.ball_vel, self._p, v.vx, v.vy)
        else:
            last = single or done >= INTENT_MAX_KICKS - 1
            cmd, kicks = wb.kick_step(action, v.x, v.y, v.vx, v.vy, v.body, ball, v.ball_vel, self._p, last)
            if kicks > 1 and not last:
                self._intent = Intent(action, self._cycle + 1, done + 1)
            elif action.kind == "dribble" and kicks == 1:
                self._follow_until = self._cycle + DRIBBLE_FOLLOW
        log.info("%s %s at (%.1f, %.1f): %s -> %s (%s; p %.2f)", mode, self.unum, v.x, v.y, action.kind, cmd,
                 action.reason, action.success)
        return cmd

    def _intended(self, single: bool) -> tuple[Action, int] | None:
        """The action of a multi-kick plan started last cycle and the kicks it has taken (a fresh decision
        when an opponent came near chose another shot point each cycle and the ball went round the shooter
        for six cycles)."""
        if self._intent is None or single or self._intent.cycle != self._cycle:
            return None
        return self._intent.action, self._intent.kicks

    @staticmethod
    def _opponent_near(v: View, ball: tuple[float, float]) -> bool:
        return any(math.hypot(o.x - ball[0], o.y - ball[1]) < INTENT_OPP_RADIUS for o in v.opponents)

    def _power_for(self, v: View, urgent: bool) -> float:
        """Dash power cap of a move by urgency and stamina: non-urgent moves below STAMINA_FREE use only what
        the stamina recovers per cycle (no net loss) and never more than CALM_SHARE of the dash budget left
        per cycle (the v19 capacity: every unit of power spent costs a unit of it once recovered); urgent ones
        taper from full power at RESERVE to the recovery per cycle."""
        sustain = self._p.stamina_inc_max
        floor = self._p.stamina_threshold
        if not urgent:
            budget = self._energy_budget(v)
            calm = 100.0 if v.stamina > STAMINA_FREE else sustain
            return min(calm, max(CALM_MIN, CALM_SHARE * budget))
        if v.stamina >= RESERVE:
            return 100.0
        share = max(0.0, v.stamina - floor) / (RESERVE - floor)
        return sustain + (100.0 - sustain) * share

    def _energy_budget(self, v: View) -> float:
        """Dash power we may spend per remaining cycle of the half on average: the v19 capacity (every unit
        recovered costs one) plus the stamina above the recovery threshold."""
        return (v.capacity + max(0.0, v.stamina - self._p.stamina_threshold)) / max(v.half_left, 1)

    def _pace_cap(self, v: View, urgent: bool) -> float:
        """Dash power cap that makes the remaining energy last the half: the capacity plus the stamina above
        the recovery threshold, per remaining cycle, is about what we may spend per cycle on average (the
        same budget as _power_for's). Urgent moves stay unpaced down to a budget of PACE_URGENT_FREE (then
        twice the budget). Counting the capacity alone, centre backs with a full 8000 stamina crawled back at
        power 30-34 in the last 500 cycles while helios scored half its goals there."""
        budget = self._energy_budget(v)
        if budget >= (PACE_URGENT_FREE if urgent else PACE_FREE):
            return 100.0
        return clamp(budget * (2.0 if urgent else 1.0), PACE_MIN, 100.0)

    def _chase_cmd(self, v: View, ball: tuple[float, float], vel: tuple[float, float],
                   must: bool = False) -> str | None:
        """The skills' chase command, with small turns replaced by an omni-directional dash (v19 dashes
        off-axis at a small loss; a turn costs a whole cycle of running)."""
        cmd = nb.chase(ball, vel, (v.x, v.y, v.vx, v.vy, v.body), self._p, v.effort)
        if cmd is not None and cmd.startswith("(turn "):
            moment = float(cmd[6:-1])
            angle = moment / (1.0 + self._p.inertia_moment * math.hypot(v.vx, v.vy))
            if abs(angle) < SMALL_TURN:
                cmd = f"(dash 100 {round(angle):d})"
        if cmd is not None and cmd.startswith("(dash "):
            # keep the stamina above the recovery threshold, always: below it the recovery drops for the rest
            # of the half and the effort falls (defenders that sprinted near our goal ended at effort 0.54,
            # recovery 0.5)
            power, direction = cmd[6:-1].split()
            limit = max_dash_power(v.stamina, self._p)
            limit = min(limit, self._pace_cap(v, True))
            if must or v.capacity <= 1.0:  # never freeze: a restart taker must get there (see _go_or_face)
                limit = max(limit, min(LOW_POWER_URGENT, v.stamina))
            if float(power) > limit:
                cmd = f"(dash {_fmt(max(limit, 0.0))} {direction})"
        return cmd

    def _our_restart(self, v: View, ball: tuple[float, float], base: str, dist: float, mode: str) -> str:
        goalie_ball = self._goalie_ball and base == "free_kick"
        taker = sp.is_taker(base, self.unum, self.goalie, dist, v.teammates, ball, self.kick_off_taker,
                            goalie_ball)
        if not taker and self._mode_age >= sp.BACKUP_AGE and not self.goalie:
            # the designated taker has not kicked yet (exhausted, lost): the nearest field player apart from
            # him takes over, so that no restart runs into drop_ball
            taker = sp.is_backup_taker(self.unum, dist, v.teammates, ball,
                                       self.kick_off_taker if base == "kick_off" else 0)
        if not taker:
            return self._positioning(v, ball, base, True, our_ball=True)
        if dist <= self._p.kickable_area:
            if goalie_ball and self.goalie and not self._catch_moved:
                self._catch_moved = True  # one move (two are allowed): the belief of it lags a cycle or two
                sx, sy = gk.kick_spot(ball, [(o.x, o.y) for o in v.opponents])
                self.last_action, self.last_target = "kick_spot", (sx, sy)
                return f"(move {_fmt(sx)} {_fmt(sy)})"
            if self._mode_age < sp.wait_cycles(base) and self._mode_age < sp.LATEST:
                self.last_action = "wait"
                if base != "kick_off":  # (the kick-off taker has looked round before it)
                    self._gaze = LOOK_ROUND
                return self._turn_to(v, 52.5, 0.0)[0] if not goalie_ball else "(turn 0)"
            if sp.patient(base, ball[0], self._mode_age):
                action = self._choose(v, ball, mode)
                if action.success < sp.PATIENT_P:  # nobody free yet: wait for the others to get free
                    self.last_action = "wait"
                    self._gaze = LOOK_ROUND
                    return self._turn_to(v, 52.5, 0.0)[0] if not goalie_ball else "(turn 0)"
                return self._carry_out(v, ball, mode, action, single=True)
            return self._with_ball(v, ball, mode, single=True)
        cmd = self._chase_cmd(v, ball, (0.0, 0.0), must=True)
        self.last_action = "to_ball"
        if cmd is not None:
            return cmd
        return self._go_or_face(v, ball[0], ball[1], ball, "to_ball", sprint=True)

    def _penalty(self, v: View, ball: tuple[float, float], base: str, ours: bool | None, dist: float,
                 mode: str) -> str:
        """Shoot-out: our taker (nearest) dribbles and shoots; their turn: our goalie guards its line."""
        if ours and not self.goalie and base in ("penalty_ready", "penalty_taken"):
            if dist <= self._p.kickable_area:
                return self._with_ball(v, ball, "play_on", single=False)
            if sp.is_taker("free_kick", self.unum, False, dist, v.teammates, ball, 0, False):
                cmd = nb.chase(ball, v.ball_vel, (v.x, v.y, v.vx, v.vy, v.body), self._p, v.effort)
                if cmd is not None:
                    self.last_action = "chase"
                    return cmd
        if self.goalie and not ours:
            if dist <= self._p.kickable_area * 1.1:
                d = gk.catch_dir(v.x, v.y, v.body, ball)
                if d is not None and self._catch_ban == 0:
                    self._catch_ban = gk.CATCH_BAN
                    return f"(catch {_fmt(d)})"
            gx, gy = gk.guard_point(ball)
            return self._go_or_face(v, gx, gy, ball, "guard")
        self.last_action = "wait"
        return self._turn_to(v, ball[0], ball[1])[0]

    def _get_open(self, v: View, ball: tuple[float, float], tx: float, ty: float,
                  lateral: bool) -> tuple[float, float]:
        """Our waiting spot moved (up to 6 m) to where a pass from the ball gets through (get_open)."""
        opps = [(o.x, o.y) for o in v.opponents if o.conf >= nb.MIN_CONF]
        max_x = nb.our_offside_line(v.opponents, ball[0]) - nb.OFFSIDE_MARGIN
        x, y, self._open_offset = go.open_spot(min(tx, max_x), ty, ball, opps, max_x, self._open_offset,
                                               lateral)
        return x, y

    @staticmethod
    def _called(v: View) -> bool:
        """A teammate has passed to us within CALL_CYCLES (his kick announcement named us): the race lets us
        go for it even when a teammate is faster. Through passes were lost 0.6-0.8 of the time, often with
        the receiver standing still (helios halves, session 22)."""
        return v.called_time >= 0 and v.time - v.called_time <= CALL_CYCLES

    def _press_rank(self, v: View, ball: tuple[float, float]) -> int:
        """How many goal-side field teammates are nearer the ball than we are (the chaser may be one)."""
        mine = math.hypot(ball[0] - v.x, ball[1] - v.y)
        return sum(1 for t in v.teammates if not t.goalie and t.conf >= nb.MIN_CONF
                   and nb.goal_side(t.x, t.y, ball) and math.hypot(ball[0] - t.x, ball[1] - t.y) < mine)

    def _positioning(self, v: View, ball: tuple[float, float], base: str, ours: bool | None,
                     our_ball: bool, attack: bool | None = None) -> str:
        """The move to our place for the situation. ``our_ball`` is this cycle's race (pressing, marking);
        ``attack`` (default: ``our_ball``) whose ball it is with memory (the forwards' run to the line)."""
        if attack is None:
            attack = our_ball
        kind = sit.kind_of(base)
        bp = predict_ball(ball, v.ball_vel)
        # the formation follows the bare race: with the held verdict (offense kept through ties) we conceded
        # 18 in 5 halves against helios (session 19), the defence caught up the pitch when the ball was lost
        situation = sit.formation_situation(base, ours, our_ball, self._goalie_ball)
        formation = sit.resolve(self.formations, situation)
        targets = self._targets(formation, bp)
        tx, ty = self._cache_target
        if self.goalie:
            if kind == "setplay" and ours:
                tx, ty = clamp(tx, *GOALIE_X), clamp(ty, *GOALIE_Y)
            else:
                tx, ty = gk.guard_point(bp)
                urgent = ball[0] < URGENT_X
                power = min(self._power_for(v, urgent), self._pace_cap(v, urgent))
                cmd = gk.guard_step(v.x, v.y, v.vx, v.vy, v.body, (tx, ty), ball, power)
                if cmd is not None:
                    self.last_action, self.last_target = "guard", (tx, ty)
                    return cmd
            return self._go_or_face(v, tx, ty, ball, "guard")
        tag = "formation"
        # their set play: keep clear of the ball. Not in the pause after an offence (``ours`` there names the
        # offender): walking out of the circle in the pause after ours conceded 10 goals within 150 cycles
        # after 40 of our offences, standing our ground 3 after 39 (helios, session 17: the server places
        # those inside on the circle's edge, beside the ball); after theirs the free kick is ours anyway
        their_setplay = kind == "setplay" and not our_ball
        press = kind == "play" and not our_ball and bp[0] < PRESS_X
        press = press and math.hypot(bp[0] - v.x, bp[1] - v.y) < PRESS_RADIUS
        # only from goal-side: a presser in front of the ball is dribbled past (helios walked through the
        # middle past our two centre backs, who had stepped up level with the ball to press it)
        press = press and nb.goal_side(v.x, v.y, bp)
        if press and self._press_rank(v, bp) < PRESSERS:
            px, py = nb.mark_point_of(bp[0], bp[1], PRESS_DIST)
            return self._go_or_face(v, px, py, ball, "press", sprint=True)
        if kind == "kick_off":
            tx, ty = kick_off_spot(tx, ty, bool(ours))
        else:
            rows = self.deep_marker_rows if bp[0] < DEEP_MARK_X else self.marker_rows
            if not our_ball and self.row in rows and bp[0] < MARK_X:
                marks = nb.mark_assignments(targets, rows, v.opponents, bp)
                if self.row in marks:
                    (tx, ty), self._gaze = marks[self.row]  # the neck watches the man himself too
                    tag = "mark"
            if attack and kind == "play" and self.row in self.forward_rows and bp[0] > FORWARD_LINE_BALL_X:
                tx, ty = nb.on_the_line(tx, ty, v.opponents, bp[0])
                tag = "line"
            if attack and kind == "play" and self.row in self.open_rows and tag != "mark":
                tx, ty = self._get_open(v, bp, tx, ty, tag == "line")
            else:
                self._open_offset = 0  # the sticky choice is of this spell of getting open only
            if their_setplay:
                tx, ty = sp.keep_clear(tx, ty, ball, base)
            if base not in ("goal_kick", "kick_in", "corner_kick") or not ours:
                tx, ty = nb.offside_cap(tx, ty, v.opponents, bp[0])
        tx, ty = clamp(tx, -52.0, 52.0), clamp(ty, -33.5, 33.5)
        if their_setplay and base != "goal_kick":
            wx, wy = sp.around_ball(v.x, v.y, tx, ty, ball, self._around_side)
            if (wx, wy) != (tx, ty):
                self._around_side = sp.around_side(v.x, v.y, wx, wy, ball)
                return self._go_or_face(v, wx, wy, ball, "around")
        self._around_side = 0
        return self._go_or_face(v, tx, ty, ball, tag)


__all__ = ["DEG", "Agent", "View", "kick_off_spot", "load_formations", "mode_kind", "predict_ball", "view_of"]
