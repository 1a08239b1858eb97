"""Fast parser of rcssserver -> player messages (protocol 19/18; older short/long forms accepted).

``see`` and ``sense_body`` are hand-scanned (string splitting, one regex) because they arrive every cycle;
the rare messages go through the generic reader in :mod:`team.sexp`. Any malformed input raises
:class:`ProtocolError` with a one-line reason and a short excerpt, never another exception.
"""

from __future__ import annotations

import logging
import re
import sys
from collections.abc import Callable

from team import messages as m
from team.sexp import Sexp, SexpError, dumps, read, unquote

log = logging.getLogger(__name__)

_tuple_new = tuple.__new__
_SeenFlag = m.SeenFlag
_SeenLine = m.SeenLine
_SeenBall = m.SeenBall
_SeenUnknown = m.SeenUnknown
_SeenPlayer = m.SeenPlayer


class ProtocolError(ValueError):
    """A server message that cannot be parsed; the text is one line: reason + excerpt of the message."""

    def __init__(self, reason: str, text: str = "") -> None:
        excerpt = text if len(text) <= 70 else text[:67] + "..."
        msg = f"{reason}: {excerpt!r}" if text else reason
        super().__init__(msg.replace("\n", " "))
        self.reason = reason
        self.text = text


# ------------------------------------------------------------------------------------------------------------
# Landmark names
# ------------------------------------------------------------------------------------------------------------


def _flag_names() -> list[str]:
    """All 53 flag names of rcssserver's landmark set, short form without brackets."""
    names = ["f c", "f c t", "f c b", "f l t", "f l b", "f r t", "f r b", "f t 0", "f b 0", "f l 0", "f r 0"]
    names += [f"f {tb} {lr} {n}" for tb in "tb" for lr in "lr" for n in (10, 20, 30, 40, 50)]
    names += [f"f g {lr} {tb}" for lr in "lr" for tb in "tb"]
    names += [f"f p {lr} {tcb}" for lr in "lr" for tcb in "tcb"]
    names += [f"f {lr} {tb} {n}" for lr in "lr" for tb in "tb" for n in (10, 20, 30)]
    return names


FLAG_NAMES: frozenset[str] = frozenset(_flag_names())
"""The 53 flag names as they appear in ``See.flags[i].name`` ("f c t", "f r b 10", ...)."""
GOAL_NAMES: frozenset[str] = frozenset({"g l", "g r"})
LINE_NAMES: frozenset[str] = frozenset({"l l", "l r", "l t", "l b"})

_FLAG, _GOAL, _LINE, _BALL, _CLOSE = range(5)


def _object_table() -> dict[str, tuple[int, str]]:
    """Raw object name (short and pre-v6 long forms) -> (kind, interned short key)."""
    table: dict[str, tuple[int, str]] = {}
    for name in FLAG_NAMES:
        key = sys.intern(name)
        table[key] = (_FLAG, key)
        table["flag" + key[1:]] = (_FLAG, key)
    for name in GOAL_NAMES:
        key = sys.intern(name)
        table[key] = (_GOAL, key)
        table["goal" + key[1:]] = (_GOAL, key)
    for name in LINE_NAMES:
        key = sys.intern(name)
        table[key] = (_LINE, key)
        table["line" + key[1:]] = (_LINE, key)
    table["b"] = table["ball"] = (_BALL, "b")
    for short, long in (("F", "Flag"), ("G", "Goal"), ("B", "Ball"), ("P", "Player")):
        table[short] = table[long] = (_CLOSE, short)
    return table


_OBJECTS = _object_table()


# ------------------------------------------------------------------------------------------------------------
# see
# ------------------------------------------------------------------------------------------------------------


