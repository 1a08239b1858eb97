"""Our own hand-editable YAML formation format (``format: delaunay-fc-formation``, ``version: 1``).

See docs/formations-formats.md for the specification. Floats are written with Python's
shortest round-trip repr, so save -> load reproduces every number exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import yaml

from formations.formats.common import (
    RawRole,
    build,
    check_method,
    integer,
    normalise_roles,
    number,
    parse_type,
)
from formations.model import N_PLAYERS, Formation, FormationError, SBSPPlayer

FORMAT_NAME = "delaunay-fc-formation"
FORMAT_VERSION = 1
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
TOP_KEYS = ("format", "version", "name", "method", "roles", "samples", "sbsp", "options")
SBSP_KEYS = ("home", "attraction", "x_range", "y_range", "behind_ball")


def _pair(obj: Any, what: str, **where: Any) -> list[float]:
    if not isinstance(obj, list | tuple) or len(obj) != 2:
        raise FormationError(f"{what} must be a pair [a, b], found {obj!r}"[:120], **where)
    return [number(obj[0], what, **where), number(obj[1], what, **where)]


def _load_doc(text: str) -> dict[str, Any]:
    try:
        doc = yaml.load(text, Loader=_LOADER)  # safe loader, C version when available
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line = mark.line + 1 if mark is not None else None
        raise FormationError(f"invalid YAML: {e.problem or e.context}", line=line) from None
    except yaml.YAMLError as e:
        raise FormationError(f"invalid YAML: {str(e).splitlines()[0]}") from None
    if not isinstance(doc, dict):
        raise FormationError(f"not a {FORMAT_NAME} file: the YAML document is not a mapping")
    if doc.get("format") != FORMAT_NAME:
        raise FormationError(
            f"not a {FORMAT_NAME} file: 'format' is {doc.get('format')!r}, expected '{FORMAT_NAME}'"
        )
    if doc.get("version") != FORMAT_VERSION:
        raise FormationError(
            f"unsupported {FORMAT_NAME} version {doc.get('version')!r} "
            f"(this library reads version {FORMAT_VERSION})"
        )
    unknown = [k for k in doc if k not in TOP_KEYS]
    if unknown:
        raise FormationError(f"unknown key {unknown[0]!r}; allowed keys: {', '.join(TOP_KEYS)}")
    return doc


def _roles(doc: dict[str, Any]) -> list[RawRole]:
    roles = doc.get("roles")
    if not isinstance(roles, list) or len(roles) != N_PLAYERS:
        n = len(roles) if isinstance(roles, list) else 0
        raise FormationError(f"'roles' must list {N_PLAYERS} players, found {n}")
    raw = []
    for k, r in enumerate(roles):
        if not isinstance(r, dict) or "unum" not in r or "name" not in r:
            raise FormationError(f"role entry {k + 1} needs at least 'unum' and 'name': {r!r}"[:120])
        bad = [key for key in r if key not in ("unum", "name", "type", "side", "pair")]
        if bad:
            raise FormationError(f"role entry {k + 1}: unknown key {bad[0]!r} (unum, name, type, side, pair)")
        unum = integer(r["unum"], "unum", player=k + 1)
        name = str(r["name"])
        pair = integer(r.get("pair", 0), "pair", player=unum)
        if pair < 0:
            raise FormationError(
                f"pair {pair}: our YAML names the partner's unum, or 0 for none", player=unum
            )
        side = r.get("side")
        raw.append(
            RawRole(
                unum, name, parse_type(r.get("type"), name, unum), pair, None if side is None else str(side)
            )
        )
    raw.sort(key=lambda x: x.unum)
    return raw


def _samples(doc: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    samples = doc.get("samples") or []
    if not isinstance(samples, list):
        raise FormationError("'samples' must be a list of {ball: [x, y], players: {unum: [x, y]}}")
    balls, players = [], []
    for i, s in enumerate(samples):
        if not isinstance(s, dict) or "ball" not in s or "players" not in s:
            raise FormationError("a sample needs 'ball' and 'players'", sample=i)
        balls.append(_pair(s["ball"], "ball", sample=i))
        pl = s["players"]
        if not isinstance(pl, dict):
            raise FormationError("'players' must map unum -> [x, y]", sample=i)
        got = {}
        for key, value in pl.items():
            unum = integer(key, "player number", sample=i)
            if not 1 <= unum <= N_PLAYERS or unum in got:
                raise FormationError(f"player number {key!r} is not a new 1..11", sample=i)
            got[unum] = _pair(value, "position", sample=i, player=unum)
        if len(got) != N_PLAYERS:
            missing = [u for u in range(1, N_PLAYERS + 1) if u not in got]
            raise FormationError(
                f"sample has {len(got)} players, expected {N_PLAYERS} (missing {missing})",
                sample=i,
                player=missing[0],
            )
        players.append([got[u] for u in range(1, N_PLAYERS + 1)])
    return (
        np.array(balls, dtype=float).reshape(-1, 2),
        np.array(players, dtype=float).reshape(-1, N_PLAYERS, 2),
    )


def _sbsp(doc: dict[str, Any]) -> tuple[SBSPPlayer, ...] | None:
    params = doc.get("sbsp")
    if params is None:
        return None
    if not isinstance(params, dict):
        raise FormationError("'sbsp' must map unum -> {home, attraction, x_range, y_range, behind_ball}")
    out = {}
    for key, p in params.items():
        unum = integer(key, "sbsp player number")
        if not 1 <= unum <= N_PLAYERS or not isinstance(p, dict):
            raise FormationError(f"sbsp entry {key!r} is not a 1..11 mapping", player=unum)
        missing = [k for k in SBSP_KEYS[:4] if k not in p]
        extra = [k for k in p if k not in SBSP_KEYS]
        if missing or extra:
            raise FormationError(
                f"sbsp entry needs {', '.join(SBSP_KEYS[:4])} (optional behind_ball); "
                f"{'missing ' + str(missing) if missing else 'unknown ' + str(extra)}",
                player=unum,
            )
        vals = [tuple(_pair(p[k], f"sbsp {k}", player=unum)) for k in SBSP_KEYS[:4]]
        for k, v in zip(("x_range", "y_range"), vals[2:], strict=True):
            if v[0] > v[1]:
                raise FormationError(f"sbsp {k} {list(v)} has min > max", player=unum)
        behind = p.get("behind_ball", False)
        if not isinstance(behind, bool):
            raise FormationError(f"sbsp behind_ball must be true or false, found {behind!r}", player=unum)
        out[unum] = SBSPPlayer(vals[0], vals[1], vals[2], vals[3], behind)
    if sorted(out) != list(range(1, N_PLAYERS + 1)):
        missing = sorted(set(range(1, N_PLAYERS + 1)) - set(out))
        raise FormationError(f"sbsp parameters missing for players {missing}", player=missing[0])
    return tuple(out[u] for u in range(1, N_PLAYERS + 1))


def _key_node(mapping: yaml.Node, key: str) -> yaml.Node | None:
    if isinstance(mapping, yaml.MappingNode):
        for k, v in mapping.value:
            if str(k.value) == key:
                return v
    return None


def _locate(text: str, e: FormationError) -> int | None:
    """The line of the sample / role / sbsp entry an error names (looked up only when one occurs)."""
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError:
        return None
    node: yaml.Node | None = None
    if e.sample is not None:
        samples = _key_node(root, "samples")
        if isinstance(samples, yaml.SequenceNode) and e.sample < len(samples.value):
            node = samples.value[e.sample]
            if e.player is not None:
                node = _key_node(_key_node(node, "players"), str(e.player)) or node
    elif e.player is not None:
        if "sbsp" in e.reason:
            node = _key_node(_key_node(root, "sbsp"), str(e.player))
        else:
            roles = _key_node(root, "roles")
            if isinstance(roles, yaml.SequenceNode):
                node = next(
                    (
                        r
                        for r in roles.value
                        if str(getattr(_key_node(r, "unum"), "value", "")) == str(e.player)
                    ),
                    None,
                )
    return None if node is None else node.start_mark.line + 1


def parse_yaml(text: str, name: str, source: str | None = None) -> Formation:
    """Parse our YAML format into a validated Formation; errors name the line of the entry at fault."""
    try:
        return _parse(text, name, source)
    except FormationError as e:
        if e.line is not None:
            raise
        line = _locate(text, e)
        if line is None:
            raise
        raise FormationError(e.reason, line=line, sample=e.sample, player=e.player) from None


def _parse(text: str, name: str, source: str | None) -> Formation:
    doc = _load_doc(text)
    method = check_method(str(doc.get("method", "")))
    raw = _roles(doc)
    balls, players = _samples(doc)
    roles = normalise_roles(raw, players)
    sbsp = _sbsp(doc)
    if sbsp is not None and method != "sbsp":
        raise FormationError(f"'sbsp' parameters given but method is {method}")
    options = doc.get("options") or {}
    if not isinstance(options, dict):
        raise FormationError("'options' must be a mapping of option name -> value")
    return build(
        str(doc.get("name") or name), method, roles, balls, players, sbsp=sbsp, options=options, source=source
    )


# --- writer ------------------------------------------------------------------------------------


def _f(v: float) -> str:
    """Shortest exact float text that YAML 1.1 (PyYAML) still reads as a float."""
    s = repr(float(v))
    if "e" in s and "." not in s.split("e")[0]:
        mant, exp = s.split("e")
        s = f"{mant}.0e{exp}"
    return s


def _xy(p: Any) -> str:
    return f"[{_f(p[0])}, {_f(p[1])}]"


def _scalar(v: Any) -> str:
    return yaml.safe_dump(v, default_flow_style=True, width=10**6).strip().removesuffix("\n...").strip()


def write_yaml(formation: Formation) -> str:
    """Our YAML: one flow mapping per role, one line per player position, exact floats."""
    out = [
        "# Delaunay FC formation (docs/formations-formats.md). Coordinates in metres, our",
        "# frame: we attack towards +x, y grows downwards (left of the attack direction is y < 0).",
        f"format: {FORMAT_NAME}",
        f"version: {FORMAT_VERSION}",
        f"name: {_scalar(formation.name)}",
        f"method: {formation.method}",
        "roles:",
    ]
    for r in formation.roles:
        out.append(
            f"  - {{unum: {r.unum}, name: {_scalar(r.name)}, type: {r.type}, side: {r.side}, pair: {r.pair}}}"
        )
    if formation.options:
        out.append("options:")
        for k, v in formation.options.items():
            out.append(f"  {_scalar(str(k))}: {_scalar(v)}")
    if formation.sbsp is not None:
        out.append("sbsp:")
        for u, p in enumerate(formation.sbsp, start=1):
            out.append(
                f"  {u}: {{home: {_xy(p.home)}, attraction: {_xy(p.attraction)}, "
                f"x_range: {_xy(p.x_range)}, y_range: {_xy(p.y_range)}, "
                f"behind_ball: {'true' if p.behind_ball else 'false'}}}"
            )
    if formation.n_samples:
        out.append("samples:")
    for i in range(formation.n_samples):
        out.append(f"  - ball: {_xy(formation.balls[i])}  # sample {i}")
        out.append("    players:")
        for j in range(N_PLAYERS):
            out.append(f"      {j + 1}: {_xy(formation.players[i, j])}")
    return "\n".join(out) + "\n"
