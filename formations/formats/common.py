"""Helpers shared by the format parsers: checked numbers, comment-skipping line cursor, role
normalisation (librcsc pair conventions -> mutual pairs + L/C/R sides) and final validation."""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from formations.model import (
    METHODS,
    N_PLAYERS,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PITCH_MARGIN,
    ROLE_SIDES,
    ROLE_TYPES,
    Formation,
    FormationError,
    Role,
    SBSPPlayer,
)

log = logging.getLogger(__name__)

#: librcsc's FormationData limits: fedit2 refuses files beyond these.
LIBRCSC_MAX_SAMPLES = 128
LIBRCSC_NEAR_DIST = 0.5
#: Balls closer than this are "the same ball position" (librcsc stores 0.01 m precision).
SAME_BALL_DIST = 0.005

LIBRCSC_METHODS = {"DelaunayTriangulation": "delaunay", "Static": "static"}
LIBRCSC_NAMES = {v: k for k, v in LIBRCSC_METHODS.items()}


def number(
    token: object, what: str, *, line: int | None = None, sample: int | None = None, player: int | None = None
) -> float:
    """``token`` as a finite float, else a FormationError naming ``what`` and the value."""
    if isinstance(token, bool) or token is None:
        raise FormationError(f"{what}: {token!r} is not a number", line=line, sample=sample, player=player)
    if isinstance(token, int | float):
        value = float(token)
    else:
        try:
            value = float(str(token).strip())
        except ValueError:
            raise FormationError(
                f"{what}: {token!r} is not a number", line=line, sample=sample, player=player
            ) from None
    if not math.isfinite(value):
        raise FormationError(
            f"{what}: {token!r} is not a finite number", line=line, sample=sample, player=player
        )
    return value


def integer(
    token: object, what: str, *, line: int | None = None, sample: int | None = None, player: int | None = None
) -> int:
    """``token`` as an int (a float with a fraction is refused), else a one-line FormationError."""
    if isinstance(token, bool):
        raise FormationError(f"{what}: {token!r} is not an integer", line=line, sample=sample, player=player)
    if isinstance(token, int):
        return token
    try:
        return int(str(token).strip())
    except ValueError:
        raise FormationError(
            f"{what}: {token!r} is not an integer", line=line, sample=sample, player=player
        ) from None


def is_comment(line: str) -> bool:
    """librcsc skips empty lines and lines starting with '#' or '//'."""
    s = line.strip()
    return not s or s.startswith("#") or s.startswith("//")


class Lines:
    """Cursor over the significant (non-comment) lines of a text, keeping 1-based line numbers."""

    def __init__(self, text: str) -> None:
        self.items = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines()) if not is_comment(ln)]
        self.pos = 0

    def peek(self) -> tuple[int, str] | None:
        """The next significant line without consuming it (None at the end)."""
        return self.items[self.pos] if self.pos < len(self.items) else None

    def next(self, expected: str) -> tuple[int, str]:
        """Consume the next significant line; at the end of the text say what was ``expected``."""
        if self.pos >= len(self.items):
            last = self.items[-1][0] if self.items else None
            raise FormationError(f"unexpected end of file, expected {expected}", line=last)
        item = self.items[self.pos]
        self.pos += 1
        return item

    def expect(self, literal: str) -> int:
        """Consume a line that must equal ``literal``; return its line number."""
        lineno, text = self.next(repr(literal))
        if text != literal:
            raise FormationError(f"expected {literal!r}, found {text[:60]!r}", line=lineno)
        return lineno


# --- roles -------------------------------------------------------------------------------------

_TYPE_WORDS = (
    ("G", ("goal", "keeper")),
    ("MF", ("half", "midfield")),
    ("DF", ("back", "sweeper", "stopper", "libero", "defen")),
    ("FW", ("forward", "wing", "striker", "attack", "centerforward", "top")),
)


def guess_type(name: str, unum: int) -> str:
    """Role type from a librcsc role name (v1/v2/Static files carry none): Goalie -> G, *Back -> DF..."""
    low = name.lower()
    for role_type, words in _TYPE_WORDS:
        if any(w in low for w in words):
            return role_type
    return "G" if unum == 1 else "MF"