def _player_name(name: str) -> tuple[str | None, int | None, bool]:
    """``p "TEAM" 3 goalie`` / ``player TEAM 3`` / ``p`` -> (team, unum, goalie)."""
    if name == "p" or name == "player":
        return None, None, False
    if name.startswith('p "'):
        q = name.find('"', 3)
        if q < 0:
            raise ProtocolError("unterminated team name in see player", name)
        team = name[3:q]
        rest = name[q + 1 :].split()
    elif name.startswith("player "):
        parts = name[7:].split()
        team = unquote(parts[0])
        rest = parts[1:]
    else:
        raise ProtocolError("unknown object in see", name)
    if not team:
        raise ProtocolError("empty team name in see player", name)
    if not rest:
        return team, None, False
    unum = int(rest[0])
    if not 1 <= unum <= 11:
        raise ProtocolError("uniform number out of range in see player", name)
    if len(rest) == 1:
        return team, unum, False
    if len(rest) == 2 and rest[1] == "goalie":
        return team, unum, True
    raise ProtocolError("bad player name in see", name)


def _has_nonfinite(text: str) -> bool:
    """True if a token of ``text`` is nan/inf (which float() would accept); quoted names do not count."""
    low = text.lower()
    for word in ("nan", "inf"):
        i = low.find(word)
        while i >= 0:
            j = i - 1
            if j >= 0 and low[j] in "+-":
                j -= 1
            if j < 0 or low[j] in " (\t":
                return True
            i = low.find(word, i + 1)
    return False


def _check_finite(text: str) -> None:
    if ("n" in text or "N" in text) and _has_nonfinite(text):
        raise ProtocolError("non-finite number (nan/inf)", text)


def _parse_see(text: str) -> m.See:
    _check_finite(text)
    parts = text[5:-1].split(" ((")
    time = int(parts[0])
    flags: list[m.SeenFlag] = []
    goals: list[m.SeenFlag] = []
    lines: list[m.SeenLine] = []
    players: list[m.SeenPlayer] = []
    unknown: list[m.SeenUnknown] = []
    ball = None
    objects = _OBJECTS
    for chunk in parts[1:]:
        if chunk[-1] != ")":
            raise ProtocolError("see object not closed by ')'", chunk)
        if chunk[0] == "p" and chunk[1:3] == ' "':
            close = chunk.find(")", chunk.find('"', 3))
        else:
            close = chunk.find(")")
        if close < 0:
            raise ProtocolError("see object name not closed", chunk)
        name = chunk[:close]
        v = chunk[close + 1 : -1].split()
        n = len(v)
        obj = objects.get(name)
        if obj is not None:
            kind, key = obj
            if kind <= _GOAL:  # _FLAG or _GOAL
                if n == 4:
                    item = _tuple_new(_SeenFlag, (key, float(v[0]), float(v[1]), float(v[2]), float(v[3])))
                elif n == 2:
                    item = _tuple_new(_SeenFlag, (key, float(v[0]), float(v[1]), None, None))
                else:
                    raise ProtocolError(f"see landmark with {n} values (want 2 or 4)", chunk)
                if kind == _FLAG:
                    flags.append(item)
                else:
                    goals.append(item)
            elif kind == _LINE:
                if n != 2:
                    raise ProtocolError(f"see line with {n} values (want 2)", chunk)
                lines.append(_tuple_new(_SeenLine, (key, float(v[0]), float(v[1]))))
            elif kind == _BALL:
                if ball is not None:
                    raise ProtocolError("see with two balls", chunk)
                if n == 4:
                    ball = _tuple_new(_SeenBall, (float(v[0]), float(v[1]), float(v[2]), float(v[3])))
                elif n == 2:
                    ball = _tuple_new(_SeenBall, (float(v[0]), float(v[1]), None, None))
                else:
                    raise ProtocolError(f"see ball with {n} values (want 2 or 4)", chunk)
            else:
                if n != 2:
                    raise ProtocolError(f"see close object with {n} values (want 2)", chunk)
                unknown.append(_tuple_new(_SeenUnknown, (key, float(v[0]), float(v[1]))))
            continue
        team, unum, goalie = _player_name(name)
        tackle = kick = False
        if n and (v[-1] == "t" or v[-1] == "k"):
            if v[-1] == "t":
                tackle = True
            else:
                kick = True
            n -= 1
        if n == 2 or n == 3:
            players.append(
                _tuple_new(
                    _SeenPlayer,
                    (
                        team, unum, goalie, float(v[0]), float(v[1]), None, None, None, None,
                        float(v[2]) if n == 3 else None, tackle, kick,
                    ),
                )
            )  # fmt: skip
        elif n == 6 or n == 7:
            players.append(
                _tuple_new(
                    _SeenPlayer,
                    (
                        team, unum, goalie, float(v[0]), float(v[1]), float(v[2]), float(v[3]),
                        float(v[4]), float(v[5]), float(v[6]) if n == 7 else None, tackle, kick,
                    ),
                )
            )  # fmt: skip
        else:
            raise ProtocolError(f"see player with {n} values (want 2, 3, 6 or 7)", chunk)
    return m.See(time, flags, goals, lines, ball, players, unknown)


