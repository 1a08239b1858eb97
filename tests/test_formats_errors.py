"""Bad formation files give one-line FormationErrors naming file, line/sample, player and value."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formations import io
from formations.model import FormationError

NAMES = [
    "Goalie",
    "CenterBack",
    "CenterBack",
    "SideBack",
    "SideBack",
    "DefensiveHalf",
    "OffensiveHalf",
    "OffensiveHalf",
    "SideForward",
    "SideForward",
    "CenterForward",
]
V2_PAIRS = [0, -1, 2, -1, 4, 0, -1, 7, -1, 9, 0]
BALLS = [(0.0, 0.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 0.0)]


def _pos(ball: tuple[float, float], unum: int) -> tuple[float, float]:
    """A plausible position: a base spot shifted a little towards the ball."""
    base = [
        (-50, 0),
        (-30, -5),
        (-30, 5),
        (-28, -18),
        (-28, 18),
        (-20, 0),
        (-10, -10),
        (-10, 10),
        (5, -20),
        (5, 20),
        (10, 0),
    ][unum - 1]
    return base[0] + 0.3 * ball[0], base[1] + 0.2 * ball[1]


def v2_text(
    players: int = 11,
    pairs: list[int] | None = None,
    method: str = "DelaunayTriangulation",
    value: str | None = None,
) -> str:
    """A valid v2 file; ``players`` < 11 truncates sample 1, ``value`` replaces player 3's x in sample 0."""
    pairs = pairs or V2_PAIRS
    out = [f"Formation {method} 2", "Begin Roles"]
    out += [f"{u} {NAMES[u - 1]} {pairs[u - 1]}" for u in range(1, 12)]
    out += ["End Roles", f"Begin Samples 2 {len(BALLS)}"]
    for i, b in enumerate(BALLS):
        out += [f"----- {i} -----", f"Ball {b[0]} {b[1]}"]
        for u in range(1, (players if i == 1 else 11) + 1):
            x, y = _pos(b, u)
            xs = value if (value is not None and i == 0 and u == 3) else f"{x:.2f}"
            out.append(f"{u} {xs} {y:.2f}")
    out += ["End Samples", "End"]
    return "\n".join(out) + "\n"


def json_text(
    drop_player: int | None = None, pair2: int = 3, method: str = "DelaunayTriangulation", x11: object = None
) -> str:
    roles = []
    pairs = {2: pair2, 3: 2, 4: 5, 5: 4, 7: 8, 8: 7, 9: 10, 10: 9}
    for u in range(1, 12):
        side = "C" if u not in pairs else ("L" if u in (2, 4, 7, 9) else "R")
        roles.append(
            {
                "number": u,
                "name": NAMES[u - 1],
                "type": "MF" if u > 1 else "G",
                "side": side,
                "pair": pairs.get(u, 0),
            }
        )
    data = []
    for i, b in enumerate(BALLS):
        d: dict[str, object] = {"index": i, "ball": {"x": b[0], "y": b[1]}}
        for u in range(1, 12):
            if u == drop_player and i == 2:
                continue
            x, y = _pos(b, u)
            d[str(u)] = {"x": x11 if (u == 11 and i == 1 and x11 is not None) else x, "y": y}
        data.append(d)
    return json.dumps({"version": "", "method": method, "role": roles, "data": data}, indent=1)


def yaml_text(extra_player: bool = True, method: str = "delaunay", pair3: int = 2) -> str:
    pairs = {2: 3, 3: pair3, 4: 5, 5: 4, 7: 8, 8: 7, 9: 10, 10: 9}
    out = ["format: delaunay-fc-formation", "version: 1", "name: t", f"method: {method}", "roles:"]
    for u in range(1, 12):
        out.append(f"  - {{unum: {u}, name: {NAMES[u - 1]}, pair: {pairs.get(u, 0)}}}")
    out.append("samples:")
    for b in BALLS:
        out += [f"  - ball: [{b[0]}, {b[1]}]", "    players:"]
        for u in range(1, 12 if extra_player else 11):
            x, y = _pos(b, u)
            out.append(f"      {u}: [{x}, {y}]")
    return "\n".join(out) + "\n"


