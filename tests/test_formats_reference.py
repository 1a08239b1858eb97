"""Every real formation file in ../shared/reference/formations: detection, counts, spot values from the
raw text, cross-format equality (pyrus2d v2 == helios-base JSON), round trips, obsolete rejection."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from formations import io
from formations.model import FormationError

REF = Path(__file__).resolve().parent.parent.parent / "shared" / "reference" / "formations"
OBSOLETE_HEADED = ("BPN", "UvA")


def _all_files() -> list[Path]:
    return sorted(REF.rglob("*.conf")) if REF.is_dir() else []


def _first_line(path: Path) -> str:
    for line in path.read_text().splitlines():
        s = line.strip()
        if s and not s.startswith("#") and not s.startswith("//"):
            return s
    return ""


def _is_obsolete(path: Path) -> bool:
    return "obsolete" in path.parts and not _first_line(path).startswith("Formation Static")


SUPPORTED = [p for p in _all_files() if not _is_obsolete(p)]
OBSOLETE = [p for p in _all_files() if _is_obsolete(p)] + (
    sorted((REF / "helios-base" / "obsolete").rglob("*.dat")) if REF.is_dir() else []
)


def _ids(paths: list[Path]) -> list[str]:
    return [str(p.relative_to(REF)) for p in paths]


@pytest.fixture(autouse=True)
def _need_reference(shared_dir: Path) -> None:
    """Skip (via the shared_dir fixture) when the reference material is absent."""


def _expected_format(path: Path) -> str:
    """The format from the first significant line, by an independent rule of thumb."""
    first = _first_line(path)
    if first.startswith("{"):
        return "json"
    if first.startswith("Method,"):
        return "csv"
    words = first.split()
    if words[:2] == ["Formation", "Static"]:
        return "static"
    return "v" + words[2] if len(words) > 2 else "v1"


def _raw_samples(path: Path, fmt: str) -> list[tuple[list[float], list[list[float]]]]:
    """(ball, 11 positions) per sample, read straight from the text with regexes / the json module."""
    text = path.read_text()
    out = []
    if fmt == "json":
        for d in json.loads(text)["data"]:
            out.append(
                ([d["ball"]["x"], d["ball"]["y"]], [[d[str(u)]["x"], d[str(u)]["y"]] for u in range(1, 12)])
            )
    elif fmt in ("v2", "v3"):
        blocks = re.split(r"^----- \d+ -----$", text, flags=re.M)[1:]
        for b in blocks:
            ball = re.search(r"^Ball (\S+) (\S+)$", b, flags=re.M)
            pl = re.findall(r"^(\d+) (\S+) (\S+)$", b, flags=re.M)
            out.append(([float(ball[1]), float(ball[2])], [[float(x), float(y)] for _, x, y in pl[:11]]))
    elif fmt == "v1":
        for line in text.splitlines():
            t = line.split()
            if len(t) == 24 and all(re.fullmatch(r"-?[\d.]+(e-?\d+)?", v) for v in t):
                v = [float(x) for x in t]
                out.append((v[:2], [v[2 + 2 * j : 4 + 2 * j] for j in range(11)]))
    elif fmt == "csv":
        for line in text.splitlines():
            if re.match(r"^\d+,", line):
                v = [float(x) for x in line.split(",")[1:]]
                out.append((v[:2], [v[2 + 2 * j : 4 + 2 * j] for j in range(11)]))
            elif line.startswith("Position,"):
                v = [float(x) for x in line.split(",")[1:]]
                out.append(([0.0, 0.0], [v[2 * j : 2 * j + 2] for j in range(11)]))
    elif fmt == "static":
        rows = re.findall(r"^\s*(\d+)\s+\S+\s+(\S+)\s+(\S+)\s*$", text, flags=re.M)
        out.append(([0.0, 0.0], [[float(x), float(y)] for _, x, y in rows]))
    return out


@pytest.mark.parametrize("path", SUPPORTED, ids=_ids(SUPPORTED))
def test_reference_file_loads_with_raw_values(path: Path) -> None:
    fmt = _expected_format(path)
    text = path.read_text()
    assert io.detect_format(text) == fmt
    f = io.load(path)
    raw = _raw_samples(path, fmt)
    assert raw, "the independent reader found no samples"
    if path.name == "example-json.conf":
        # librcsc refuses this file: two samples share ball (0, 0); both are all-zero, we keep one
        assert len(raw) == 2 and f.n_samples == 1
        raw = raw[:1]
    assert f.n_samples == len(raw)
    balls = np.array([b for b, _ in raw])
    players = np.array([p for _, p in raw])
    assert np.array_equal(f.balls, balls)
    assert np.array_equal(f.players, players)
    static = re.search(r'Formation Static|Method,Static|"method"\s*:\s*"Static"', text)
    assert f.method == ("static" if static else "delaunay")


def test_sample_counts_match_grep_counts() -> None:
    """Counts in the style of `grep -c`: sample separators, JSON indices, CSV rows, v1 data lines."""
    cases = {
        "librcsc/example-v2.conf": (r"^----- \d+ -----$", 115),
        "librcsc/example-v3.conf": (r"^----- \d+ -----$", 87),
        "librcsc/example-csv-dt.conf": (r"^\d+,", 68),
        "helios-base/formations-dt/normal-formation.conf": (r'"index"', 115),
        "helios-base/formations-dt/goalie-formation.conf": (r'"index"', 42),
        "librcsc/example-v1.conf": (r"^-?\d[\d.e-]* -?\d", 83),
    }
    for rel, (pattern, n) in cases.items():
        text = (REF / rel).read_text()
        assert len(re.findall(pattern, text, flags=re.M)) == n, rel
        assert io.load(REF / rel).n_samples == n, rel
    hdr = re.search(r"Begin Samples 2 (\d+)", (REF / "librcsc/example-v2.conf").read_text())
    assert hdr is not None and int(hdr[1]) == 115


def test_spot_values_from_raw_text() -> None:
    v2 = io.load(REF / "librcsc/example-v2.conf")
    assert v2.balls[0].tolist() == [54.5, -36.0]  # "Ball 54.5 -36"
    assert v2.players[0, 4].tolist() == [10.0, 8.0]  # "5 10 8"
    assert v2.players[114, 10].tolist() == [24.72, 14.15]  # last sample, "11 24.72 14.15"
    v1 = io.load(REF / "librcsc/example-v1.conf")
    assert v1.balls[0].tolist() == [5.0, 0.0]
    assert v1.players[0, 1].tolist() == [-11.8233, -4.76336]
    assert [r.name for r in v1.roles][:3] == ["Goalie", "CenterBack", "CenterBack"]
    csv = io.load(REF / "librcsc/example-csv-static.conf")
    assert csv.method == "static" and csv.players[0, 10].tolist() == [-0.385, 0.0]
    st = io.load(REF / "librcsc/example-static.conf")
    assert st.players[0, 8].tolist() == [-15.0, -10.0] and st.roles[8].name == "SideForward"


def test_roles_normalised_from_each_convention() -> None:
    v3 = io.load(REF / "librcsc/example-v3.conf")  # "4 DF SideBack -1", "5 DF SideBack 4"
    assert (v3.roles[3].pair, v3.roles[3].side, v3.roles[4].pair, v3.roles[4].side) == (5, "L", 4, "R")
    assert (v3.roles[1].pair, v3.roles[1].side, v3.roles[1].type) == (0, "C", "DF")
    csv = io.load(REF / "librcsc/example-csv-dt.conf")  # SymmetryNumber,0,-1,2,-1,4,0,-1,7,-1,9,0
    assert [r.pair for r in csv.roles] == [0, 3, 2, 5, 4, 0, 8, 7, 10, 9, 0]
    assert [r.side for r in csv.roles] == ["C", "L", "R", "L", "R", "C", "L", "R", "L", "R", "C"]
    old_json = io.load(REF / "librcsc/example-json.conf")  # pair -1 / k, no "side"
    assert [r.pair for r in old_json.roles] == [0, 3, 2, 5, 4, 0, 8, 7, 10, 9, 0]
    assert [r.side for r in old_json.roles][:3] == ["C", "L", "R"]


@pytest.mark.parametrize("path", SUPPORTED, ids=_ids(SUPPORTED))
def test_left_player_of_each_pair_stands_left(path: Path) -> None:
    """Independent geometry: the L partner's mean y is below the R partner's (y < 0 is left)."""
    f = io.load(path)
    if not np.any(f.players):
        pytest.skip("all-zero placeholder data")
    mean_y = f.players[:, :, 1].mean(axis=0)
    for r in f.roles:
        if r.pair and r.side == "L":
            assert mean_y[r.unum - 1] < mean_y[r.pair - 1], (r, mean_y)


PYRUS_HELIOS = [
    ("before_kick_off.conf", "before-kick-off.conf"),
    ("defense_formation.conf", "defense-formation.conf"),
    ("offense_formation.conf", "offense-formation.conf"),
    ("goalie_kick_opp_formation.conf", "goal-kick-opp.conf"),
    ("kickin_our_formation.conf", "kickin-our-formation.conf"),
    ("setplay_opp_formation.conf", "setplay-opp-formation.conf"),
    ("setplay_our_formation.conf", "setplay-our-formation.conf"),
]


@pytest.mark.parametrize(("pyrus", "helios"), PYRUS_HELIOS)
def test_pyrus_v2_equals_helios_json(pyrus: str, helios: str) -> None:
    """LICENSE-NOTE: pyrus2d's v2/Static files carry the same data as helios-base's JSON ones.

    Also checks that role types guessed from v2 names and sides/pairs derived from the -1/k
    convention equal what the JSON states explicitly.
    """
    a = io.load(REF / "pyrus2d" / pyrus)
    b = io.load(REF / "helios-base" / "formations-dt" / helios)
    assert a.method == b.method
    assert np.array_equal(a.balls, b.balls)
    assert np.array_equal(a.players, b.players)
    assert a.roles == b.roles


@pytest.mark.parametrize("path", SUPPORTED, ids=_ids(SUPPORTED))
def test_round_trips(path: Path, tmp_path: Path) -> None:
    """load -> save json/v3 -> load agrees to 0.005 m; YAML reproduces everything exactly."""
    f = io.load(path)
    targets = [("json", tmp_path / "x.json"), ("yaml", tmp_path / "x.yaml")]
    targets.append(("v3", tmp_path / "x.v3") if f.method == "delaunay" else ("static", tmp_path / "x.st"))
    for fmt, out in targets:
        io.save(f, out, fmt)
        g = io.load(out)
        assert io.detect_format(out.read_text()) == fmt
        assert g.method == f.method and g.n_samples == f.n_samples
        tol = 0.0 if fmt == "yaml" else 0.005 + 1e-9
        assert np.abs(g.balls - f.balls).max() <= tol
        assert np.abs(g.players - f.players).max() <= tol
        if fmt == "static":
            assert [r.name for r in g.roles] == [r.name for r in f.roles]
        else:
            assert g.roles == f.roles
        if fmt == "yaml":
            assert g.name == f.name


@pytest.mark.parametrize(
    "rel",
    [
        "formations-dt/normal-formation.conf",
        "formations-dt/goalie-formation.conf",
        "formations-dt/setplay-opp-formation.conf",
        "formations-dt/kickin-our-formation.conf",
    ],
)
def test_json_writer_reproduces_fedit2_bytes(rel: str, tmp_path: Path) -> None:
    """fedit2 wrote these DT files; our writer must reproduce them byte for byte."""
    src = REF / "helios-base" / rel
    out = tmp_path / "out.conf"
    io.save(io.load(src), out)
    assert out.read_bytes() == src.read_bytes()


@pytest.mark.parametrize("path", OBSOLETE, ids=_ids(OBSOLETE))
def test_obsolete_formats_rejected(path: Path) -> None:
    with pytest.raises(FormationError) as e:
        io.load(path)
    msg = str(e.value)
    assert "\n" not in msg and str(path) in msg
    first = _first_line(path)
    if first.split()[:2] in (["Formation", m] for m in OBSOLETE_HEADED):
        assert "unsupported format" in msg and first.split()[1] in msg
    else:
        assert "unknown format" in msg and first[:20] in msg
