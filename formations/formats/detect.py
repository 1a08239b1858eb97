"""Which format a formation text is in, decided from its content (the first significant lines)."""

from __future__ import annotations

import re

from formations.formats.common import LIBRCSC_METHODS, is_comment
from formations.model import FormationError

FORMATS = ("yaml", "json", "v3", "v2", "v1", "csv", "static")

#: Methods of librcsc's obsolete formation classes (BPN, UvA, ...), which current librcsc refuses too.
OBSOLETE = ("BPN", "UvA", "CDT", "KNN", "NGNet", "RBF", "SBSP")

_HEADER = re.compile(r"^Formation\s+(\S+)(?:\s+(\S+))?")
_YAML_KEY = re.compile(r"^(---|[A-Za-z_][\w-]*\s*:(\s|$))")
_CSV = re.compile(r"^Method\s*,")


def _significant(text: str, n: int) -> list[tuple[int, str]]:
    out = []
    for i, line in enumerate(text.splitlines()):
        if not is_comment(line):
            out.append((i + 1, line.strip()))
            if len(out) == n:
                break
    return out


def detect_format(text: str) -> str:
    """One of FORMATS for ``text``; a one-line FormationError for empty, obsolete or unknown content."""
    text = text.lstrip("\ufeff")
    head = _significant(text, 2)
    if not head:
        raise FormationError("empty file (no content besides blank lines and comments)")
    lineno, first = head[0]
    if first.startswith("{"):
        return "json"
    if _CSV.match(first):
        return "csv"
    m = _HEADER.match(first)
    if m:
        method, version = m.group(1), m.group(2)
        if method in OBSOLETE or (method not in LIBRCSC_METHODS and version is None):
            raise FormationError(
                f"unsupported format: first line {first[:60]!r} is librcsc's obsolete '{method}' format; "
                "supported: DelaunayTriangulation (v1/v2/v3, JSON, CSV) and Static",
                line=lineno,
            )
        if version is None:
            if method == "Static":
                return "static"
            # librcsc sends every version-less header to its v2 parser; a v2 body starts "Begin Roles".
            return "v2" if len(head) > 1 and head[1][1] == "Begin Roles" else "v1"
        if version in ("1", "2", "3"):
            return "v" + version
        raise FormationError(
            f"unsupported format version {version!r} in {first[:60]!r} (known: 1, 2, 3)", line=lineno
        )
    if first.startswith("%YAML") or _YAML_KEY.match(first):
        return "yaml"
    raise FormationError(
        f"unknown format: first line is {first[:60]!r}; expected 'format: delaunay-fc-formation' (YAML), "
        "'{' (librcsc JSON), 'Formation <Method> [<version>]' or 'Method,<Method>' (CSV)",
        line=lineno,
    )