def parse_type(token: str | None, name: str, unum: int, *, line: int | None = None) -> str:
    """A role type G/DF/MF/FW; librcsc's "Unknown"/"U" (Static files) or None -> guessed from the name."""
    if token is None or token in ("Unknown", "U", ""):
        return guess_type(name, unum)
    if token not in ROLE_TYPES:
        raise FormationError(
            f"role type {token!r} is not one of {'/'.join(ROLE_TYPES)}", line=line, player=unum
        )
    return token


@dataclass
class RawRole:
    """A role as a file states it, before pair/side normalisation."""

    unum: int
    name: str
    type: str
    pair: int  # raw librcsc value: -1, 0 or a uniform number
    side: str | None = None  # None when the format carries no side
    line: int | None = None


def normalise_roles(raw: Sequence[RawRole], players: np.ndarray) -> tuple[Role, ...]:
    """Turn librcsc pair conventions into mutual pairs (partner unum or 0) and fill missing sides.

    Conventions read: old (v1/v2/v3/CSV, old JSON) "-1 = I have a mirror, k = I mirror k", and new
    JSON "both name each other". A pair that does not point back is an error naming both players.
    Missing side: unpaired -> C (L for a lone -1); paired -> the "-1" player is L (librcsc's v3/CSV
    rule); when both name each other, the smaller mean y is L (y points down: L is y < 0), else lower unum.
    """
    if len(raw) != N_PLAYERS:
        raise FormationError(f"{len(raw)} roles, expected {N_PLAYERS}")
    by = {r.unum: r for r in raw}
    if sorted(by) != list(range(1, N_PLAYERS + 1)):
        missing = sorted(set(range(1, N_PLAYERS + 1)) - set(by))
        raise FormationError(f"roles must number 1..11 once each; missing {missing}")
    partner = dict.fromkeys(by, 0)
    for r in raw:
        k = r.pair
        if k < -1 or k > N_PLAYERS:
            raise FormationError(
                f"pair {k} is not -1, 0 or a uniform number 1..11", line=r.line, player=r.unum
            )
        if k == r.unum:
            raise FormationError(f"pair {k} names the player itself", line=r.line, player=r.unum)
        if k <= 0:
            continue
        back = by[k].pair
        if back > 0 and back != r.unum:
            raise FormationError(
                f"pair does not point back: player {r.unum} pairs with {k} but player {k} pairs with {back}",
                line=r.line,
                player=r.unum,
            )
        if back == 0:
            raise FormationError(
                f"pair does not point back: player {r.unum} pairs with {k} but player {k} has pair 0",
                line=r.line,
                player=r.unum,
            )
        if partner[k] not in (0, r.unum):
            raise FormationError(
                f"players {partner[k]} and {r.unum} both pair with player {k}", line=r.line, player=r.unum
            )
        partner[r.unum] = k
        partner[k] = r.unum

    mean_y = players[:, :, 1].mean(axis=0) if players.shape[0] else np.zeros(N_PLAYERS)
    sides: dict[int, str] = {}
    for r in raw:
        if r.side is not None:
            if r.side not in ROLE_SIDES:
                raise FormationError(f"side {r.side!r} is not one of L/C/R", line=r.line, player=r.unum)
            sides[r.unum] = r.side
    for r in raw:
        if r.unum in sides:
            continue
        k = partner[r.unum]
        if k == 0:  # librcsc reads a lone "-1" as side Left
            sides[r.unum] = "L" if r.pair == -1 else "C"
            continue
        if k in sides:
            sides[r.unum] = {"L": "R", "R": "L"}.get(sides[k], "C")
            continue
        dy = mean_y[r.unum - 1] - mean_y[k - 1]
        if r.pair == -1 or by[k].pair == -1:
            left = r.pair == -1
        elif abs(dy) > 0.01:
            left = dy < 0
        else:
            left = r.unum < k
        sides[r.unum] = "L" if left else "R"
    roles = []
    for r in raw:
        k = partner[r.unum]
        if k and {sides[r.unum], sides[k]} != {"L", "R"}:
            raise FormationError(
                f"paired players {r.unum} and {k} have sides {sides[r.unum]} and {sides[k]}; "
                "a pair needs one L and one R",
                line=r.line,
                player=r.unum,
            )
        roles.append(Role(unum=r.unum, name=r.name, type=r.type, side=sides[r.unum], pair=k))
    roles.sort(key=lambda x: x.unum)
    return tuple(roles)


