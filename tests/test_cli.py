"""``python -m formations``: show/check/convert/plot output, exit codes (0 ok, 1 check errors, 2 bad input).

Oracles: the affine formation's exact positions, the helios-base file read with the json module,
round trips through the writers, the PNG header.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from test_check import HELIOS_NORMAL, affine_formation, affine_positions, index_of

from formations.cli import main
from formations.io import load, save


@pytest.fixture
def clean_file(tmp_path: Path) -> Path:
    path = tmp_path / "clean.yaml"
    save(affine_formation(name="clean"), str(path), fmt="yaml")
    return path


@pytest.fixture
def broken_file(tmp_path: Path) -> tuple[Path, int]:
    f = affine_formation(name="broken")
    k = index_of(f, 37.5, -20.0)
    f.players[k, 8] = (20.0, -37.0)
    path = tmp_path / "broken.yaml"
    save(f, str(path), fmt="yaml")
    return path, k


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {lines}"
    return lines[0]


def test_show_prints_summary_roles_and_positions(
    clean_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["show", str(clean_file), "--ball", "10", "-8"]) == 0
    out = capsys.readouterr().out
    assert "name:    clean" in out and "method:  delaunay" in out
    # 9 x 7 grid over 100 x 60 m: hull area 6000 m^2; triangles 2V - 2 - h = 126 - 2 - 28 = 96.
    assert "samples: 63" in out and "hull area: 6000.0 m^2" in out and "triangles: 96" in out
    assert "SideForward" in out
    rows = [line.split() for line in out.splitlines()[-11:]]
    got = np.array([[float(r[-2]), float(r[-1])] for r in rows])
    np.testing.assert_allclose(got, affine_positions(np.array([[10.0, -8.0]]))[0], atol=0.006)


def test_show_helios_roles(shared_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = shared_dir / HELIOS_NORMAL
    raw = json.loads(path.read_text())
    assert main(["show", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"samples: {len(raw['data'])}" in out
    for r in raw["role"]:
        assert any(line.split()[:2] == [str(r["number"]), r["name"]] for line in out.splitlines())


def test_check_exit_codes_and_json(
    clean_file: Path, broken_file: tuple[Path, int], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", str(clean_file)]) == 0
    assert "0 errors, 0 warnings" in capsys.readouterr().out
    path, k = broken_file
    assert main(["check", str(path), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["samples"] == 63 and report["counts"]["error"] >= 1
    off = [x for x in report["findings"] if x["kind"] == "off_pitch"]
    assert [(x["samples"], x["players"], x["level"]) for x in off] == [([k], [9], "error")]
    # A threshold flag changes the verdict: 3 m off the pitch is within a 5 m margin.
    relaxed = ["--pitch-margin", "5", "--loo-error", "100", "--loo-warning", "100"]
    assert main(["check", str(path), *relaxed]) == 0


def test_check_text_limits_output(shared_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(shared_dir / HELIOS_NORMAL), "--limit", "3"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("(115 samples, method delaunay)")
    assert sum(line.startswith("warning fold ") and "more" not in line for line in out) == 3
    assert any(line.startswith("warning fold") and "more" in line for line in out)


def test_convert_round_trips(clean_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    original = load(str(clean_file))
    for fmt, name in (("json", "out.conf"), ("v3", "out.v3.conf"), ("yaml", "out.yaml")):
        out = tmp_path / name
        assert main(["convert", str(clean_file), str(out), "--to", fmt]) == 0
        back = load(str(out))
        assert back.n_samples == original.n_samples
        order = np.lexsort(back.balls.T[::-1])
        ref = np.lexsort(original.balls.T[::-1])
        np.testing.assert_allclose(back.balls[order], original.balls[ref], atol=0.006)
        np.testing.assert_allclose(back.players[order], original.players[ref], atol=0.006)
    assert "wrote" in capsys.readouterr().out


def test_convert_mirror_completes_half(tmp_path: Path) -> None:
    full = affine_formation()
    half = affine_formation(full.balls[full.balls[:, 1] >= 0], name="half")
    src = tmp_path / "half.yaml"
    save(half, str(src), fmt="yaml")
    out = tmp_path / "full.yaml"
    assert main(["convert", str(src), str(out), "--mirror"]) == 0
    back = load(str(out))
    assert back.n_samples == full.n_samples  # 4 rows y > 0 mirrored + the axis row: 7 x 9
    np.testing.assert_allclose(back.players, affine_positions(back.balls), atol=0.006)


def test_plot_writes_png(clean_file: Path, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from test_plot import png_size

    out = tmp_path / "p.png"
    assert main(["plot", str(clean_file), "--ball", "0", "0", "-o", str(out), "--size", "400", "300"]) == 0
    assert png_size(out) == (400, 300)
    out2 = tmp_path / "c.png"
    assert main(["plot", str(clean_file), "--ball", "5", "5", "-o", str(out2), "--compare", "ngnet"]) == 0
    w, h = png_size(out2)
    assert w == 2 * h * 1000 // 700
    out3 = tmp_path / "m.png"
    assert main(["plot", str(clean_file), "--ball", "5", "5", "-o", str(out3), "--map", "9"]) == 0
    assert png_size(out3) == (2000, 700)


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["show", "/nonexistent/x.yaml"], "no such file"),
        (["check", "/nonexistent/x.yaml"], "no such file"),
        (["show", "{clean}", "--ball", "x", "1"], "not a number"),
        (["show", "{clean}", "--ball", "nan", "1"], "not a finite number"),
        (["check", "{clean}", "--player-distance", "-1"], "player_distance"),
        (["convert", "{clean}", "/nonexistent/dir/out.yaml"], "out.yaml"),
        (["convert", "{clean}", "{tmp}/o.x", "--to", "xml"], "invalid choice"),
        (["frobnicate"], "invalid choice"),
        (["plot", "{clean}", "-o", "{tmp}/p.png"], "--ball"),
        (["show", "{garbage}"], "garbage.yaml"),
        (["plot", "{clean}", "--ball", "0", "0", "-o", "{tmp}/m.png", "--map", "0"], "uniform number 0"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    argv: list[str], needle: str, clean_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    garbage = tmp_path / "garbage.yaml"
    garbage.write_text("this: [is not, a formation\n")
    argv = [a.format(clean=clean_file, tmp=tmp_path, garbage=garbage) for a in argv]
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse usage errors
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err
    assert needle in one_line(err)


def test_plot_without_matplotlib_exits_2(
    clean_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in list(sys.modules):
        if name == "matplotlib" or name.startswith("matplotlib."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["plot", str(clean_file), "--ball", "0", "0", "-o", str(tmp_path / "x.png")]) == 2
    assert "pip install delaunay-fc[plot]" in one_line(capsys.readouterr().err)


def run_module(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "formations", *args], capture_output=True, text=True, timeout=120, check=False
    )


def test_subprocess_exit_codes(clean_file: Path, broken_file: tuple[Path, int]) -> None:
    ok = run_module("check", str(clean_file))
    assert ok.returncode == 0, ok.stderr
    bad = run_module("check", str(broken_file[0]))
    assert bad.returncode == 1 and "off_pitch" in bad.stdout
    missing = run_module("check", "/nonexistent/f.conf")
    assert missing.returncode == 2 and "Traceback" not in missing.stderr
    assert "no such file" in one_line(missing.stderr)
    unknown = run_module("nosuchcommand")
    assert unknown.returncode == 2 and "invalid choice" in one_line(unknown.stderr)


def test_help_lists_subcommands() -> None:
    r = run_module("--help")
    assert r.returncode == 0
    for cmd in ("show", "check", "convert", "plot"):
        assert cmd in r.stdout
