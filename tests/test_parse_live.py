"""Parser against a live rcssserver: fullstate and see checked against the pose we moved to (geometry of the
protocol document, section 2.2), so names, units and signs are verified, not just the syntax."""

from __future__ import annotations

import math
import time

import pytest

from team import messages as m
from team.connection import Connection
from team.parse import parse
from team.server import LocalServer, free_udp_port_block


def flag_xy(name: str) -> tuple[float, float]:
    """Landmark position from the rules in the protocol document (independent of team code)."""
    p = name.split()
    side_x = {"l": -52.5, "r": 52.5}
    if p[0] == "g":
        return side_x[p[1]], 0.0
    tb = {"t": -1.0, "b": 1.0}
    if p[1] == "c":
        return 0.0, (34.0 * tb[p[2]] if len(p) == 3 else 0.0)
    if p[1] == "g":
        return side_x[p[2]], 7.01 * tb[p[3]]
    if p[1] == "p":
        return 36.0 * (1 if p[2] == "r" else -1), {"t": -20.16, "c": 0.0, "b": 20.16}[p[3]]
    if p[1] in ("t", "b"):  # (f t 0), (f t l 10) ...
        y = 39.0 * tb[p[1]]
        return (0.0, y) if p[2] == "0" else (float(p[3]) * (1 if p[2] == "r" else -1), y)
    x_out = 57.5 * (1 if p[1] == "r" else -1)
    if p[2] == "0":
        return x_out, 0.0
    if len(p) == 3:  # corner (f l t)
        return side_x[p[1]], 34.0 * tb[p[2]]
    return x_out, float(p[3]) * tb[p[2]]


@pytest.mark.live
def test_live_see_and_fullstate_agree_with_the_pose(rcssserver, tmp_path):
    port = free_udp_port_block(3)
    args = [
        f"server::port={port}", f"server::coach_port={port + 1}", f"server::olcoach_port={port + 2}",
        "server::game_logging=false", "server::text_logging=false", "server::keepaway_logging=false",
        "server::fullstate_l=true",
    ]  # fmt: skip
    x0, y0 = -10.0, 5.0
    with LocalServer(rcssserver, args, port, str(tmp_path)), Connection("127.0.0.1", port, "PyTeam") as conn:
        conn.connect()
        conn.send(f"(move {x0:g} {y0:g})")
        fulls: list[m.FullState] = []
        sees: list[m.See] = []
        deadline = time.monotonic() + 1.5
        while time.monotonic() < deadline and not (sees and fulls):
            text = conn.recv(0.3)
            if text is None:
                continue
            msg = parse(text)
            if isinstance(msg, m.FullState) and msg.counts["move"] == 1:
                fulls.append(msg)
            elif isinstance(msg, m.See) and fulls:  # a see after the move took effect
                sees.append(msg)
    assert fulls and sees
    fs = fulls[-1]
    assert (fs.pmode, fs.score, fs.ball) == ("before_kick_off", (0, 0), (0.0, 0.0, 0.0, 0.0))
    (me,) = fs.players
    assert (me.side, me.unum, me.goalie, me.type, me.x, me.y, me.body) == ("l", 1, False, 0, x0, y0, 0.0)
    assert (me.stamina, me.effort, me.recovery, me.capacity) == (8000.0, 1.0, 1.0, 130600.0)
    see = sees[-1]
    assert len(see.flags) + len(see.goals) >= 10
    for f in see.flags + see.goals:
        fx, fy = flag_xy(f.name)
        d = math.hypot(fx - x0, fy - y0)
        a = math.degrees(math.atan2(fy - y0, fx - x0))  # head angle 0: body 0, neck 0
        assert abs(f.dist - d) <= 0.006 * d + 0.1, f
        assert abs((f.dir - a + 180) % 360 - 180) <= 1.0, f
    assert see.ball is not None
    assert see.ball.dist == pytest.approx(math.hypot(x0, y0), rel=0.06)
    assert see.ball.dir == round(math.degrees(math.atan2(-y0, -x0)))