# ------------------------------------------------------------------------------------------------------------
# sense_body
# ------------------------------------------------------------------------------------------------------------

_N = r"([-+0-9.eE]+)"
_SENSE_V18 = re.compile(
    r"\(sense_body (\d+) \(view_mode (high|low) (narrow|normal|wide)\)"
    rf" \(stamina {_N} {_N} {_N}\) \(speed {_N} {_N}\) \(head_angle {_N}\)"
    rf" \(kick (\d+)\) \(dash (\d+)\) \(turn (\d+)\) \(say (\d+)\) \(turn_neck (\d+)\)"
    rf" \(catch (\d+)\) \(move (\d+)\) \(change_view (\d+)\) \(change_focus (\d+)\)"
    rf" \(arm \(movable (\d+)\) \(expires (\d+)\) \(target {_N} {_N}\) \(count (\d+)\)\)"
    r" \(focus \(target (none|[lr] \d+)\) \(count (\d+)\)\)"
    r" \(tackle \(expires (\d+)\) \(count (\d+)\)\)"
    r" \(collision (none|\((?:ball|player|post)\)(?: ?\((?:ball|player|post)\))*)\)"
    r" \(foul \(charged (\d+)\) \(card (none|yellow|red)\)\)"
    rf" \(focus_point {_N} {_N}\)\)"
)
_COLLISIONS = ("ball", "player", "post")
_NO_COLLISION: frozenset[str] = frozenset()


def _collision_set(raw: str) -> frozenset[str]:
    """``none`` or ``(ball) (player) (post)`` (the server separates them by blanks) -> set of names."""
    if raw == "none":
        return _NO_COLLISION
    found = frozenset(c for c in _COLLISIONS if f"({c})" in raw)
    if sum(len(c) + 2 for c in found) != len(raw.replace(" ", "")):
        raise ProtocolError("bad collision list in sense_body", raw)
    return found


def _focus_target(raw: str) -> tuple[str, int] | None:
    if raw == "none":
        return None
    side, unum = raw.split()
    return side, int(unum)


def _parse_sense_body(text: str) -> m.SenseBody:
    g = _SENSE_V18.fullmatch(text)
    if g is None:
        return _parse_sense_body_generic(text)
    g = g.groups()
    return m.SenseBody(
        int(g[0]), g[1], g[2], float(g[3]), float(g[4]), float(g[5]), float(g[6]), float(g[7]), float(g[8]),
        int(g[9]), int(g[10]), int(g[11]), int(g[12]), int(g[13]), int(g[14]), int(g[15]), int(g[16]),
        int(g[17]), int(g[18]), int(g[19]), float(g[20]), float(g[21]), int(g[22]),
        _focus_target(g[23]), int(g[24]), int(g[25]), int(g[26]), _collision_set(g[27]), int(g[28]), g[29],
        float(g[30]), float(g[31]),
    )  # fmt: skip


def _atoms(item: Sexp, n: int | tuple[int, ...], what: str) -> list[str]:
    """The n atom arguments of a list ``(key a1 .. an)``, checked."""
    if isinstance(item, str) or any(not isinstance(a, str) for a in item):
        raise ProtocolError(f"{what}: expected a flat list", dumps(item))
    args = item[1:]
    if (len(args) not in n) if isinstance(n, tuple) else (len(args) != n):
        raise ProtocolError(f"{what}: {len(args)} values", dumps(item))
    return args  # type: ignore[return-value]


