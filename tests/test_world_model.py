"""WorldModel end to end: a simulated player (server physics and see/sense_body formulas written in the tests)
drives the model; plus game state, fullstate frames and a replay of the real transcript."""

from __future__ import annotations

import math
import re

import pytest
from test_localization import norm, synth_flags, synth_line
from test_move_to import Sim

from team import messages as m
from team.skills.move_to import move_to
from team.skills.neck import body_relative, look_at_ball
from team.world import WorldModel
from team.world.game import split_mode


def q_dist(d: float, step: float = 0.1) -> float:
    return round(math.exp(round(math.log(d + 1e-10) / step) * step) / 0.1) * 0.1


def trunc(v: float) -> float:
    return float(math.trunc(v))


class Harness:
    """Simulated server for one player: Sim physics, neck, counters, see/sense_body synthesis (absolute)."""

    def __init__(self, side: str, noise: bool, ball=(0.0, 0.0)):
        self.side = side
        self.sim = Sim(0.0, 0.0, 0.0, noise=noise, seed=3)
        self.neck = 0.0
        self.counts = {"turn": 0, "turn_neck": 0, "move": 0, "dash": 0}
        self.t = 0
        self.ball = ball

    def sense_body(self) -> m.SenseBody:
        s = self.sim
        head = s.body + self.neck
        sp = math.hypot(s.vx, s.vy)
        sdir = trunc(norm(math.degrees(math.atan2(s.vy, s.vx)) - head)) if sp > 0 else 0.0
        c = self.counts
        return m.SenseBody(self.t, "high", "normal", s.stamina, s.effort, s.capacity, round(sp, 2), sdir,
                           trunc(self.neck), 0, c["dash"], c["turn"], 0, c["turn_neck"], 0, c["move"])

    def see(self) -> m.See:
        s = self.sim
        head = s.body + self.neck
        flags, goals = [], []
        for name, d, a in synth_flags(s.x, s.y, head):
            (goals if name.startswith("g") else flags).append(m.SeenFlag(name, d, a, None, None))
        lines = []
        ln = synth_line(s.x, s.y, head)
        if ln is not None:
            lines.append(m.SeenLine(*ln))
        ball = None
        bx, by = self.ball
        d = math.hypot(bx - s.x, by - s.y)
        rel = norm(math.degrees(math.atan2(by - s.y, bx - s.x)) - head)
        if abs(rel) < 60 and d > 0:
            ball = m.SeenBall(q_dist(d), float(round(rel)), None, None)
        return m.See(self.t, flags, goals, lines, ball, [], [])

    def apply(self, cmds: str) -> None:
        body = None
        for cmd in re.findall(r"\([^()]*\)", cmds):
            name, *args = cmd[1:-1].split()
            if name == "turn_neck":
                self.neck = max(-90.0, min(90.0, self.neck + float(args[0])))
                self.counts["turn_neck"] += 1
            elif name == "move":
                x, y = float(args[0]), float(args[1])
                self.sim.x, self.sim.y = (x, y) if self.side == "l" else (-x, -y)
                self.counts["move"] += 1
            else:
                body = cmd
                self.counts[name] += 1
        if "(move" not in cmds:
            self.sim.step(body)
        self.t += 1


def _own(x, y, side):
    return (x, y) if side == "l" else (-x, -y)


