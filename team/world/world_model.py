"""WorldModel: one object the player loop feeds with parsed messages; everything in OUR frame (we attack +x).

Per cycle: update_sense_body (dead reckoning, prediction of ball and players), update_see (localisation and
sightings), update_hear (referee, messages), and after deciding note_commands (for the next dead reckoning).
"""

from __future__ import annotations

import logging
import math
from typing import Any

from team import messages as m
from team.body import DEFAULT_BODY, BodyParams, body_params_from
from team.geometry import normalize_angle
from team.landmarks import angle_from_absolute, from_absolute, landmarks_for_side, line_normals_for_side
from team.params import PlayerType, ServerParams
from team.world.ball import BallModel
from team.world.game import GameState
from team.world.last_kick import kick_call
from team.world.localization import head_from_line, localize
from team.world.players import PlayersModel, PlayerTrack
from team.world.self_model import SelfModel

log = logging.getLogger(__name__)

NEAR_MARGIN = 0.5  # m inside visible_distance where a ball not reported cannot be (quantisation, own error)
_BODY_CMDS = frozenset({"turn", "dash", "move", "kick", "tackle", "catch"})


def split_commands(text: str) -> list[tuple[str, list[str]]]:
    """Top-level commands of a command string: "(dash 100 0)(turn_neck 20)" -> [("dash", [...]), ...].

    Nested groups (bipedal dash legs) are returned flattened as their atoms, e.g. ["(l", "60", "0)"].
    """
    out: list[tuple[str, list[str]]] = []
    depth = 0
    start = 0
    for i, ch in enumerate(text):
        if ch == "(":
            if depth == 0:
                start = i
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                parts = text[start + 1 : i].split()
                if parts:
                    out.append((parts[0], parts[1:]))
    return out


def set_play_spot(base: str, who: str | None, ball_y: float) -> tuple[float, float] | None:
    """Where the referee puts the ball for a set play (our frame, y side from the belief), or None."""
    sy = 1.0 if ball_y >= 0.0 else -1.0
    if base == "kick_off":
        return (0.0, 0.0)
    if base == "corner_kick" and who is not None:
        return (51.5 if who == "our" else -51.5, 33.0 * sy)
    if base == "goal_kick" and who is not None:
        return (-47.0 if who == "our" else 47.0, 9.16 * sy)
    return None


def _num(s: str) -> float:
    return float(s.strip("()lr"))


