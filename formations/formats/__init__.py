"""Formation file formats: our YAML and librcsc's JSON, v1/v2/v3 text, CSV and Static.

``PARSERS[fmt](text, name, source)`` returns a validated Formation; ``WRITERS[fmt](formation)``
returns the file text. ``formations.io`` picks the parser from the content (``detect_format``).
"""

from __future__ import annotations

from collections.abc import Callable

from formations.formats.detect import FORMATS, detect_format
from formations.formats.librcsc_csv import parse_csv
from formations.formats.librcsc_json import parse_json, write_json
from formations.formats.librcsc_static import parse_static, write_static
from formations.formats.librcsc_text import parse_v1, parse_v2, parse_v3, write_v3
from formations.formats.yaml_format import parse_yaml, write_yaml
from formations.model import Formation

PARSERS: dict[str, Callable[..., Formation]] = {
    "yaml": parse_yaml,
    "json": parse_json,
    "v3": parse_v3,
    "v2": parse_v2,
    "v1": parse_v1,
    "csv": parse_csv,
    "static": parse_static,
}

WRITERS: dict[str, Callable[[Formation], str]] = {
    "yaml": write_yaml,
    "json": write_json,
    "v3": write_v3,
    "static": write_static,
}

__all__ = ["FORMATS", "PARSERS", "WRITERS", "detect_format"]