def load_error(tmp_path: Path, text: str, name: str = "f.conf") -> str:
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(FormationError) as e:
        io.load(p)
    msg = str(e.value)
    assert "\n" not in msg, msg
    assert str(p) in msg, msg
    return msg


def line_of(msg: str) -> int:
    """The line number in "path:LINE, sample i, player j: reason"."""
    m = re.search(r"\.\w+:(\d+)[,:]", msg)
    assert m, msg
    return int(m[1])


def test_valid_fixtures_load(tmp_path: Path) -> None:
    """The generators above make valid files: the error tests below change one thing each."""
    for name, text in (("a.conf", v2_text()), ("b.conf", json_text()), ("c.yaml", yaml_text())):
        (tmp_path / name).write_text(text)
        f = io.load(tmp_path / name)
        assert f.n_samples == len(BALLS) and f.roles[1].pair == 3


def test_sample_with_ten_players(tmp_path: Path) -> None:
    msg = load_error(tmp_path, v2_text(players=10))
    assert "sample 1" in msg and "10 players" in msg and "player 11" in msg
    assert v2_text(players=10).splitlines()[line_of(msg) - 1] == "----- 2 -----"
    msg = load_error(tmp_path, json_text(drop_player=7))
    assert "sample 2" in msg and "10 players" in msg and "player 7" in msg
    msg = load_error(tmp_path, yaml_text(extra_player=False), "f.yaml")
    assert "sample 0" in msg and "10 players" in msg and "player 11" in msg
    assert yaml_text(extra_player=False).splitlines()[line_of(msg) - 1] == "  - ball: [0.0, 0.0]"
    bad = yaml_text().replace("      4: [-28.0, -18.0]", "      4: [-28.0, minus18]", 1)
    msg = load_error(tmp_path, bad, "g.yaml")
    assert "'minus18' is not a number" in msg and "player 4" in msg
    assert bad.splitlines()[line_of(msg) - 1] == "      4: [-28.0, minus18]"
    row = ",".join(["0", "0", "0"] + ["1"] * 20)
    msg = load_error(
        tmp_path,
        "Method,Static\nRoleNumber,"
        + ",".join(map(str, range(1, 12)))
        + "\nRoleName,"
        + ",".join(NAMES)
        + "\nPosition,"
        + row[6:]
        + "\n",
    )
    assert "players" in msg and "expected 22" in msg


def test_number_that_is_not_a_number(tmp_path: Path) -> None:
    msg = load_error(tmp_path, v2_text(value="-3O.5"))
    assert "'-3O.5'" in msg and "not a number" in msg and "sample 0" in msg and "player 3" in msg
    assert v2_text(value="-3O.5").splitlines()[line_of(msg) - 1].startswith("3 -3O.5")
    msg = load_error(tmp_path, v2_text(value="nan"))
    assert "not a finite number" in msg and "player 3" in msg
    msg = load_error(tmp_path, json_text(x11="far"))
    assert "'far'" in msg and "sample 1" in msg and "player 11" in msg


def test_unknown_method(tmp_path: Path) -> None:
    msg = load_error(tmp_path, v2_text(method="Voronoi"))
    assert "unknown method 'Voronoi'" in msg and ":1:" in msg
    msg = load_error(tmp_path, json_text(method="Voronoi"))
    assert "unknown method 'Voronoi'" in msg
    msg = load_error(tmp_path, yaml_text(method="magic"), "f.yaml")
    assert "unknown method 'magic'" in msg and "delaunay" in msg