@pytest.mark.parametrize(("side", "noise"), [("l", False), ("l", True), ("r", False), ("r", True)])
def test_tracks_simulated_run(side, noise):
    h = Harness(side, noise, ball=(5.0, -3.0) if side == "l" else (-5.0, 3.0))
    wm = WorldModel("Us", side=side, unum=7)
    targets = [(-20.0, 5.0), (10.0, -15.0), (-5.0, 20.0), (30.0, 0.0)]
    first = "(move -20 5)"
    errs, berrs, berrs_dr = [], [], []
    ti = reached = 0
    for cycle in range(160):
        wm.update_sense_body(h.sense_body())
        if cycle % 2 == 0:
            wm.update_see(h.see())
        if cycle > 1:
            tx, ty = _own(h.sim.x, h.sim.y, side)
            errs.append(math.hypot(wm.x - tx, wm.y - ty))
            true_body = h.sim.body if side == "l" else h.sim.body + 180.0
            (berrs if cycle % 2 == 0 else berrs_dr).append(abs(norm(wm.body - true_body)))
            assert wm.neck == pytest.approx(h.neck, abs=1e-9)
        if cycle == 0:
            cmd = first
        else:
            tgt = targets[ti]
            cmd = move_to(wm.x, wm.y, wm.vx, wm.vy, wm.body, *tgt, wm.stamina, wm.effort, wm.body_params)
            if cmd is None:
                ti = (ti + 1) % len(targets)
                reached += 1
                cmd = ""
            neck = look_at_ball(wm, cmd)
            cmd += neck or ""
        wm.note_commands(cmd)
        h.apply(cmd)
    assert reached >= 3  # it went somewhere
    assert max(errs) < 0.5, max(errs)
    assert sum(errs) / len(errs) < 0.15
    assert max(berrs) < 2.0  # right after a see
    assert max(berrs_dr) < (19.0 if noise else 2.0)  # dead reckoning: turn noise is +-10% of the moment
    bx, by = _own(*h.ball, side)
    assert math.hypot(wm.ball_x - bx, wm.ball_y - by) < 1.0
    assert wm.ball_seen_ago <= 20


def test_neck_keeps_ball_in_view_cone():
    h = Harness("l", False, ball=(0.0, 10.0))
    wm = WorldModel("Us", side="l", unum=2)
    seen = 0
    for cycle in range(40):
        wm.update_sense_body(h.sense_body())
        if cycle % 2 == 0:
            see = h.see()
            seen += see.ball is not None and cycle > 6
            wm.update_see(see)
        cmd = "(move -10 0)" if cycle == 0 else (look_at_ball(wm, None) or "")
        wm.note_commands(cmd)
        h.apply(cmd)
    assert seen >= 15  # once found by scanning, the ball stays in view


def test_kickable_and_future():
    wm = WorldModel("Us")
    wm.ball.observe(1, 0, 0, 0, 0, 0, 0.0, 0.8, 0.0, 0.0, 0.0)
    assert wm.ball_kickable()
    wm.ball.observe(2, 0, 0, 0, 0, 0, 0.0, 1.3, 0.0, 0.0, 0.0)
    assert not wm.ball_kickable()


# ---- game state --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("raw", "side", "expected"),
    [
        ("kick_off_l", "l", ("kick_off", "our")),
        ("kick_off_l", "r", ("kick_off", "their")),
        ("indirect_free_kick_r", "r", ("indirect_free_kick", "our")),
        ("play_on", "l", ("play_on", None)),
        ("goalie_catch_ball_r", "l", ("goalie_catch_ball", "their")),
        ("penalty_score_l", "l", ("penalty_score", "our")),
        ("before_kick_off", "r", ("before_kick_off", None)),
        ("free_kick_fault_l", "r", ("free_kick_fault", "their")),
    ],
)
def test_split_mode(raw, side, expected):
    assert split_mode(raw, side) == expected


