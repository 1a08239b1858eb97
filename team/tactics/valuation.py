"""What the with-ball decision weighs: the gain of owning the ball at a point, the loss of their owning it
there, and a goal, all on one scale.

Two valuations: the hand-made one (team.tactics.field_value and the danger of a lost ball, LOSS_WEIGHT,
GOAL_GAIN) and one read from a possession-value table fitted on game logs (team.replay.value_fit: goals for
minus against over the next few hundred cycles). The table's goals are mapped affinely onto the hand-made
scale (a goal worth GOAL_GAIN, our ball on the centre spot its field value), so the decision's
multiplicative factors (hold, dribble, back passes) keep their size in midfield; an affine map changes no
choice between two kicks.
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

from team.tactics.field_value import HALF_L, HALF_W, field_value
from team.tactics.tackle import danger_at

# Their ball weighs this much danger (team.tactics.tackle.danger_at: 1 in front of our goal). 0.6 until
# session 37: against helios-base with its player types (session 36's fix) 30 of 38 goals came from its
# possessions that began in our third, after our passes (14), clears (6) and dribbles (4) there; at 1.0 we
# conceded 2.72 a half over 25 halves, 4.8 shots (at 0.6: 3.47 over 30, 5.6 shots; Welch t 1.58, permutation
# p 0.15: suggestive, not proven; docs/play.md, session 37).
LOSS_WEIGHT = 1.0
GOAL_GAIN = 2.0  # a goal is worth two units of the best possession (field value <= 1)
FORMAT = "delaunay-fc-possession-value"


class ValuationError(ValueError):
    """A possession-value file that cannot be used; one line naming file, field and value."""


class Valuation(Protocol):
    """gain(x, y): we own the ball there; loss(x, y): they do (our frame); goal: we score."""

    goal: float

    def gain(self, x: float, y: float) -> float: ...

    def loss(self, x: float, y: float) -> float: ...


class HandValuation:
    """The hand-made curves: field value for possession, -LOSS_WEIGHT * danger for a lost ball."""

    __slots__ = ("goal",)

    def __init__(self) -> None:
        self.goal = GOAL_GAIN

    def gain(self, x: float, y: float) -> float:
        """Field value of our ball at (x, y)."""
        return field_value(x, y)

    def loss(self, x: float, y: float) -> float:
        """Their ball at (x, y): minus the weighted danger."""
        return -LOSS_WEIGHT * danger_at(x, y)


class Grid:
    """Bilinear interpolation on a rectangular grid (clamped at the outer nodes)."""

    __slots__ = ("vals", "xs", "ys")

    def __init__(self, xs: Sequence[float], ys: Sequence[float], vals: Sequence[Sequence[float]]) -> None:
        self.xs, self.ys = list(xs), list(ys)
        self.vals = [list(r) for r in vals]

    def __call__(self, x: float, y: float) -> float:
        i, fx = _cell(self.xs, x)
        j, fy = _cell(self.ys, y)
        r0, r1 = self.vals[i], self.vals[i + 1]
        a = r0[j] + (r0[j + 1] - r0[j]) * fy
        b = r1[j] + (r1[j + 1] - r1[j]) * fy
        return a + (b - a) * fx


def _cell(nodes: list[float], v: float) -> tuple[int, float]:
    """Index of the cell holding v and v's fraction across it (clamped to the grid)."""
    if v <= nodes[0]:
        return 0, 0.0
    if v >= nodes[-1]:
        return len(nodes) - 2, 1.0
    i = bisect.bisect_right(nodes, v) - 1
    return i, (v - nodes[i]) / (nodes[i + 1] - nodes[i])


class TableValuation:
    """A fitted possession-value table: our ball at (x, y) is worth ours(x, y) goals, theirs there
    theirs(-x, -y) goals to them; on the decision's scale u = a + b * goals with u(1 goal) = GOAL_GAIN and
    u(ours at the centre spot) = the hand-made field value there."""

    __slots__ = ("a", "b", "goal", "ours", "theirs")

    def __init__(self, ours: Grid, theirs: Grid) -> None:
        self.ours, self.theirs = ours, theirs
        centre = ours(0.0, 0.0)
        self.goal = GOAL_GAIN
        self.b = (GOAL_GAIN - field_value(0.0, 0.0)) / (1.0 - centre) if centre < 1.0 else 1.0
        self.a = GOAL_GAIN - self.b

    def gain(self, x: float, y: float) -> float:
        """Our ball at (x, y); off the pitch it is theirs where it went out."""
        if x < -HALF_L or x > HALF_L or y < -HALF_W or y > HALF_W:
            return self.loss(min(max(x, -HALF_L), HALF_L), min(max(y, -HALF_W), HALF_W))
        return self.a + self.b * self.ours(x, y)

    def loss(self, x: float, y: float) -> float:
        """Their ball at (x, y) (our frame): minus what it is worth to them, on the same scale."""
        return self.a - self.b * self.theirs(-x, -y)


def _grid(where: str, data: Mapping[str, Any], key: str, xs: list[float], ys: list[float]) -> Grid:
    rows = data.get(key)
    if not isinstance(rows, list) or len(rows) != len(xs):
        raise ValuationError(f"{where}: field {key!r}: expected {len(xs)} rows (one per x node)")
    for i, r in enumerate(rows):
        if not isinstance(r, list) or len(r) != len(ys) or not all(_is_num(v) for v in r):
            raise ValuationError(f"{where}: field '{key}[{i}]': expected {len(ys)} numbers (one per y node)")
    return Grid(xs, ys, rows)


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and v == v and abs(v) != float("inf")


def _nodes(where: str, data: Mapping[str, Any], key: str) -> list[float]:
    v = data.get(key)
    if not isinstance(v, list) or len(v) < 2 or not all(_is_num(a) for a in v):
        raise ValuationError(f"{where}: field {key!r}: expected a list of at least 2 numbers")
    if any(b <= a for a, b in itertools.pairwise(v)):
        raise ValuationError(f"{where}: field {key!r}: nodes must increase")
    return [float(a) for a in v]


def table_valuation(data: Any, where: str = "<table>") -> TableValuation:
    """A TableValuation from a loaded table mapping (team.replay.value_fit.fit_table's form)."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValuationError(f"{where}: field 'format': expected {FORMAT!r}")
    xs, ys = _nodes(where, data, "x"), _nodes(where, data, "y")
    return TableValuation(_grid(where, data, "ours", xs, ys), _grid(where, data, "theirs", xs, ys))


def load_valuation(path: str | Path) -> TableValuation:
    """Read a possession-value file (YAML); raises ValuationError with a one-line message."""
    from team.config import read_yaml

    p = Path(path)
    return table_valuation(read_yaml(p, "possession values", ValuationError), str(p))


HAND = HandValuation()
