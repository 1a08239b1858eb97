"""scripts/backpass_report.py on the reference helios-vs-helios half (teams HELIOS_A and HELIOS_B)."""

from __future__ import annotations

import gzip
import re
from pathlib import Path

from script_module import load_script


def test_the_report_counts_the_referees_catches_and_agrees(shared_dir: Path, tmp_path: Path) -> None:
    src = shared_dir / "reference" / "matches"
    half = tmp_path / "half1"
    half.mkdir()
    (half / "20260101000000-HELIOS_base_2-vs-HELIOS_other_0.rcg.gz").symlink_to(
        src / "helios-vs-helios-synch-half.rcg.gz")
    (half / "20260101000000-HELIOS_base_2-vs-HELIOS_other_0.rcl.gz").symlink_to(
        src / "helios-vs-helios-synch-half.rcl.gz")
    with gzip.open(src / "helios-vs-helios-synch-half.rcl.gz", "rt", errors="replace") as fh:
        text = fh.read()
    left_catches = len(re.findall(r"\(referee (?:goalie_catch_ball|back_pass)_l\)", text))
    br = load_script("backpass_report")
    judged, back, wrong, refused, needless = br.report(half, "HELIOS_A")
    assert judged == left_catches >= 1 and wrong == 0 and back == 0
    assert refused == needless == 0  # no player logs here
    assert br.main([str(tmp_path), "--team", "HELIOS_A"]) == 0


def test_errors_are_one_line(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    br = load_script("backpass_report")
    assert br.main([str(tmp_path / "missing")]) == 2
    assert br.main([str(tmp_path)]) == 2
    (tmp_path / "x-A_0-vs-B_0.rcg").write_text("ULG5\n")
    (tmp_path / "x-A_0-vs-B_0.rcl").write_text("")
    assert br.main([str(tmp_path)]) == 2  # DelaunayFC is neither side
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(e.startswith("backpass_report: ") for e in err)
