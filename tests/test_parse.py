"""Parser checks against the real v19 transcript: values compared with independent regex extraction and
hand-read expectations, plus hand-built messages of every other documented form and malformed inputs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from team import messages as m
from team.parse import FLAG_NAMES, ProtocolError, parse, parse_or_none

RECV = re.compile(r"^\s*\d+\s+(\S+)\s+RECV\s+(.*)$")


def transcript_messages(shared: Path) -> list[tuple[str, str]]:
    """(client, text) of every verbatim RECV line of the sample transcript."""
    out = []
    path = shared / "reference" / "transcripts" / "player-v19-sample.txt"
    for line in path.read_text().splitlines():
        mt = RECV.match(line)
        if mt and not mt.group(2).startswith("[..."):
            out.append((mt.group(1), mt.group(2)))
    return out


@pytest.fixture(scope="module")
def recv(shared_dir: Path) -> list[tuple[str, str]]:
    msgs = transcript_messages(shared_dir)
    assert len(msgs) > 50
    return msgs


def texts(recv: list[tuple[str, str]], head: str) -> list[str]:
    return [t for _, t in recv if t.startswith("(" + head + " ") or t == "(" + head + ")"]


# ---------------------------------------------------------------- every real message parses to the right type

TYPES = {
    "init": m.InitReply,
    "server_param": m.ServerParamMsg,
    "player_param": m.PlayerParamMsg,
    "player_type": m.PlayerTypeMsg,
    "ok": m.Ok,
    "sense_body": m.SenseBody,
    "see": m.See,
    "error": m.Error,
    "warning": m.Warning,
    "hear": m.Hear,
    "score": m.Score,
    "change_player_type": m.ChangePlayerType,
}


def test_every_transcript_message_parses_to_its_type(recv):
    seen = set()
    for _, text in recv:
        head = text[1:].split(" ", 1)[0].rstrip(")")
        msg = parse(text + "\x00")  # as received: NUL-terminated
        assert isinstance(msg, TYPES[head]), text[:60]
        seen.add(head)
    assert seen == set(TYPES)


# ------------------------------------------------------- see, checked object by object against a regex

OBJ = re.compile(r"\(\(([^()]*)\) ([^()]*)\)")


def expected_objects(text: str) -> list[tuple[str, list[str]]]:
    """Independent extraction: (name, value tokens) of each object, in message order."""
    return [(name, vals.split()) for name, vals in OBJ.findall(text)]


def opt(vals: list[str], i: int) -> float | None:
    return float(vals[i]) if len(vals) > i else None


def test_see_objects_match_regex_extraction(recv):
    sees = texts(recv, "see")
    assert len(sees) >= 10
    for text in sees:
        see = parse(text)
        assert see.time == int(text.split()[1])
        objs = expected_objects(text)
        flags = [(n, v) for n, v in objs if n.startswith("f ")]
        goals = [(n, v) for n, v in objs if n.startswith("g ")]
        lines = [(n, v) for n, v in objs if n.startswith("l ")]
        balls = [(n, v) for n, v in objs if n == "b"]
        players = [(n, v) for n, v in objs if n == "p" or n.startswith("p ")]
        close = [(n, v) for n, v in objs if n in ("F", "G", "B", "P")]
        assert len(flags) + len(goals) + len(lines) + len(balls) + len(players) + len(close) == len(objs)
        assert [f.name for f in see.flags] == [n for n, _ in flags]
        assert [g.name for g in see.goals] == [n for n, _ in goals]
        assert [li.name for li in see.lines] == [n for n, _ in lines]
        for got, (_, v) in zip(see.flags + see.goals, flags + goals, strict=True):
            assert (got.dist, got.dir, got.distchg, got.dirchg) == (
                float(v[0]),
                float(v[1]),
                opt(v, 2),
                opt(v, 3),
            )
        for got, (_, v) in zip(see.lines, lines, strict=True):
            assert (got.dist, got.dir) == (float(v[0]), float(v[1]))
        if balls:
            v = balls[0][1]
            assert see.ball == (float(v[0]), float(v[1]), opt(v, 2), opt(v, 3))
        else:
            assert see.ball is None
        assert [(u.kind, u.dist, u.dir) for u in see.unknown] == [
            (n, float(v[0]), float(v[1])) for n, v in close
        ]
        assert len(see.players) == len(players)
        for got, (name, v) in zip(see.players, players, strict=True):
            parts = name.split()
            assert got.team == (parts[1].strip('"') if len(parts) > 1 else None)
            assert got.unum == (int(parts[2]) if len(parts) > 2 else None)
            assert got.goalie == ("goalie" in parts)
            assert (got.dist, got.dir) == (float(v[0]), float(v[1]))
            assert got.tackle == (v[-1] == "t") and got.kick == (v[-1] == "k")


def test_see_hand_read_values(recv):
    by_time = {}
    for text in texts(recv, "see"):
        by_time.setdefault(int(text.split()[1]), []).append(parse(text))
    (o14,) = by_time[14]  # the right player's view after the kick-off
    p1 = o14.players[0]
    assert p1 == m.SeenPlayer("PyTeam", 1, False, 14.9, 48.0, -0.298, 0.2, -150.0, -120.0, None, False, False)
    assert o14.players[1] == m.SeenPlayer("PyTeam", None, False, 60.3, 38.0)
    assert o14.lines == [m.SeenLine("l b", 55.1, 38.0)]
    assert o14.ball == m.SeenBall(10.0, 38.0, 0.0, 0.0)
    s35 = by_time[35][0]
    assert s35.unknown == [m.SeenUnknown("F", 0.3, -60.0)]
    assert s35.flags[0] == m.SeenFlag("f c b", 34.1, -19.0, -0.0, 0.1)
    assert s35.ball == m.SeenBall(3.3, -49.0, 1.254, 0.1)
    goalie_views = [s for s in by_time[0] if any(u.kind == "G" for u in s.unknown)]
    tackling = [p for s in goalie_views for p in s.players if p.tackle]
    assert tackling == [
        m.SeenPlayer("PyTeam", None, False, 40.4, 0.0, None, None, None, None, 63.0, True, False)
    ]
    kicking = [p for p in by_time[34][0].players if p.kick]
    assert kicking == [m.SeenPlayer("PyTeam", None, False, 49.4, 0.0, kick=True)]
    assert by_time[34][0].goals == [m.SeenFlag("g r", 102.5, 0.0, None, None)]


def test_flag_names_are_the_55_landmarks_and_interned(recv):
    assert len(FLAG_NAMES) == 53
    names = {f.name for t in texts(recv, "see") for f in parse(t).flags}
    assert names <= FLAG_NAMES
    a = parse("(see 1 ((f c t) 1 2))").flags[0].name
    b = parse("(see 2 ((f c t) 3 4))").flags[0].name
    assert a is b  # interned key: cheap dict lookups for the localiser


def test_see_long_names_and_goalie():
    see = parse(
        "(see 7 ((flag c) 10 0) ((goal r) 5.5 3 0.1 -0.2) ((ball) 1 2) ((player T 3) 4 5 0 0 10 20)"
        ' ((player "U" 4 goalie) 6 7) ((line r) 6 7) ((Flag) 1 2) ((Player) 0.5 90)'
        ' ((p "PyTeam" 2 goalie) 10 0 0 0 0 0)'
        " ((p) 50 -10))"
    )
    assert see.flags == [m.SeenFlag("f c", 10.0, 0.0, None, None)]
    assert see.goals == [m.SeenFlag("g r", 5.5, 3.0, 0.1, -0.2)]
    assert see.ball == m.SeenBall(1.0, 2.0, None, None)
    assert see.lines == [m.SeenLine("l r", 6.0, 7.0)]
    assert see.unknown == [m.SeenUnknown("F", 1.0, 2.0), m.SeenUnknown("P", 0.5, 90.0)]
    assert see.players == [
        m.SeenPlayer("T", 3, False, 4.0, 5.0, 0.0, 0.0, 10.0, 20.0),
        m.SeenPlayer("U", 4, True, 6.0, 7.0),
        m.SeenPlayer("PyTeam", 2, True, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        m.SeenPlayer(None, None, False, 50.0, -10.0),
    ]
    assert parse("(see 3)") == m.See(3)


def test_team_names_with_nan_or_inf_are_not_numbers():
    see = parse('(see 1 ((p "inf") 1 2) ((p "Banana" 3) 4 5 0 0 1 2) ((p "nan_Inf") 6 7))')
    assert [p.team for p in see.players] == ["inf", "Banana", "nan_Inf"]


def test_see_pointing_players():
    see = parse('(see 5 ((p "A" 9) 3 4 0.1 0.2 30 40 -15 k) ((p "A") 30 4 12) ((p "B" 1) 3 4 0 0 1 2 7))')
    got = [(p.pointdir, p.kick, p.tackle) for p in see.players]
    assert got == [(-15.0, True, False), (12.0, False, False), (7.0, False, False)]


# ---------------------------------------------------------------- sense_body

SB_ITEM = re.compile(r"\((\w+) ([^()]*)\)")
COUNT_KEYS = ("kick", "dash", "turn", "say", "turn_neck", "catch", "move", "change_view", "change_focus")


def test_sense_body_matches_regex_extraction(recv):
    bodies = texts(recv, "sense_body")
    assert len(bodies) >= 10
    for text in bodies:
        sb = parse(text)
        # innermost items; the sub-keys of arm/focus/tackle/foul merge into the same dict
        kv = {k: v.split() for k, v in SB_ITEM.findall(text)}
        assert sb.time == int(text.split()[1])
        assert [sb.view_quality, sb.view_width] == kv["view_mode"]
        assert [sb.stamina, sb.effort, sb.capacity] == [float(x) for x in kv["stamina"]]
        assert [sb.speed_amount, sb.speed_dir] == [float(x) for x in kv["speed"]]
        assert sb.head_angle == float(kv["head_angle"][0])
        for key in COUNT_KEYS:
            assert getattr(sb, key + "_count") == int(kv[key][0]), key
        assert [sb.focus_point_dist, sb.focus_point_dir] == [float(x) for x in kv["focus_point"]]
        assert sb.foul_card == kv["card"][0]


def test_sense_body_hand_read_cycle_34(recv):
    (text,) = [t for t in texts(recv, "sense_body") if t.startswith("(sense_body 34 ")]
    assert parse(text) == m.SenseBody(
        time=34, view_quality="high", view_width="normal", stamina=7937.74, effort=0.86552, capacity=129062.0,
        speed_amount=0.01, speed_dir=147.0, head_angle=29.0, kick_count=1, dash_count=20, turn_count=13,
        say_count=1, turn_neck_count=1, catch_count=0, move_count=1, change_view_count=3,
        change_focus_count=0, arm_movable=0, arm_expires=0, arm_target_dist=0.0, arm_target_dir=0.0,
        arm_count=1,
        focus_target=("l", 2), focus_count=1, tackle_expires=0, tackle_count=1, collision=frozenset(),
        foul_charged=0, foul_card="none", focus_point_dist=0.0, focus_point_dir=0.0,
    )  # fmt: skip


V19_BODY = (
    "(sense_body 12 (view_mode high wide) (stamina 7000.5 0.9 120000) (speed 0.52 -30) (head_angle -45)"
    " (kick 1) (dash 2) (turn 3) (say 4) (turn_neck 5) (catch 6) (move 7) (change_view 8) (change_focus 9)"
    " (arm (movable 3) (expires 17) (target 12.5 -20) (count 2)) (focus (target r 11) (count 4))"
    " (tackle (expires 9) (count 1)) (collision (ball) (post)) (foul (charged 4) (card yellow))"
    " (focus_point 10.5 -30))"
)


def test_sense_body_fast_and_generic_paths_agree():
    from team.parse import _parse_sense_body_generic

    fast = parse(V19_BODY)
    assert fast == _parse_sense_body_generic(V19_BODY)
    assert fast.collision == frozenset({"ball", "post"})
    assert fast.focus_target == ("r", 11)
    assert (fast.arm_movable, fast.arm_expires, fast.arm_target_dist, fast.arm_target_dir) == (
        3,
        17,
        12.5,
        -20.0,
    )
    assert (fast.tackle_expires, fast.foul_charged, fast.foul_card) == (9, 4, "yellow")
    spaced = V19_BODY.replace(") (", ")  (")  # not the canonical spacing: generic path, same result
    assert parse(spaced) == fast
    assert parse(V19_BODY.replace("(ball) (post)", "(ball)(post)")) == fast
    three = V19_BODY.replace("(ball) (post)", "(ball) (player) (post)")
    assert (
        parse(three).collision
        == frozenset({"ball", "player", "post"})
        == _parse_sense_body_generic(three).collision
    )
    for twice in ("(ball) (ball)", "(post) (ball) (post)"):
        with pytest.raises(ProtocolError):
            parse(V19_BODY.replace("(ball) (post)", twice))
        with pytest.raises(ProtocolError):
            parse(spaced.replace("(ball)  (post)", twice))  # generic path


def test_sense_body_v17_and_v12_forms():
    v17 = (
        "(sense_body 5 (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) (head_angle 0) (kick 0)"
        " (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) (change_view 0)"
        " (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none) (count 0))"
        " (tackle (expires 0) (count 0)) (collision (player)) (foul (charged 0) (card red)))"
    )
    sb = parse(v17)
    assert sb.change_focus_count is None and sb.focus_point_dist is None
    assert sb.collision == frozenset({"player"}) and sb.foul_card == "red"
    v12 = "(sense_body 5 (view_mode low narrow) (stamina 7000 0.8) (speed 0.3 10) (head_angle 3) (kick 0)" \
          " (dash 4) (turn 0) (say 0) (turn_neck 0))"  # fmt: skip
    sb = parse(v12)
    assert (sb.capacity, sb.dash_count, sb.view_quality, sb.view_width) == (None, 4, "low", "narrow")


# ---------------------------------------------------------------- hear and the small messages


def test_hear_forms(recv):
    got = [parse(t) for t in texts(recv, "hear")]
    assert m.Hear(0, "self", None, None, "hello", True) in got
    assert m.Hear(0, "our", 0.0, 1, "hello", True) in got
    assert m.Hear(0, "opp", 180.0, None, "hello", True) in got
    assert m.Hear(0, "opp", 170.0, None, "hello", True) in got
    assert m.Hear(0, "referee", None, None, "kick_off_l", False) in got
    assert m.Hear(33, "referee", None, None, "play_on", False) in got
    assert parse("(hear 10 our 4)") == m.Hear(10, "our", None, 4, None)
    assert parse("(hear 10 opp)") == m.Hear(10, "opp", None, None, None)
    assert parse('(hear 10 -35 our 4 "a (b) c")') == m.Hear(10, "our", -35.0, 4, "a (b) c", True)
    assert parse('(hear 10 referee "trainer says")') == m.Hear(
        10, "referee", None, None, "trainer says", True
    )
    assert parse('(hear 10 online_coach_left (freeform "go"))') == m.Hear(
        10, "online_coach_left", None, None, '(freeform "go")', False
    )
    assert parse('(hear 3 45 "old")') == m.Hear(3, "player", 45.0, None, "old", True)
    assert parse("(hear 3 referee goal_l_1)").message == "goal_l_1"


def test_small_messages(recv):
    assert parse(texts(recv, "init")[0]) == m.InitReply("l", 1, "before_kick_off")
    assert parse(texts(recv, "init")[1]) == m.InitReply("l", 2, "before_kick_off")
    assert parse("(init r 11 play_on)") == m.InitReply("r", 11, "play_on")
    assert parse("(reconnect r play_on)") == m.ReconnectReply("r", "play_on")
    assert [parse(t) for t in texts(recv, "change_player_type")][:2] == [
        m.ChangePlayerType(1, 1),
        m.ChangePlayerType(2, None),
    ]
    assert parse(texts(recv, "score")[0]) == m.Score(0, 0, 0)
    assert parse("(score 3000 2 1)") == m.Score(3000, 2, 1)
    assert parse(texts(recv, "ok")[0]) == m.Ok("synch_see")
    assert parse("(ok compression 1)") == m.Ok("compression", ("1",))
    assert parse("(ok clang (ver 7 8))") == m.Ok("clang", ("(ver 7 8)",))
    assert parse("(think)") == m.Think()
    errors = [parse(t).text for t in texts(recv, "error")]
    assert errors == [
        "no_more_team", "no_more_player_or_goalie_or_illegal_client_version", "no_more_team",
        "illegal_teamname_or_too_long_teamname", "unknown_command", "illegal_command_form",
        "cannot_reconnect_while_playon",
    ]  # fmt: skip
    assert parse("(error no team with name X)") == m.Error("no team with name X")
    assert parse(texts(recv, "warning")[0]) == m.Warning("message_not_null_terminated")


def test_parameter_messages_match_regex(recv):
    (sp_text,) = texts(recv, "server_param")
    sp = parse(sp_text)
    pairs = re.findall(r"\((\w+) ([^()]*)\)", sp_text)
    assert len(sp.params) == len(pairs) == 200
    for name, raw in pairs:
        want = raw.strip('"') if raw.startswith('"') else float(raw)
        assert sp.params[name] == want, name
    assert sp.params["landmark_file"] == "~/.rcssserver-landmark.xml"
    assert isinstance(sp.params["port"], int) and sp.params["port"] == 16000
    (pp_text,) = texts(recv, "player_param")
    pp = parse(pp_text)
    assert len(pp.params) == 29 and pp.params["random_seed"] == 1797133392
    types = [parse(t) for t in texts(recv, "player_type")]
    assert [t.id for t in types] == [0, 1]
    assert all(len(t.params) == 29 for t in types)
    assert types[1].params["effort_max"] == 0.86552 and types[1].params["player_decay"] == 0.497927


# Built by hand after rcssserver's serializers (v18+: 9 counts, focus_point, stamina with capacity).
FULLSTATE_V19 = (
    "(fullstate 12 (pmode play_on) (vmode high normal) (count 1 2 3 4 5 6 7 8 9)"
    " (arm (movable 0) (expires 3) (target 5.5 -30) (count 2)) (score 1 0) ((b) 1.5 -2 0.1 0)"
    " ((p l 1 g 0) -50 0 0 0 0 0 (focus_point 0 0) (stamina 8000 1 1 130600))"
    " ((p r 2 3) 10 5 0.2 0.1 45 -10 2.5 30 (focus_point 1 2) (stamina 7000 0.9 0.95 120000) t y))"
)


def test_fullstate_v19_form():
    text = FULLSTATE_V19
    fs = parse(text)
    assert (fs.time, fs.pmode, fs.view_quality, fs.view_width) == (12, "play_on", "high", "normal")
    assert fs.counts == dict(kick=1, dash=2, turn=3, catch=4, move=5, turn_neck=6, change_view=7, say=8,
                             change_focus=9)  # fmt: skip
    assert fs.arm == (0, 3, 5.5, -30.0, 2)
    assert fs.score == (1, 0) and fs.ball == (1.5, -2.0, 0.1, 0.0)
    g, p = fs.players
    assert g == m.FullStatePlayer("l", 1, True, 0, -50.0, 0.0, 0.0, 0.0, 0.0, 0.0, None, None, 0.0, 0.0,
                                  8000.0, 1.0, 1.0, 130600.0, "", "")  # fmt: skip
    assert p == m.FullStatePlayer("r", 2, False, 3, 10.0, 5.0, 0.2, 0.1, 45.0, -10.0, 2.5, 30.0, 1.0, 2.0,
                                  7000.0, 0.9, 0.95, 120000.0, "t", "y")  # fmt: skip


# ---------------------------------------------------------------- malformed input

BAD = [
    "",
    "\x00",
    "see 0",
    "(see)",
    "(see x ((f c) 1 2))",
    "(see 0 ((f c) 1 2)",
    "(see 0 ((f c) 1))",
    "(see 0 ((f c) 1 2 3))",
    "(see 0 ((f q) 1 2))",
    "(see 0 ((b) 1 2) ((b) 1 2))",
    "(see 0 ((f c) 1 2x))",
    '(see 0 ((p "T" 12) 1 2))',
    '(see 0 ((p "T) 1 2))',
    '(see 0 ((p "T" 1) 1 2 3 4))',
    "(sense_body 0)",
    "(sense_body 0 (view_mode high normal) (stamina 1 2 3))",
    V19_BODY.replace("(card yellow)", "(card blue)"),
    V19_BODY.replace("(collision (ball) (post))", "(collision (dog))"),
    V19_BODY[:-1],
    "(hear)",
    "(hear 0 self)",
    '(hear 0 self "abc)',
    '(hear 0 45 our 13 "x")',
    "(init x 1 play_on)",
    "(init l 0 play_on)",
    "(init l 1)",
    "(server_param (a 1)(b 2) junk)",
    "(server_param (a 1)(a 2))",
    "(player_type (player_decay 0.4))",
    "(change_player_type)",
    "(score 1 2)",
    "(think now)",
    "(error)",
    "(frobnicate 1)",
    "(fullstate 1 (pmode play_on))",
    "(see 0 ((f c) nan 2))",
    "(see 0 ((f c) 1 -Inf))",
    '(see 0 ((p "inf") 1 2) ((b) +NaN 3))',
    V19_BODY.replace("(speed 0.52 -30)", "(speed inf -30)"),
]


@pytest.mark.parametrize("text", BAD)
def test_malformed_raises_protocol_error_with_one_line(text):
    with pytest.raises(ProtocolError) as info:
        parse(text)
    msg = str(info.value)
    assert "\n" not in msg and len(msg) < 300
    if text.strip("\x00"):
        assert repr(text[:20])[1:-1][:10] in msg  # names an excerpt of the message


def test_parse_or_none_logs(caplog):
    assert parse_or_none("(see 0 ((f c) 1))") is None
    assert "dropped server message" in caplog.text
    assert parse_or_none("(think)\x00") == m.Think()
