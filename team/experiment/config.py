"""Experiment files (conf/experiments/*.yaml): configurations (method x sample set), opponent, halves.

``load_experiment(path)`` validates everything up front (sample-set files, NGnet options, names,
numbers) and raises ``ExperimentError`` with one line naming the file, field and value. The result
is an ``Experiment`` whose ``matches(log_root)`` lists the self-contained ``MatchSpec`` of every half.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from formations import io as fio
from formations.model import Formation, FormationError
from team.config import TEAM_NAME_RE, read_yaml
from team.experiment.positioning import METHODS, method_formation

KEEP_LOGS = ("all", "games", "failed")
KICK_OFF_DEFAULT = "../formations/before-kick-off.yaml"
OUR_TEAM_COMMAND = (
    "{python} -m team start --config {log_dir}/%(side)s-team.yaml --host {host} --port {port} "
    "--team {team} --{mode} --log-dir {log_dir}"
)
_TOP = {
    "name": str, "halves": int, "cycles": int, "synch": bool, "seed": int, "sets": dict, "methods": list,
    "configurations": list, "ngnet": dict, "team": str, "opponent": dict, "kick_off_formation": str,
    "server_args": list, "keep_logs": str, "connect_timeout": (int, float), "timeout": (int, float),
}  # fmt: skip
_REQUIRED = ("name", "halves", "cycles", "sets")
_OPPONENT = {"name": str, "method": str, "set": str, "command": str}


class ExperimentError(ValueError):
    """An experiment file that cannot be used; one line naming file, field and value."""


@dataclass(frozen=True)
class Configuration:
    """One tested team: positioning ``method`` trained on sample set ``set``; named METHOD-SET."""

    method: str
    set: str

    @property
    def name(self) -> str:
        """The configuration's name, e.g. ``ngnet-biased``."""
        return f"{self.method}-{self.set}"


@dataclass(frozen=True)
class MatchSpec:
    """Everything one worker needs to play one half, with no file of this host (picklable).

    ``files`` maps file names to text written into ``log_dir`` before the teams start (the team
    configs and formation files of our team(s)); the commands refer to them through ``{log_dir}``.
    """

    id: str
    experiment: str
    config: str
    method: str
    set: str
    half: int
    seed: int
    cycles: int
    synch: bool
    left_command: str
    right_command: str
    left_name: str
    right_name: str
    opponent: str
    log_dir: str
    files: dict[str, str] = field(default_factory=dict)
    server_args: tuple[str, ...] = ()
    keep_logs: str = "games"
    connect_timeout: float = 60.0
    timeout: float | None = None


@dataclass
class Experiment:
    """A validated experiment file."""

    name: str
    halves: int
    cycles: int
    synch: bool
    seed: int
    sets: dict[str, Formation]
    configurations: list[Configuration]
    ngnet: dict[str, Any]
    team: str
    opponent_name: str
    opponent_config: Configuration | None  # our own team with this configuration ...
    opponent_command: str | None  # ... or any start command
    kick_off: Formation
    server_args: tuple[str, ...] = ()
    keep_logs: str = "games"
    connect_timeout: float = 60.0
    timeout: float | None = None
    source: Path | None = None

    def match_id(self, config: Configuration, half: int) -> str:
        """Stable id of one half, e.g. ``ngnet-biased-007`` (the resume key)."""
        return f"{config.name}-{half:03d}"

    def _team_files(self, side: str, config: Configuration, team: str) -> dict[str, str]:
        formation = method_formation(self.sets[config.set], config.method, self.ngnet)
        formation = dataclasses.replace(formation, name=f"{config.name}")
        team_yaml = (
            f"# written by team.experiment for {config.name}\nteam: {team}\nformation_dir: .\n"
            "formations:\n  before_kick_off: before-kick-off.yaml\n"
            f"  normal: {side}-formation.yaml\n"
        )
        return {f"{side}-formation.yaml": fio.dumps(formation, "yaml"), f"{side}-team.yaml": team_yaml}

    def matches(self, log_root: str | Path) -> list[MatchSpec]:
        """Every half of every configuration, in order (configuration-major); logs under ``log_root``."""
        root = Path(log_root).resolve()
        common = {"before-kick-off.yaml": fio.dumps(self.kick_off, "yaml")}
        right_files: dict[str, str] = {}
        if self.opponent_config is not None:
            right_files = self._team_files("right", self.opponent_config, self.opponent_name)
            right_cmd = OUR_TEAM_COMMAND % {"side": "right"}
        else:
            assert self.opponent_command is not None
            right_cmd = self.opponent_command
        out = []
        for config in self.configurations:
            files = {**common, **self._team_files("left", config, self.team), **right_files}
            for half in range(self.halves):
                mid = self.match_id(config, half)
                out.append(
                    MatchSpec(
                        id=mid, experiment=self.name, config=config.name, method=config.method,
                        set=config.set, half=half, seed=self.seed + half, cycles=self.cycles,
                        synch=self.synch, left_command=OUR_TEAM_COMMAND % {"side": "left"},
                        right_command=right_cmd, left_name=self.team, right_name=self.opponent_name,
                        opponent=self.opponent_label, log_dir=str(root / mid), files=files,
                        server_args=self.server_args, keep_logs=self.keep_logs,
                        connect_timeout=self.connect_timeout, timeout=self.timeout,
                    )
                )  # fmt: skip
        return out

    @property
    def opponent_label(self) -> str:
        """How the opponent is shown in results: its configuration or its command's first word."""
        if self.opponent_config is not None:
            return f"{self.opponent_name} ({self.opponent_config.name})"
        return f"{self.opponent_name} ({(self.opponent_command or '').split()[0]})"