def _sublists(item: Sexp, what: str) -> dict[str, list[Sexp]]:
    """``(key (k1 ..) (k2 ..))`` -> {k1: [...], k2: [...]}."""
    if isinstance(item, str):
        raise ProtocolError(f"{what}: expected a list", item)
    out: dict[str, list[Sexp]] = {}
    for sub in item[1:]:
        if isinstance(sub, str) or not sub or not isinstance(sub[0], str):
            raise ProtocolError(f"{what}: bad entry", dumps(sub))
        out[sub[0]] = sub
    return out


_VIEW_QUALITY = ("high", "low")
_SENSE_KEYS = frozenset(
    {"view_mode", "stamina", "speed", "head_angle", "kick", "dash", "turn", "say", "turn_neck", "catch"}
    | {"move", "change_view", "change_focus", "arm", "focus", "tackle", "collision", "foul", "focus_point"}
)
_VIEW_WIDTH = ("narrow", "normal", "wide")


def _parse_sense_body_generic(text: str) -> m.SenseBody:
    """Any protocol's sense_body (fields missing in old versions get their documented defaults/None)."""
    _check_finite(text)
    tree = read(text)
    if len(tree) < 2 or not isinstance(tree[1], str):
        raise ProtocolError("sense_body without time", text)
    time = int(tree[1])
    f: dict[str, list[Sexp]] = {}
    for item in tree[2:]:
        if isinstance(item, str) or not item or not isinstance(item[0], str):
            raise ProtocolError("sense_body: unexpected item", dumps(item))
        if item[0] in f:
            raise ProtocolError(f"sense_body: duplicate {item[0]}", text)
        if item[0] not in _SENSE_KEYS:
            raise ProtocolError(f"sense_body: unknown item {item[0]}", text)
        f[item[0]] = item
    for need in ("view_mode", "stamina", "speed", "head_angle", "kick", "dash", "turn", "say", "turn_neck"):
        if need not in f:
            raise ProtocolError(f"sense_body without {need}", text)
    quality, width = _atoms(f["view_mode"], 2, "sense_body view_mode")
    if quality not in _VIEW_QUALITY or width not in _VIEW_WIDTH:
        raise ProtocolError("sense_body: bad view_mode", dumps(f["view_mode"]))
    st = _atoms(f["stamina"], (2, 3), "sense_body stamina")
    sp = _atoms(f["speed"], (1, 2), "sense_body speed")

    def count(key: str, default: int | None = 0) -> int | None:
        return int(_atoms(f[key], 1, f"sense_body {key}")[0]) if key in f else default

    kw: dict[str, object] = {}
    if "arm" in f:
        arm = _sublists(f["arm"], "sense_body arm")
        kw["arm_movable"] = int(_atoms(arm["movable"], 1, "arm movable")[0])
        kw["arm_expires"] = int(_atoms(arm["expires"], 1, "arm expires")[0])
        tgt = _atoms(arm["target"], 2, "arm target")
        kw["arm_target_dist"], kw["arm_target_dir"] = float(tgt[0]), float(tgt[1])
        kw["arm_count"] = int(_atoms(arm["count"], 1, "arm count")[0])
    if "focus" in f:
        foc = _sublists(f["focus"], "sense_body focus")
        tgt = _atoms(foc["target"], (1, 2), "focus target")
        if tgt == ["none"]:
            kw["focus_target"] = None
        elif len(tgt) == 2 and tgt[0] in ("l", "r"):
            kw["focus_target"] = (tgt[0], int(tgt[1]))
        else:
            raise ProtocolError("sense_body: bad focus target", dumps(foc["target"]))
        kw["focus_count"] = int(_atoms(foc["count"], 1, "focus count")[0])
    if "tackle" in f:
        tck = _sublists(f["tackle"], "sense_body tackle")
        kw["tackle_expires"] = int(_atoms(tck["expires"], 1, "tackle expires")[0])
        kw["tackle_count"] = int(_atoms(tck["count"], 1, "tackle count")[0])
    if "collision" in f:
        col = f["collision"][1:]
        if col == ["none"]:
            kw["collision"] = _NO_COLLISION
        else:
            names = []
            for c in col:
                if isinstance(c, str) or len(c) != 1 or c[0] not in _COLLISIONS or c[0] in names:
                    raise ProtocolError("sense_body: bad collision", dumps(f["collision"]))
                names.append(c[0])
            kw["collision"] = frozenset(names)
    if "foul" in f:
        foul = _sublists(f["foul"], "sense_body foul")
        kw["foul_charged"] = int(_atoms(foul["charged"], 1, "foul charged")[0])
        card = _atoms(foul["card"], 1, "foul card")[0]
        if card not in ("none", "yellow", "red"):
            raise ProtocolError("sense_body: bad card", card)
        kw["foul_card"] = card
    if "focus_point" in f:
        fp = _atoms(f["focus_point"], 2, "sense_body focus_point")
        kw["focus_point_dist"], kw["focus_point_dir"] = float(fp[0]), float(fp[1])
    return m.SenseBody(
        time=time,
        view_quality=quality,
        view_width=width,
        stamina=float(st[0]),
        effort=float(st[1]),
        capacity=float(st[2]) if len(st) == 3 else None,
        speed_amount=float(sp[0]),
        speed_dir=float(sp[1]) if len(sp) == 2 else 0.0,
        head_angle=float(_atoms(f["head_angle"], 1, "sense_body head_angle")[0]),
        kick_count=count("kick"),  # type: ignore[arg-type]
        dash_count=count("dash"),  # type: ignore[arg-type]
        turn_count=count("turn"),  # type: ignore[arg-type]
        say_count=count("say"),  # type: ignore[arg-type]
        turn_neck_count=count("turn_neck"),  # type: ignore[arg-type]
        catch_count=count("catch"),  # type: ignore[arg-type]
        move_count=count("move"),  # type: ignore[arg-type]
        change_view_count=count("change_view"),  # type: ignore[arg-type]
        change_focus_count=count("change_focus", None),
        **kw,  # type: ignore[arg-type]
    )