@pytest.mark.live
@pytest.mark.parametrize("version", [17, 18])
def test_live_older_protocols_parse(rcssserver, tmp_path, version):
    """A v17 sense_body has no change_focus/focus_point (generic path); v18 has them (fast path)."""
    port = free_udp_port_block(3)
    args = [
        f"server::port={port}", f"server::coach_port={port + 1}", f"server::olcoach_port={port + 2}",
        "server::game_logging=false", "server::text_logging=false", "server::keepaway_logging=false",
    ]  # fmt: skip
    kinds: dict[type, object] = {}
    with (
        LocalServer(rcssserver, args, port, str(tmp_path)),
        Connection("127.0.0.1", port, "PyTeam", version=version) as conn,
    ):
        conn.connect()
        assert len(conn.params.types) == 18
        deadline = time.monotonic() + 1.5
        while time.monotonic() < deadline and not (m.SenseBody in kinds and m.See in kinds):
            text = conn.recv(0.3)
            if text is not None:
                msg = parse(text)
                kinds[type(msg)] = msg
    sb = kinds[m.SenseBody]
    assert isinstance(sb, m.SenseBody) and sb.stamina == 8000.0 and sb.capacity == 130600.0
    if version == 17:
        assert sb.change_focus_count is None and sb.focus_point_dist is None
    else:
        assert sb.change_focus_count == 0 and sb.focus_point_dist == 0.0
    see = kinds[m.See]
    assert isinstance(see, m.See) and len(see.flags) >= 5


@pytest.mark.live
def test_live_say_is_heard_by_a_teammate_and_the_commands_after_it_still_run(rcssserver, tmp_path):
    """Our kick announcement ``(say "k")`` (team.world.last_kick) reaches a teammate as ``our UNUM "k"``, and
    the turn_neck sent after it in the same datagram is executed (an unquoted say swallowed it)."""
    port = free_udp_port_block(3)
    args = [
        f"server::port={port}", f"server::coach_port={port + 1}", f"server::olcoach_port={port + 2}",
        "server::game_logging=false", "server::text_logging=false", "server::keepaway_logging=false",
    ]  # fmt: skip
    from team.world.last_kick import KICK_SAY

    say = next(c for c in _kicker().decide_view(_kicking_view()) if c.startswith("(say"))
    with (
        LocalServer(rcssserver, args, port, str(tmp_path)),
        Connection("127.0.0.1", port, "PyTeam") as a,
        Connection("127.0.0.1", port, "PyTeam") as b,
    ):
        a.connect()
        b.connect()
        a.send("(move -10 0)")
        b.send("(move -12 0)")
        time.sleep(0.25)
        a.send(say, "(turn_neck 30)")
        heard, neck, said = None, None, None
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline and (heard is None or neck is None):
            for conn in (a, b):
                text = conn.recv(0.05)
                if text is None:
                    continue
                msg = parse(text)
                if conn is b and isinstance(msg, m.Hear) and msg.sender == "our":
                    heard = msg
                if conn is a and isinstance(msg, m.SenseBody) and msg.turn_neck_count >= 1 and neck is None:
                    neck, said = msg.head_angle, msg.time  # the first sense_body after the cycle of the say
                    assert msg.say_count == 1
    assert heard is not None and (heard.unum, heard.message) == (a.unum, KICK_SAY)
    assert heard.time == said  # stamped with the cycle after the say (world model: kick time = hear time - 1)
    assert neck is not None and abs(neck - 30) <= 1.0  # head_angle is truncated


class _Still:
    """A formation stand-in: everybody at the centre spot."""

    def positions(self, ball):
        import numpy as np

        return np.zeros((11, 2))


def _kicker():
    from team.agent import Agent

    return Agent({"before_kick_off": _Still(), "normal": _Still()}, unum=5, positioning_only=False)


def _kicking_view():
    """A field player with the ball at his feet: he kicks, so his commands carry the announcement."""
    from team.agent import View

    return View("play_on", "l", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, (0.5, 0.0), (0.0, 0.0))
