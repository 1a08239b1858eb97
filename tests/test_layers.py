"""The packages' layering, read from the import statements: the positioning library stands alone, and the
code that plays (world model, skills, tactics, behaviours, agent) does not depend on the log analysis."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# (team/player.py, the I/O shell, writes the belief log whose format team.replay.belief defines)
PLAY = ("team/world", "team/skills", "team/tactics", "team/behaviors", "team/agent.py")
ANALYSIS = ("team.replay", "team.experiment")


def imported(path: Path) -> set[str]:
    """Every module name a file imports (absolute imports; relative ones resolved against its package)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)
    return out


def files(*where: str) -> list[Path]:
    out: list[Path] = []
    for w in where:
        p = ROOT / w
        out.extend(sorted(p.rglob("*.py")) if p.is_dir() else [p])
    return out


def _hits(paths: list[Path], banned: tuple[str, ...]) -> list[str]:
    return [f"{p.relative_to(ROOT)} imports {m}" for p in paths for m in sorted(imported(p))
            if any(m == b or m.startswith(b + ".") for b in banned)]


def test_the_checker_sees_imports(tmp_path: Path) -> None:
    """The import reader finds plain, from- and relative imports (else the layering tests pass vacuously)."""
    pkg = ROOT / "team" / "tactics" / "decide.py"
    names = imported(pkg)
    assert "math" in names and "team.tactics.candidates" in names
    assert _hits([pkg], ("team.tactics.candidates",))


def test_formations_import_nothing_of_the_team() -> None:
    assert _hits(files("formations"), ("team",)) == []


@pytest.mark.parametrize("where", PLAY)
def test_play_code_does_not_import_the_log_analysis(where: str) -> None:
    assert _hits(files(where), ANALYSIS) == []