# ------------------------------------------------------------------------------------------------------------
# hear
# ------------------------------------------------------------------------------------------------------------

_NAMED_SENDERS = frozenset({"referee", "self", "online_coach_left", "online_coach_right", "coach"})


_EVENT = re.compile(r"[A-Za-z0-9_]+")


def _message_part(raw: str, text: str, quoted_only: bool = False) -> tuple[str, bool]:
    """The message text of a hear (unquoted) and whether it was quoted.

    Unquoted text is accepted only as a referee event word or a balanced clang expression ``(...)``.
    """
    if not raw:
        raise ProtocolError("hear without a message", text)
    if raw[0] == '"':
        if len(raw) < 2 or raw[-1] != '"' or '"' in raw[1:-1]:
            raise ProtocolError("hear: badly quoted message", text)
        return raw[1:-1], True
    if quoted_only:
        raise ProtocolError("hear: player message not quoted", text)
    if _EVENT.fullmatch(raw):
        return raw, False
    if raw[0] == "(":
        read(raw)  # one balanced expression, else SexpError
        return raw, False
    raise ProtocolError("hear: unquoted message is neither an event word nor (clang)", text)


def _direction(raw: str) -> float:
    d = float(raw)
    if not -180.0 <= d <= 180.0:
        raise ProtocolError(f"hear: direction {raw} outside [-180, 180]", raw)
    return d


