"""Streaming reader for rcssserver game logs (.rcg): text ULG4/ULG5/ULG6 and the JSON log, plain or gzip.

``read_rcg(path)`` returns a :class:`GameLog` whose headers (server_param, player_param, player types) are
read at once; iterating it streams one :class:`ShowFrame` per ``show`` record without loading the file.
"""

from __future__ import annotations

import gzip
import io
import json
import logging
import math
import re
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

log = logging.getLogger(__name__)

N_SLOTS = 22
#: Columns of ``ShowFrame.floats`` (22, 15); absent values (no arm, no focus point) are NaN.
FLOAT_COLUMNS = (
    "x", "y", "vx", "vy", "body", "neck", "arm_x", "arm_y", "view_width",
    "focus_dist", "focus_dir", "stamina", "effort", "recovery", "capacity",
)
#: Command counters, in the order of the log's ``(c ...)`` list (ULG4/5 have no change_focus: -1).
COUNT_NAMES = (
    "kick", "dash", "turn", "catch", "move", "turn_neck", "change_view", "say", "tackle",
    "pointto", "attentionto", "change_focus",
)
#: Columns of ``ShowFrame.ints`` (22, 17): focus_side is 0 none, 1 left, 2 right.
INT_COLUMNS = ("type", "state", "view_high", "focus_side", "focus_unum", *COUNT_NAMES)
FCOL = {name: i for i, name in enumerate(FLOAT_COLUMNS)}
ICOL = {name: i for i, name in enumerate(INT_COLUMNS)}
X, Y, VX, VY, BODY, NECK = 0, 1, 2, 3, 4, 5
STAMINA, EFFORT, RECOVERY, CAPACITY = 11, 12, 13, 14
T_TYPE, T_STATE = 0, 1
C_KICK, C_DASH, C_TURN, C_CATCH, C_MOVE = 5, 6, 7, 8, 9
C_TACKLE = 5 + COUNT_NAMES.index("tackle")

# Player state bits (rcssserver types.h); see the protocol doc section 7.1.
STATE_STAND = 0x1
STATE_KICK = 0x2
STATE_KICK_FAULT = 0x4
STATE_GOALIE = 0x8
STATE_CATCH = 0x10
STATE_CATCH_FAULT = 0x20
STATE_BALL_COLLIDE = 0x400
STATE_PLAYER_COLLIDE = 0x800
STATE_TACKLE = 0x1000
STATE_TACKLE_FAULT = 0x2000
STATE_BACK_PASS = 0x4000
STATE_FREE_KICK_FAULT = 0x8000
STATE_POST_COLLIDE = 0x10000
STATE_FOUL_CHARGED = 0x20000
STATE_YELLOW_CARD = 0x40000
STATE_RED_CARD = 0x80000
STATE_ILLEGAL_DEFENSE = 0x100000

TEXT_VERSIONS = (4, 5, 6)
JSON_VERSION = -1
_GZIP_MAGIC = b"\x1f\x8b"


class LogError(ValueError):
    """A game/text log that cannot be read; the message is ``FILE:LINE: reason`` (or ``FILE: reason``)."""

    def __init__(self, path: str | Path, line: int | None, reason: str) -> None:
        self.path = str(path)
        self.line = line
        self.reason = reason
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {reason}")


def slot_index(side: str, unum: int) -> int:
    """Row of player (side 'l'/'r', unum 1..11) in the (22, ...) arrays: left 0..10, right 11..21."""
    return unum - 1 if side == "l" else 10 + unum


def side_sign(side: str) -> float:
    """+1 for the left side ("l"), -1 for the right: a side's own frame is the log's, the right's rotated by
    180 degrees (its x and y negated)."""
    return 1.0 if side == "l" else -1.0


def slot_player(index: int) -> tuple[str, int]:
    """Inverse of :func:`slot_index`: (side, unum) of row ``index``."""
    return ("l", index + 1) if index < 11 else ("r", index - 10)


@dataclass(frozen=True)
class PlayerState:
    """One player in one show, as plain values (built on demand from the frame's arrays)."""

    side: str
    unum: int
    type: int
    state: int
    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    stamina: float
    effort: float
    recovery: float
    capacity: float
    counts: tuple[int, ...]
    view_high: bool = True
    view_width: float = math.nan
    arm: tuple[float, float] | None = None
    focus: tuple[str, int] | None = None

    @property
    def enabled(self) -> bool:
        """True when the slot holds a connected player (state != 0)."""
        return self.state != 0


