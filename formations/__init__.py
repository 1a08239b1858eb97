"""Delaunay-triangulation formations (Akiyama & Noda 2007) and the SBSP / NGnet baselines.

A standalone library: no networking and no agent code. ``load(path)`` reads any supported file
(our YAML, librcsc JSON / v3 / v2 / CSV / Static) and returns a ``Formation`` whose
``positions(ball)`` gives the 11 target positions for a ball position.
"""

from formations.model import Formation, FormationError, Role, SBSPPlayer

__all__ = ["Formation", "FormationError", "Role", "SBSPPlayer", "load", "save"]


def load(path, **kwargs):  # type: ignore[no-untyped-def]
    """Read a formation file of any supported format (detected from its content)."""
    from formations.io import load as _load

    return _load(path, **kwargs)


def save(formation, path, fmt=None):  # type: ignore[no-untyped-def]
    """Write ``formation`` to ``path`` ("yaml", "json" or "v3"; default from the extension)."""
    from formations.io import save as _save

    _save(formation, path, fmt=fmt)