def test_referee_sequence_right_side():
    wm = WorldModel("Us", side="r")
    wm.update_init(m.InitReply("r", 3, "before_kick_off"))
    assert (wm.side, wm.unum, wm.play_mode) == ("r", 3, "before_kick_off")
    wm.update_hear(m.Hear(0, "referee", None, None, "kick_off_l"))
    assert wm.play_mode == "kick_off_their"
    assert (wm.ball_x, wm.ball_y, wm.ball_vx) == (0.0, 0.0, 0.0)
    wm.update_hear(m.Hear(50, "referee", None, None, "goal_r_1"))
    assert wm.score == (1, 0) and wm.play_mode == "goal_our"
    wm.update_hear(m.Hear(60, "referee", None, None, "goal_l_1"))
    assert wm.score == (1, 1)
    wm.update_hear(m.Hear(70, "referee", None, None, "yellow_card_l_5"))
    assert wm.game.cards[("their", 5)] == "yellow"
    wm.update_hear(m.Hear(3000, "referee", None, None, "half_time"))
    assert wm.play_mode == "before_kick_off"
    wm.game.time = 3001
    assert wm.half == 2
    wm.update_hear(m.Hear(6000, "referee", None, None, "time_up"))
    assert wm.play_mode == "time_over"
    wm.update_hear(m.Hear(71, "our", 30.0, 2, "hi"))
    assert wm.heard[-1].message == "hi"


def test_fullstate_is_converted_to_own_frame():
    wm = WorldModel("Us", side="r", unum=2)
    me = m.FullStatePlayer("r", 2, False, 0, 10.0, -5.0, 0.2, 0.1, 30.0, 10.0, None, None, None, None,
                           7000.0, 0.9, 0.95, 120000.0, "", "")
    opp = m.FullStatePlayer("l", 9, False, 0, -20.0, 3.0, 0.0, 0.0, 0.0, 0.0, None, None, None, None,
                            8000.0, 1.0, 1.0, 130600.0, "", "")
    fs = m.FullState(5, "play_on", "high", "normal", {}, None, (2, 1), (1.0, 2.0, 0.5, -0.5), [me, opp])
    wm.update_fullstate(fs)
    assert (wm.x, wm.y, wm.vx, wm.vy) == (-10.0, 5.0, -0.2, -0.1)
    assert wm.body == pytest.approx(-150.0) and wm.neck == 10.0
    assert (wm.ball_x, wm.ball_y, wm.ball_vx, wm.ball_vy) == (-1.0, -2.0, -0.5, 0.5)
    assert wm.score == (2, 1) and wm.stamina == 7000.0 and wm.recovery == 0.95
    (o,) = wm.opponents
    assert (o.unum, o.x, o.y) == (9, 20.0, -3.0)


def test_change_player_type_reloads_params():
    class PT:
        player_decay = 0.5
        kickable_margin = 0.8

    wm = WorldModel("Us", unum=4, player_types={0: None, 5: PT()})
    wm.update_change_player_type(m.ChangePlayerType(4, 5))
    assert wm.body_params.player_decay == 0.5
    assert wm.body_params.kickable_area == pytest.approx(1.185)
    wm.update_change_player_type(m.ChangePlayerType(3, 0))
    assert wm.me.type_id == 5


# ---- real transcript replay --------------------------------------------------------------------
def test_transcript_replay(shared_dir):
    from team.parse import parse

    text = (shared_dir / "reference/transcripts/player-v19-sample.txt").read_text()
    wms = {"P1": WorldModel("PyTeam", "l"), "G": WorldModel("PyTeam", "l"), "O": WorldModel("OppTeam", "r")}
    poses = {}
    for line in text.splitlines():
        parts = line.split(None, 3)
        if len(parts) < 4 or parts[1] not in wms or parts[3].startswith("["):
            continue
        wm = wms[parts[1]]
        body = parts[3].split("  [")[0]
        if parts[2] == "SEND":
            wm.note_commands(body)
            continue
        if parts[2] != "RECV":
            continue
        wm.update(parse(body))
        if body.startswith("(see"):
            poses[(parts[1], int(parts[0]))] = (wm.x, wm.y, wm.head)
    assert poses[("P1", 972)][:2] == pytest.approx((-10.0, 0.0), abs=0.1)
    assert poses[("G", 972)][:2] == pytest.approx((-50.0, 0.0), abs=0.1)
    assert poses[("O", 7135)][:2] == pytest.approx((-10.0, 0.0), abs=0.1)  # absolute (10, 0), own frame
    # P1 at 972: opponent 1 (O, absolute (10, 0)) in P1's frame
    opp = {(t.unum): (t.x, t.y) for t in wms["P1"].opponents if t.unum is not None}
    assert opp[1] == pytest.approx((10.0, 0.0), abs=0.6)
    # the O player sees P1 at about absolute (-4.7, -2.6) == own (4.7, 2.6); names from O's side
    o_opp = [t for t in wms["O"].opponents if t.unum == 1]
    assert o_opp and o_opp[0].side == "their"
    assert wms["P1"].play_mode == "play_on"
    # (change_player_type 1 1) reloaded P1's type 1 from the transcript's player_type datagram
    assert wms["P1"].me.type_id == 1
    assert wms["P1"].body_params.player_decay == pytest.approx(0.497927)
    assert wms["P1"].body_params.dash_power_rate == pytest.approx(0.0049086)
    assert wms["G"].me.type_id == 0