@dataclass
class ShowFrame:
    """One ``show`` record: the clock, play mode, teams, ball and the 22 player slots as numpy arrays.

    ``floats`` has shape (22, 15) with columns :data:`FLOAT_COLUMNS`, ``ints`` shape (22, 17) with
    columns :data:`INT_COLUMNS`; row ``slot_index(side, unum)``. Coordinates are absolute.
    ``stime`` counts repeated ``time`` values (0 for the first show of a cycle).
    """

    time: int
    stime: int
    playmode: str
    team_l: str | None
    team_r: str | None
    score_l: int
    score_r: int
    ball: tuple[float, float, float, float]
    floats: np.ndarray
    ints: np.ndarray
    line: int = 0
    penalties: tuple[int, int, int, int] | None = None

    @property
    def pos(self) -> np.ndarray:
        """Player positions, shape (22, 2)."""
        return self.floats[:, 0:2]

    @property
    def state(self) -> np.ndarray:
        """Player state bit sets, shape (22,)."""
        return self.ints[:, T_STATE]

    def player(self, index: int) -> PlayerState:
        """The player in row ``index`` (0..21) as a :class:`PlayerState`."""
        f = self.floats[index]
        i = self.ints[index]
        side, unum = slot_player(index)
        arm = None if math.isnan(f[6]) else (float(f[6]), float(f[7]))
        focus = None if i[3] == 0 else ("l" if i[3] == 1 else "r", int(i[4]))
        return PlayerState(
            side, unum, int(i[0]), int(i[1]), float(f[0]), float(f[1]), float(f[2]), float(f[3]),
            float(f[4]), float(f[5]), float(f[11]), float(f[12]), float(f[13]), float(f[14]),
            tuple(int(c) for c in i[5:]), bool(i[2]), float(f[8]), arm, focus,
        )

    def player_state(self, side: str, unum: int) -> PlayerState:
        """The player (side 'l'/'r', unum 1..11) as a :class:`PlayerState`."""
        return self.player(slot_index(side, unum))

    @property
    def players(self) -> tuple[PlayerState, ...]:
        """All 22 slots as :class:`PlayerState` (slow: prefer the arrays in loops)."""
        return tuple(self.player(i) for i in range(N_SLOTS))


@dataclass
class GameLog:
    """A game log opened for streaming: headers now, frames on iteration (each iteration re-reads the file).

    After a full iteration ``messages``, ``playmode_changes`` and ``team_changes`` hold the
    non-show records and ``warnings`` the number of skipped malformed records (lenient mode).
    """

    path: Path
    strict: bool = True
    version: int = 0
    compressed: bool = False
    server_param: dict[str, Any] = field(default_factory=dict)
    player_param: dict[str, Any] = field(default_factory=dict)
    player_types: dict[int, dict[str, Any]] = field(default_factory=dict)
    json_info: dict[str, Any] = field(default_factory=dict)
    messages: list[tuple[int, int, str]] = field(default_factory=list)
    playmode_changes: list[tuple[int, str]] = field(default_factory=list)
    team_changes: list[tuple[int, str | None, str | None, int, int]] = field(default_factory=list)
    warnings: int = 0

    def __iter__(self) -> Iterator[ShowFrame]:
        return self.frames()

    def frames(self) -> Iterator[ShowFrame]:
        """Stream the show frames from the start of the file."""
        self.messages.clear()
        self.playmode_changes.clear()
        self.team_changes.clear()
        self.warnings = 0
        parser = _JsonParser(self) if self.version == JSON_VERSION else _TextParser(self)
        return parser.run(header_only=False)

    def param(self, name: str, default: float) -> float:
        """A numeric server parameter (``default`` when the log has none)."""
        value = self.server_param.get(name, default)
        return float(value) if isinstance(value, int | float) else default