def _parse_hear(text: str) -> m.Hear:
    body = text[6:-1]
    time_s, _, rest = body.partition(" ")
    time = int(time_s)
    first, _, tail = rest.partition(" ")
    if first in _NAMED_SENDERS:
        msg, quoted = _message_part(tail, text, quoted_only=first == "self")
        return m.Hear(time, first, None, None, msg, quoted)
    if first == "our" or first == "opp":  # partial form, only the sender
        if first == "our":
            unum = int(tail)
            if not 1 <= unum <= 11:
                raise ProtocolError("hear: uniform number out of range", text)
            return m.Hear(time, "our", None, unum, None)
        if tail:
            raise ProtocolError("hear opp (partial) with arguments", text)
        return m.Hear(time, "opp", None, None, None)
    direction = _direction(first)
    who, _, tail2 = tail.partition(" ")
    if who == "our":
        unum_s, _, raw = tail2.partition(" ")
        unum = int(unum_s)
        if not 1 <= unum <= 11:
            raise ProtocolError("hear: uniform number out of range", text)
        msg, quoted = _message_part(raw, text, quoted_only=True)
        return m.Hear(time, "our", direction, unum, msg, quoted)
    if who == "opp":
        msg, quoted = _message_part(tail2, text, quoted_only=True)
        return m.Hear(time, "opp", direction, None, msg, quoted)
    msg, quoted = _message_part(tail, text, quoted_only=True)  # pre-v8: (hear T DIR "MSG")
    return m.Hear(time, "player", direction, None, msg, quoted)


# ------------------------------------------------------------------------------------------------------------
# parameter messages
# ------------------------------------------------------------------------------------------------------------

_PARAM_ITEM = re.compile(r'\(([A-Za-z_][A-Za-z0-9_\-]*) ("[^"]*"|[^\s()"]+)\)')
_INT = re.compile(r"[-+]?\d+")


def _value(raw: str) -> int | float | str:
    if raw[0] == '"':
        return raw[1:-1]
    if _INT.fullmatch(raw):
        return int(raw)
    try:
        return float(raw)
    except ValueError:
        return raw  # e.g. old protocols' bare words; kept verbatim


def _param_dict(text: str, head: str) -> dict[str, int | float | str]:
    body = text[len(head) + 1 : -1]
    items = _PARAM_ITEM.findall(body)
    leftover = _PARAM_ITEM.sub("", body).strip()
    if leftover:
        raise ProtocolError(f"{head[1:]}: unexpected text {leftover[:20]!r}", text)
    out: dict[str, int | float | str] = {}
    for k, v in items:
        if k in out:
            raise ProtocolError(f"{head}: duplicate parameter {k}", text)
        out[k] = _value(v)
    return out


def _parse_server_param(text: str) -> m.ServerParamMsg:
    return m.ServerParamMsg(_param_dict(text, "(server_param"))


def _parse_player_param(text: str) -> m.PlayerParamMsg:
    return m.PlayerParamMsg(_param_dict(text, "(player_param"))


def _parse_player_type(text: str) -> m.PlayerTypeMsg:
    params = _param_dict(text, "(player_type")
    ptype = params.pop("id", None)
    if not isinstance(ptype, int) or ptype < 0:
        raise ProtocolError("player_type without an integer id", text)
    return m.PlayerTypeMsg(ptype, params)


# ------------------------------------------------------------------------------------------------------------
# fullstate
# ------------------------------------------------------------------------------------------------------------

_FS_COUNT_NAMES = ("kick", "dash", "turn", "catch", "move", "turn_neck", "change_view", "say", "change_focus")


