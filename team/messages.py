"""Plain, immutable records of every rcssserver -> player message (protocol 19, older forms mapped onto them).

Units follow the server: metres, degrees, cycles. Directions in ``see`` are relative to the observer's head,
``hear`` directions and ``head_angle`` to its body (positive = clockwise on screen, +y down). Seen objects are
NamedTuples (cheap to build, indexable like tuples); messages are frozen slotted dataclasses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

# ----------------------------------------------------------------------------------------------------
# Objects inside a ``see``
# ----------------------------------------------------------------------------------------------------


class SeenFlag(NamedTuple):
    """A flag or goal: ``name`` is the short name without brackets, e.g. "f c t", "f r b 10", "g r".

    ``name`` is an interned string so the localiser can look up landmark coordinates with a dict.
    ``distchg`` (m/cycle, as printed: reported_dist * relative radial speed) and ``dirchg`` (deg/cycle) are
    None when the server left the velocity pair out (flag farther than ~20 m).
    """

    name: str
    dist: float
    dir: float
    distchg: float | None
    dirchg: float | None


class SeenLine(NamedTuple):
    """A field line ("l l", "l r", "l t", "l b"): distance along the central sight ray, direction (deg)."""

    name: str
    dist: float
    dir: float


class SeenBall(NamedTuple):
    """The ball: distance (m), direction (deg, head-relative), optional change terms (None when far)."""

    dist: float
    dir: float
    distchg: float | None
    dirchg: float | None


class SeenUnknown(NamedTuple):
    """An object inside ``visible_distance`` but outside the view cone: kind "F", "G", "B" or "P"."""

    kind: str
    dist: float
    dir: float


class SeenPlayer(NamedTuple):
    """A seen player. ``team`` is the unquoted team name (None for ``(p)``), ``unum`` None when not shown.

    ``body``/``head`` (deg) are the other player's body / body+neck minus my head angle; present only with
    the velocity pair. ``pointdir`` (deg) while it points; ``tackle`` = "t" flag, ``kick`` = "k" flag.
    """

    team: str | None
    unum: int | None
    goalie: bool
    dist: float
    dir: float
    distchg: float | None = None
    dirchg: float | None = None
    body: float | None = None
    head: float | None = None
    pointdir: float | None = None
    tackle: bool = False
    kick: bool = False


# ----------------------------------------------------------------------------------------------------
# Connection and parameter messages
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class InitReply:
    """``(init SIDE UNUM PLAYMODE)``: side "l"/"r", uniform number, current play mode."""

    side: str
    unum: int
    playmode: str


@dataclass(frozen=True, slots=True)
class ReconnectReply:
    """``(reconnect SIDE PLAYMODE)``: answer to a successful ``(reconnect TEAM UNUM)``."""

    side: str
    playmode: str


@dataclass(frozen=True, slots=True)
class ServerParamMsg:
    """``(server_param (name value)...)``: values are int, float or str (strings unquoted; booleans 0/1)."""

    params: dict[str, int | float | str]


@dataclass(frozen=True, slots=True)
class PlayerParamMsg:
    """``(player_param (name value)...)``: ranges that define the heterogeneous player types."""

    params: dict[str, int | float | str]


@dataclass(frozen=True, slots=True)
class PlayerTypeMsg:
    """``(player_type (id N)(name value)...)``: one heterogeneous type; ``params`` excludes ``id``."""

    id: int
    params: dict[str, int | float | str]


@dataclass(frozen=True, slots=True)
class ChangePlayerType:
    """``(change_player_type UNUM [TYPE])``: ``type`` is None for an opponent (its type is hidden)."""

    unum: int
    type: int | None


# ----------------------------------------------------------------------------------------------------
# Sensors
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class See:
    """``(see TIME OBJ*)``. Lists keep the server's order; see the Seen* tuples for the units."""

    time: int
    flags: list[SeenFlag] = field(default_factory=list)
    goals: list[SeenFlag] = field(default_factory=list)
    lines: list[SeenLine] = field(default_factory=list)
    ball: SeenBall | None = None
    players: list[SeenPlayer] = field(default_factory=list)
    unknown: list[SeenUnknown] = field(default_factory=list)


