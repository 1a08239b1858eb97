"""The team configuration (conf/team.yaml): server address, protocol, and formation files per situation.

Validated up front so a bad file fails with one line naming file, field and value, never mid-match.
Formation paths are resolved against ``formation_dir``, which itself is relative to the config file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

#: Game situations a formation file can be given for; ``normal`` (play_on) and ``before_kick_off`` are
#: required, the others fall back to ``normal`` when left empty (the agent first tries the more general
#: situation, team.behaviors.situation.FALLBACK: e.g. kick_in_our -> setplay_our -> setplay -> normal).
SITUATIONS = ("before_kick_off", "normal", "offense", "defense", "setplay", "setplay_our", "setplay_their",
              "kick_in_our", "kick_in_their", "goal_kick_our", "goal_kick_their", "goalie_catch_our")
REQUIRED_SITUATIONS = ("before_kick_off", "normal")
TEAM_NAME_RE = re.compile(r"^[A-Za-z0-9_+-]{1,15}$")
VERSIONS = (18, 19)

_TOP_KEYS = {
    "team": str,
    "host": str,
    "port": int,
    "version": int,
    "synch": bool,
    "server_timeout": (int, float),
    "formation_dir": str,
    "formations": dict,
    "substitutions": dict,
    "possession_value": (str, type(None)),
}
_SUB_KEYS = {"before_end": int, "unums": list}


class ConfigError(ValueError):
    """A team config that cannot be used; the message is one line naming file, field and value."""


@dataclass(frozen=True)
class TeamConfig:
    """The validated team configuration; ``formations`` maps situation -> absolute file path (or None)."""

    team: str = "DelaunayFC"
    host: str = "127.0.0.1"
    port: int = 6000
    version: int = 19
    synch: bool = False
    server_timeout: float = 5.0  # seconds without a server message before a player gives up
    formation_dir: Path = Path("formations")
    formations: dict[str, Path | None] = field(default_factory=dict)
    # the coach's substitutions of tired players (v19 restores their stamina and capacity): at the first
    # stoppage within sub_before_end cycles of the end of normal time, these unums in order (0 = none)
    sub_before_end: int = 1000
    sub_unums: tuple[int, ...] = (2, 3, 6)
    source: Path | None = None
    # the with-ball decision's possession-value table (team.tactics.valuation); None = the hand-made curves
    possession_value: Path | None = None

    def formation_path(self, situation: str) -> Path:
        """File for ``situation``, falling back to the ``normal`` formation when none is configured."""
        path = self.formations.get(situation)
        return path if path is not None else self.formations["normal"]

    def with_overrides(self, **changes: Any) -> TeamConfig:
        """A copy with the non-None keyword values replaced (CLI flags override the file)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


def _type_name(t: Any) -> str:
    if isinstance(t, tuple):
        return " or ".join(x.__name__ for x in t)
    return t.__name__


def _check_type(where: str, key: str, value: Any, expected: Any) -> None:
    # bool is an int subclass: reject True for a port and 1 for a flag
    if expected is bool:
        ok = isinstance(value, bool)
    else:
        ok = isinstance(value, expected) and not isinstance(value, bool)
    if not ok:
        raise ConfigError(f"{where}: field {key!r}: expected {_type_name(expected)}, got {value!r}")


