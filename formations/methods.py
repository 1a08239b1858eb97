"""Build the positioner object for a Formation's method: delaunay, sbsp, ngnet or static."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from formations.model import METHODS, Formation, FormationError


class Positioner(Protocol):
    """What every positioner offers: (x, y) -> (11, 2); an (N, 2) array -> (N, 11, 2)."""

    def positions(self, ball: Any) -> np.ndarray: ...


def _build(formation: Formation) -> Positioner:
    method = formation.method
    if method == "delaunay":
        from formations.delaunay import DelaunayPositioner

        return DelaunayPositioner(formation.balls, formation.players)
    if method == "static":
        from formations.static import StaticPositioner

        return StaticPositioner(formation.players)
    if method == "sbsp":
        from formations.sbsp import SBSPPositioner

        if formation.sbsp is None:
            raise FormationError("method sbsp needs per-player SBSP parameters (formation.sbsp is empty)")
        return SBSPPositioner(formation.sbsp)
    if method == "ngnet":
        from formations.ngnet import NGnetPositioner

        return NGnetPositioner(formation.balls, formation.players, **dict(formation.options))
    raise FormationError(f"unknown positioning method {method!r} (known: {', '.join(METHODS)})")


def build_positioner(formation: Formation) -> Positioner:
    """The positioner for ``formation.method``; errors name the formation's file when it has one."""
    try:
        return _build(formation)
    except FormationError as e:
        raise e.with_path(formation.source) if formation.source else e from None