@dataclass(frozen=True, slots=True)
class SenseBody:
    """``(sense_body TIME ...)``; counts are executed commands. Fields absent in old protocols are None.

    speed_amount (m/cycle, rounded 0.01), speed_dir (deg rel. head, truncated), head_angle (neck rel. body,
    truncated). arm_* = cycles until a new pointto / cycles of pointing left / target (m, deg rel. head).
    focus_target = (side, unum) of the attentionto target or None. collision = set of "ball", "player",
    "post". foul_card = "none" | "yellow" | "red".
    focus_point_* = focus distance (m) and direction (deg rel. head).
    """

    time: int
    view_quality: str
    view_width: str
    stamina: float
    effort: float
    capacity: float | None
    speed_amount: float
    speed_dir: float
    head_angle: float
    kick_count: int
    dash_count: int
    turn_count: int
    say_count: int
    turn_neck_count: int
    catch_count: int = 0
    move_count: int = 0
    change_view_count: int = 0
    change_focus_count: int | None = None
    arm_movable: int = 0
    arm_expires: int = 0
    arm_target_dist: float = 0.0
    arm_target_dir: float = 0.0
    arm_count: int = 0
    focus_target: tuple[str, int] | None = None
    focus_count: int = 0
    tackle_expires: int = 0
    tackle_count: int = 0
    collision: frozenset[str] = frozenset()
    foul_charged: int = 0
    foul_card: str = "none"
    focus_point_dist: float | None = None
    focus_point_dir: float | None = None


@dataclass(frozen=True, slots=True)
class Hear:
    """``(hear TIME ...)``. sender: "referee", "self", "our", "opp", "online_coach_left",
    "online_coach_right" or "player" (pre-v7 form without a side).
    ``direction`` (deg rel. body) and ``unum`` only for players.
    ``message`` is unquoted; None for the partial form ``(hear T our UNUM)`` / ``(hear T opp)``.
    ``quoted`` tells a quoted referee/trainer "MSG" from an unquoted referee event like ``play_on``.
    """

    time: int
    sender: str
    direction: float | None
    unum: int | None
    message: str | None
    quoted: bool = False


class FullStatePlayer(NamedTuple):
    """One player in ``fullstate``: absolute pitch coordinates (even for the right team), degrees.

    neck is relative to the body; arm_dist/arm_dir while pointing; state = "t" tackle, "k" kicked,
    "f" fouled or ""; card = "y", "r" or "".
    """

    side: str
    unum: int
    goalie: bool
    type: int
    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    arm_dist: float | None
    arm_dir: float | None
    focus_point_dist: float | None
    focus_point_dir: float | None
    stamina: float
    effort: float
    recovery: float
    capacity: float | None
    state: str
    card: str


@dataclass(frozen=True, slots=True)
class FullState:
    """``(fullstate T ...)`` (only with server::fullstate_l/r=1): exact state, absolute coordinates.

    counts = dict kick, dash, turn, catch, move, turn_neck, change_view, say[, change_focus];
    arm = (movable, expires, target_dist, target_dir, count) of myself or None; score = (ours, theirs);
    ball = (x, y, vx, vy).
    """

    time: int
    pmode: str
    view_quality: str
    view_width: str
    counts: dict[str, int]
    arm: tuple[int, int, float, float, int] | None
    score: tuple[int, int]
    ball: tuple[float, float, float, float]
    players: list[FullStatePlayer]


# ----------------------------------------------------------------------------------------------------
# Small control messages
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Think:
    """``(think)``: synch mode, decide now and answer with ``(done)``."""


@dataclass(frozen=True, slots=True)
class Ok:
    """``(ok WHAT ARGS...)``, e.g. ``(ok synch_see)``, ``(ok compression 1)``; args as raw strings."""

    what: str
    args: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class Warning:  # shadows the builtin on purpose (the protocol's word); ServerWarning is an alias
    """``(warning TEXT)``, e.g. message_not_null_terminated, moving_to_opponent_field."""

    text: str


ServerWarning = Warning


@dataclass(frozen=True, slots=True)
class Error:
    """``(error TEXT)``, e.g. no_more_team, illegal_command_form, too_many_moves."""

    text: str


@dataclass(frozen=True, slots=True)
class Score:
    """``(score TIME OURS THEIRS)``: answer to ``(score)``."""

    time: int
    ours: int
    theirs: int


Message = (
    InitReply
    | ReconnectReply
    | ServerParamMsg
    | PlayerParamMsg
    | PlayerTypeMsg
    | ChangePlayerType
    | See
    | SenseBody
    | Hear
    | FullState
    | Think
    | Ok
    | Warning
    | Error
    | Score
)
"""Union of everything :func:`team.parse.parse` returns."""
