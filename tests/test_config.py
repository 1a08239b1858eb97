"""conf/team.yaml loading: defaults, path resolution relative to the file, one-line errors."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from team.config import SITUATIONS, ConfigError, TeamConfig, load_config

ROOT = Path(__file__).resolve().parent.parent


def write(tmp_path: Path, text: str, files: tuple[str, ...] = ("bko.yaml", "normal.yaml")) -> Path:
    fdir = tmp_path / "forms"
    fdir.mkdir(exist_ok=True)
    for name in files:
        (fdir / name).write_text("placeholder\n")
    cfg = tmp_path / "team.yaml"
    cfg.write_text(text)
    return cfg


GOOD = """
team: Foo-1
port: 7000
version: 18
synch: true
formation_dir: forms
formations:
  before_kick_off: bko.yaml
  normal: normal.yaml
  offense:
"""


def test_good_file_and_relative_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    cfg_path = write(tmp_path, GOOD)
    monkeypatch.chdir(ROOT)  # paths are relative to the config file, not to the working directory
    cfg = load_config(cfg_path)
    assert (cfg.team, cfg.port, cfg.version, cfg.synch, cfg.host) == ("Foo-1", 7000, 18, True, "127.0.0.1")
    assert cfg.formations["normal"] == (tmp_path / "forms" / "normal.yaml").resolve()
    assert cfg.formations["offense"] is None
    assert set(cfg.formations) == set(SITUATIONS)
    assert cfg.formation_path("offense") == cfg.formations["normal"]  # empty falls back to normal
    assert cfg.formation_path("before_kick_off") == (tmp_path / "forms" / "bko.yaml").resolve()


def test_formation_dir_override(tmp_path: Path) -> None:
    cfg_path = write(tmp_path, GOOD)
    other = tmp_path / "other"
    other.mkdir()
    with pytest.raises(ConfigError, match="other"):
        load_config(cfg_path, formation_dir=other)  # the files are not in the override dir
    for name in ("bko.yaml", "normal.yaml"):
        (other / name).write_text("x\n")
    assert (
        load_config(cfg_path, formation_dir=other).formations["normal"] == (other / "normal.yaml").resolve()
    )


@pytest.mark.parametrize(
    ("edit", "pattern"),
    [
        ("colour: red\n", r"team\.yaml: unknown field 'colour'"),
        ("port: abc\n", r"field 'port': expected int, got 'abc'"),
        ("port: true\n", r"field 'port': expected int, got True"),
        ("synch: 1\n", r"field 'synch': expected bool, got 1"),
        ("port: 70000\n", r"field 'port': 70000 is not in 1\.\.65535"),
        ("version: 17\n", r"field 'version': 17 is not one of \(18, 19\)"),
        ("team: Bad.Name\n", r"field 'team': 'Bad.Name' is not 1-15 characters"),
        ("team: ABCDEFGHIJKLMNOP\n", r"field 'team'"),
        ("server_timeout: 0\n", r"field 'server_timeout'"),
        ("substitutions: [2]\n", r"field 'substitutions': expected dict, got \[2\]"),
        ("substitutions:\n  when: 5\n", r"unknown field 'substitutions\.when' \(known: before_end, unums\)"),
        ("substitutions:\n  before_end: -1\n", r"'substitutions\.before_end': -1 must be >= 0 cycles"),
        ("substitutions:\n  before_end: soon\n", r"'substitutions\.before_end': expected int, got 'soon'"),
        ("substitutions:\n  unums: 2\n", r"'substitutions\.unums': expected list, got 2"),
        ("substitutions:\n  unums: [2, 1]\n", r"'substitutions\.unums': 1 is not a field player's number 2"),
        ("substitutions:\n  unums: [2, x]\n", r"'substitutions\.unums': 'x' is not a field player's number"),
        ("substitutions:\n  unums: [3, 3]\n", r"'substitutions\.unums': \[3, 3\] names a player twice"),
    ],
)
def test_bad_fields_give_one_line_errors(tmp_path: Path, edit: str, pattern: str) -> None:
    key = edit.split(":")[0]
    lines = [ln for ln in GOOD.splitlines() if not ln.startswith(key + ":")]
    cfg_path = write(tmp_path, "\n".join(lines) + "\n" + edit)
    with pytest.raises(ConfigError, match=pattern) as info:
        load_config(cfg_path)
    assert "\n" not in str(info.value)


def test_substitutions_default_and_given(tmp_path: Path) -> None:
    """Absent: the coach substitutes 2, 3, 6 in the last 1000 cycles; given: as written; 0 switches it off."""
    cfg = load_config(write(tmp_path, GOOD))
    assert (cfg.sub_before_end, cfg.sub_unums) == (1000, (2, 3, 6))
    cfg = load_config(write(tmp_path, GOOD + "substitutions:\n  before_end: 0\n  unums: [7, 11]\n"))
    assert (cfg.sub_before_end, cfg.sub_unums) == (0, (7, 11))


def test_missing_formation_file_is_named(tmp_path: Path) -> None:
    cfg_path = write(tmp_path, GOOD, files=("bko.yaml",))
    with pytest.raises(ConfigError, match=r"formations\.normal': file not found: .*forms/normal\.yaml"):
        load_config(cfg_path)


def test_required_and_unknown_situations(tmp_path: Path) -> None:
    cfg_path = write(tmp_path, GOOD.replace("  normal: normal.yaml\n", ""))
    with pytest.raises(ConfigError, match=r"'formations\.normal' is required"):
        load_config(cfg_path)
    cfg_path = write(tmp_path, GOOD + "  corner: bko.yaml\n")
    with pytest.raises(ConfigError, match=r"unknown field 'formations\.corner'"):
        load_config(cfg_path)
    cfg_path = write(tmp_path, GOOD.replace("normal: normal.yaml", "normal: [a, b]"))
    with pytest.raises(ConfigError, match=r"'formations\.normal': expected a file name"):
        load_config(cfg_path)


def test_unreadable_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nope\.yaml: cannot read config"):
        load_config(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("team: a\nformations: [\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml:\d+: invalid YAML"):
        load_config(bad)
    top = tmp_path / "list.yaml"
    top.write_text("- a\n- b\n")
    with pytest.raises(ConfigError, match="mapping"):
        load_config(top)


def test_overrides_ignore_none() -> None:
    cfg = TeamConfig(formations={"normal": Path("/x")})
    new = cfg.with_overrides(port=7000, team=None)
    assert (new.port, new.team) == (7000, "DelaunayFC")


def test_shipped_config_is_valid_when_its_formations_exist() -> None:
    path = ROOT / "conf" / "team.yaml"
    try:
        cfg = load_config(path)
    except ConfigError as exc:
        if "file not found" in str(exc):
            pytest.skip(f"formation files not committed yet: {exc}")
        raise
    assert cfg.team == "DelaunayFC" and cfg.version == 19
    assert all(os.path.isfile(p) for p in cfg.formations.values() if p is not None)