def read_rcg(path: str | Path, strict: bool = True) -> GameLog:
    """Open an rcg (ULG4/5/6 text or JSON, plain or gzip) and read its headers.

    Iterate the result for :class:`ShowFrame` s. ``strict`` raises :class:`LogError` on the first
    malformed record; otherwise malformed records are skipped and counted in ``GameLog.warnings``.
    """
    p = Path(path)
    if not p.exists():
        raise LogError(p, None, "no such file")
    if not p.is_file():
        raise LogError(p, None, "not a regular file")
    game = GameLog(path=p, strict=strict)
    with p.open("rb") as fh:
        head = fh.read(2)
    game.compressed = head == _GZIP_MAGIC
    first = _first_bytes(game)
    stripped = first.lstrip()
    if stripped.startswith(b"ULG"):
        tag = stripped[:4]
        if tag in (b"ULG4", b"ULG5", b"ULG6"):
            game.version = int(tag[3:4])
        elif len(tag) == 4 and tag[3] in (1, 2, 3):
            reason = f"binary rcg version {tag[3]} is not supported (use game_log_version 4, 5, 6 or -1)"
            raise LogError(p, 1, reason)
        else:
            shown = tag.decode("latin-1", "replace")
            reason = f"unsupported rcg version header {shown!r} (supported: ULG4, ULG5, ULG6, JSON)"
            raise LogError(p, 1, reason)
    elif stripped.startswith(b"["):
        game.version = JSON_VERSION
    else:
        shown = first[:20].decode("latin-1", "replace").strip()
        raise LogError(p, 1, f"not an rcg game log (starts with {shown!r})")
    parser = _JsonParser(game) if game.version == JSON_VERSION else _TextParser(game)
    for _ in parser.run(header_only=True):
        pass
    return game


def _first_bytes(game: GameLog) -> bytes:
    try:
        if game.compressed:
            with gzip.open(game.path, "rb") as fh:
                return fh.read(64)
        with game.path.open("rb") as fh:
            return fh.read(64)
    except (OSError, EOFError, zlib.error) as exc:
        raise LogError(game.path, None, f"cannot read gzip data: {exc}") from None


class _GunzipRaw(io.RawIOBase):
    """Raw stream of a gzip file's decompressed bytes that delivers everything before a truncation and
    only then raises EOFError (gzip.GzipFile may lose the last buffered part)."""

    CHUNK = 1 << 18

    def __init__(self, path: Path) -> None:
        self._fh = path.open("rb")
        self._z = zlib.decompressobj(wbits=31)
        self._pending = b""
        self._done = False

    def readable(self) -> bool:
        return True

    def readinto(self, b: Any) -> int:
        while not self._pending and not self._done:
            data = self._fh.read(self.CHUNK)
            if not data:
                if not self._z.eof:
                    self._done = True
                    raise EOFError("compressed file ended before the end-of-stream marker")
                self._done = True
                break
            self._pending = self._z.decompress(data)
            while self._z.eof and self._z.unused_data:  # concatenated gzip members
                rest = self._z.unused_data
                self._z = zlib.decompressobj(wbits=31)
                self._pending += self._z.decompress(rest)
        n = min(len(b), len(self._pending))
        b[:n] = self._pending[:n]
        self._pending = self._pending[n:]
        return n

    def close(self) -> None:
        self._fh.close()
        super().close()


def open_text(path: Path, compressed: bool) -> TextIO:
    """Open a plain or gzip text file for line iteration (UTF-8, undecodable bytes replaced)."""
    if compressed:
        return io.TextIOWrapper(io.BufferedReader(_GunzipRaw(path), 1 << 16), encoding="utf-8",
                                errors="replace")
    return path.open("r", encoding="utf-8", errors="replace", buffering=1 << 20)


# --------------------------------------------------------------------------------------------- parsing

_NUM = r"([-+.\deE]+|-?nan|-?inf)"
_INT = r"(-?\d+)"
_SHOW_RE = re.compile(r"\(show (\d+) \(\(b\) " + " ".join([_NUM] * 4) + r"\)")
_PLAYER_RE = re.compile(
    r"\(\(([lr]) (\d+)\) (\d+) (0x[0-9a-fA-F]+|\d+) "
    + " ".join([_NUM] * 6)
    + r"(?: " + _NUM + " " + _NUM + r")?"
    + r" \(v ([hl]) " + _NUM + r"\)"
    + r"(?: \(fp " + _NUM + " " + _NUM + r"\))?"
    + r" \(s " + _NUM + " " + _NUM + " " + _NUM + r"(?: " + _NUM + r")?\)"
    + r"(?: \(f ([lr]) (\d+)\))?"
    + r" \(c ((?:\d+ ?)+)\)\)"
)
_PARAM_RE = re.compile(r'\((\w+) ("(?:[^"\\]|\\.)*"|[^()\s]+)\)')
_PLAYMODE_RE = re.compile(r"\(playmode (\d+) (\w+)\)\s*$")
_TEAM_RE = re.compile(r"\(team (\d+) (\S+) (\S+) " + _INT + " " + _INT + r"((?: -?\d+){4})?\)\s*$")
_MSG_RE = re.compile(r'\(msg (\d+) (\d+) "(.*)"\)\s*$', re.S)
_NAN = "nan"
_FOCUS_SIDE = {"": "0", "l": "1", "r": "2"}


