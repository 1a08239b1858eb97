"""librcsc's text formats "Formation DelaunayTriangulation" v1 (no version), 2 and 3; v3 writer.

v1: a roles line of 11 "name pair" tokens, then one line per sample of 24 numbers (ball x y, then
players 1..11 x y) and a closing "End". v2/v3: "Begin Roles" .. "End Roles" (v2 "unum name pair",
v3 "unum type name pair marker setplay_marker"), "Begin Samples 2 <n>", per sample "----- i -----",
"Ball x y" and 11 lines "unum x y", then "End Samples" and "End".
"""

from __future__ import annotations

import re

import numpy as np

from formations.formats.common import (
    LIBRCSC_NAMES,
    Lines,
    RawRole,
    build,
    check_librcsc_writable,
    check_point,
    fmt_coord,
    integer,
    librcsc_method,
    normalise_roles,
    number,
    parse_type,
)
from formations.model import N_PLAYERS, Formation, FormationError

_INDEX = re.compile(r"^-+\s*(\S+)\s*-+$")


def _header(lines: Lines, version: int | None) -> str:
    lineno, text = lines.next("'Formation <Method> <version>'")
    parts = text.split()
    if len(parts) < 2 or parts[0] != "Formation":
        raise FormationError(f"expected 'Formation <Method>', found {text[:60]!r}", line=lineno)
    if version is not None and (len(parts) < 3 or parts[2] != str(version)):
        raise FormationError(f"expected format version {version} in {text[:60]!r}", line=lineno)
    return librcsc_method(parts[1], line=lineno)


def _point(
    tokens: list[str], i: int, what: str, *, line: int, sample: int, player: int | None
) -> list[float]:
    """(x, y) from two tokens, checked as numbers and against the pitch margin at their own line."""
    x = number(tokens[i], f"{what} x", line=line, sample=sample, player=player)
    y = number(tokens[i + 1], f"{what} y", line=line, sample=sample, player=player)
    check_point(x, y, what, line=line, sample=sample, player=player)
    return [x, y]


def parse_v1(text: str, name: str, source: str | None = None) -> Formation:
    """Parse the headerless-version v1 text format (which librcsc itself misroutes to v2)."""
    lines = Lines(text)
    method = _header(lines, None)
    lineno, roles_line = lines.next("the roles line (11 'name pair' pairs)")
    tokens = roles_line.split()
    if len(tokens) != 2 * N_PLAYERS:
        raise FormationError(
            f"roles line has {len(tokens)} fields, expected {2 * N_PLAYERS} ('name pair' for 11 players)",
            line=lineno,
        )
    raw = []
    for k in range(N_PLAYERS):
        unum = k + 1
        role_name = tokens[2 * k]
        pair = integer(tokens[2 * k + 1], "pair", line=lineno, player=unum)
        raw.append(RawRole(unum, role_name, parse_type(None, role_name, unum), pair, None, lineno))
    balls, players, where = [], [], []
    while True:
        lineno, row = lines.next("a sample line or 'End'")
        if row == "End":
            break
        values = row.split()
        idx = len(balls)
        if len(values) != 2 + 2 * N_PLAYERS:
            n = (len(values) - 2) / 2
            raise FormationError(
                f"{len(values)} numbers ({n:g} players), expected {2 + 2 * N_PLAYERS} (ball + 11 players)",
                line=lineno,
                sample=idx,
            )
        balls.append(_point(values, 0, "ball", line=lineno, sample=idx, player=None))
        players.append(
            [
                _point(values, 2 + 2 * j, "position", line=lineno, sample=idx, player=j + 1)
                for j in range(N_PLAYERS)
            ]
        )
        where.append(lineno)
    b = np.array(balls, dtype=float).reshape(-1, 2)
    p = np.array(players, dtype=float).reshape(-1, N_PLAYERS, 2)
    roles = normalise_roles(raw, p)
    return build(name, method, roles, b, p, source=source, lines=where)


def _roles_v2v3(lines: Lines, version: int) -> list[RawRole]:
    lines.expect("Begin Roles")
    raw = []
    for unum in range(1, N_PLAYERS + 1):
        lineno, text = lines.next(f"the role line of player {unum}")
        tokens = text.split()
        want = 3 if version == 2 else 6
        layout = "unum name pair" if version == 2 else "unum type name pair marker setplay_marker"
        if len(tokens) != want:
            raise FormationError(
                f"role line {text[:60]!r} has {len(tokens)} fields, expected {want} ({layout})",
                line=lineno,
                player=unum,
            )
        read = integer(tokens[0], "role number", line=lineno, player=unum)
        if read != unum:
            raise FormationError(f"role line numbered {read}, expected {unum}", line=lineno, player=unum)
        if version == 2:
            role_name, pair_tok, role_type = tokens[1], tokens[2], None
        else:
            role_type, role_name, pair_tok = tokens[1], tokens[2], tokens[3]
        pair = integer(pair_tok, "pair", line=lineno, player=unum)
        raw.append(
            RawRole(unum, role_name, parse_type(role_type, role_name, unum, line=lineno), pair, None, lineno)
        )
    lines.expect("End Roles")
    return raw