def _type_name(t: Any) -> str:
    return " or ".join(x.__name__ for x in t) if isinstance(t, tuple) else t.__name__


def _check(where: str, key: str, value: Any, expected: Any) -> None:
    ok = (
        isinstance(value, bool)
        if expected is bool
        else (isinstance(value, expected) and not isinstance(value, bool))
    )
    if not ok:
        raise ExperimentError(f"{where}: field {key!r}: expected {_type_name(expected)}, got {value!r}")


def _positive(where: str, key: str, value: Any) -> None:
    if value <= 0 or (isinstance(value, float) and not math.isfinite(value)):
        raise ExperimentError(f"{where}: field {key!r}: must be > 0, got {value!r}")


def _team_name(where: str, key: str, value: str) -> None:
    if not TEAM_NAME_RE.match(value):
        raise ExperimentError(f"{where}: field {key!r}: {value!r} is not 1-15 characters of [A-Za-z0-9_+-]")


def _load_formation(where: str, key: str, base: Path, value: str) -> Formation:
    path = (base / value).resolve()
    if not path.is_file():
        raise ExperimentError(f"{where}: field {key!r}: file not found: {path}")
    try:
        return fio.load(path)
    except FormationError as exc:
        raise ExperimentError(f"{where}: field {key!r}: {exc}") from None


def _configuration(where: str, key: str, item: Any, sets: dict[str, Formation]) -> Configuration:
    if (
        not isinstance(item, dict)
        or set(item) - {"method", "set"}
        or "method" not in item
        or "set" not in item
    ):
        raise ExperimentError(f"{where}: field {key!r}: expected {{method: M, set: S}}, got {item!r}")
    method, set_name = item["method"], item["set"]
    if method not in METHODS:
        raise ExperimentError(f"{where}: field '{key}.method': {method!r} is not one of {', '.join(METHODS)}")
    if set_name not in sets:
        raise ExperimentError(
            f"{where}: field '{key}.set': {set_name!r} is not a set of 'sets' ({', '.join(sets) or 'none'})"
        )
    return Configuration(method, set_name)