# ---- other players ------------------------------------------------------------------------------
def _player_see(t, players):
    """A see with only players, observer at the origin facing +x (own frame = absolute for side l)."""
    seen = []
    for team, unum, x, y in players:
        d = math.hypot(x, y)
        seen.append(m.SeenPlayer(team, unum, False, q_dist(d), float(round(math.degrees(math.atan2(y, x))))))
    return m.See(t, [], [], [], None, seen, [])


def _origin_world():
    wm = WorldModel("Us", "l", unum=1)
    wm.me.x = wm.me.y = 0.0
    wm.me.pos_var = 0.0
    return wm


def _sb(t):
    return m.SenseBody(t, "high", "normal", 8000.0, 1.0, 130600.0, 0.0, 0.0, 0.0, 0, 0, 0, 0, 0)


def test_unnamed_sightings_match_named_tracks_and_stale_ones_are_forgotten():
    from team.world.players import FORGET_ANON, FORGET_NAMED

    wm = _origin_world()
    wm.update_sense_body(_sb(1))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(_player_see(1, [("Us", 4, 10.0, 2.0), ("Them", 9, 15.0, -3.0)]))
    assert {(t.side, t.unum) for t in wm.players.all()} == {("our", 4), ("their", 9)}
    # far away now: numbers missing, team names present, players moved a little
    for t in range(2, 6):
        wm.update_sense_body(_sb(t))
        wm.me.x = wm.me.y = 0.0
        far = [("Us", None, 10.0 + 0.3 * t, 2.0), ("Them", None, 15.0, -3.0 - 0.3 * t)]
        wm.update_see(_player_see(t, far))
    tracks = wm.players.all()
    assert len(tracks) == 2  # matched, not duplicated
    mate = wm.teammates[0]
    assert mate.unum == 4 and mate.x == pytest.approx(11.5, abs=0.6)
    opp = wm.opponents[0]
    assert opp.unum == 9 and opp.y == pytest.approx(-4.5, abs=0.6)
    # a (p) sighting with no team far from everyone: a new anonymous track of unknown side
    wm.update_sense_body(_sb(6))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(_player_see(6, [(None, None, -20.0, 10.0)]))
    assert any(t.side is None and t.unum is None for t in wm.players.all())
    for c in range(7, 7 + FORGET_ANON + 1):
        wm.update_sense_body(_sb(c))
    assert all(p.unum is not None for p in wm.players.all())
    for c in range(7 + FORGET_ANON + 1, 7 + FORGET_NAMED + 2):
        wm.update_sense_body(_sb(c))
    assert wm.players.all() == []