def _fs_player(item: list[Sexp], text: str) -> m.FullStatePlayer:
    name = item[0]
    if isinstance(name, str) or len(name) < 3 or name[0] != "p" or name[1] not in ("l", "r"):
        raise ProtocolError("fullstate: bad player name", dumps(item))
    side, unum = str(name[1]), int(str(name[2]))
    rest_name = [str(x) for x in name[3:]]
    goalie = bool(rest_name) and rest_name[0] == "g"
    if goalie:
        rest_name = rest_name[1:]
    if len(rest_name) > 1:
        raise ProtocolError("fullstate: bad player name", dumps(item))
    ptype = int(rest_name[0]) if rest_name else 0
    nums: list[float] = []
    lists: dict[str, list[str]] = {}
    marks: list[str] = []
    for x in item[1:]:
        if isinstance(x, str):
            if x in ("t", "k", "f", "r", "y"):
                marks.append(x)
            elif lists or marks:
                raise ProtocolError("fullstate: number after the player's lists", dumps(item))
            else:
                nums.append(float(x))
        else:
            if marks:
                raise ProtocolError("fullstate: list after the player's flags", dumps(item))
            lists[str(x[0])] = [str(a) for a in x[1:]]
    if len(nums) not in (6, 8):
        raise ProtocolError(f"fullstate player with {len(nums)} numbers (want 6 or 8)", dumps(item))
    st = lists.get("stamina")
    if st is None or len(st) not in (3, 4):
        raise ProtocolError("fullstate player without (stamina S E R [CAP])", dumps(item))
    fp = lists.get("focus_point")
    if fp is not None and len(fp) != 2:
        raise ProtocolError("fullstate: bad focus_point", dumps(item))
    state = "".join(c for c in marks if c in "tkf")
    card = "".join(c for c in marks if c in "ry")
    if len(state) > 1 or len(card) > 1:
        raise ProtocolError("fullstate: conflicting player flags", dumps(item))
    return m.FullStatePlayer(
        side, unum, goalie, ptype, nums[0], nums[1], nums[2], nums[3], nums[4], nums[5],
        nums[6] if len(nums) == 8 else None, nums[7] if len(nums) == 8 else None,
        float(fp[0]) if fp else None, float(fp[1]) if fp else None,
        float(st[0]), float(st[1]), float(st[2]), float(st[3]) if len(st) == 4 else None, state, card,
    )  # fmt: skip


def _parse_fullstate(text: str) -> m.FullState:
    _check_finite(text)
    tree = read(text)
    if len(tree) < 2 or not isinstance(tree[1], str):
        raise ProtocolError("fullstate without time", text)
    time = int(tree[1])
    pmode = quality = width = None
    counts: dict[str, int] = {}
    arm = None
    score = None
    ball = None
    players: list[m.FullStatePlayer] = []
    for item in tree[2:]:
        if isinstance(item, str) or not item:
            raise ProtocolError("fullstate: unexpected atom", text)
        key = item[0]
        if key == "pmode":
            pmode = _atoms(item, 1, "fullstate pmode")[0]
        elif key == "vmode":
            quality, width = _atoms(item, 2, "fullstate vmode")
        elif key == "count":
            vals = _atoms(item, (8, 9), "fullstate count")
            counts = {k: int(v) for k, v in zip(_FS_COUNT_NAMES, vals, strict=False)}
        elif key == "arm":
            a = _sublists(item, "fullstate arm")
            tgt = _atoms(a["target"], 2, "arm target")
            arm = (
                int(_atoms(a["movable"], 1, "arm movable")[0]),
                int(_atoms(a["expires"], 1, "arm expires")[0]),
                float(tgt[0]),
                float(tgt[1]),
                int(_atoms(a["count"], 1, "arm count")[0]),
            )
        elif key == "score":
            s = _atoms(item, 2, "fullstate score")
            score = (int(s[0]), int(s[1]))
        elif isinstance(key, list) and key == ["b"]:
            b = item[1:]
            if len(b) != 4 or not all(isinstance(x, str) for x in b):
                raise ProtocolError("fullstate: ball needs X Y VX VY", dumps(item))
            ball = (float(b[0]), float(b[1]), float(b[2]), float(b[3]))
        elif isinstance(key, list):
            players.append(_fs_player(item, text))
        else:
            raise ProtocolError(f"fullstate: unknown item {key!r}", text)
    if pmode is None or quality is None or width is None or score is None or ball is None:
        raise ProtocolError("fullstate without pmode, vmode, score or ball", text)
    return m.FullState(time, pmode, quality, width, counts, arm, score, ball, players)


# ------------------------------------------------------------------------------------------------------------
# small messages
# ------------------------------------------------------------------------------------------------------------


def _flat(text: str, what: str, n: int | tuple[int, ...]) -> list[str]:
    tree = read(text)
    return _atoms(tree, n, what)


