"""librcsc's old "Formation Static" text format: a header, then 11 lines "unum name x y"."""

from __future__ import annotations

import numpy as np

from formations.formats.common import (
    Lines,
    RawRole,
    build,
    check_librcsc_writable,
    fmt_coord,
    integer,
    normalise_roles,
    number,
    parse_type,
)
from formations.model import N_PLAYERS, Formation, FormationError


def parse_static(text: str, name: str, source: str | None = None) -> Formation:
    """Parse "Formation Static" (one fixed position per player; the ball does not matter)."""
    lines = Lines(text)
    lineno, header = lines.next("'Formation Static'")
    if header.split()[:2] != ["Formation", "Static"]:
        raise FormationError(f"expected 'Formation Static', found {header[:60]!r}", line=lineno)
    raw, pos = [], []
    first_line = None
    while lines.peek() is not None:
        lineno, text_line = lines.next("a player line")
        first_line = first_line or lineno
        tokens = text_line.split()
        k = len(raw) + 1
        if len(tokens) != 4:
            raise FormationError(
                f"player line {text_line[:60]!r} has {len(tokens)} fields, expected 4 (unum name x y)",
                line=lineno,
                player=k,
            )
        unum = integer(tokens[0], "player number", line=lineno, player=k)
        if unum != k:
            raise FormationError(f"player line numbered {unum}, expected {k}", line=lineno, player=k)
        if k > N_PLAYERS:
            raise FormationError(f"more than {N_PLAYERS} players", line=lineno, player=k)
        pos.append(
            [
                number(tokens[2], "position x", line=lineno, player=k),
                number(tokens[3], "position y", line=lineno, player=k),
            ]
        )
        raw.append(RawRole(k, tokens[1], parse_type(None, tokens[1], k), 0, "C", lineno))
    if len(raw) != N_PLAYERS:
        raise FormationError(f"{len(raw)} players, expected {N_PLAYERS}", line=lineno)
    players = np.array([pos], dtype=float)
    roles = normalise_roles(raw, players)
    return build(name, "static", roles, np.zeros((1, 2)), players, source=source, lines=[first_line])


def write_static(formation: Formation) -> str:
    """The "Formation Static" text (librcsc still reads it; keeps names, drops types and pairs)."""
    check_librcsc_writable(formation, "static")
    if formation.method != "static":
        raise FormationError(f"'Formation Static' holds static formations only, not {formation.method}")
    out = [f"# {formation.name} (written by Delaunay FC)", "Formation Static"]
    for r in formation.roles:
        x, y = formation.players[0, r.unum - 1]
        out.append(f"{r.unum} {r.name} {fmt_coord(x)} {fmt_coord(y)}")
    return "\n".join(out) + "\n"