class WorldModel:
    """The player's belief about the game. Read the attributes/properties; feed it with update_* calls."""

    def __init__(self, team_name: str, side: str = "l", unum: int = 0, goalie: bool = False,
                 server: Any = None, player_types: dict[int, Any] | None = None) -> None:
        self.team_name = team_name
        self.server = server
        self.player_types: dict[int, Any] = dict(player_types or {})
        self.teammate_types: dict[int, int] = {}  # unum -> type id, from change_player_type / fullstate
        self._type_params: dict[int, BodyParams] = {}  # type id -> BodyParams (cache, see body_params_for)
        self._type_map: dict[int, BodyParams] | None = None
        bp = self.body_params_for(0) if server or player_types else DEFAULT_BODY
        cap = float(getattr(server, "stamina_capacity", 130600.0)) if server is not None else 130600.0
        self.me = SelfModel(bp, cap)
        self.me.goalie = goalie
        self.ball = BallModel(bp.ball_decay)
        self.players = PlayersModel(team_name, bp.player_decay)
        half_cycles, extra_cycles = 3000, 1000
        if server is not None and hasattr(server, "half_time"):
            step = float(getattr(server, "simulator_step", 100))
            half_cycles = round(float(server.half_time) * 1000 / step)
            extra_cycles = round(float(getattr(server, "extra_half_time", 100)) * 1000 / step)
        halves = int(getattr(server, "nr_normal_halfs", 2) or 2)
        self.game = GameState(side, half_cycles, extra_cycles, halves)
        self.unum = unum
        self.cycle = 0  # sense_body counter: advances also while the server clock stands
        self.heard: list[m.Hear] = []
        self.mate_kick_time = -1  # cycle of the latest kick a teammate announced (back-pass rule)
        self.called_time = -1  # cycle of the latest pass a teammate announced to us ("k" + our unum)
        self._set_side(side)

    # ---- configuration ------------------------------------------------------------------
    def _set_side(self, side: str) -> None:
        self.side = side
        self.game.side = side
        self._landmarks = landmarks_for_side(side)
        self._normals = line_normals_for_side(side)

    def update_init(self, msg: m.InitReply) -> None:
        """Side, uniform number and play mode from the init reply.

        Both teams start with absolute body angle 0, so a right-side player faces its own goal (180 in our
        frame) until it turns (doc §0).
        """
        self._set_side(msg.side)
        self.unum = msg.unum
        self.game.set_mode(msg.playmode)
        if self.me.pos_var > 100.0:  # nothing seen yet
            self.me.body = angle_from_absolute(0.0, msg.side)

    def set_params(self, server: Any = None, player_types: dict[int, Any] | None = None) -> None:
        """Install server params and player types (team.params objects or dicts); keeps the own type id."""
        if server is not None:
            self.server = server
            self.me.stamina_capacity = float(getattr(server, "stamina_capacity", self.me.stamina_capacity))
            step = float(getattr(server, "simulator_step", 100))
            self.game.half_cycles = round(float(getattr(server, "half_time", 300)) * 1000 / step)
            self.game.extra_half_cycles = round(float(getattr(server, "extra_half_time", 100)) * 1000 / step)
        if player_types is not None:
            self.player_types.update(player_types)
        self._type_params = {}
        self._type_map = None
        self._apply_type(self.me.type_id)

    def _apply_type(self, type_id: int) -> None:
        self.me.type_id = type_id
        bp = self.body_params_for(type_id)
        self.me.params = bp
        self.ball.decay = bp.ball_decay

    def body_params_for(self, type_id: int) -> BodyParams:
        """BodyParams of a player type id (cached until new params arrive); unknown ids -> default type 0."""
        bp = self._type_params.get(type_id)
        if bp is None:
            pt = self.player_types.get(type_id)
            bp = self.body_params_for(0) if pt is None and type_id != 0 else body_params_from(self.server, pt)
            self._type_params[type_id] = bp
        return bp

    @property
    def type_params(self) -> dict[int, BodyParams]:
        """All known player types as {type id: BodyParams}, with type 0 (one dict per params update)."""
        tm = self._type_map
        if tm is None:
            tm = {0: self.body_params_for(0)}
            for tid in self.player_types:
                tm[int(tid)] = self.body_params_for(int(tid))
            self._type_map = tm
        return tm

    def teammate_type(self, unum: int) -> int:
        """Type id of our player ``unum`` as the server told us; -1 when unknown (use the default type)."""
        if unum == self.unum:
            return self.me.type_id
        return self.teammate_types.get(unum, -1)

    def teammate_body_params(self, unum: int) -> BodyParams:
        """Movement parameters of our player ``unum`` (the default type when his type is unknown)."""
        return self.body_params_for(self.teammate_type(unum))

    def update_change_player_type(self, msg: m.ChangePlayerType) -> None:
        """`(change_player_type UNUM [TYPE])`: remember a teammate's type (the server sends the type only for
        our own team) and reload our movement parameters when it is us."""
        if msg.type is None:
            return  # an opponent's substitution: his type is hidden
        self.teammate_types[msg.unum] = msg.type
        if msg.unum == self.unum:
            self._apply_type(msg.type)

    def update(self, msg: Any) -> None:
        """Dispatch any parsed message to the matching update_* method (others are ignored)."""
        if isinstance(msg, m.SenseBody):
            self.update_sense_body(msg)
        elif isinstance(msg, m.See):
            self.update_see(msg)
        elif isinstance(msg, m.Hear):
            self.update_hear(msg)
        elif isinstance(msg, m.FullState):
            self.update_fullstate(msg)
        elif isinstance(msg, m.InitReply):
            self.update_init(msg)
        elif isinstance(msg, m.ChangePlayerType):
            self.update_change_player_type(msg)
        elif isinstance(msg, m.Score):
            self.game.our_score, self.game.their_score = msg.ours, msg.theirs
        elif isinstance(msg, m.ServerParamMsg):
            self.set_params(server=ServerParams.from_message(msg))
        elif isinstance(msg, m.PlayerTypeMsg):
            sp = self.server if isinstance(self.server, ServerParams) else None
            self.set_params(player_types={msg.id: PlayerType.from_message(msg, sp)})

    # ---- sensors ------------------------------------------------------------------------
    def update_sense_body(self, sb: m.SenseBody) -> None:
        """Start of a cycle: time, dead reckoning of self, prediction of ball and players."""
        self.cycle += 1
        self.game.time = sb.time
        self.heard = []
        self.me.apply_sense_body(sb, self.cycle)
        self.ball.predict()
        if self.game.dead_ball:
            self.ball.stop()
        self.players.predict(self.cycle)

    def update_see(self, see: m.See) -> None:
        """Localise from landmarks and lines, then place the ball and players seen."""
        me = self.me
        lm = self._landmarks
        obs = []
        for f in see.flags:
            pt = lm.get(f.name)
            if pt is not None:
                obs.append((pt[0], pt[1], f.dist, f.dir))
        for g in see.goals:
            pt = lm.get(g.name)
            if pt is not None:
                obs.append((pt[0], pt[1], g.dist, g.dir))
        line_head = None
        if len(see.lines) == 1:
            ln = see.lines[0]
            normal = self._normals.get(ln.name)
            if normal is not None:
                line_head = head_from_line(ln.dist, ln.dir, normal)
        pose = localize(obs, line_head, me.head)
        if pose is not None:
            me.apply_pose(pose, line_head is not None)
        elif line_head is not None:
            me.body = normalize_angle(line_head - me.neck)
        head = me.head
        svar = me.pos_var
        c = self.cycle
        if see.ball is not None:
            b = see.ball
            self.ball.observe(c, me.x, me.y, head, me.vx, me.vy, svar, b.dist, b.dir, b.distchg, b.dirchg)
        else:
            near = False
            for u in see.unknown:
                if u.kind == "B":
                    self.ball.observe_near(c, me.x, me.y, head, u.dist, u.dir, svar)
                    near = True
            if not near and self.ball.known:
                # Negative information: the believed ball lies well inside the cone, or inside
                # visible_distance (where the server reports it as (B) in any direction), but was not seen.
                # Without the second rule a player whose ball an unseen opponent had taken went on
                # "kicking" it at his feet: 22 % of our kick decisions in a helios half had no ball there.
                b = self.ball
                if self.ball_dist + me.pos_err < self._visible_distance - NEAR_MARGIN:
                    b.conf = 0.0  # it is more than visible_distance away: our belief is simply wrong
                else:
                    rel = normalize_angle(math.degrees(math.atan2(b.y - me.y, b.x - me.x)) - head)
                    spread = 3.0 * b.pos_err + me.pos_err
                    margin = 5.0 + math.degrees(math.atan2(spread, max(self.ball_dist, 1.0)))
                    if abs(rel) < me.view_angle / 2.0 - margin:
                        b.conf = min(b.conf, 0.1)
        # (P): a player within visible_distance outside the view cone, side and number not shown. He is
        # usually the one about to tackle us from behind, so he is tracked like an unnamed (p).
        near_players = [m.SeenPlayer(None, None, False, u.dist, u.dir) for u in see.unknown if u.kind == "P"]
        players = see.players + near_players if near_players else see.players
        if players:
            self.players.observe(c, me.x, me.y, head, me.vx, me.vy, svar, players)

    def update_hear(self, h: m.Hear) -> None:
        """Referee events change the game state (and place the ball at kick-off); others are kept in heard."""
        if h.sender == "referee" and not h.quoted and h.message is not None:
            self.game.referee(h.time, h.message)
            spot = set_play_spot(self.game.mode_base, self.game.mode_side, self.ball.y)
            if spot is not None and (self.ball.conf < 0.5 or math.hypot(
                    spot[0] - self.ball.x, spot[1] - self.ball.y) < 15.0):
                self.ball.place(*spot)
            elif self.game.dead_ball:
                self.ball.stop()
        else:
            call = kick_call(h.message) if h.sender == "our" and h.unum != self.unum else None
            if call is not None:
                # the server delivers players' says at the end of the cycle, stamped with the next one
                self.mate_kick_time = max(self.mate_kick_time, h.time - 1)
                if call == self.unum:
                    self.called_time = max(self.called_time, h.time - 1)
            self.heard.append(h)

    def update_fullstate(self, fs: m.FullState) -> None:
        """Exact state (testing / fullstate servers): overwrite self, ball, players, mode and score."""
        side = self.side
        self.game.time = fs.time
        self.game.set_mode(fs.pmode, fs.time)
        self.game.our_score, self.game.their_score = fs.score
        bx, by = from_absolute(fs.ball[0], fs.ball[1], side)
        bvx, bvy = from_absolute(fs.ball[2], fs.ball[3], side)
        b = self.ball
        b.x, b.y, b.vx, b.vy = bx, by, bvx, bvy
        b.pos_var, b.vel_var, b.conf, b.last_seen = 1e-6, 1e-6, 1.0, self.cycle
        b.prev_obs = None
        named: dict[tuple[str, int], PlayerTrack] = {}
        for p in fs.players:
            x, y = from_absolute(p.x, p.y, side)
            vx, vy = from_absolute(p.vx, p.vy, side)
            body = angle_from_absolute(p.body, side)
            if p.side == side and p.unum == self.unum:
                me = self.me
                me.x, me.y, me.vx, me.vy, me.body, me.neck = x, y, vx, vy, body, p.neck
                me.pos_var = 1e-6
                me.stamina, me.effort, me.recovery = p.stamina, p.effort, p.recovery
                if p.capacity is not None:
                    me.capacity = p.capacity
                if p.type != me.type_id:
                    self._apply_type(p.type)
                continue
            who = "our" if p.side == side else "their"
            if who == "our" and p.unum:
                self.teammate_types[p.unum] = p.type
            t = PlayerTrack(who, p.unum, p.goalie, x, y, self.cycle, 1e-6)
            t.vx, t.vy, t.body = vx, vy, body
            named[(who, p.unum)] = t
        self.players.named = named
        self.players.anon = []

    def note_commands(self, cmds: str | list[str]) -> None:
        """Record the commands sent this cycle; the next sense_body applies those its counters confirm."""
        text = cmds if isinstance(cmds, str) else "".join(cmds)
        pend: dict[str, tuple[float, ...]] = {}
        try:
            for name, args in split_commands(text):
                if name == "turn" and args:
                    pend["turn"] = (float(args[0]),)
                elif name == "turn_neck" and args:
                    pend["turn_neck"] = (float(args[0]),)
                elif name == "move" and len(args) >= 2:
                    pend["move"] = (float(args[0]), float(args[1]))
                elif name == "dash" and args:
                    if args[0].startswith("("):  # bipedal: cost is the mean of the clamped leg powers
                        legs = {"l": (0.0, 0.0), "r": (0.0, 0.0)}
                        for i, a in enumerate(args[:-2]):
                            if a in ("(l", "(r"):
                                legs[a[1]] = (max(0.0, min(100.0, _num(args[i + 1]))), _num(args[i + 2]))
                        pend["dash"] = ((legs["l"][0] + legs["r"][0]) / 2.0,)
                        pend["legs"] = (*legs["l"], *legs["r"])
                    else:
                        pend["dash"] = (min(max(float(args[0]), 0.0), 100.0),)
        except ValueError:
            log.warning("note_commands: unparsable command text %r", text)
        self.me.pending = pend

    @property
    def _visible_distance(self) -> float:
        return float(getattr(self.server, "visible_distance", 3.0)) if self.server is not None else 3.0

    # ---- read-only view -----------------------------------------------------------------
    @property
    def time(self) -> int:
        """Server time T of the latest sensor message."""
        return self.game.time

    @property
    def x(self) -> float:
        """Own x (our frame)."""
        return self.me.x

    @property
    def y(self) -> float:
        """Own y (our frame)."""
        return self.me.y

    @property
    def vx(self) -> float:
        """Own velocity x (m/cycle, as reported: already decayed)."""
        return self.me.vx

    @property
    def vy(self) -> float:
        """Own velocity y."""
        return self.me.vy

    @property
    def body(self) -> float:
        """Own body direction (deg, our frame)."""
        return self.me.body

    @property
    def neck(self) -> float:
        """Own neck angle relative to the body (deg, tracked from commands)."""
        return self.me.neck

    @property
    def head(self) -> float:
        """Own head direction (body + neck, our frame)."""
        return self.me.head

    @property
    def self_conf(self) -> float:
        """Confidence in the own position, 1 = exact, falls towards 0 as the error estimate grows to 5 m."""
        return max(0.0, 1.0 - self.me.pos_err / 5.0)

    @property
    def self_pos_err(self) -> float:
        """Standard deviation estimate of the own position (m)."""
        return self.me.pos_err

    @property
    def stamina(self) -> float:
        """Own stamina."""
        return self.me.stamina

    @property
    def effort(self) -> float:
        """Own effort."""
        return self.me.effort

    @property
    def recovery(self) -> float:
        """Own recovery (estimated)."""
        return self.me.recovery

    @property
    def capacity(self) -> float:
        """Own remaining stamina capacity."""
        return self.me.capacity

    @property
    def body_params(self) -> BodyParams:
        """Movement parameters of the own player type."""
        return self.me.params

    @property
    def view_width(self) -> str:
        """'narrow' | 'normal' | 'wide'."""
        return self.me.view_width

    @property
    def view_angle(self) -> float:
        """Full view cone width (deg)."""
        return self.me.view_angle

    @property
    def ball_x(self) -> float:
        """Ball x (our frame)."""
        return self.ball.x

    @property
    def ball_y(self) -> float:
        """Ball y (our frame)."""
        return self.ball.y

    @property
    def ball_vx(self) -> float:
        """Ball velocity x (m/cycle)."""
        return self.ball.vx

    @property
    def ball_vy(self) -> float:
        """Ball velocity y (m/cycle)."""
        return self.ball.vy

    @property
    def ball_conf(self) -> float:
        """1 right after a sighting, decays by 0.93 per unseen cycle; 0 before the first sighting."""
        return self.ball.conf

    @property
    def ball_seen_ago(self) -> int:
        """Cycles since the ball was last seen (large when never seen)."""
        return self.cycle - self.ball.last_seen if self.ball.known else 1_000_000

    @property
    def ball_dist(self) -> float:
        """Distance from self to the believed ball position."""
        return math.hypot(self.ball.x - self.me.x, self.ball.y - self.me.y)

    def ball_future(self, n: int) -> tuple[float, float]:
        """Ball position predicted n cycles ahead (decay only, no kicks)."""
        return self.ball.future(n)

    def ball_kickable(self) -> bool:
        """True when the believed ball is within the own kickable area."""
        return self.ball.known and self.ball_dist <= self.me.params.kickable_area

    @property
    def teammates(self) -> list[PlayerTrack]:
        """Tracks of teammates (named and anonymous)."""
        return self.players.side_tracks("our")

    @property
    def opponents(self) -> list[PlayerTrack]:
        """Tracks of opponents (named and anonymous)."""
        return self.players.side_tracks("their")

    @property
    def play_mode(self) -> str:
        """Normalised play mode, e.g. "play_on", "kick_off_our", "corner_kick_their"."""
        return self.game.play_mode

    @property
    def score(self) -> tuple[int, int]:
        """(ours, theirs)."""
        return (self.game.our_score, self.game.their_score)

    @property
    def half(self) -> int:
        """1, 2 for the normal halves, 3+ for extra halves."""
        return self.game.half