def check_roles(roles: Sequence[Role]) -> None:
    """Validate already-normalised roles (our YAML, or a Formation about to be saved)."""
    if len(roles) != N_PLAYERS:
        raise FormationError(f"{len(roles)} roles, expected {N_PLAYERS}")
    for i, r in enumerate(roles, start=1):
        if r.unum != i:
            raise FormationError(f"role {i} has unum {r.unum}; roles must be listed 1..11 in order", player=i)
        if r.type not in ROLE_TYPES:
            raise FormationError(f"role type {r.type!r} is not one of {'/'.join(ROLE_TYPES)}", player=i)
        if r.side not in ROLE_SIDES:
            raise FormationError(f"side {r.side!r} is not one of L/C/R", player=i)
        if not r.name or any(c.isspace() for c in r.name):
            raise FormationError(
                f"role name {r.name!r} must be one word (librcsc files are space separated)", player=i
            )
        if r.pair:
            if not 1 <= r.pair <= N_PLAYERS or r.pair == i:
                raise FormationError(f"pair {r.pair} is not another uniform number 1..11", player=i)
            back = roles[r.pair - 1].pair
            if back != i:
                raise FormationError(
                    f"pair does not point back: player {i} pairs with {r.pair} but player {r.pair} "
                    f"pairs with {back}",
                    player=i,
                )
            if {r.side, roles[r.pair - 1].side} != {"L", "R"}:
                raise FormationError(
                    f"paired players {i} and {r.pair} have sides {r.side} and {roles[r.pair - 1].side}; "
                    "a pair needs one L and one R",
                    player=i,
                )


# --- samples -----------------------------------------------------------------------------------


def check_point(
    x: float,
    y: float,
    what: str,
    *,
    sample: int | None = None,
    player: int | None = None,
    line: int | None = None,
) -> None:
    """Reject coordinates farther than PITCH_MARGIN outside the pitch (a typo, or a wrong unit/frame)."""
    lim_x = PITCH_HALF_LENGTH + PITCH_MARGIN
    lim_y = PITCH_HALF_WIDTH + PITCH_MARGIN
    if abs(x) > lim_x or abs(y) > lim_y:
        raise FormationError(
            f"{what} ({x:g}, {y:g}) lies outside the pitch (allowed |x| <= {lim_x:g}, |y| <= {lim_y:g})",
            line=line,
            sample=sample,
            player=player,
        )


def check_samples(balls: np.ndarray, players: np.ndarray, lines: Sequence[int | None] | None = None) -> None:
    """Shapes and the pitch-margin check for every ball and player coordinate."""
    if balls.ndim != 2 or balls.shape[1] != 2 or players.shape != (balls.shape[0], N_PLAYERS, 2):
        raise FormationError(f"bad sample arrays: balls {balls.shape}, players {players.shape}")
    for i in range(balls.shape[0]):
        ln = lines[i] if lines is not None else None
        check_point(float(balls[i, 0]), float(balls[i, 1]), "ball", sample=i, line=ln)
        for j in range(N_PLAYERS):
            check_point(
                float(players[i, j, 0]), float(players[i, j, 1]), "position", sample=i, player=j + 1, line=ln
            )


