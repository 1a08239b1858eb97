"""Property and fuzz tests: random see/sense_body messages printed the way rcssserver prints them (6
significant digits) round-trip through the parser; mutated real messages give a message or ProtocolError."""

from __future__ import annotations

import random
from dataclasses import fields

from hypothesis import given, settings
from hypothesis import strategies as st

from team import messages as m
from team.parse import FLAG_NAMES, ProtocolError, _parse_sense_body_generic, parse
from tests.test_parse import FULLSTATE_V19, V19_BODY, transcript_messages

FLAGS = sorted(FLAG_NAMES)


def fmt(x: float) -> str:
    """C++ ostream default formatting (6 significant digits), as the server prints doubles."""
    return f"{x:g}"


num = st.floats(min_value=-1000, max_value=1000, allow_nan=False, allow_infinity=False)
dist = st.floats(min_value=0, max_value=130, allow_nan=False)
angle = st.integers(min_value=-180, max_value=180)
team_name = st.text(alphabet="ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-", min_size=1,
                    max_size=15)  # fmt: skip


@st.composite
def landmark(draw: st.DrawFn) -> tuple[str, str, tuple]:
    name = draw(st.sampled_from([*FLAGS, "g l", "g r"]))
    d, a = draw(dist), draw(angle)
    vals = [fmt(d), str(a)]
    chg: tuple = (None, None)
    if draw(st.booleans()):
        dc, ac = draw(num), draw(num)
        vals += [fmt(dc), fmt(ac)]
        chg = (float(fmt(dc)), float(fmt(ac)))
    return f"(({name}) {' '.join(vals)})", name, (float(fmt(d)), float(a), *chg)


@st.composite
def player(draw: st.DrawFn) -> tuple[str, m.SeenPlayer]:
    form = draw(st.sampled_from(["none", "team", "full"]))
    d, a = draw(dist), draw(angle)
    team = draw(team_name) if form != "none" else None
    unum = draw(st.integers(1, 11)) if form == "full" else None
    goalie = form == "full" and draw(st.booleans())
    name = (
        "p" if team is None else f'p "{team}"' + (f" {unum}" if unum else "") + (" goalie" if goalie else "")
    )
    vals = [fmt(d), str(a)]
    exp: dict = dict(team=team, unum=unum, goalie=goalie, dist=float(fmt(d)), dir=float(a))
    if form == "full":
        dc, ac, body, head = draw(num), draw(num), draw(angle), draw(angle)
        vals += [fmt(dc), fmt(ac), str(body), str(head)]
        exp.update(distchg=float(fmt(dc)), dirchg=float(fmt(ac)), body=float(body), head=float(head))
    if form != "none":
        if draw(st.booleans()):
            pd = draw(angle)
            vals.append(str(pd))
            exp["pointdir"] = float(pd)
        flag = draw(st.sampled_from(["", "t", "k"]))
        if flag:
            vals.append(flag)
            exp["tackle"], exp["kick"] = flag == "t", flag == "k"
    return f"(({name}) {' '.join(vals)})", m.SeenPlayer(**exp)


@settings(max_examples=150, deadline=None)
@given(
    time=st.integers(0, 6000),
    lms=st.lists(landmark(), max_size=45),
    ball=st.none() | st.tuples(dist, angle, st.none() | st.tuples(num, num)),
    players=st.lists(player(), max_size=12),
    lines=st.lists(st.tuples(st.sampled_from(["l l", "l r", "l t", "l b"]), dist, angle), max_size=2),
    close=st.lists(st.tuples(st.sampled_from("FGBP"), dist, angle), max_size=3),
)
def test_see_round_trip(time, lms, ball, players, lines, close):
    parts = [lm[0] for lm in lms]
    if ball is not None:
        d, a, chg = ball
        parts.append(f"((b) {fmt(d)} {a}" + (f" {fmt(chg[0])} {fmt(chg[1])})" if chg else ")"))
    parts += [p[0] for p in players]
    parts += [f"(({n}) {fmt(d)} {a})" for n, d, a in lines]
    parts += [f"(({k}) {fmt(d)} {a})" for k, d, a in close]
    text = f"(see {time}" + "".join(" " + p for p in parts) + ")\x00"
    see = parse(text)
    assert see.time == time
    assert [tuple(f) for f in see.flags] == [(n, *v) for _, n, v in lms if n.startswith("f")]
    assert [tuple(g) for g in see.goals] == [(n, *v) for _, n, v in lms if n.startswith("g")]
    if ball is None:
        assert see.ball is None
    else:
        d, a, chg = ball
        want = (float(fmt(d)), float(a)) + ((float(fmt(chg[0])), float(fmt(chg[1]))) if chg else (None, None))
        assert tuple(see.ball) == want
    assert see.players == [p[1] for p in players]
    assert [tuple(li) for li in see.lines] == [(n, float(fmt(d)), float(a)) for n, d, a in lines]
    assert [tuple(u) for u in see.unknown] == [(k, float(fmt(d)), float(a)) for k, d, a in close]


count = st.integers(0, 99999)


