"""Experiment files: the shipped ones load; every kind of bad field is one line naming file, field, value."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from formations import io as fio
from team.experiment.config import ExperimentError, load_experiment, parse_experiment

ROOT = Path(__file__).resolve().parent.parent
EXP = ROOT / "conf" / "experiments"


def _write(tmp_path: Path, data: dict) -> Path:
    p = tmp_path / "exp.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


def _base() -> dict:
    f = str(ROOT / "conf" / "formations")
    return {
        "name": "t",
        "halves": 2,
        "cycles": 100,
        "sets": {"all": f + "/paper-all.yaml", "minimum": f + "/paper-minimum.yaml"},
        "kick_off_formation": f + "/before-kick-off.yaml",
    }


def test_paper_matrix_is_every_method_on_every_set() -> None:
    exp = load_experiment(EXP / "paper.yaml")
    names = {c.name for c in exp.configurations}
    assert names == {f"{m}-{s}" for m in ("delaunay", "ngnet", "sbsp") for s in ("all", "biased", "minimum")}
    assert exp.halves == 50 and exp.cycles == 3000 and exp.synch
    specs = exp.matches("/tmp/logs")
    assert len(specs) == 450
    assert len({s.id for s in specs}) == 450
    # the same seeds for every configuration (paired design): half k has seed 1 + k
    assert {s.seed for s in specs if s.config == "ngnet-biased"} == set(range(1, 51))


def test_smoke_file_loads() -> None:
    exp = load_experiment(EXP / "smoke.yaml")
    assert [c.name for c in exp.configurations] == ["delaunay-all", "ngnet-biased"]
    assert exp.opponent_config is not None and exp.opponent_config.name == "sbsp-all"


def test_spec_files_are_valid_team_and_formation_files(tmp_path: Path) -> None:
    """The files a spec carries load with the team's own config loader and formation reader."""
    from team.config import load_config

    exp = load_experiment(EXP / "paper.yaml")
    spec = next(s for s in exp.matches(tmp_path) if s.config == "sbsp-biased")
    for name, text in spec.files.items():
        (tmp_path / name).write_text(text)
    cfg = load_config(tmp_path / "left-team.yaml")
    assert cfg.team == "DelaunayFC"
    left = fio.load(cfg.formation_path("normal"))
    assert left.method == "sbsp" and left.sbsp is not None
    biased = fio.load(ROOT / "conf" / "formations" / "paper-biased.yaml")
    assert left.n_samples == biased.n_samples
    right = fio.load(load_config(tmp_path / "right-team.yaml").formation_path("normal"))
    assert right.method == "delaunay"
    assert "{log_dir}/left-team.yaml" in spec.left_command and "{port}" in spec.left_command


def test_ngnet_options_reach_the_formation_file(tmp_path: Path) -> None:
    d = _base() | {"methods": ["ngnet"], "ngnet": {"sigma_scale": 2.0}}
    exp = load_experiment(_write(tmp_path, d))
    spec = exp.matches(tmp_path)[0]
    f = fio.loads(spec.files["left-formation.yaml"])
    assert f.method == "ngnet" and f.options == {"sigma_scale": 2.0}


def test_opponent_command(tmp_path: Path) -> None:
    cmd = "/opt/src/helios-base/src/start.sh -h {host} -p {port} -t {team}"
    exp = load_experiment(_write(tmp_path, _base() | {"opponent": {"name": "HELIOS", "command": cmd}}))
    spec = exp.matches(tmp_path)[0]
    assert spec.right_command == cmd and spec.right_name == "HELIOS"
    assert "right-team.yaml" not in spec.files


@pytest.mark.parametrize(
    ("change", "field", "value"),
    [
        ({"halves": 0}, "'halves'", "0"),
        ({"cycles": "many"}, "'cycles'", "'many'"),
        ({"synch": 1}, "'synch'", "1"),
        ({"colour": "red"}, "'colour'", "unknown field"),
        ({"methods": ["delaunay", "kmeans"]}, "'methods'", "'kmeans'"),
        ({"sets": {"all": "nope.yaml"}}, "'sets.all'", "nope.yaml"),
        ({"sets": {}}, "'sets'", "at least one"),
        ({"configurations": [{"method": "ngnet", "set": "biased"}]}, "configurations[0].set", "'biased'"),
        ({"configurations": [{"method": "ngnet"}]}, "configurations[0]", "{'method': 'ngnet'}"),
        ({"configurations": [{"method": "sbsp", "set": "all"}] * 2}, "'configurations'", "twice"),
        ({"ngnet": {"sigma": 2}}, "'ngnet'", "'sigma'"),
        ({"ngnet": {"eta": -1}}, "'ngnet'", "-1"),
        ({"team": "a team"}, "'team'", "'a team'"),
        ({"opponent": {"name": "DelaunayFC"}}, "'opponent.name'", "'DelaunayFC'"),
        ({"opponent": {"method": "ngnet", "set": "biased"}}, "opponent.set", "'biased'"),
        ({"opponent": {"command": "start.sh -h {host}"}}, "'opponent.command'", "{port}"),
        ({"opponent": {"command": "x {port}", "method": "sbsp"}}, "'opponent'", "not both"),
        ({"opponent": {"side": "left"}}, "'opponent.side'", "unknown field"),
        ({"keep_logs": "some"}, "'keep_logs'", "'some'"),
        ({"server_args": ["half_time=3"]}, "'server_args[0]'", "'half_time=3'"),
        ({"timeout": -5}, "'timeout'", "-5"),
        ({"name": "a/b"}, "'name'", "'a/b'"),
    ],
)
def test_bad_fields_name_file_field_value(tmp_path: Path, change: dict, field: str, value: str) -> None:
    path = _write(tmp_path, _base() | change)
    with pytest.raises(ExperimentError) as e:
        load_experiment(path)
    msg = str(e.value)
    assert "\n" not in msg
    assert msg.startswith(str(path))
    assert field in msg and value in msg


def test_missing_required_field(tmp_path: Path) -> None:
    d = _base()
    del d["cycles"]
    with pytest.raises(ExperimentError, match=r"field 'cycles' is required"):
        load_experiment(_write(tmp_path, d))


def test_bad_formation_file_is_named(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: delaunay-fc-formation\nversion: 1\nname: x\nmethod: delaunay\nroles: 3\n")
    with pytest.raises(ExperimentError) as e:
        load_experiment(_write(tmp_path, _base() | {"sets": {"all": str(bad)}}))
    assert "'sets.all'" in str(e.value) and "bad.yaml" in str(e.value)


def test_unreadable_and_invalid_yaml(tmp_path: Path) -> None:
    with pytest.raises(ExperimentError, match="cannot read"):
        load_experiment(tmp_path / "absent.yaml")
    p = tmp_path / "x.yaml"
    p.write_text("name: [unclosed\n")
    with pytest.raises(ExperimentError, match=r"x\.yaml:\d+: invalid YAML"):
        load_experiment(p)
    with pytest.raises(ExperimentError, match="mapping at the top level"):
        parse_experiment([1, 2])


def test_cli_plan_and_bad_file_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from team.experiment.__main__ import main

    assert main(["plan", str(EXP / "smoke.yaml")]) == 0
    assert "2 halves in total" in capsys.readouterr().out
    path = _write(tmp_path, _base() | {"halves": -1})
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'halves'" in err[0] and "-1" in err[0]
    assert main(["run", str(EXP / "smoke.yaml"), "--executor", "spark://x"]) == 2
    assert "--executor" in capsys.readouterr().err