def parse_param_value(text: str) -> Any:
    """A header value: quoted string, int, or float (as the log wrote it)."""
    if text.startswith('"'):
        return text[1:-1]
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def parse_params(line: str) -> dict[str, Any]:
    """``(server_param (name value)...)`` -> dict of converted values."""
    return {m.group(1): parse_param_value(m.group(2)) for m in _PARAM_RE.finditer(line, line.find(" "))}


class _Base:
    """Shared state of the text and JSON parsers: current mode/teams, stoppage counting, warnings."""

    def __init__(self, game: GameLog) -> None:
        self.game = game
        self.playmode = "unknown"
        self.team_l: str | None = None
        self.team_r: str | None = None
        self.score_l = 0
        self.score_r = 0
        self.penalties: tuple[int, int, int, int] | None = None
        self.last_time = -1
        self.stime = 0
        self.seen_show = False

    def bad(self, line: int, reason: str) -> None:
        if self.game.strict:
            raise LogError(self.game.path, line, reason)
        self.game.warnings += 1
        if self.game.warnings <= 5:
            log.warning("%s:%d: %s (skipped)", self.game.path, line, reason)

    def broken_gzip(self, exc: Exception) -> None:
        """A truncated or corrupt gzip stream: LogError when strict, else a counted warning; stop reading."""
        game = self.game
        reason = "truncated gzip file" if isinstance(exc, EOFError) else f"corrupt gzip data ({exc})"
        if game.strict:
            raise LogError(game.path, None, reason) from None
        game.warnings += 1
        log.warning("%s: %s; stopped reading", game.path, reason)

    def count_stime(self, time: int) -> int:
        if time == self.last_time:
            self.stime += 1
        else:
            self.last_time = time
            self.stime = 0
        return self.stime

    def set_team(self, time: int, left: str | None, right: str | None, sl: int, sr: int) -> None:
        self.team_l, self.team_r, self.score_l, self.score_r = left, right, sl, sr
        self.game.team_changes.append((time, left, right, sl, sr))


