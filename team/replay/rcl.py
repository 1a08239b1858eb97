"""Streaming reader for rcssserver text logs (.rcl): commands received per cycle and referee calls.

Each line is ``TIME,STOPPAGE<TAB>Recv TEAM_UNUM: (cmd)(cmd)...``, ``Recv TEAM_Coach: ...``,
``Recv Coach: ...`` (trainer) or ``(referee MODE)``. ``read_rcl`` yields one :class:`RclEntry` a line.
"""

from __future__ import annotations

import gzip
import logging
import re
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from team.replay.rcg import LogError, open_text

log = logging.getLogger(__name__)

_LINE_RE = re.compile(r"(\d+),(\d+)\t(.*)$", re.S)
_RECV_RE = re.compile(r"Recv (.+?): (.*)$", re.S)
_SIMPLE_CMD_RE = re.compile(r'\((?:[^()"]|"[^"]*")*\)')

PLAYER = "player"
COACH = "coach"  # online coach of a team
TRAINER = "trainer"  # the offline coach ("Recv Coach:")
REFEREE = "referee"


@dataclass(frozen=True)
class RclEntry:
    """One rcl line: cycle (time, stoppage), who (kind, team, unum) and the split commands.

    For referee lines ``kind == "referee"``, ``commands == ("(referee kick_off_l)",)`` and
    ``referee == "kick_off_l"``. ``unum`` is 0 for coaches, the trainer and the referee.
    """

    time: int
    stoppage: int
    kind: str
    team: str | None
    unum: int
    commands: tuple[str, ...]
    line: int
    referee: str | None = None

    def command_names(self) -> tuple[str, ...]:
        """First word of each command: ``("dash", "turn_neck", "done")``."""
        return tuple(c[1:].split(None, 1)[0].rstrip(")") if len(c) > 2 else "" for c in self.commands)


def split_commands(text: str) -> list[str] | None:
    """Split ``(a 1)(b (c 2))(say "x)(")`` into top-level commands; None when parentheses don't balance."""
    text = text.strip().rstrip("\x00").strip()
    parts = _SIMPLE_CMD_RE.findall(text)
    if "".join(parts) == text:
        return parts
    out: list[str] = []
    depth = 0
    start = -1
    quote = False
    for i, ch in enumerate(text):
        if quote:
            if ch == '"':
                quote = False
            continue
        if ch == '"':
            quote = True
        elif ch == "(":
            if depth == 0:
                start = i
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth < 0:
                return None
            if depth == 0:
                out.append(text[start:i + 1])
        elif depth == 0 and not ch.isspace():
            return None
    if depth != 0 or quote:
        return None
    return out


def parse_who(who: str) -> tuple[str, str | None, int]:
    """``HELIOS_A_7`` -> (player, HELIOS_A, 7); ``HELIOS_A_Coach`` -> (coach, ...); ``Coach`` -> trainer."""
    if who == "Coach":
        return TRAINER, None, 0
    team, sep, tail = who.rpartition("_")
    if sep and tail == "Coach":
        return COACH, team, 0
    if sep and tail.isdigit():
        return PLAYER, team, int(tail)
    raise ValueError(f"unknown sender {who!r}")


def read_rcl(path: str | Path, strict: bool = True) -> Iterator[RclEntry]:
    """Stream the entries of an rcl (plain or gzip). ``strict`` raises :class:`LogError` on a bad line."""
    p = Path(path)
    if not p.is_file():
        raise LogError(p, None, "no such file")
    with p.open("rb") as fh:
        compressed = fh.read(2) == b"\x1f\x8b"
    return _iter_rcl(p, compressed, strict)


def _iter_rcl(p: Path, compressed: bool, strict: bool) -> Iterator[RclEntry]:
    warnings = 0
    lineno = 0
    try:
        with open_text(p, compressed) as fh:
            for raw in fh:
                lineno += 1
                line = raw.rstrip("\r\n")
                if not line:
                    continue
                entry, reason = _parse_line(line, lineno)
                if entry is not None:
                    yield entry
                    continue
                if strict:
                    raise LogError(p, lineno, reason)
                warnings += 1
                if warnings <= 5:
                    log.warning("%s:%d: %s (skipped)", p, lineno, reason)
    except (EOFError, zlib.error, gzip.BadGzipFile) as exc:
        reason = "truncated gzip file" if isinstance(exc, EOFError) else f"corrupt gzip data ({exc})"
        if strict:
            raise LogError(p, None, reason) from None
        log.warning("%s: %s; stopped reading", p, reason)


def _parse_line(line: str, lineno: int) -> tuple[RclEntry | None, str]:
    m = _LINE_RE.match(line)
    if not m:
        if lineno == 1 and not line[:1].isdigit():
            return None, "not an rcl text log (expected 'TIME,STOPPAGE<TAB>...')"
        return None, f"malformed line {line[:50]!r}"
    t, s, rest = int(m.group(1)), int(m.group(2)), m.group(3)
    if rest.startswith("(referee "):
        mode = rest[9:].rstrip().rstrip(")").strip()
        return RclEntry(t, s, REFEREE, None, 0, (rest.strip(),), lineno, mode), ""
    r = _RECV_RE.match(rest)
    if not r:
        return None, f"malformed line {line[:50]!r}"
    try:
        kind, team, unum = parse_who(r.group(1))
    except ValueError as exc:
        return None, str(exc)
    cmds = split_commands(r.group(2))
    if cmds is None:
        return None, f"unbalanced command text {r.group(2)[:50]!r}"
    return RclEntry(t, s, kind, team, unum, tuple(cmds), lineno), ""