def drop_duplicate_balls(
    balls: np.ndarray, players: np.ndarray, lines: Sequence[int | None] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Samples sharing one ball position: identical copies are dropped (logged), differing ones refused.

    librcsc refuses any two balls closer than 0.5 m; we only refuse true contradictions, since the
    triangulation cannot hold two answers for one ball position.
    """
    keep: list[int] = []
    for i in range(balls.shape[0]):
        dup = None
        for j in keep:
            if float(np.hypot(*(balls[i] - balls[j]))) < SAME_BALL_DIST:
                dup = j
                break
        if dup is None:
            keep.append(i)
            continue
        if np.max(np.abs(players[i] - players[dup])) > SAME_BALL_DIST:
            ln = lines[i] if lines is not None else None
            raise FormationError(
                f"same ball position ({balls[i, 0]:g}, {balls[i, 1]:g}) as sample {dup} but different "
                "player positions",
                sample=i,
                line=ln,
            )
        log.warning(
            "sample %d repeats sample %d (ball %.2f, %.2f); dropped", i, dup, balls[i, 0], balls[i, 1]
        )
    if len(keep) == balls.shape[0]:
        return balls, players
    return balls[keep], players[keep]


def check_method(method: str, *, line: int | None = None) -> str:
    """``method`` if it is one of ours, else a one-line error listing the known ones."""
    if method not in METHODS:
        raise FormationError(f"unknown method {method!r}; known methods: {', '.join(METHODS)}", line=line)
    return method


def librcsc_method(name: str, *, line: int | None = None) -> str:
    """Map librcsc's method name (DelaunayTriangulation / Static) to ours."""
    if name not in LIBRCSC_METHODS:
        raise FormationError(
            f"unknown method {name!r}; librcsc files use {' or '.join(LIBRCSC_METHODS)}", line=line
        )
    return LIBRCSC_METHODS[name]


def build(
    name: str,
    method: str,
    roles: tuple[Role, ...],
    balls: np.ndarray,
    players: np.ndarray,
    *,
    sbsp: tuple[SBSPPlayer, ...] | None = None,
    options: dict | None = None,
    source: str | None = None,
    lines: Sequence[int | None] | None = None,
) -> Formation:
    """Validate and assemble a Formation (shared last step of every parser)."""
    check_method(method)
    balls = np.asarray(balls, dtype=float).reshape(-1, 2)
    players = np.asarray(players, dtype=float).reshape(-1, N_PLAYERS, 2)
    check_samples(balls, players, lines)
    balls, players = drop_duplicate_balls(balls, players, lines)
    check_roles(roles)
    if method in ("delaunay", "ngnet") and balls.shape[0] == 0:
        raise FormationError(f"method {method} needs at least one sample")
    if method == "static" and balls.shape[0] != 1:
        raise FormationError(f"a static formation has exactly one sample, found {balls.shape[0]}")
    if method == "sbsp" and sbsp is None:
        raise FormationError("method sbsp needs per-player 'sbsp' parameters")
    return Formation(
        name=name,
        method=method,
        roles=roles,
        balls=balls,
        players=players,
        sbsp=sbsp,
        options=dict(options or {}),
        source=source,
    )


def check_librcsc_writable(formation: Formation, fmt: str) -> None:
    """Refuse what fedit2 / librcsc would not open: other methods, >128 samples, balls < 0.5 m apart."""
    if formation.method not in LIBRCSC_NAMES:
        raise FormationError(
            f"method {formation.method} cannot be written as librcsc {fmt} (only delaunay and static); "
            "save it as yaml"
        )
    n = formation.n_samples
    if n > LIBRCSC_MAX_SAMPLES:
        raise FormationError(f"{n} samples; librcsc accepts at most {LIBRCSC_MAX_SAMPLES}")
    if formation.method == "static" and n != 1:
        raise FormationError(f"a static formation has exactly one sample, found {n}")
    b = np.round(formation.balls, 2)
    for i in range(n):
        d = np.hypot(b[:i, 0] - b[i, 0], b[:i, 1] - b[i, 1])
        close = np.nonzero(d < LIBRCSC_NEAR_DIST)[0]
        if close.size:
            raise FormationError(
                f"ball ({b[i, 0]:g}, {b[i, 1]:g}) is {d[close[0]]:.2f} m from sample {close[0]}; "
                f"librcsc refuses samples closer than {LIBRCSC_NEAR_DIST} m",
                sample=i,
            )
    check_roles(formation.roles)


def fmt_coord(v: float) -> str:
    """A coordinate at librcsc's 0.01 m precision in the shortest form ("-0.72", "54.5", "-50")."""
    s = f"{round(float(v), 2):.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s