class _TextParser(_Base):
    def run(self, header_only: bool) -> Iterator[ShowFrame]:
        game = self.game
        try:
            with open_text(game.path, game.compressed) as fh:
                lineno = 0
                for raw in fh:
                    lineno += 1
                    if raw.startswith("(show "):
                        if header_only:
                            return
                        frame = self.show(raw, lineno)
                        if frame is not None:
                            yield frame
                        continue
                    line = raw.strip()
                    if not line:
                        continue
                    if lineno == 1:
                        continue  # ULGn, checked by read_rcg
                    self.other(line, lineno, header_only)
        except (EOFError, zlib.error, gzip.BadGzipFile) as exc:
            if not header_only:
                self.broken_gzip(exc)
        except OSError as exc:
            raise LogError(game.path, None, f"cannot read: {exc}") from None

    def other(self, line: str, lineno: int, header_only: bool) -> None:
        game = self.game
        if line.startswith("(playmode "):
            m = _PLAYMODE_RE.match(line)
            if not m:
                self.bad(lineno, f"malformed playmode record {line[:60]!r}")
                return
            self.playmode = m.group(2)
            game.playmode_changes.append((int(m.group(1)), self.playmode))
        elif line.startswith("(team "):
            m = _TEAM_RE.match(line)
            if not m:
                self.bad(lineno, f"malformed team record {line[:60]!r}")
                return
            left = None if m.group(2) == "null" else m.group(2)
            right = None if m.group(3) == "null" else m.group(3)
            if m.group(6):
                a, b, c, d = (int(v) for v in m.group(6).split())
                self.penalties = (a, b, c, d)
            self.set_team(int(m.group(1)), left, right, int(m.group(4)), int(m.group(5)))
        elif line.startswith("(msg "):
            m = _MSG_RE.match(line)
            if not m:
                self.bad(lineno, f"malformed msg record {line[:60]!r}")
                return
            game.messages.append((int(m.group(1)), int(m.group(2)), m.group(3)))
        elif line.startswith("(server_param "):
            game.server_param = parse_params(line)
        elif line.startswith("(player_param "):
            game.player_param = parse_params(line)
        elif line.startswith("(player_type "):
            params = parse_params(line)
            if not isinstance(params.get("id"), int):
                self.bad(lineno, "player_type without an integer id")
                return
            game.player_types[params["id"]] = params
        else:
            self.bad(lineno, f"unknown record {line[:40]!r}")

    def show(self, line: str, lineno: int) -> ShowFrame | None:
        m = _SHOW_RE.match(line)
        if not m:
            self.bad(lineno, "malformed show record: bad time or ball")
            return None
        players = _PLAYER_RE.findall(line, m.end())
        if len(players) != N_SLOTS or line.count("((") != N_SLOTS + 1:
            what = "truncated" if not line.rstrip().endswith("))") else "malformed"
            self.bad(lineno, f"{what} show record: {len(players)} of {N_SLOTS} players readable")
            return None
        fl: list[str] = []
        it: list[str] = []
        order = []
        for r in players:
            order.append((0 if r[0] == "l" else 11) + int(r[1]) - 1)
            fl += (r[4], r[5], r[6], r[7], r[8], r[9], r[10] or _NAN, r[11] or _NAN, r[13],
                   r[14] or _NAN, r[15] or _NAN, r[16], r[17], r[18], r[19] or _NAN)
            counts = r[22].split()
            if len(counts) == 11:
                counts.append("-1")
            elif len(counts) != 12:
                self.bad(lineno, f"malformed show record: player {r[0]} {r[1]} has {len(counts)} counts")
                return None
            it += (r[2], str(int(r[3], 16)), "1" if r[12] == "h" else "0", _FOCUS_SIDE[r[20]], r[21] or "0")
            it += counts
        try:
            floats = np.array(fl, dtype=np.float64).reshape(N_SLOTS, len(FLOAT_COLUMNS))
            ints = np.array(it, dtype=np.int64).reshape(N_SLOTS, len(INT_COLUMNS))
            ball = (float(m.group(2)), float(m.group(3)), float(m.group(4)), float(m.group(5)))
        except ValueError as exc:
            self.bad(lineno, f"malformed show record: {exc}")
            return None
        if order != list(range(N_SLOTS)):
            if sorted(order) != list(range(N_SLOTS)):
                self.bad(lineno, "malformed show record: duplicate or invalid player slots")
                return None
            inv = np.argsort(order)
            floats, ints = floats[inv], ints[inv]
        t = int(m.group(1))
        return ShowFrame(t, self.count_stime(t), self.playmode, self.team_l, self.team_r, self.score_l,
                         self.score_r, ball, floats, ints, lineno, self.penalties)


