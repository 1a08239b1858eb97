"""librcsc's CSV formation format (FormationParserCSV), DelaunayTriangulation and Static.

DT: Method, RoleNumber, RoleName, RoleType, SymmetryNumber (-1/0/k), Marker, SetplayMarker,
SampleData, "Size,<n>", an "idx,ballX,..." header and n rows "i,bx,by,x1,y1,...,x11,y11".
Static: Method, RoleNumber, RoleName, then "Position,x1,y1,...,x11,y11" (ball at the centre).
"""

from __future__ import annotations

import numpy as np

from formations.formats.common import (
    Lines,
    RawRole,
    build,
    integer,
    librcsc_method,
    normalise_roles,
    number,
    parse_type,
)
from formations.model import N_PLAYERS, Formation, FormationError


def _row(lines: Lines, tag: str, n: int | None = N_PLAYERS) -> tuple[int, list[str]]:
    lineno, text = lines.next(f"the {tag!r} line")
    cells = [c.strip() for c in text.split(",")]
    if cells[0] != tag:
        raise FormationError(f"expected a {tag!r} line, found {text[:60]!r}", line=lineno)
    if n is not None and len(cells) - 1 != n:
        raise FormationError(f"{tag!r} line has {len(cells) - 1} values, expected {n}", line=lineno)
    return lineno, cells[1:]


def _points(cells: list[str], lineno: int, sample: int) -> list[list[float]]:
    """11 (x, y) from 22 cells."""
    if len(cells) != 2 * N_PLAYERS:
        raise FormationError(
            f"{len(cells)} coordinates ({len(cells) / 2:g} players), expected {2 * N_PLAYERS} (11 players)",
            line=lineno,
            sample=sample,
        )
    return [
        [
            number(cells[2 * j], "position x", line=lineno, sample=sample, player=j + 1),
            number(cells[2 * j + 1], "position y", line=lineno, sample=sample, player=j + 1),
        ]
        for j in range(N_PLAYERS)
    ]


def parse_csv(text: str, name: str, source: str | None = None) -> Formation:
    """Parse librcsc CSV (DT or Static)."""
    lines = Lines(text)
    lineno, (method_name,) = _row(lines, "Method", 1)
    method = librcsc_method(method_name, line=lineno)
    _, numbers = _row(lines, "RoleNumber")
    for k, cell in enumerate(numbers):
        if integer(cell, "role number", line=lineno) != k + 1:
            raise FormationError(f"RoleNumber lists {cell!r} at position {k + 1}", line=lineno)
    name_line, names = _row(lines, "RoleName")
    if method == "static":
        pos_line, cells = _row(lines, "Position", None)
        players = np.array([_points(cells, pos_line, 0)], dtype=float)
        raw = [
            RawRole(u, names[u - 1], parse_type(None, names[u - 1], u), 0, "C", name_line)
            for u in range(1, N_PLAYERS + 1)
        ]
        roles = normalise_roles(raw, players)
        return build(name, method, roles, np.zeros((1, 2)), players, source=source, lines=[pos_line])
    type_line, types = _row(lines, "RoleType")
    pair_line, pairs = _row(lines, "SymmetryNumber")
    _row(lines, "Marker")
    _row(lines, "SetplayMarker")
    lines.expect("SampleData")
    size_line, (size_cell,) = _row(lines, "Size", 1)
    size = integer(size_cell, "Size", line=size_line)
    lineno, header = lines.next("the 'idx,ballX,ballY,...' header")
    if not header.startswith("idx"):
        raise FormationError(f"expected the 'idx,ballX,ballY,...' header, found {header[:60]!r}", line=lineno)
    raw = []
    for u in range(1, N_PLAYERS + 1):
        role_name = names[u - 1]
        raw.append(
            RawRole(
                u,
                role_name,
                parse_type(types[u - 1], role_name, u, line=type_line),
                integer(pairs[u - 1], "SymmetryNumber", line=pair_line, player=u),
                None,
                pair_line,
            )
        )
    balls, players_list, where = [], [], []
    for i in range(size):
        lineno, text = lines.next(f"sample row {i} (Size says {size})")
        cells = [c.strip() for c in text.split(",")]
        if integer(cells[0], "sample index", line=lineno, sample=i) != i:
            raise FormationError(
                f"sample row starts with index {cells[0]!r}, expected {i}", line=lineno, sample=i
            )
        if len(cells) < 3:
            raise FormationError("sample row has no ball position", line=lineno, sample=i)
        balls.append(
            [
                number(cells[1], "ball x", line=lineno, sample=i),
                number(cells[2], "ball y", line=lineno, sample=i),
            ]
        )
        players_list.append(_points(cells[3:], lineno, i))
        where.append(lineno)
    tail = lines.peek()
    if tail is not None:
        raise FormationError(f"more rows than Size={size}: {tail[1][:60]!r}", line=tail[0])
    b = np.array(balls, dtype=float).reshape(-1, 2)
    p = np.array(players_list, dtype=float).reshape(-1, N_PLAYERS, 2)
    roles = normalise_roles(raw, p)
    return build(name, method, roles, b, p, source=source, lines=where)
