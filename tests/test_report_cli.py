"""The reports' shared shell: exit status and one stderr line for unusable input, progress per item."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay.report_cli import ReportError, rcg_paths, reading, report_parser, run_report


def test_run_report_turns_input_errors_into_one_line_and_status_2(capsys: pytest.CaptureFixture[str]) -> None:
    def bad_value() -> None:
        raise ReportError("no usable decisions in x")

    def missing() -> None:
        open("/nonexistent/dir/file.rcg")  # noqa: SIM115

    assert run_report("some_report", bad_value) == 2
    err = capsys.readouterr().err
    assert err == "some_report: error: no usable decisions in x\n"
    assert run_report("some_report", missing) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("some_report: error: ")
    assert "/nonexistent/dir/file.rcg" in err[0]
    assert run_report("some_report", lambda: print("table")) == 0
    assert capsys.readouterr().out == "table\n"


def test_run_report_lets_programming_errors_through() -> None:
    def broken() -> None:
        raise KeyError("bug")

    with pytest.raises(KeyError):
        run_report("some_report", broken)


def test_reading_reports_progress_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    assert list(reading(["a", "b"])) == ["a", "b"]
    assert capsys.readouterr().err.splitlines() == ["reading 1/2: a", "reading 2/2: b"]


def test_report_parser_inputs_and_team() -> None:
    args = report_parser("Title line.\nMore.").parse_args(["d1", "d2"])
    assert args.dirs == ["d1", "d2"] and args.team == "DelaunayFC"
    args = report_parser("T", inputs="matches", team=False).parse_args(["m.rcg"])
    assert args.matches == ["m.rcg"] and not hasattr(args, "team")
    with pytest.raises(SystemExit):
        report_parser("T").parse_args([])  # at least one input


def test_chance_report_names_a_bad_band(capsys: pytest.CaptureFixture[str]) -> None:
    assert load_script("chance_report").main(["x.rcg", "--band", "20", "15"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == ["chance_report: error: --band 20 15 must rise and --ahead 5 be >= 0"]


def test_rcg_paths_skip_an_aborted_halfs_dangling_link(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """A half killed mid-match leaves incomplete.rcg pointing at nothing: the directory's real logs are
    still found (a file argument as itself), and a directory with only such a link is a one-line error
    naming it."""
    (tmp_path / "half1").mkdir()
    (tmp_path / "half2").mkdir()
    real = tmp_path / "half1" / "m.rcg"
    real.write_text("ULG6\n")
    (tmp_path / "half2" / "incomplete.rcg").symlink_to(tmp_path / "half2" / "gone.rcg")
    assert rcg_paths([str(tmp_path)]) == [real]
    assert rcg_paths([str(real), str(tmp_path / "half1")]) == [real, real]
    with pytest.raises(FileNotFoundError, match=r"half2: no \.rcg"):
        rcg_paths([str(tmp_path / "half2")])
    assert load_script("goal_report").main([str(tmp_path / "half2")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("goal_report: error: ") and "half2" in err[0]
