"""Read and write formation files; the parser is chosen from the file's content, not its name.

``load(path)`` reads our YAML or any librcsc format (JSON, v3, v2, v1, CSV, Static) and returns a
validated Formation; bad input raises a one-line FormationError naming file, line/sample, player.
``save(formation, path, fmt)`` writes YAML, librcsc JSON / v3 (fedit2 opens both) or Static text.
"""

from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path

from formations.formats import FORMATS, PARSERS, WRITERS
from formations.formats import detect_format as _detect
from formations.formats.common import check_roles, check_samples
from formations.model import Formation, FormationError

log = logging.getLogger(__name__)

__all__ = ["FORMATS", "SAVE_FORMATS", "detect_format", "load", "loads", "save"]

SAVE_FORMATS = tuple(WRITERS)
_EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".json": "json", ".conf": "json"}


def detect_format(text: str) -> str:
    """The format of ``text``: "yaml", "json", "v3", "v2", "v1", "csv" or "static" (else FormationError)."""
    return _detect(text)


def loads(text: str, fmt: str | None = None, source: str | None = None) -> Formation:
    """Parse a formation from ``text`` (format detected unless ``fmt`` is given); ``source`` names it."""
    try:
        if fmt is None:
            fmt = _detect(text)
        elif fmt not in PARSERS:
            raise FormationError(f"unknown format {fmt!r}; known: {', '.join(FORMATS)}")
        name = Path(source).stem if source else "formation"
        return PARSERS[fmt](text.lstrip("\ufeff"), name, source)
    except FormationError as e:
        raise e.with_path(source) if source else e from None
    except (KeyError, IndexError, ValueError, TypeError, AttributeError) as e:  # a parser bug; stay one line
        log.debug("parser failure", exc_info=True)
        raise FormationError(f"cannot parse as {fmt}: {type(e).__name__}: {e}", path=source) from None


def _read_text(path: str | os.PathLike[str]) -> str:
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise FormationError("no such file", path=str(p)) from None
    except IsADirectoryError:
        raise FormationError("is a directory, not a formation file", path=str(p)) from None
    except OSError as e:
        raise FormationError(f"cannot read: {e.strerror}", path=str(p)) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FormationError(
            f"not a text file (byte 0x{data[e.start]:02x} at offset {e.start} is not UTF-8)", path=str(p)
        ) from None


def load(path: str | os.PathLike[str], *, mirror: bool | str = False) -> Formation:
    """Read a formation file of any supported format; ``mirror=True``/"positive" completes a half field.

    With ``mirror`` the samples of one half (ball y >= 0 for "positive") are mirrored onto the other
    via ``formations.symmetry.mirror_samples`` (pairs swap, y flips).
    """
    formation = loads(_read_text(path), source=str(path))
    if mirror:
        keep = "positive" if mirror is True else str(mirror)
        from formations.symmetry import mirror_samples

        try:
            formation = mirror_samples(formation, keep=keep)
        except FormationError as e:
            raise e.with_path(str(path)) from None
        formation.source = str(path)
    return formation


def format_for(path: str | os.PathLike[str], fmt: str | None = None) -> str:
    """The output format: ``fmt`` if given, else from the extension (.yaml/.yml, .json/.conf), else yaml."""
    if fmt is None:
        return _EXTENSIONS.get(Path(path).suffix.lower(), "yaml")
    if fmt not in WRITERS:
        raise FormationError(f"cannot write format {fmt!r}; writable: {', '.join(SAVE_FORMATS)}")
    return fmt


def dumps(formation: Formation, fmt: str = "yaml") -> str:
    """The file text of ``formation`` in ``fmt`` ("yaml", "json", "v3" or "static")."""
    if fmt not in WRITERS:
        raise FormationError(f"cannot write format {fmt!r}; writable: {', '.join(SAVE_FORMATS)}")
    check_roles(formation.roles)
    check_samples(formation.balls, formation.players)
    return WRITERS[fmt](formation)


def save(formation: Formation, path: str | os.PathLike[str], fmt: str | None = None) -> None:
    """Write ``formation`` to ``path`` ("yaml" | "json" | "v3" | "static"; default from the extension).

    The file is replaced atomically, so a failed save never leaves half a formation behind.
    """
    fmt = format_for(path, fmt)
    try:
        text = dumps(formation, fmt)
    except FormationError as e:
        raise e.with_path(str(path)) from None
    p = Path(path)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", dir=str(p.parent))
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, p)
    except OSError as e:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise FormationError(f"cannot write: {e.strerror}", path=str(p)) from None
