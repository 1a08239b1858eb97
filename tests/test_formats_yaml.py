"""Our YAML format: exact round trips (hypothesis), sbsp/ngnet sections, hand-written files, and
property round trips through librcsc JSON and v3 for random formations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from formations import io
from formations.model import Formation, FormationError, Role, SBSPPlayer

ROOT = Path(__file__).resolve().parent.parent

coord = st.floats(-52.5, 52.5, allow_nan=False, allow_infinity=False)


@st.composite
def formations(draw: st.DrawFn, decimals: int | None = None) -> Formation:
    """Random valid formations: random mutual pairs with L/R sides, balls at least 1 m apart."""
    order = draw(st.permutations(list(range(2, 12))))
    n_pairs = draw(st.integers(0, 5))
    pair = [0] * 12
    side = ["C"] * 12
    for k in range(n_pairs):
        a, b = order[2 * k], order[2 * k + 1]
        pair[a], pair[b] = b, a
        side[a], side[b] = "L", "R"
    for u in range(1, 12):
        if pair[u] == 0 and draw(st.booleans()) and u % 3 == 0:
            side[u] = "L"  # a lone L player (e.g. a winger without partner)
    types = draw(st.lists(st.sampled_from(["G", "DF", "MF", "FW"]), min_size=11, max_size=11))
    roles = tuple(Role(u, f"Role{u}", types[u - 1], side[u], pair[u]) for u in range(1, 12))
    cells = draw(
        st.lists(st.tuples(st.integers(-50, 50), st.integers(-32, 32)), min_size=1, max_size=20, unique=True)
    )
    n = len(cells)
    jitter = np.array(draw(st.lists(st.floats(-0.2, 0.2), min_size=2 * n, max_size=2 * n))).reshape(n, 2)
    balls = np.array(cells, dtype=float) + jitter
    players = np.array(draw(st.lists(coord, min_size=22 * n, max_size=22 * n))).reshape(n, 11, 2)
    players[:, :, 1] = np.clip(players[:, :, 1], -34, 34)
    if decimals is not None:
        balls, players = np.round(balls, decimals), np.round(players, decimals)
    return Formation(name="random formation", method="delaunay", roles=roles, balls=balls, players=players)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(f=formations())
def test_yaml_round_trip_is_exact(f: Formation, tmp_path: Path) -> None:
    p = tmp_path / "f.yaml"
    io.save(f, p)
    g = io.load(p)
    assert np.array_equal(g.balls, f.balls) and np.array_equal(g.players, f.players)
    assert g.roles == f.roles and g.name == f.name and g.method == f.method
    doc = yaml.safe_load(p.read_text())  # independent reader: plain PyYAML sees the same numbers
    assert doc["samples"][0]["players"][11] == [float(v) for v in f.players[0, 10]]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(f=formations())
def test_librcsc_round_trips_within_half_a_centimetre(f: Formation, tmp_path: Path) -> None:
    for fmt in ("json", "v3"):
        p = tmp_path / f"f.{fmt}"
        io.save(f, p, fmt)
        g = io.load(p)
        assert g.roles == f.roles, fmt
        assert np.abs(g.balls - f.balls).max() <= 0.005 + 1e-9
        assert np.abs(g.players - f.players).max() <= 0.005 + 1e-9


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(f=formations(decimals=2))
def test_two_decimal_data_survives_json_and_v3_exactly(f: Formation, tmp_path: Path) -> None:
    p = tmp_path / "a.json"
    io.save(f, p)
    g = io.load(p)
    io.save(g, tmp_path / "b.v3", "v3")
    h = io.load(tmp_path / "b.v3")
    assert np.allclose(h.players, f.players, atol=1e-9, rtol=0) and np.allclose(h.balls, f.balls, atol=1e-9)


HAND_WRITTEN = """\
# written by hand: sides and types left out where they can be derived
format: delaunay-fc-formation
version: 1
name: hand
method: ngnet
options: {sigma_scale: 1.5, note: "made by hand"}
roles:
  - {unum: 1, name: Goalie}
  - {unum: 2, name: CenterBack, pair: 3}
  - {unum: 3, name: CenterBack, pair: 2}
  - {unum: 4, name: SideBack, type: DF, side: L, pair: 5}
  - {unum: 5, name: SideBack, type: DF, side: R, pair: 4}
  - {unum: 6, name: DefensiveHalf}
  - {unum: 7, name: OffensiveHalf}
  - {unum: 8, name: OffensiveHalf}
  - {unum: 9, name: SideForward}
  - {unum: 10, name: SideForward}
  - {unum: 11, name: CenterForward, type: FW}
samples:
  - ball: [0, 0]
    players: {1: [-50, 0], 2: [-15, 5], 3: [-15, -5], 4: [-12, -16], 5: [-12, 16], 6: [-7, 0],
              7: [3, -10], 8: [3, 10], 9: [9, -24], 10: [9, 24], 11: [9.5, 0]}
"""


def test_hand_written_yaml_derives_types_and_sides() -> None:
    f = io.loads(HAND_WRITTEN)
    assert f.method == "ngnet" and f.options == {"sigma_scale": 1.5, "note": "made by hand"}
    assert [r.type for r in f.roles] == ["G", "DF", "DF", "DF", "DF", "MF", "MF", "MF", "FW", "FW", "FW"]
    # 2 stands at y = +5, 3 at y = -5: the one with the smaller y is L
    assert (f.roles[1].side, f.roles[2].side) == ("R", "L")
    assert f.players[0, 1].tolist() == [-15.0, 5.0]
    g = io.loads(io.dumps(f, "yaml"))
    assert g.roles == f.roles and g.options == f.options and np.array_equal(g.players, f.players)


def test_sbsp_section_round_trips() -> None:
    sbsp = tuple(
        SBSPPlayer((-40.0 + u, 0.5 * u), (0.6, 0.25), (-50.0, 10.0 + u), (-30.0, 30.0), u < 6)
        for u in range(1, 12)
    )
    roles = tuple(Role(u, f"R{u}", "G" if u == 1 else "MF") for u in range(1, 12))
    f = Formation(name="sbsp one", method="sbsp", roles=roles, sbsp=sbsp)
    text = io.dumps(f, "yaml")
    g = io.loads(text)
    assert g.sbsp == sbsp and g.n_samples == 0
    assert yaml.safe_load(text)["sbsp"][3] == {
        "home": [-37.0, 1.5],
        "attraction": [0.6, 0.25],
        "x_range": [-50.0, 13.0],
        "y_range": [-30.0, 30.0],
        "behind_ball": True,
    }
    with pytest.raises(FormationError, match="min > max"):
        io.loads(text.replace("x_range: [-50.0, 13.0]", "x_range: [13.0, -50.0]"))
    with pytest.raises(FormationError, match="missing for players"):
        io.loads("\n".join(ln for ln in text.splitlines() if not ln.startswith("  7: {home")))
    with pytest.raises(FormationError, match="needs per-player 'sbsp'"):
        io.loads(
            "\n".join(ln for ln in text.splitlines() if not ln.startswith("  ") or "unum" in ln).replace(
                "sbsp:\n", ""
            )
        )


def test_doc_example_loads() -> None:
    """The YAML example in docs/formations-formats.md is a valid file."""
    doc = (ROOT / "docs" / "formations-formats.md").read_text()
    block = doc.split("```yaml\n", 1)[1].split("```", 1)[0]
    f = io.loads(block, source="doc-example.yaml")
    assert f.method == "delaunay" and f.n_samples >= 2