def parse_config(data: Any, source: Path | None = None, formation_dir: Path | None = None) -> TeamConfig:
    """Validate a loaded YAML mapping; relative paths are resolved against ``source``'s directory.

    ``formation_dir`` (e.g. from ``--formation-dir``) replaces the file's ``formation_dir``.
    """
    where = str(source) if source else "<config>"
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping at the top level, got {type(data).__name__}")
    for key, value in data.items():
        if key not in _TOP_KEYS:
            raise ConfigError(f"{where}: unknown field {key!r} (known: {', '.join(_TOP_KEYS)})")
        _check_type(where, key, value, _TOP_KEYS[key])
    base = source.resolve().parent if source else Path.cwd()
    defaults = TeamConfig()
    team = data.get("team", defaults.team)
    if not TEAM_NAME_RE.match(team):
        raise ConfigError(f"{where}: field 'team': {team!r} is not 1-15 characters of [A-Za-z0-9_+-]")
    port = data.get("port", defaults.port)
    if not 1 <= port <= 65535:
        raise ConfigError(f"{where}: field 'port': {port!r} is not in 1..65535")
    version = data.get("version", defaults.version)
    if version not in VERSIONS:
        raise ConfigError(f"{where}: field 'version': {version!r} is not one of {VERSIONS}")
    timeout = float(data.get("server_timeout", defaults.server_timeout))
    if timeout <= 0:
        raise ConfigError(f"{where}: field 'server_timeout': {timeout!r} must be > 0 seconds")
    if formation_dir is not None:
        fdir = Path(formation_dir).resolve()
    else:
        fdir = (base / data.get("formation_dir", str(defaults.formation_dir))).resolve()
    raw = data.get("formations", {}) or {}
    formations: dict[str, Path | None] = {}
    for key, value in raw.items():
        if key not in SITUATIONS:
            raise ConfigError(f"{where}: unknown field 'formations.{key}' (known: {', '.join(SITUATIONS)})")
        if value is None or value == "":
            formations[key] = None
            continue
        if not isinstance(value, str):
            raise ConfigError(f"{where}: field 'formations.{key}': expected a file name, got {value!r}")
        path = (fdir / value).resolve()
        if not path.is_file():
            raise ConfigError(f"{where}: field 'formations.{key}': file not found: {path}")
        formations[key] = path
    for key in REQUIRED_SITUATIONS:
        if formations.get(key) is None:
            raise ConfigError(f"{where}: field 'formations.{key}' is required (a formation file name)")
    for key in SITUATIONS:
        formations.setdefault(key, None)
    before_end, unums = _substitutions(where, data.get("substitutions") or {}, defaults)
    value_path = None
    if data.get("possession_value"):
        value_path = (base / data["possession_value"]).resolve()
        if not value_path.is_file():
            raise ConfigError(f"{where}: field 'possession_value': file not found: {value_path}")
        from team.tactics.valuation import ValuationError, load_valuation

        try:  # checked here, so that the launcher fails once and up front, not eleven players mid-start
            load_valuation(value_path)
        except ValuationError as exc:
            raise ConfigError(f"{where}: field 'possession_value': {exc}") from None
    return TeamConfig(
        team=team,
        host=data.get("host", defaults.host),
        port=port,
        version=version,
        synch=data.get("synch", defaults.synch),
        server_timeout=timeout,
        formation_dir=fdir,
        formations=formations,
        sub_before_end=before_end,
        sub_unums=unums,
        source=source,
        possession_value=value_path,
    )


def _substitutions(where: str, raw: dict[str, Any], defaults: TeamConfig) -> tuple[int, tuple[int, ...]]:
    """The validated ``substitutions`` section: (before_end cycles, field players' unums in order)."""
    for key, value in raw.items():
        if key not in _SUB_KEYS:
            raise ConfigError(f"{where}: unknown field 'substitutions.{key}' (known: {', '.join(_SUB_KEYS)})")
        _check_type(where, f"substitutions.{key}", value, _SUB_KEYS[key])
    before_end = raw.get("before_end", defaults.sub_before_end)
    if before_end < 0:
        raise ConfigError(f"{where}: field 'substitutions.before_end': {before_end!r} must be >= 0 cycles")
    unums = raw.get("unums", list(defaults.sub_unums))
    for u in unums:
        if isinstance(u, bool) or not isinstance(u, int) or not 2 <= u <= 11:
            raise ConfigError(f"{where}: field 'substitutions.unums': {u!r} is not a field player's number "
                              "2..11")
    if len(set(unums)) != len(unums):
        raise ConfigError(f"{where}: field 'substitutions.unums': {unums!r} names a player twice")
    return before_end, tuple(unums)


def read_yaml(path: Path, what: str, error: type[Exception] = ValueError) -> Any:
    """The YAML document in ``path``; an unreadable file or bad YAML raises ``error`` (one line)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(f"{path}: cannot read {what}: {exc.strerror or exc}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise error(f"{path}{line}: invalid YAML: {problem}") from None


def load_config(path: str | Path, formation_dir: str | Path | None = None) -> TeamConfig:
    """Read and validate a team config file (YAML); raises ConfigError with a one-line message."""
    path = Path(path)
    data = read_yaml(path, "config", ConfigError)
    return parse_config(data, source=path, formation_dir=Path(formation_dir) if formation_dir else None)