def test_player_inside_visible_distance_behind_us_is_tracked_and_counts_as_opponent():
    """A (P) (within 3 m, outside the cone) becomes a track of unknown side at its seen spot, and the agent's
    view lists it among the opponents while it is near us (a teammate's track there would absorb it)."""
    from team.agent import view_of

    wm = _origin_world()
    wm.update_sense_body(_sb(1))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(m.See(1, [], [], [], None, [], [m.SeenUnknown("P", 1.5, 180.0)]))
    (t,) = wm.players.all()
    assert t.side is None and t.x == pytest.approx(-1.5, abs=0.1) and abs(t.y) < 0.1
    assert wm.opponents == []
    v = view_of(wm)
    assert [(round(o.x, 1), round(o.y, 1)) for o in v.opponents] == [(round(t.x, 1), round(t.y, 1))]
    # the same player named next cycle: one track, now an opponent
    wm.update_sense_body(_sb(2))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(_player_see(2, [("Them", 7, -1.4, 0.0)]))
    (t2,) = wm.players.all()
    assert (t2.side, t2.unum) == ("their", 7)


def test_named_sighting_adopts_anonymous_track():
    wm = _origin_world()
    wm.update_sense_body(_sb(1))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(_player_see(1, [("Them", None, 30.0, 0.0)]))
    wm.update_sense_body(_sb(2))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(_player_see(2, [("Them", 5, 29.0, 0.5)]))
    (o,) = wm.opponents
    assert o.unum == 5


# ---- live: the belief against the server's own fullstate ------------------------------------------
@pytest.mark.live
def test_live_belief_matches_fullstate(rcssserver, tmp_path):
    """Synch-mode server with fullstate for the left team; a trainer switches to play_on; the player runs
    between targets with move_to/look_at_ball while its belief is compared with the exact fullstate."""
    import socket

    from team.connection import Connection
    from team.landmarks import angle_from_absolute, from_absolute
    from team.parse import parse
    from team.server import LocalServer, free_udp_port_block

    port = free_udp_port_block(3)
    args = [
        f"server::port={port}", f"server::coach_port={port + 1}", f"server::olcoach_port={port + 2}",
        "server::game_logging=false", "server::text_logging=false", "server::keepaway_logging=false",
        "server::fullstate_l=true", "server::synch_mode=true", "server::coach=true",
        "server::connect_wait=1000",
    ]  # fmt: skip
    targets = [(-20.0, 10.0), (0.0, -10.0), (-30.0, -20.0)]
    errs, berrs, nerrs, ball_errs = [], [], [], []
    err_at: dict[int, float] = {}  # our own position error by cycle
    reached = 0
    with (
        LocalServer(rcssserver, args, port, str(tmp_path)),
        Connection("127.0.0.1", port, "PyTeam") as conn,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as trainer,
    ):
        rep = conn.connect()
        params = conn.params
        wm = WorldModel("PyTeam", rep.side, rep.unum, server=params.server, player_types=params.types)
        wm.update_init(rep)
        for text in conn.pending:
            wm.update(parse(text))
        trainer.bind(("127.0.0.1", 0))
        trainer.settimeout(2.0)
        trainer.sendto(b"(init (version 19))\0", ("127.0.0.1", port + 1))
        _, trainer_addr = trainer.recvfrom(9000)
        fs = None
        seen_cycle = -1
        thinks = 0
        ti = 0
        while thinks < 130:
            text = conn.recv(3.0)
            assert text is not None, "server stopped talking"
            msg = parse(text)
            if isinstance(msg, m.FullState):
                fs = msg  # never fed to the world model: it is the oracle
                continue
            if not isinstance(msg, m.Think):
                wm.update(msg)
                if isinstance(msg, m.See):
                    seen_cycle = wm.cycle
                continue
            thinks += 1
            cmd = ""
            if thinks == 1:
                cmd = "(move -20 10)"
            elif thinks == 3:
                trainer.sendto(b"(change_mode play_on)\0", trainer_addr)
            elif thinks > 4:
                cmd = move_to(wm.x, wm.y, wm.vx, wm.vy, wm.body, *targets[ti], wm.stamina, wm.effort,
                              wm.body_params) or ""
                if not cmd:
                    ti = (ti + 1) % len(targets)
                    reached += 1
                cmd += look_at_ball(wm, cmd) or ""
            if fs is not None and thinks > 3:
                (me,) = [p for p in fs.players if p.unum == wm.unum]
                x, y = from_absolute(me.x, me.y, wm.side)
                errs.append(math.hypot(wm.x - x, wm.y - y))
                err_at[wm.cycle] = errs[-1]
                if seen_cycle == wm.cycle:  # between sees the body carries the +-10% turn noise
                    berrs.append(abs(norm(wm.body - angle_from_absolute(me.body, wm.side))))
                nerrs.append(abs(wm.neck - me.neck))
                if wm.ball_seen_ago <= 1:
                    bx, by = from_absolute(fs.ball[0], fs.ball[1], wm.side)
                    d = math.hypot(bx - x, by - y)
                    # the ball is seen from where we believed we were when we saw it: that error carries over
                    # (the most since the see; session 24's 60 probe runs had no sample past 0.86 either way)
                    since = range(wm.cycle - wm.ball_seen_ago, wm.cycle + 1)
                    own = max(err_at.get(c, errs[-1]) for c in since)
                    ball_errs.append(math.hypot(wm.ball_x - bx, wm.ball_y - by) / (0.06 * d + 0.2 + own))
            if cmd:
                conn.send(cmd)
            wm.note_commands(cmd)
            conn.send("(done)")
    assert wm.play_mode == "play_on"
    assert reached >= 3
    assert len(errs) > 100
    assert sum(errs) / len(errs) < 0.12 and max(errs) < 0.5, (sum(errs) / len(errs), max(errs))
    assert max(berrs) < 2.0 and max(nerrs) < 0.01
    # about one run in 60 has a single sample at 1.0-1.2 (a CI run failed on 1.007): bound the share, and the
    # worst far out; a broken ball model fails both (session 23's notes have the tail, not explained yet)
    assert ball_errs and sum(e > 1.0 for e in ball_errs) <= 0.02 * len(ball_errs), sorted(ball_errs)[-5:]
    assert max(ball_errs) < 2.0