def test_pair_that_does_not_point_back(tmp_path: Path) -> None:
    pairs = [0, 3, 5, -1, -1, 0, -1, 7, -1, 9, 0]  # 2 says 3, 3 says 5
    msg = load_error(tmp_path, v2_text(pairs=pairs))
    assert "player 2 pairs with 3 but player 3 pairs with 5" in msg
    msg = load_error(tmp_path, json_text(pair2=4))  # 2 says 4, 4 says 5
    assert "player 2 pairs with 4 but player 4 pairs with 5" in msg
    msg = load_error(tmp_path, yaml_text(pair3=0), "f.yaml")  # 2 says 3, 3 says 0
    assert "player 2 pairs with 3 but player 3 has pair 0" in msg


def test_coordinates_far_outside_the_pitch(tmp_path: Path) -> None:
    msg = load_error(tmp_path, v2_text(value="105.0"))
    assert "(105, " in msg and "outside the pitch" in msg and "player 3" in msg and "sample 0" in msg
    assert v2_text(value="105.0").splitlines()[line_of(msg) - 1].startswith("3 105.0")
    # the corner-kick ball samples librcsc uses (54.5, 36) stay legal
    text = v2_text().replace("Ball 30.0 -20.0", "Ball 54.5 -36")
    (tmp_path / "ok.conf").write_text(text)
    assert io.load(tmp_path / "ok.conf").balls[1].tolist() == [54.5, -36.0]


def test_unknown_format_names_the_first_line(tmp_path: Path) -> None:
    msg = load_error(tmp_path, "# a comment\nhello world, this is not a formation\n")
    assert "unknown format" in msg and "'hello world, this is not a formation'" in msg and ":2:" in msg
    msg = load_error(tmp_path, "Formation Voronoi\n1 2 3\n")
    assert "unsupported format" in msg and "Voronoi" in msg
    msg = load_error(tmp_path, "Formation DelaunayTriangulation 7\n")
    assert "version '7'" in msg
    msg = load_error(tmp_path, "some: yaml\nbut: not ours\n", "f.yaml")
    assert "not a delaunay-fc-formation file" in msg


def test_empty_and_missing_files(tmp_path: Path) -> None:
    assert "empty file" in load_error(tmp_path, "")
    assert "empty file" in load_error(tmp_path, "\n# only a comment\n\n// another\n")
    missing = tmp_path / "nope.yaml"
    with pytest.raises(FormationError) as e:
        io.load(missing)
    assert str(e.value) == f"{missing}: no such file"
    with pytest.raises(FormationError, match="is a directory"):
        io.load(tmp_path)
    (tmp_path / "bin.conf").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(FormationError, match="not a text file"):
        io.load(tmp_path / "bin.conf")


def test_truncated_and_malformed_structure(tmp_path: Path) -> None:
    text = v2_text()
    cut = text[: text.index("----- 2 -----")]
    msg = load_error(tmp_path, cut)
    assert "unexpected end of file" in msg and "'----- 2 -----'" in msg
    msg = load_error(tmp_path, text.replace("Begin Samples 2 4", "Begin Samples 2 3"))
    assert "more samples than the 3" in msg
    msg = load_error(tmp_path, json_text()[:-20])
    assert "invalid JSON" in msg
    msg = load_error(tmp_path, "format: delaunay-fc-formation\nversion: 1\nroles: [\n", "f.yaml")
    assert "invalid YAML" in msg
    msg = load_error(tmp_path, yaml_text().replace("version: 1", "version: 9"), "f.yaml")
    assert "unsupported delaunay-fc-formation version 9" in msg
    msg = load_error(tmp_path, yaml_text().replace("name: t", "nmae: t"), "f.yaml")
    assert "unknown key 'nmae'" in msg


def test_contradicting_duplicate_ball(tmp_path: Path) -> None:
    text = v2_text().replace("Ball -30.0 0.0", "Ball 0.0 0.0")
    msg = load_error(tmp_path, text)
    assert "sample 3" in msg and "same ball position (0, 0) as sample 0" in msg


