"""librcsc's JSON formation format (FormationParserJSON; what fedit2 writes and helios-base ships).

Top level: "version" (string), "method" ("DelaunayTriangulation" or "Static"), "role" (11 objects:
number, name, type G/DF/MF/FW/Unknown, side L/C/R, pair -1/0/k) and "data" (objects: index,
ball {x, y}, "1".."11" {x, y}). The writer reproduces librcsc's layout ("% 6.2f" coordinates).
"""

from __future__ import annotations

import json
import re

import numpy as np

from formations.formats.common import (
    LIBRCSC_NAMES,
    RawRole,
    build,
    check_librcsc_writable,
    integer,
    librcsc_method,
    normalise_roles,
    number,
    parse_type,
)
from formations.model import N_PLAYERS, Formation, FormationError


def _index_lines(text: str) -> list[int]:
    """Line numbers of the '"index"' keys, so sample errors can name a line."""
    return [text.count("\n", 0, m.start()) + 1 for m in re.finditer(r'"index"\s*:', text)]


def _xy(obj: object, what: str, *, sample: int, player: int | None, line: int | None) -> list[float]:
    if not isinstance(obj, dict) or "x" not in obj or "y" not in obj:
        raise FormationError(
            f'{what} must be an object {{"x": .., "y": ..}}, found {str(obj)[:40]!r}',
            sample=sample,
            player=player,
            line=line,
        )
    return [
        number(obj["x"], f"{what} x", sample=sample, player=player, line=line),
        number(obj["y"], f"{what} y", sample=sample, player=player, line=line),
    ]


def parse_json(text: str, name: str, source: str | None = None) -> Formation:
    """Parse a librcsc JSON formation; accepts the old example's missing "side" and -1/k pairs."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise FormationError(f"invalid JSON: {e.msg} (column {e.colno})", line=e.lineno) from None
    if not isinstance(doc, dict):
        raise FormationError("a librcsc JSON formation must be an object with 'method', 'role' and 'data'")
    if "method" not in doc:
        raise FormationError('no \'method\' key (expected "DelaunayTriangulation" or "Static")')
    method = librcsc_method(str(doc["method"]))
    role_list = doc.get("role")
    if not isinstance(role_list, list):
        raise FormationError("no 'role' array of 11 role objects")
    raw = []
    for k, role in enumerate(role_list):
        if not isinstance(role, dict):
            raise FormationError(f"role entry {k} is not an object: {str(role)[:40]!r}")
        for key in ("number", "name", "pair"):
            if key not in role:
                raise FormationError(f"role entry {k} has no {key!r}", player=role.get("number"))
        unum = integer(role["number"], "role number")
        if not 1 <= unum <= N_PLAYERS:
            raise FormationError(f"role number {unum} is not 1..11", player=unum)
        role_name = str(role["name"])
        role_type = parse_type(role.get("type"), role_name, unum)
        if role.get("type") in ("Unknown", "U") and method != "static":
            raise FormationError(
                "role type 'Unknown' is allowed only for Static (librcsc refuses it)", player=unum
            )
        pair = integer(role["pair"], "pair", player=unum)
        side = role.get("side")
        raw.append(RawRole(unum, role_name, role_type, pair, None if side is None else str(side)))
    data = doc.get("data")
    if not isinstance(data, list):
        raise FormationError("no 'data' array of samples")
    index_lines = _index_lines(text)
    balls, players, where = [], [], []
    for i, elem in enumerate(data):
        line = index_lines[i] if i < len(index_lines) else None
        if not isinstance(elem, dict):
            raise FormationError(f"sample is not an object: {str(elem)[:40]!r}", sample=i, line=line)
        if "ball" not in elem:
            raise FormationError("sample has no 'ball'", sample=i, line=line)
        balls.append(_xy(elem["ball"], "ball", sample=i, player=None, line=line))
        missing = [u for u in range(1, N_PLAYERS + 1) if str(u) not in elem]
        if missing:
            raise FormationError(
                f"sample has {N_PLAYERS - len(missing)} players, expected {N_PLAYERS} (missing {missing})",
                sample=i,
                line=line,
                player=missing[0],
            )
        extra = [k for k in elem if k not in ("index", "ball") and k not in {str(u) for u in range(1, 12)}]
        if extra:
            raise FormationError(f"unexpected key {extra[0]!r} in sample", sample=i, line=line)
        players.append(
            [_xy(elem[str(u)], "position", sample=i, player=u, line=line) for u in range(1, N_PLAYERS + 1)]
        )
        where.append(line)
    b = np.array(balls, dtype=float).reshape(-1, 2)
    p = np.array(players, dtype=float).reshape(-1, N_PLAYERS, 2)
    roles = normalise_roles(raw, p)
    return build(name, method, roles, b, p, source=source, lines=where)


def write_json(formation: Formation) -> str:
    """librcsc's JSON layout (Formation::print + FormationDT/Static::printData), 2-decimal coordinates."""
    check_librcsc_writable(formation, "json")
    tab = "  "
    out = [
        "{",
        f'{tab}"version" : "",',
        f'{tab}"method" : "{LIBRCSC_NAMES[formation.method]}",',
        f'{tab}"role" : [',
    ]
    roles = []
    for r in formation.roles:
        roles.append(
            "\n".join(
                [
                    f"{tab * 2}{{",
                    f'{tab * 3} "number" : {r.unum},',
                    f'{tab * 3} "name" : {json.dumps(r.name)},',
                    f'{tab * 3} "type" : "{r.type}",',
                    f'{tab * 3} "side" : "{r.side}",',
                    f'{tab * 3} "pair" : {r.pair}',
                    f"{tab * 2}}}",
                ]
            )
        )
    out.append(",\n".join(roles))
    out.append(f"{tab}],")
    out.append(f'{tab}"data" : [')
    elems = []
    for i in range(formation.n_samples):
        bx, by = (float(v) for v in formation.balls[i])
        lines = [
            f"{tab * 2}{{",
            f'{tab * 3}"index" : {i},',
            f'{tab * 3}"ball" : {{ "x" : {_c(bx)}, "y" : {_c(by)} }}',
        ]
        for j in range(N_PLAYERS):
            x, y = (float(v) for v in formation.players[i, j])
            pad = " " if j < 9 else ""
            lines[-1] += ","
            lines.append(f'{tab * 3}  {pad}"{j + 1}" : {{ "x" : {_c(x)}, "y" : {_c(y)} }}')
        lines.append(f"{tab * 2}}}")
        elems.append("\n".join(lines))
    out.append(",\n".join(elems))
    out.append(f"{tab}]")
    out.append("}")
    return "\n".join(out) + "\n"


def _c(v: float) -> str:
    """C's "% 6.2f" (sign or space, width 6, 2 decimals), as librcsc's snprintf writes it."""
    return f"{v: 6.2f}"