def test_set_play_spots_and_right_side_initial_body():
    wm = WorldModel("Us", side="l")
    wm.update_init(m.InitReply("r", 5, "before_kick_off"))
    assert wm.body == 180.0  # absolute 0 = facing our own goal for the right team
    wm.ball.observe(1, 0, 0, 0, 0, 0, 0.0, 52.0, -33.0, None, None)  # ball around (44, -28)
    wm.update_hear(m.Hear(10, "referee", None, None, "corner_kick_r"))  # our corner: their end, top
    assert (wm.ball_x, wm.ball_y) == (51.5, -33.0)
    wm.update_hear(m.Hear(20, "referee", None, None, "goal_kick_l"))  # their goal kick, far away
    assert (wm.ball_x, wm.ball_y) == (51.5, -33.0)  # too far from the belief: kept, but stopped
    assert (wm.ball_vx, wm.ball_vy) == (0.0, 0.0)


def test_note_commands_parses_what_was_sent():
    wm = WorldModel("Us")
    wm.note_commands(["(dash (l 60 0) (r 20 0))", "(turn_neck -20)"])
    assert wm.me.pending == {"dash": (40.0,), "legs": (60.0, 0.0, 20.0, 0.0), "turn_neck": (-20.0,)}
    wm.note_commands("(turn 35.2)(change_view wide)(say \"hi\")")
    assert wm.me.pending == {"turn": (35.2,)}
    wm.note_commands("(move -10 5)")
    assert wm.me.pending == {"move": (-10.0, 5.0)}
    wm.note_commands("(dash -30)")
    assert wm.me.pending == {"dash": (0.0,)}


def test_bipedal_dash_turns_the_tracked_body():
    wm = WorldModel("Us")
    wm.update_sense_body(_sb(1))
    wm.note_commands("(dash (l 100 0))")
    sb = m.SenseBody(2, "high", "normal", 7995.0, 1.0, 130550.0, 0.12, 0.0, 0.0, 0, 1, 0, 0, 0)
    wm.update_sense_body(sb)
    assert wm.body == pytest.approx(57.2958, abs=1e-3)