@settings(max_examples=150, deadline=None)
@given(
    ints=st.lists(count, min_size=20, max_size=20),
    floats=st.lists(num, min_size=10, max_size=10),
    mode=st.tuples(st.sampled_from(["high", "low"]), st.sampled_from(["narrow", "normal", "wide"])),
    focus=st.none() | st.tuples(st.sampled_from("lr"), st.integers(1, 11)),
    collision=st.sets(st.sampled_from(["ball", "player", "post"])),
    card=st.sampled_from(["none", "yellow", "red"]),
)
def test_sense_body_round_trip(ints, floats, mode, focus, collision, card):
    i, f = ints, [fmt(x) for x in floats]
    col = "none" if not collision else " ".join(f"({c})" for c in sorted(collision))  # as the server prints
    foc = "none" if focus is None else f"{focus[0]} {focus[1]}"
    text = (
        f"(sense_body {i[0]} (view_mode {mode[0]} {mode[1]}) (stamina {f[0]} {f[1]} {f[2]})"
        f" (speed {f[3]} {f[4]})"
        f" (head_angle {f[5]}) (kick {i[1]}) (dash {i[2]}) (turn {i[3]}) (say {i[4]}) (turn_neck {i[5]})"
        f" (catch {i[6]}) (move {i[7]}) (change_view {i[8]}) (change_focus {i[9]})"
        f" (arm (movable {i[10]}) (expires {i[11]}) (target {f[6]} {f[7]}) (count {i[12]}))"
        f" (focus (target {foc}) (count {i[13]})) (tackle (expires {i[14]}) (count {i[15]}))"
        f" (collision {col}) (foul (charged {i[16]}) (card {card})) (focus_point {f[8]} {f[9]}))"
    )
    sb = parse(text)
    want = m.SenseBody(
        i[0], mode[0], mode[1], *map(float, f[:6]), *i[1:10], i[10], i[11], float(f[6]), float(f[7]), i[12],
        focus, i[13], i[14], i[15], frozenset(collision), i[16], card, float(f[8]), float(f[9]),
    )  # fmt: skip
    assert sb == want
    assert _parse_sense_body_generic(text) == want
    assert len(fields(sb)) == 32


# ---------------------------------------------------------------- mutation loop over the real transcript

CHARS = '()" 0123456789-.eabcfgklprt\x00\t'
MESSAGE_TYPES = tuple(
    t
    for t in vars(m).values()
    if isinstance(t, type) and hasattr(t, "__dataclass_fields__") and t.__module__ == m.__name__
)


def mutate(rng: random.Random, text: str) -> str:
    """One to three random edits: delete, duplicate, replace or insert a character, or truncate."""
    for _ in range(rng.randint(1, 3)):
        if not text:
            return text
        i = rng.randrange(len(text))
        op = rng.randrange(5)
        if op == 0:
            text = text[:i] + text[i + 1 :]
        elif op == 1:
            text = text[:i] + text[i] + text[i:]
        elif op == 2:
            text = text[:i] + rng.choice(CHARS) + text[i + 1 :]
        elif op == 3:
            text = text[:i] + rng.choice(CHARS) + text[i:]
        else:
            text = text[:i]
    return text


def test_mutated_messages_give_a_message_or_protocol_error(shared_dir):
    rng = random.Random(20261213)
    hand_made = {
        V19_BODY,
        FULLSTATE_V19,
        '(hear 10 online_coach_left (freeform "go"))',
        '(hear 10 -35 our 4 "a (b) c")',
        "(ok clang (ver 7 8))",
        "(see 7 ((flag c) 10 0) ((goal r) 5 3 0.1 -0.2) ((ball) 1 2) ((player T 3) 4 5 0 0 1 2) ((F) 1 2))",
    }
    corpus = sorted({t for _, t in transcript_messages(shared_dir)} | hand_made)
    outcomes = {"ok": 0, "error": 0}
    for text in corpus:
        tries = 8 if len(text) > 2000 else 60
        for _ in range(tries):
            bad = mutate(rng, text)
            try:
                msg = parse(bad)
            except ProtocolError as exc:
                assert "\n" not in str(exc)
                outcomes["error"] += 1
            else:
                assert isinstance(msg, MESSAGE_TYPES), (bad, msg)
                outcomes["ok"] += 1
    assert outcomes["error"] > 1000 and outcomes["ok"] > 50  # both outcomes are exercised


SAY_CHARS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789 ().+-*/?<>_"


@settings(max_examples=200, deadline=None)
@given(
    time=st.integers(0, 6000),
    direction=st.integers(-180, 180),
    unum=st.integers(1, 11),
    sender=st.sampled_from(["our", "opp", "self"]),
    msg=st.text(alphabet=SAY_CHARS, min_size=1, max_size=10),
)
def test_hear_round_trip(time, direction, unum, sender, msg):
    """Any legal say text (doc 4.2 character set, <= 10 chars) comes back unchanged with its sender."""
    if sender == "self":
        text, want = f'(hear {time} self "{msg}")', m.Hear(time, "self", None, None, msg, True)
    elif sender == "our":
        text = f'(hear {time} {direction} our {unum} "{msg}")'
        want = m.Hear(time, "our", float(direction), unum, msg, True)
    else:
        text, want = (
            f'(hear {time} {direction} opp "{msg}")',
            m.Hear(time, "opp", float(direction), None, msg, True),
        )
    assert parse(text + "\x00") == want