def test_loads_without_a_path() -> None:
    with pytest.raises(FormationError) as e:
        io.loads(v2_text(players=10))
    assert str(e.value).startswith("line ") and "sample 1" in str(e.value)
    with pytest.raises(FormationError, match=r"^src\.conf:"):
        io.loads(v2_text(players=10), source="src.conf")
    with pytest.raises(FormationError, match="unknown format 'xml'"):
        io.loads("x", fmt="xml")


def _v1_text() -> str:
    roles = " ".join(f"{NAMES[u - 1]} {V2_PAIRS[u - 1]}" for u in range(1, 12))
    rows = [" ".join(f"{v:.2f}" for v in (*b, *(c for u in range(1, 12) for c in _pos(b, u)))) for b in BALLS]
    return "Formation DelaunayTriangulation\n" + roles + "\n" + "\n".join(rows) + "\nEnd\n"


def _csv_text() -> str:
    out = [
        "Method,DelaunayTriangulation",
        "RoleNumber," + ",".join(map(str, range(1, 12))),
        "RoleName," + ",".join(NAMES),
        "RoleType,G,DF,DF,DF,DF,MF,MF,MF,FW,FW,FW",
        "SymmetryNumber," + ",".join(map(str, V2_PAIRS)),
        "Marker," + ",".join("0" * 11),
        "SetplayMarker," + ",".join("0" * 11),
        "SampleData",
        f"Size,{len(BALLS)}",
        "idx,ballX,ballY",
    ]
    for i, b in enumerate(BALLS):
        out.append(
            ",".join([str(i), *(f"{v:.2f}" for v in (*b, *(c for u in range(1, 12) for c in _pos(b, u))))])
        )
    return "\n".join(out) + "\n"


def _static_text() -> str:
    return "Formation Static\n" + "".join(
        f"{u} {NAMES[u - 1]} {_pos((0, 0), u)[0]} {_pos((0, 0), u)[1]}\n" for u in range(1, 12)
    )


VALID = {
    "v1": _v1_text(),
    "v2": v2_text(),
    "v3": io.dumps(io.loads(v2_text()), "v3"),
    "csv": _csv_text(),
    "json": json_text(),
    "static": _static_text(),
    "yaml": yaml_text(),
}


def test_fuzz_fixtures_are_valid() -> None:
    for fmt, text in VALID.items():
        assert io.detect_format(text) == fmt
        assert io.loads(text).roles[1].pair == 3 or fmt == "static"


@settings(max_examples=300, deadline=None)
@given(fmt=st.sampled_from(sorted(VALID)), data=st.data())
def test_mutated_files_fail_cleanly(fmt: str, data: st.DataObject) -> None:
    """Random edits (drop/duplicate/swap a line, cut, change a character) never escape as a bare
    exception nor hit the parser-bug safety net: either a valid Formation or a domain FormationError."""
    lines = VALID[fmt].splitlines(keepends=True)
    for _ in range(data.draw(st.integers(1, 3))):
        if not lines:
            break
        i = data.draw(st.integers(0, len(lines) - 1))
        op = data.draw(st.sampled_from(["drop", "dup", "swap", "cut", "char"]))
        if op == "drop":
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "swap" and i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        elif op == "cut":
            lines = [*lines[:i], lines[i][: data.draw(st.integers(0, len(lines[i])))]]
        elif op == "char" and lines[i]:
            k = data.draw(st.integers(0, len(lines[i]) - 1))
            c = data.draw(st.sampled_from([*list('x-.,:{}[]0 9#\t"'), "nan", "1e999", ""]))
            lines[i] = lines[i][:k] + c + lines[i][k + 1 :]
    text = "".join(lines)
    try:
        f = io.loads(text, source="fuzz.conf")
    except FormationError as e:
        msg = str(e)
        assert "\n" not in msg and msg.startswith("fuzz.conf")
        assert "cannot parse as" not in msg, msg  # the safety net for parser bugs
        return
    assert f.players.shape[1:] == (11, 2) and np.isfinite(f.players).all()
