"""The formation data model: roles, samples and method parameters, as plain data.

A formation maps a ball position (in our team's frame: we attack towards +x, +y points down, as on a
monitor) to 11 target positions. Everything here is plain data; the positioners that turn it into
positions live in their own modules (``delaunay``, ``sbsp``, ``ngnet``, ``static``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

N_PLAYERS = 11
PITCH_HALF_LENGTH = 52.5
PITCH_HALF_WIDTH = 34.0
#: How far outside the pitch a sample coordinate may lie before a file is rejected (librcsc puts
#: corner-kick ball samples at |x| = 54.5, |y| = 36; the outer flags stand 5 m outside the lines).
PITCH_MARGIN = 10.0

METHODS = ("delaunay", "sbsp", "ngnet", "static")
ROLE_TYPES = ("G", "DF", "MF", "FW")
ROLE_SIDES = ("L", "C", "R")


class FormationError(ValueError):
    """A formation that cannot be used, with a one-line message naming file, line/sample, player, value."""

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        line: int | None = None,
        sample: int | None = None,
        player: int | None = None,
    ) -> None:
        self.reason = message
        self.path = path
        self.line = line
        self.sample = sample
        self.player = player
        super().__init__(self._format())

    def _format(self) -> str:
        where = []
        if self.path:
            where.append(str(self.path) + (f":{self.line}" if self.line is not None else ""))
        elif self.line is not None:
            where.append(f"line {self.line}")
        if self.sample is not None:
            where.append(f"sample {self.sample}")
        if self.player is not None:
            where.append(f"player {self.player}")
        return (": ".join([", ".join(where), self.reason])) if where else self.reason

    def with_path(self, path: str) -> FormationError:
        """Return the same error with ``path`` filled in (parsers raise first, loaders add the file)."""
        if self.path:
            return self
        return FormationError(self.reason, path=path, line=self.line, sample=self.sample, player=self.player)


@dataclass(frozen=True)
class Role:
    """Per-player metadata: uniform number, role name, type (G/DF/MF/FW), side (L/C/R), mirror pair."""

    unum: int
    name: str
    type: str = "MF"
    side: str = "C"
    pair: int = 0  # uniform number this player mirrors onto across y = 0; 0 for a centre player


@dataclass(frozen=True)
class SBSPPlayer:
    """SBSP parameters of one player (paper Fig. 1): home + ball * attraction, clamped to a region."""

    home: tuple[float, float]
    attraction: tuple[float, float]
    x_range: tuple[float, float]  # (min x, max x) of the movable region
    y_range: tuple[float, float]
    behind_ball: bool = False  # stay at or behind the ball's x (defenders)


@dataclass
class Formation:
    """A named formation: roles, the sample set (ball -> 11 positions) and the positioning method.

    ``balls`` has shape (N, 2) and ``players`` shape (N, 11, 2); sample i says where the 11 players
    stand (row j = uniform number j + 1) when the ball is at ``balls[i]``. ``sbsp`` holds SBSP
    parameters when ``method == "sbsp"``; ``options`` holds method options (e.g. NGnet sigma scale).
    """

    name: str
    method: str
    roles: tuple[Role, ...]
    balls: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    players: np.ndarray = field(default_factory=lambda: np.zeros((0, N_PLAYERS, 2)))
    sbsp: tuple[SBSPPlayer, ...] | None = None
    options: dict[str, Any] = field(default_factory=dict)
    source: str | None = None  # the file it was loaded from, for messages
    _positioner: Any = field(default=None, init=False, repr=False, compare=False)

    @property
    def n_samples(self) -> int:
        """Number of samples (ball positions) in the sample set."""
        return int(self.balls.shape[0])

    def role(self, unum: int) -> Role:
        """The role of uniform number ``unum`` (1..11)."""
        return self.roles[unum - 1]

    def positioner(self) -> Any:
        """The (cached) positioner object that implements ``self.method``; built on first use."""
        if self._positioner is None:
            from formations.methods import build_positioner

            self._positioner = build_positioner(self)
        return self._positioner

    def invalidate(self) -> None:
        """Drop the cached positioner after the samples or parameters were edited in place."""
        self._positioner = None

    def positions(self, ball: Any) -> np.ndarray:
        """Targets for a ball at (x, y) -> (11, 2), or for an (N, 2) array of balls -> (N, 11, 2)."""
        return self.positioner().positions(ball)

    def save(self, path: str, fmt: str | None = None) -> None:
        """Write to ``path`` in ``fmt`` ("yaml", "json", "v3"; default from the extension, else yaml)."""
        from formations.io import save

        save(self, path, fmt=fmt)