def test_ball_not_seen_where_believed_loses_confidence():
    wm = _origin_world()
    wm.update_sense_body(_sb(1))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(m.See(1, [], [], [], m.SeenBall(10.0, 0.0, 0.0, 0.0), [], []))
    assert wm.ball_conf == 1.0
    wm.update_sense_body(_sb(2))
    wm.me.x = wm.me.y = 0.0
    wm.update_see(m.See(2, [], [], [], None, [], []))  # looking straight at it: not there
    assert wm.ball_conf <= 0.1
    wm2 = _origin_world()
    wm2.update_sense_body(_sb(1))
    wm2.me.x = wm2.me.y = 0.0
    wm2.update_see(m.See(1, [], [], [], m.SeenBall(10.0, 0.0, 0.0, 0.0), [], []))
    wm2.update_sense_body(_sb(2))
    wm2.me.x = wm2.me.y = 0.0
    wm2.me.neck = 90.0  # now looking away: no information about the ball
    wm2.update_see(m.See(2, [], [], [], None, [], []))
    assert wm2.ball_conf > 0.5


def test_look_at_accounts_for_this_cycles_turn():
    from team.skills.neck import look_at

    wm = _origin_world()
    assert look_at(wm, 0.0, 10.0) == "(turn_neck 90)"  # +y is to the right (clockwise)
    assert look_at(wm, 0.0, 10.0, "(turn 90)") is None  # the body turn does it (v = 0: full moment)
    assert look_at(wm, -10.0, 0.0) == "(turn_neck 90)" or look_at(wm, -10.0, 0.0) == "(turn_neck -90)"


@pytest.mark.parametrize(("dist", "near_report", "lost"), [
    (0.8, False, True),  # believed at our feet, behind us, not reported: an unseen opponent took it
    (2.2, False, True),
    (0.8, True, False),  # reported as (B): still there
    (2.9, False, False),  # at the edge of visible_distance: it may just have rolled out of it
])
def test_ball_believed_inside_visible_distance_but_not_reported_is_lost(dist, near_report, lost):
    """The server reports every object within visible_distance, as (B) outside the cone; a ball believed
    there but absent from the see message is elsewhere, and the agent must not keep kicking it."""
    from team.agent import view_of

    wm = _origin_world()
    wm.update_sense_body(_sb(1))
    wm.me.x = wm.me.y = 0.0
    wm.me.neck = 0.0
    wm.update_see(m.See(1, [], [], [], None, [], [m.SeenUnknown("B", dist, 180.0)]))
    assert wm.ball_conf >= 0.9 and wm.ball_dist == pytest.approx(dist, abs=0.05)
    wm.update_sense_body(_sb(2))
    wm.me.x = wm.me.y = 0.0
    unknown = [m.SeenUnknown("B", dist, 180.0)] if near_report else []
    wm.update_see(m.See(2, [], [], [], None, [], unknown))
    if lost:
        assert wm.ball_conf == 0.0 and view_of(wm).ball is None
    else:
        assert wm.ball_conf > 0.5 and view_of(wm).ball is not None


@pytest.mark.parametrize(("point", "body", "expected"), [
    ((0.0, 10.0), 90.0, 0.0), ((-10.0, 0.0), 90.0, 90.0), ((10.0, 0.0), 90.0, -90.0),
    ((3.0, 3.0), -135.0, 180.0), ((1.0, 1.0), 0.0, 45.0),
])
def test_body_relative_is_the_neck_angle_that_looks_at_a_point(point, body, expected) -> None:
    """Seen from the origin: the point's direction (atan2 in the server's frame, degrees) minus the body
    angle, wrapped to (-180, 180]."""
    got = body_relative(point[0], point[1], 0.0, 0.0, body)
    assert abs(((got - expected) + 180.0) % 360.0 - 180.0) < 1e-9
