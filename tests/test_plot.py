"""Pictures: valid PNGs of the requested size, and the plotted data is where the formation says.

Oracles: the PNG header parsed by hand (struct), the affine formation's exact positions, and Euler's
formula for the number of triangulation edges of a grid (E = 3V - 3 - h, h = points on the boundary).
"""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import numpy as np
import pytest
from test_check import affine_formation, affine_positions

pytest.importorskip("matplotlib")

from formations.plot import (
    INSTALL_HINT,
    PANEL_SIZE,
    PlotUnavailable,
    draw_pitch,
    plot_compare,
    plot_formation,
    with_method,
)


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from a PNG's IHDR chunk; asserts the signature."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def by_gid(ax, gid: str):  # type: ignore[no-untyped-def]
    found = [a for a in ax.get_children() if a.get_gid() == gid]
    assert len(found) == 1, f"expected one artist with gid {gid!r}, found {len(found)}"
    return found[0]


def test_plot_formation_png_and_marker_positions(tmp_path: Path) -> None:
    f = affine_formation()
    ball = (17.0, -9.5)
    out = tmp_path / "f.png"
    fig = plot_formation(f, ball, out, size=(640, 480))
    assert png_size(out) == (640, 480)
    (ax,) = fig.axes
    expected = affine_positions(np.array([ball]))[0]
    np.testing.assert_allclose(by_gid(ax, "players").get_offsets(), expected, atol=1e-9)
    np.testing.assert_allclose(by_gid(ax, "ball").get_offsets(), [ball])
    np.testing.assert_allclose(by_gid(ax, "samples").get_offsets(), f.balls)
    for j in range(11):
        label = by_gid(ax, f"unum-{j + 1}")
        assert label.get_text() == str(j + 1)
        np.testing.assert_allclose(label.get_position(), expected[j], atol=1e-9)
    # 9 x 7 grid: V = 63, h = 28 boundary points -> 3 * 63 - 3 - 28 = 158 edges.
    assert len(by_gid(ax, "triangulation").get_segments()) == 158
    # The highlighted triangle contains the ball.
    tri = by_gid(ax, "ball-triangle").get_xy()[:3]
    from matplotlib.path import Path as MplPath

    assert MplPath(tri).contains_point(ball)
    assert ax.yaxis_inverted()


def test_draw_pitch_reusable_and_y_down() -> None:
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    draw_pitch(ax)
    lo, hi = ax.get_ylim()
    assert lo > hi  # +y down
    x0, x1 = ax.get_xlim()
    assert x0 < -52.5 and x1 > 52.5 and hi < -34 and lo > 34
    # Dimensions from the protocol doc: field 105 x 68, penalty areas 16.5 x 40.32, goal areas
    # 5.5 x 18.32, goals 2.44 deep x 14.02 wide, centre circle r 9.15.
    from matplotlib.patches import Circle, Rectangle

    rects = sorted(
        (round(p.get_width(), 2), round(p.get_height(), 2), round(p.get_x(), 2))
        for p in ax.patches
        if isinstance(p, Rectangle)
    )
    assert rects == sorted(
        [(105.0, 68.0, -52.5), (16.5, 40.32, -52.5), (16.5, 40.32, 36.0), (5.5, 18.32, -52.5),
         (5.5, 18.32, 47.0), (2.44, 14.02, -54.94), (2.44, 14.02, 52.5)]
    )
    (circle,) = [p for p in ax.patches if isinstance(p, Circle)]
    assert circle.get_radius() == pytest.approx(9.15) and tuple(circle.center) == (0, 0)


def test_plot_compare_two_methods(tmp_path: Path) -> None:
    f = affine_formation()
    ball = (-8.0, 13.0)
    out = tmp_path / "c.png"
    fig = plot_compare([f, "ngnet"], ball, out)
    assert png_size(out) == (2 * PANEL_SIZE[0], PANEL_SIZE[1])
    left, right = fig.axes
    exact = affine_positions(np.array([ball]))[0]
    np.testing.assert_allclose(by_gid(left, "players").get_offsets(), exact, atol=1e-9)
    ngnet = with_method(f, "ngnet").positions(ball)
    np.testing.assert_allclose(by_gid(right, "players").get_offsets(), ngnet, atol=1e-9)
    np.testing.assert_allclose(by_gid(right, "reference").get_offsets(), exact, atol=1e-9)
    assert "ngnet" in right.get_title() and "training RMS" in right.get_title()
    assert "nan" not in right.get_title()
    assert f.method == "delaunay"  # the input formation is not changed


def test_plot_compare_needs_a_formation_first() -> None:
    from formations.model import FormationError

    with pytest.raises(FormationError):
        plot_compare(["ngnet"], (0, 0), None)


def test_bad_ball_is_a_formation_error() -> None:
    from formations.model import FormationError

    with pytest.raises(FormationError, match="ball"):
        plot_formation(affine_formation(), ("a", 1), None)


def test_missing_matplotlib_gives_install_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in list(sys.modules):
        if name == "matplotlib" or name.startswith("matplotlib."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # makes "import matplotlib" raise ImportError
    with pytest.raises(PlotUnavailable) as exc:
        plot_formation(affine_formation(), (0, 0), None)
    assert str(exc.value) == INSTALL_HINT == "install the plot extra: pip install delaunay-fc[plot]"


def test_player_map_marks_the_folded_triangles(tmp_path: Path) -> None:
    from test_check import index_of

    from formations.delaunay import DelaunayPositioner
    from formations.plot import plot_player_map

    f = affine_formation()
    k = index_of(f, 12.5, -10.0)
    f.players[k, [6, 7]] = f.players[k, [7, 6]]  # swap 7 and 8 at sample k
    out = tmp_path / "m.png"
    fig = plot_player_map(f, 7, out, ball=(12.5, -10.0), size=(800, 300))
    assert png_size(out) == (800, 300)
    left, right = fig.axes
    np.testing.assert_allclose(by_gid(left, "vertices").get_offsets(), f.balls)
    np.testing.assert_allclose(by_gid(right, "vertices").get_offsets(), f.players[:, 6])
    # Oracle: triangles where the positioner's finite-difference Jacobian for player 7 is negative.
    pos = DelaunayPositioner(f.balls, f.players)
    h = 1e-5
    expected = []
    for t in pos.triangles:
        c = f.balls[t].mean(axis=0)
        p0 = pos.positions(c)[6]
        jx = (pos.positions(c + np.array([h, 0.0]))[6] - p0) / h
        jy = (pos.positions(c + np.array([0.0, h]))[6] - p0) / h
        if jx[0] * jy[1] - jx[1] * jy[0] < -0.01:
            expected.append(sorted(map(tuple, f.balls[t])))
    got = [sorted(map(tuple, poly[:3])) for poly in (p.vertices for p in by_gid(left, "folded").get_paths())]
    assert expected and sorted(got) == sorted(expected)
    assert all((12.5, -10.0) in tri for tri in got)  # every fold touches the swapped sample
    np.testing.assert_allclose(by_gid(right, "player").get_offsets(), [f.players[k, 6]], atol=1e-9)


def test_player_map_bad_unum() -> None:
    from formations.model import FormationError
    from formations.plot import plot_player_map

    with pytest.raises(FormationError, match="uniform number 12"):
        plot_player_map(affine_formation(), 12)