class _JsonParser(_Base):
    CHUNK = 1 << 20

    def run(self, header_only: bool) -> Iterator[ShowFrame]:
        game = self.game
        dec = json.JSONDecoder(strict=False)  # the server may log raw control bytes inside msg strings
        try:
            fh = open_text(game.path, game.compressed)
        except OSError as exc:
            raise LogError(game.path, None, f"cannot read: {exc}") from None
        with fh:
            buf = ""
            pos = 0
            lineno = 1
            eof = False
            started = False
            try:
                while True:
                    # skip separators
                    while True:
                        n = len(buf)
                        while pos < n and buf[pos] in " \t\r\n,":
                            if buf[pos] == "\n":
                                lineno += 1
                            pos += 1
                        if pos < n or eof:
                            break
                        chunk = fh.read(self.CHUNK)
                        if not chunk:
                            eof = True
                        buf = buf[pos:] + chunk
                        pos = 0
                    if pos >= len(buf):
                        self.bad(lineno, "truncated JSON log: missing closing ']'")
                        return
                    ch = buf[pos]
                    if not started:
                        if ch != "[":
                            raise LogError(game.path, lineno, "JSON game log must be an array")
                        started = True
                        pos += 1
                        continue
                    if ch == "]":
                        return
                    try:
                        obj, end = dec.raw_decode(buf, pos)
                    except json.JSONDecodeError as exc:
                        if not eof:
                            chunk = fh.read(self.CHUNK)
                            if not chunk:
                                eof = True
                            buf = buf[pos:] + chunk
                            pos = 0
                            continue
                        nl = buf.find("\n", pos)
                        self.bad(lineno, f"malformed or truncated JSON record ({exc.msg})")
                        if nl < 0:
                            return
                        pos = nl
                        continue
                    line_of_obj = lineno
                    lineno += buf.count("\n", pos, end)
                    pos = end
                    if not isinstance(obj, dict) or len(obj) != 1:
                        self.bad(line_of_obj, "JSON record is not a one-key object")
                        continue
                    ((kind, body),) = obj.items()
                    if kind == "show":
                        if header_only:
                            return
                        frame = self.show(body, line_of_obj)
                        if frame is not None:
                            yield frame
                    else:
                        self.other(kind, body, line_of_obj)
            except (EOFError, zlib.error, gzip.BadGzipFile) as exc:
                if not header_only:
                    self.broken_gzip(exc)

    def other(self, kind: str, body: Any, lineno: int) -> None:
        game = self.game
        try:
            if kind == "playmode":
                self.playmode = str(body["mode"])
                game.playmode_changes.append((int(body["time"]), self.playmode))
            elif kind == "team":
                left, right = body.get("l", {}), body.get("r", {})
                if "pen_score" in left or "pen_score" in right:
                    self.penalties = (int(left.get("pen_score", 0)), int(left.get("pen_miss", 0)),
                                      int(right.get("pen_score", 0)), int(right.get("pen_miss", 0)))
                self.set_team(int(body["time"]), left.get("name"), right.get("name"),
                              int(left.get("score", 0)), int(right.get("score", 0)))
            elif kind == "msg":
                game.messages.append((int(body["time"]), int(body["board"]), str(body["message"])))
            elif kind == "server_param":
                game.server_param = dict(body)
            elif kind == "player_param":
                game.player_param = dict(body)
            elif kind == "player_type":
                game.player_types[int(body["id"])] = dict(body)
            elif kind in ("version", "timestamp"):
                game.json_info[kind] = body
            elif kind == "team_graphic":
                pass
            else:
                self.bad(lineno, f"unknown JSON record {kind!r}")
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            self.bad(lineno, f"malformed {kind} record ({exc!r})")

    def show(self, body: Any, lineno: int) -> ShowFrame | None:
        try:
            t = int(body["time"])
            b = body["ball"]
            ball = (float(b["x"]), float(b["y"]), float(b["vx"]), float(b["vy"]))
            plist = body["players"]
            if len(plist) != N_SLOTS:
                self.bad(lineno, f"malformed show record: {len(plist)} of {N_SLOTS} players")
                return None
            floats = np.full((N_SLOTS, len(FLOAT_COLUMNS)), np.nan)
            ints = np.zeros((N_SLOTS, len(INT_COLUMNS)), dtype=np.int64)
            seen = set()
            for p in plist:
                i = slot_index(p["side"], int(p["unum"]))
                if p["side"] not in ("l", "r") or not 0 <= i < N_SLOTS or i in seen:
                    raise ValueError(f"bad player slot {p.get('side')} {p.get('unum')}")
                seen.add(i)
                f = floats[i]
                f[0:6] = (p["x"], p["y"], p["vx"], p["vy"], p["body"], p["neck"])
                if "px" in p:
                    f[6:8] = (p["px"], p["py"])
                f[8] = p.get("vw", np.nan)
                if "fdist" in p:
                    f[9:11] = (p["fdist"], p["fdir"])
                f[11:15] = (p["stamina"], p["effort"], p["recovery"], p.get("capacity", np.nan))
                fside = p.get("fside")
                ints[i, 0:5] = (int(p["type"]), int(p["state"]), p.get("vq", "h") == "h",
                                1 if fside == "l" else 2 if fside == "r" else 0, int(p.get("fnum", 0)))
                ints[i, 5:] = [int(p.get(name, -1)) for name in COUNT_NAMES]
            stime = int(body.get("stime", 0))
        except (KeyError, TypeError, ValueError) as exc:
            self.bad(lineno, f"malformed show record ({exc!r})")
            return None
        self.count_stime(t)
        return ShowFrame(t, stime, self.playmode, self.team_l, self.team_r, self.score_l,
                         self.score_r, ball, floats, ints, lineno, self.penalties)
