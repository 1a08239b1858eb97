"""formations.io public API: load/loads/save/detect_format, extension defaults, mirror=, refusals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import formations
from formations import io
from formations.model import Formation, FormationError, Role

PAIRS = {2: 3, 3: 2, 4: 5, 5: 4, 7: 8, 8: 7, 9: 10, 10: 9}


def _roles() -> tuple[Role, ...]:
    return tuple(
        Role(
            u,
            f"P{u}",
            "G" if u == 1 else "MF",
            "C" if u not in PAIRS else ("L" if u in (2, 4, 7, 9) else "R"),
            PAIRS.get(u, 0),
        )
        for u in range(1, 12)
    )


def _formation(balls: list[tuple[float, float]]) -> Formation:
    """Players at distinct spots that depend on the ball, so a mirror error cannot hide."""
    b = np.array(balls, dtype=float)
    base = np.array([[-50 + 5 * u, -20 + 4 * u] for u in range(11)], dtype=float)
    players = base[None, :, :] + 0.25 * b[:, None, :] + np.arange(11)[None, :, None] * 0.01
    return Formation(name="t", method="delaunay", roles=_roles(), balls=b, players=players)


def test_save_format_follows_the_extension(tmp_path: Path) -> None:
    f = _formation([(0, 0), (10, 10), (-10, 5)])
    for name, fmt in (
        ("a.yaml", "yaml"),
        ("b.yml", "yaml"),
        ("c.json", "json"),
        ("d.conf", "json"),
        ("e.txt", "yaml"),
    ):
        io.save(f, tmp_path / name)
        assert io.detect_format((tmp_path / name).read_text()) == fmt, name
    io.save(f, tmp_path / "f.conf", "v3")
    assert (tmp_path / "f.conf").read_text().splitlines()[1] == "Formation DelaunayTriangulation 3"
    f.save(str(tmp_path / "g.json"))  # the model's convenience method
    formations.save(f, str(tmp_path / "h.yaml"))
    g = formations.load(str(tmp_path / "g.json"))
    assert g.roles == f.roles and g.source == str(tmp_path / "g.json") and g.name == "g"
    assert not list(tmp_path.glob(".*")), "temporary files left behind"


def test_loads_and_detect_format() -> None:
    f = _formation([(0, 0), (10, 10)])
    for fmt in ("yaml", "json", "v3"):
        text = io.dumps(f, fmt)
        assert io.detect_format(text) == fmt
        g = io.loads(text)
        assert g.roles == f.roles and np.abs(g.players - f.players).max() <= 0.005
        assert io.loads(text, fmt=fmt).n_samples == 2
    assert io.detect_format("Formation DelaunayTriangulation\nGoalie 0 ...") == "v1"
    assert io.detect_format("Formation DelaunayTriangulation\nBegin Roles\n") == "v2"
    assert io.detect_format("\ufeff# c\n\nFormation Static\n1 G 0 0") == "static"
    assert io.detect_format("  Method , DelaunayTriangulation") == "csv"


def test_mirror_completes_a_half_field(tmp_path: Path) -> None:
    half = _formation([(0, 0), (20, 10), (-30, 25)])
    p = tmp_path / "half.yaml"
    io.save(half, p)
    full = io.load(p, mirror=True)
    assert full.n_samples == 5 and io.load(p, mirror="positive").n_samples == 5
    k = int(np.nonzero((np.abs(full.balls - [20, -10]) < 1e-9).all(axis=1))[0][0])
    for u in range(1, 12):  # mirrored: partner's position with y flipped
        src = PAIRS.get(u, u) - 1
        assert full.players[k, u - 1].tolist() == [half.players[1, src, 0], -half.players[1, src, 1]]
    assert full.source == str(p)
    with pytest.raises(FormationError, match="mirror keep"):
        io.load(p, mirror="sideways")


def test_refusals_on_save(tmp_path: Path) -> None:
    f = _formation([(0, 0), (0.3, 0.2), (10, 0)])
    with pytest.raises(FormationError, match=r"0\.36 m from sample 0; librcsc refuses"):
        io.save(f, tmp_path / "x.json")
    io.save(f, tmp_path / "x.yaml")  # our YAML has no such limit
    xs, ys = np.meshgrid(np.arange(-50, 50, 7.0), np.arange(-30, 31, 6.0))
    many = _formation(list(zip(xs.ravel(), ys.ravel(), strict=True)))
    assert many.n_samples > 128
    with pytest.raises(FormationError, match="at most 128"):
        io.save(many, tmp_path / "m.conf")
    sb = Formation(name="s", method="sbsp", roles=_roles())
    with pytest.raises(FormationError, match="cannot be written as librcsc json"):
        io.save(sb, tmp_path / "s.json")
    st = Formation(
        name="s",
        method="static",
        roles=_roles(),
        balls=np.zeros((1, 2)),
        players=_formation([(0, 0)]).players,
    )
    with pytest.raises(FormationError, match="v3 holds DelaunayTriangulation only"):
        io.save(st, tmp_path / "s.conf", "v3")
    io.save(st, tmp_path / "s.txt", "static")
    assert io.load(tmp_path / "s.txt").players[0, 3].tolist() == pytest.approx(
        st.players[0, 3].tolist(), abs=0.005
    )
    with pytest.raises(FormationError, match="cannot write format 'csv'"):
        io.save(f, tmp_path / "x.csv", "csv")
    with pytest.raises(FormationError, match=r"nodir.*cannot write"):
        io.save(_formation([(0, 0)]), tmp_path / "nodir" / "x.yaml")
    bad = _formation([(0, 0)])
    bad.roles = (*bad.roles[:2], Role(3, "P3", "MF", "R", 5), *bad.roles[3:])
    with pytest.raises(FormationError, match="player 2 pairs with 3 but player 3 pairs with 5"):
        io.save(bad, tmp_path / "bad.yaml")
    assert not (tmp_path / "bad.yaml").exists()