def _samples_v2v3(lines: Lines) -> tuple[np.ndarray, np.ndarray, list[int]]:
    lineno, text = lines.next("'Begin Samples 2 <count>'")
    tokens = text.split()
    if len(tokens) != 4 or tokens[:2] != ["Begin", "Samples"]:
        raise FormationError(f"expected 'Begin Samples 2 <count>', found {text[:60]!r}", line=lineno)
    if tokens[2] != "2":
        raise FormationError(f"unsupported sample data version {tokens[2]!r} (expected 2)", line=lineno)
    count = integer(tokens[3], "sample count", line=lineno)
    if count < 0:
        raise FormationError(f"sample count {count} is negative", line=lineno)
    balls, players, where = [], [], []
    for idx in range(count):
        lineno, text = lines.next(f"'----- {idx} -----' (the header says {count} samples)")
        m = _INDEX.match(text)
        if text == "End Samples":
            raise FormationError(
                f"'End Samples' after {idx} samples, but the header says {count}", line=lineno
            )
        if not m or integer(m.group(1), "sample index", line=lineno, sample=idx) != idx:
            raise FormationError(
                f"expected '----- {idx} -----', found {text[:60]!r}", line=lineno, sample=idx
            )
        where.append(lineno)
        lineno, text = lines.next(f"'Ball x y' of sample {idx}")
        tokens = text.split()
        if len(tokens) != 3 or tokens[0] != "Ball":
            raise FormationError(f"expected 'Ball x y', found {text[:60]!r}", line=lineno, sample=idx)
        balls.append(_point(tokens, 1, "ball", line=lineno, sample=idx, player=None))
        row = []
        for unum in range(1, N_PLAYERS + 1):
            lineno, text = lines.next(f"player {unum} of sample {idx}")
            tokens = text.split()
            if tokens and not tokens[0].lstrip("-").isdigit():
                raise FormationError(
                    f"sample has {unum - 1} players, expected {N_PLAYERS} (found {text[:40]!r})",
                    line=lineno,
                    sample=idx,
                    player=unum,
                )
            if len(tokens) != 3:
                raise FormationError(
                    f"player line {text[:60]!r} has {len(tokens)} fields, expected 3 (unum x y)",
                    line=lineno,
                    sample=idx,
                    player=unum,
                )
            read = integer(tokens[0], "player number", line=lineno, sample=idx, player=unum)
            if read != unum:
                raise FormationError(
                    f"player line numbered {read}, expected {unum}", line=lineno, sample=idx, player=unum
                )
            row.append(_point(tokens, 1, "position", line=lineno, sample=idx, player=unum))
        players.append(row)
    lineno, text = lines.next("'End Samples'")
    if text != "End Samples":
        if _INDEX.match(text):
            raise FormationError(
                f"more samples than the {count} the 'Begin Samples' header says", line=lineno
            )
        raise FormationError(f"expected 'End Samples', found {text[:60]!r}", line=lineno)
    b = np.array(balls, dtype=float).reshape(-1, 2)
    p = np.array(players, dtype=float).reshape(-1, N_PLAYERS, 2)
    return b, p, where


def _parse_v2v3(text: str, version: int, name: str, source: str | None) -> Formation:
    lines = Lines(text)
    method = _header(lines, version)
    raw = _roles_v2v3(lines, version)
    balls, players, where = _samples_v2v3(lines)
    nxt = lines.peek()
    if nxt is not None:  # librcsc v3 wants a final "End"; accept its absence, refuse anything else
        lineno, tail = lines.next("'End'")
        if tail != "End" or lines.peek() is not None:
            raise FormationError(f"unexpected text after the samples: {tail[:60]!r}", line=lineno)
    roles = normalise_roles(raw, players)
    return build(name, method, roles, balls, players, source=source, lines=where)


def parse_v2(text: str, name: str, source: str | None = None) -> Formation:
    """Parse "Formation DelaunayTriangulation 2" (roles without types)."""
    return _parse_v2v3(text, 2, name, source)


def parse_v3(text: str, name: str, source: str | None = None) -> Formation:
    """Parse "Formation DelaunayTriangulation 3" (roles with type and marker columns)."""
    return _parse_v2v3(text, 3, name, source)


def write_v3(formation: Formation) -> str:
    """The v3 text librcsc's FormationParserV3 (fedit2 before JSON) reads; pairs in its -1/k convention."""
    check_librcsc_writable(formation, "v3")
    if formation.method != "delaunay":
        raise FormationError(f"v3 holds DelaunayTriangulation only, not {formation.method}; use json or yaml")
    out = [
        f"# {formation.name} (written by Delaunay FC)",
        f"Formation {LIBRCSC_NAMES[formation.method]} 3",
        "Begin Roles",
        "# unum  type  name  reference_unum  marker setplay_marker",
    ]
    for r in formation.roles:
        # librcsc derives the side from this column: -1 -> L, k -> R, 0 -> C (a lone R reads as C)
        ref = (-1 if r.side == "L" else r.pair) if r.pair or r.side == "L" else 0
        out.append(f"{r.unum} {r.type:<2} {r.name} {ref} x x")
    out.append("End Roles")
    out.append(f"Begin Samples 2 {formation.n_samples}")
    for i in range(formation.n_samples):
        out.append(f"----- {i} -----")
        out.append(f"Ball {fmt_coord(formation.balls[i, 0])} {fmt_coord(formation.balls[i, 1])}")
        for j in range(N_PLAYERS):
            out.append(
                f"{j + 1} {fmt_coord(formation.players[i, j, 0])} {fmt_coord(formation.players[i, j, 1])}"
            )
    out += ["End Samples", "End", ""]
    return "\n".join(out)