def _parse_init(text: str) -> m.InitReply:
    side, unum, mode = _flat(text, "init", 3)
    if side not in ("l", "r"):
        raise ProtocolError("init: side must be l or r", text)
    u = int(unum)
    if not 1 <= u <= 11:
        raise ProtocolError("init: uniform number out of range", text)
    return m.InitReply(side, u, mode)


def _parse_reconnect(text: str) -> m.ReconnectReply:
    side, mode = _flat(text, "reconnect", 2)
    if side not in ("l", "r"):
        raise ProtocolError("reconnect: side must be l or r", text)
    return m.ReconnectReply(side, mode)


def _parse_change_player_type(text: str) -> m.ChangePlayerType:
    args = _flat(text, "change_player_type", (1, 2))
    return m.ChangePlayerType(int(args[0]), int(args[1]) if len(args) == 2 else None)


def _parse_score(text: str) -> m.Score:
    t, ours, theirs = _flat(text, "score", 3)
    return m.Score(int(t), int(ours), int(theirs))


def _parse_think(text: str) -> m.Think:
    _flat(text, "think", 0)
    return m.Think()


def _parse_ok(text: str) -> m.Ok:
    tree = read(text)
    if len(tree) < 2 or not isinstance(tree[1], str):
        raise ProtocolError("ok without a subject", text)
    return m.Ok(tree[1], tuple(dumps(a) for a in tree[2:]))


def _free_text(text: str, head: str) -> str:
    read(text)  # balanced?
    body = text[len(head) + 1 : -1].strip()
    if not body:
        raise ProtocolError(f"{head[1:]} without text", text)
    return body


def _parse_warning(text: str) -> m.Warning:
    return m.Warning(_free_text(text, "(warning"))


def _parse_error(text: str) -> m.Error:
    return m.Error(_free_text(text, "(error"))


_HANDLERS: dict[str, Callable[[str], m.Message]] = {
    "see": _parse_see,
    "sense_body": _parse_sense_body,
    "hear": _parse_hear,
    "fullstate": _parse_fullstate,
    "init": _parse_init,
    "reconnect": _parse_reconnect,
    "server_param": _parse_server_param,
    "player_param": _parse_player_param,
    "player_type": _parse_player_type,
    "change_player_type": _parse_change_player_type,
    "score": _parse_score,
    "think": _parse_think,
    "ok": _parse_ok,
    "warning": _parse_warning,
    "error": _parse_error,
}
_HEAD = re.compile(r"\(([a-z_]+)[ )]")


def parse(text: str) -> m.Message:
    """Parse one server datagram (trailing NULs/whitespace ignored) into its message record.

    Raises ProtocolError (a ValueError) with a one-line reason on anything malformed or unknown.
    """
    text = text.rstrip("\x00 \t\r\n")
    if not text.startswith("(") or not text.endswith(")"):
        raise ProtocolError("not a parenthesised message", text)
    head = _HEAD.match(text)
    if head is None:
        raise ProtocolError("message without a name", text)
    handler = _HANDLERS.get(head.group(1))
    if handler is None:
        raise ProtocolError(f"unknown message type {head.group(1)!r}", text)
    try:
        return handler(text)
    except ProtocolError as exc:
        if exc.text is text or not exc.text:
            raise
        raise ProtocolError(f"{head.group(1)}: {exc.reason} in {exc.text[:40]!r}", text) from None
    except SexpError as exc:
        raise ProtocolError(f"{head.group(1)}: {exc}", text) from None
    except (ValueError, IndexError, KeyError, TypeError, AttributeError) as exc:
        raise ProtocolError(f"malformed {head.group(1)} ({type(exc).__name__}: {exc})", text) from None


def parse_or_none(text: str, logger: logging.Logger | None = None) -> m.Message | None:
    """Like :func:`parse` but logs a warning and returns None on a malformed message."""
    try:
        return parse(text)
    except ProtocolError as exc:
        (logger or log).warning("dropped server message: %s", exc)
        return None