def parse_experiment(data: Any, source: Path | None = None) -> Experiment:
    """Validate a loaded YAML mapping; relative file names are resolved against ``source``'s directory."""
    where = str(source) if source else "<experiment>"
    if not isinstance(data, dict):
        raise ExperimentError(f"{where}: expected a mapping at the top level, got {type(data).__name__}")
    for key, value in data.items():
        if key not in _TOP:
            raise ExperimentError(f"{where}: unknown field {key!r} (known: {', '.join(_TOP)})")
        if key == "timeout" and value is None:
            continue
        _check(where, key, value, _TOP[key])
    for key in _REQUIRED:
        if key not in data:
            raise ExperimentError(f"{where}: field {key!r} is required")
    base = source.resolve().parent if source else Path.cwd()
    name = data["name"]
    if not name or any(c in name for c in "/\\ \t\n"):
        raise ExperimentError(f"{where}: field 'name': {name!r} must be non-empty without blanks or slashes")
    for key in ("halves", "cycles"):
        _positive(where, key, data[key])
    for key in ("connect_timeout", "timeout"):
        if data.get(key) is not None:
            _positive(where, key, data[key])
    if not data["sets"]:
        raise ExperimentError(f"{where}: field 'sets': needs at least one NAME: FILE entry")
    sets: dict[str, Formation] = {}
    for set_name, file in data["sets"].items():
        if not isinstance(set_name, str) or not set_name or "-" in set_name or " " in set_name:
            raise ExperimentError(f"{where}: field 'sets': set name {set_name!r} must be a word without '-'")
        if not isinstance(file, str):
            raise ExperimentError(f"{where}: field 'sets.{set_name}': expected a file name, got {file!r}")
        sets[set_name] = _load_formation(where, f"sets.{set_name}", base, file)
    ngnet = dict(data.get("ngnet") or {})
    methods = data.get("methods", list(METHODS))
    for m in methods:
        if m not in METHODS:
            raise ExperimentError(f"{where}: field 'methods': {m!r} is not one of {', '.join(METHODS)}")
    if "configurations" in data:
        configs = [_configuration(where, f"configurations[{i}]", it, sets)
                   for i, it in enumerate(data["configurations"])]  # fmt: skip
        if not configs:
            raise ExperimentError(f"{where}: field 'configurations': the list is empty")
    else:
        if not methods:
            raise ExperimentError(f"{where}: field 'methods': the list is empty")
        configs = [Configuration(m, s) for s in sets for m in methods]
    seen: set[str] = set()
    for c in configs:
        if c.name in seen:
            raise ExperimentError(f"{where}: field 'configurations': {c.name} is listed twice")
        seen.add(c.name)
    used = {c.set for c in configs}
    opp = data.get("opponent") or {}
    for key, value in opp.items():
        if key not in _OPPONENT:
            raise ExperimentError(f"{where}: unknown field 'opponent.{key}' (known: {', '.join(_OPPONENT)})")
        _check(where, f"opponent.{key}", value, _OPPONENT[key])
    team = data.get("team", "DelaunayFC")
    _team_name(where, "team", team)
    opponent_name = opp.get("name", "Opponent")
    _team_name(where, "opponent.name", opponent_name)
    if opponent_name == team:
        raise ExperimentError(f"{where}: field 'opponent.name': {opponent_name!r} is also our team's name")
    opponent_config: Configuration | None = None
    command = opp.get("command")
    if command is not None:
        if "method" in opp or "set" in opp:
            raise ExperimentError(f"{where}: field 'opponent': give either command or method/set, not both")
        if "{port}" not in command:
            raise ExperimentError(
                f"{where}: field 'opponent.command': {command!r} has no {{port}} placeholder"
            )
    else:
        default_set = "all" if "all" in sets else next(iter(sets))
        opponent_config = _configuration(
            where,
            "opponent",
            {"method": opp.get("method", "delaunay"), "set": opp.get("set", default_set)},
            sets,
        )
        used.add(opponent_config.set)
    for c in sorted(used):
        method_set = {cf.method for cf in configs if cf.set == c}
        if opponent_config is not None and opponent_config.set == c:
            method_set.add(opponent_config.method)
        for m in sorted(method_set):
            try:
                f = method_formation(sets[c], m, ngnet)
                if m == "ngnet":
                    from formations.ngnet import NGnetPositioner

                    NGnetPositioner(f.balls, f.players, **f.options)  # validates the options, no training
                else:
                    f.positioner()
            except FormationError as exc:
                key = "ngnet" if m == "ngnet" else f"sets.{c}"
                raise ExperimentError(f"{where}: field {key!r}: {m} on set {c}: {exc.reason}") from None
    kick_off = _load_formation(
        where, "kick_off_formation", base, data.get("kick_off_formation", KICK_OFF_DEFAULT)
    )
    server_args = data.get("server_args", [])
    for i, arg in enumerate(server_args):
        if not isinstance(arg, str) or not arg.startswith("server::") or "=" not in arg:
            raise ExperimentError(
                f"{where}: field 'server_args[{i}]': expected 'server::NAME=VALUE', got {arg!r}"
            )
    keep = data.get("keep_logs", "games")
    if keep not in KEEP_LOGS:
        raise ExperimentError(f"{where}: field 'keep_logs': {keep!r} is not one of {', '.join(KEEP_LOGS)}")
    return Experiment(
        name=name, halves=data["halves"], cycles=data["cycles"], synch=data.get("synch", True),
        seed=data.get("seed", 1), sets=sets, configurations=configs, ngnet=ngnet, team=team,
        opponent_name=opponent_name, opponent_config=opponent_config, opponent_command=command,
        kick_off=kick_off, server_args=tuple(server_args), keep_logs=keep,
        connect_timeout=float(data.get("connect_timeout", 60.0)),
        timeout=float(data["timeout"]) if data.get("timeout") is not None else None, source=source,
    )  # fmt: skip


def load_experiment(path: str | Path) -> Experiment:
    """Read and validate an experiment file; raises ExperimentError with a one-line message."""
    path = Path(path)
    data = read_yaml(path, "experiment file", ExperimentError)
    return parse_experiment(data, source=path)
