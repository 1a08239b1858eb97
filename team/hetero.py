"""Heterogeneous player types -> roles: fastest to forwards and side backs, stamina plus pace to midfield.

Pure functions (no I/O). ``assign_types`` maximises, over all assignments that respect the server's limits
(each type at most ``pt_max`` times per team, the default type 0 too unless ``allow_mult_default_type``; the
goalie keeps type 0), first the number of players with a type, then the number of midfielders at or above
``MF_SPEED_FLOOR``, then the summed role score. Scores are min-max normalised over the candidate types so that
the speed (m/cycle) and stamina (stamina/cycle) criteria are comparable; the optimum is exact (dynamic
programming over the subsets of field players, at most 16 of them).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from formations.model import Role
from team.params import PlayerType

SPEED = "speed"
STAMINA = "stamina"
NONE = "none"
EXTRA_STAMINA_HORIZON = 100.0
"""Cycles over which ``extra_stamina`` (a one-off reserve) is spread in the stamina score."""
ACCEL_TIE_WEIGHT = 1e-3
"""Weight of ``dash_accel_max`` in the speed score: breaks ties among types capped at player_speed_max."""
MF_SPEED_WEIGHT = 1.0 / 3.0
"""Share of the normalised speed score in a midfielder's score (the rest is stamina): stamina stays the main
criterion (the issue: "most stamina to midfielders"), but of two types with similar stamina the faster wins,
because a midfielder must also track back."""
MF_SPEED_FLOOR = 0.85
"""Lowest real top speed (m/cycle) a midfielder gets while any type at least this fast is left for it.

Type 0 runs 1.0 and the server draws types whose real top speed lies in [0.75, 1.05] (protocol doc §5.6).
0.85 is the top of the lowest third of that range, 85 % of the default: a midfielder at 0.85 loses 1.5 m per
10 sprinting cycles to a default-type attacker, one at 0.77 (seen in the reference game) 2.3 m. About 62 %
of the drawn types reach 0.85, so 17 types usually hold the 8 such types that 5 speed roles and 3
midfielders need (a Monte Carlo of rcssserver's draw, heteroplayer.cpp: fewer in about 6 % of draws; a floor
of 0.9 would fall short in 57 %); only then does the floor cost a forward or side back a faster type.
"""
LEFTOVER_WEIGHT = 0.01
"""Score scale of roles with no criterion (centre backs): they take the best all-round type that is left,
never at a real cost to the forwards, side backs and midfielders."""
MAX_FIELD_PLAYERS = 16


def speed_score(pt: PlayerType) -> float:
    """Top speed at full dash (``real_speed_max``, m/cycle), plus a tie-breaking share of the acceleration."""
    return pt.real_speed_max + ACCEL_TIE_WEIGHT * pt.dash_accel_max


def stamina_score(pt: PlayerType, horizon: float = EXTRA_STAMINA_HORIZON) -> float:
    """Stamina turned into dashing per cycle: effort_max * (stamina_inc_max + extra_stamina / horizon).

    ``stamina_inc_max`` is the sustainable dash power per cycle, ``effort_max`` scales every dash's effect,
    and ``extra_stamina`` is a reserve worth ``extra_stamina / horizon`` per cycle of a sprint episode.
    """
    return pt.effort_max * (pt.stamina_inc_max + pt.extra_stamina / horizon)


def below_mf_floor(pt: PlayerType, floor: float = MF_SPEED_FLOOR) -> bool:
    """True when the type's real top speed is too low for a midfielder (see ``MF_SPEED_FLOOR``)."""
    return pt.real_speed_max < floor - 1e-9


def is_side_back(role: Role) -> bool:
    """A defender on a wing: named SideBack, or a DF on side L/R whose name does not say centre."""
    name = role.name.lower().replace("_", "").replace("-", "")
    if "sideback" in name or "wingback" in name or "fullback" in name:
        return True
    return role.type == "DF" and role.side in ("L", "R") and not name.startswith(("center", "centre"))


def role_criterion(role: Role) -> str:
    """SPEED for forwards and side backs, STAMINA for midfielders, else NONE (centre backs, goalie)."""
    if role.type == "FW" or is_side_back(role):
        return SPEED
    if role.type == "MF":
        return STAMINA
    return NONE


@dataclass(frozen=True)
class ScoreMatrix:
    """Rows = field players (``unums``), columns = type slots; ``slot_types[j]`` is the type id of column j.

    A type with capacity c appears in c columns. ``scores[i][j]`` is the normalised score in [0, 1]
    (roles without a criterion: LEFTOVER_WEIGHT times the mean of both normalised scores). ``floor_misses``
    holds 1 where row i is a midfielder and column j a type below the midfield speed floor, else 0; the
    assignment minimises their number before it maximises the score. Empty means no misses anywhere.
    """

    unums: tuple[int, ...]
    slot_types: tuple[int, ...]
    scores: tuple[tuple[float, ...], ...]
    floor_misses: tuple[tuple[int, ...], ...] = ()

    def miss(self, i: int, j: int) -> int:
        """1 if giving column j to row i puts a midfielder below the speed floor."""
        return self.floor_misses[i][j] if self.floor_misses else 0


def type_capacities(
    type_ids: Sequence[int],
    n_players: int,
    pt_max: int,
    allow_mult_default_type: bool,
    goalie_uses_default: bool,
) -> dict[int, int]:
    """How many field players may still get each type (pt_max each; type 0 minus the goalie's use)."""
    if pt_max < 1:
        raise ValueError(f"pt_max must be at least 1, got {pt_max}")
    caps: dict[int, int] = {}
    for t in sorted(type_ids):
        if t == 0 and allow_mult_default_type:
            cap = n_players
        else:
            # the goalie's use of type 0 comes off pt_max, not off the field players' number
            cap = min(pt_max - (1 if t == 0 and goalie_uses_default else 0), n_players)
        if cap > 0:
            caps[t] = cap
    return caps


def _normalise(values: Mapping[int, float]) -> dict[int, float]:
    lo, hi = min(values.values()), max(values.values())
    span = hi - lo
    if span <= 1e-12:
        return dict.fromkeys(values, 1.0)
    return {k: (v - lo) / span for k, v in values.items()}


def score_matrix(
    player_types: Mapping[int, PlayerType],
    roles: Sequence[Role],
    *,
    pt_max: int = 1,
    allow_mult_default_type: bool = False,
    horizon: float = EXTRA_STAMINA_HORIZON,
    mf_speed_weight: float = MF_SPEED_WEIGHT,
    mf_speed_floor: float = MF_SPEED_FLOOR,
) -> ScoreMatrix:
    """The field players' score for every type slot they may take (the goalie is not a row)."""
    if not 0.0 <= mf_speed_weight <= 1.0:
        raise ValueError(f"mf_speed_weight must be in [0, 1], got {mf_speed_weight}")
    if not player_types:
        raise ValueError("no player types")
    goalies = [r for r in roles if r.type == "G"]
    if len(goalies) > 1:
        raise ValueError(f"{len(goalies)} goalie roles (unums {[r.unum for r in goalies]}); at most one")
    field = [r for r in roles if r.type != "G"]
    unums = [r.unum for r in field]
    if len(set(r.unum for r in roles)) != len(roles):
        raise ValueError(f"duplicate uniform numbers in the roles: {sorted(r.unum for r in roles)}")
    if len(field) > MAX_FIELD_PLAYERS:
        raise ValueError(f"{len(field)} field players; at most {MAX_FIELD_PLAYERS}")
    caps = type_capacities(
        list(player_types), len(field), pt_max, allow_mult_default_type, goalie_uses_default=bool(goalies)
    )
    cand = list(caps)
    if not cand:
        return ScoreMatrix(tuple(unums), (), tuple(() for _ in unums))
    norm = {
        SPEED: _normalise({t: speed_score(player_types[t]) for t in cand}),
        STAMINA: _normalise({t: stamina_score(player_types[t], horizon) for t in cand}),
    }
    slots = [t for t in cand for _ in range(caps[t])]
    slow = {t: int(below_mf_floor(player_types[t], mf_speed_floor)) for t in cand}
    rows = []
    misses = []
    for role in field:
        crit = role_criterion(role)
        if crit == NONE:
            rows.append(tuple(LEFTOVER_WEIGHT * 0.5 * (norm[SPEED][t] + norm[STAMINA][t]) for t in slots))
        elif crit == STAMINA:
            w = mf_speed_weight
            rows.append(tuple((1.0 - w) * norm[STAMINA][t] + w * norm[SPEED][t] for t in slots))
        else:
            rows.append(tuple(norm[crit][t] for t in slots))
        misses.append(tuple(slow[t] if crit == STAMINA else 0 for t in slots))
    return ScoreMatrix(tuple(unums), tuple(slots), tuple(rows), tuple(misses))


def best_assignment(matrix: ScoreMatrix) -> dict[int, int]:
    """Row -> column maximising the number of assigned rows, then minimising the floor misses, then
    maximising the summed score (exact subset DP).

    Columns are processed in order; each either stays unused or takes one unassigned row. Ties keep the
    earliest (lowest type id) solution found, so the result is deterministic.
    """
    n = len(matrix.unums)
    full = (1 << n) - 1
    # lexicographic weights: the score sum spans at most n (scores in [0, 1]), so one miss fewer (n + 1)
    # beats any score difference, and one more assigned row ((n + 1)^2) beats n misses plus any score
    miss_w = float(n + 1)
    big = float((n + 1) * (n + 1))
    neg = float("-inf")
    best = [neg] * (1 << n)
    best[0] = 0.0
    choice: list[list[int]] = []  # per column: mask after -> row taken (-1 = column unused)
    for j in range(len(matrix.slot_types)):
        new = best[:]
        took = [-1] * (1 << n)
        col = [matrix.scores[i][j] - miss_w * matrix.miss(i, j) + big for i in range(n)]
        for mask in range(full + 1):
            b = best[mask]
            if b == neg:
                continue
            free = full & ~mask
            while free:
                low = free & -free
                i = low.bit_length() - 1
                free ^= low
                v = b + col[i]
                nm = mask | low
                if v > new[nm] + 1e-12:
                    new[nm] = v
                    took[nm] = i
        choice.append(took)
        best = new
    mask = max(range(full + 1), key=lambda k: (best[k], -k))
    out: dict[int, int] = {}
    for j in range(len(matrix.slot_types) - 1, -1, -1):
        i = choice[j][mask]
        if i >= 0:
            out[i] = j
            mask &= ~(1 << i)
    return out


def assign_types(
    player_types: Mapping[int, PlayerType],
    roles: Sequence[Role],
    *,
    pt_max: int = 1,
    allow_mult_default_type: bool = False,
    horizon: float = EXTRA_STAMINA_HORIZON,
    mf_speed_weight: float = MF_SPEED_WEIGHT,
    mf_speed_floor: float = MF_SPEED_FLOOR,
) -> dict[int, int]:
    """Uniform number -> type id for every role; goalie 0, field players by the best feasible assignment.

    A field player is missing from the result only when the limits leave no type for it (fewer types than
    players); the server then keeps its default.
    """
    matrix = score_matrix(
        player_types,
        roles,
        pt_max=pt_max,
        allow_mult_default_type=allow_mult_default_type,
        horizon=horizon,
        mf_speed_weight=mf_speed_weight,
        mf_speed_floor=mf_speed_floor,
    )
    result = {r.unum: 0 for r in roles if r.type == "G"}
    if 0 not in player_types and result:
        raise ValueError("the goalie keeps type 0, but there is no player type 0")
    for i, j in best_assignment(matrix).items():
        result[matrix.unums[i]] = matrix.slot_types[j]
    return dict(sorted(result.items()))


def total_score(matrix: ScoreMatrix, assignment: Mapping[int, int]) -> float:
    """Summed score of an assignment unum -> type id under ``matrix`` (for comparisons and tests)."""
    col_of = {t: j for j, t in reversed(list(enumerate(matrix.slot_types)))}
    total = 0.0
    for i, u in enumerate(matrix.unums):
        if u in assignment:
            total += matrix.scores[i][col_of[assignment[u]]]
    return total


def floor_misses(matrix: ScoreMatrix, assignment: Mapping[int, int]) -> int:
    """How many midfielders of an assignment unum -> type id are below the speed floor under ``matrix``."""
    col_of = {t: j for j, t in reversed(list(enumerate(matrix.slot_types)))}
    return sum(matrix.miss(i, col_of[assignment[u]]) for i, u in enumerate(matrix.unums) if u in assignment)


def plan_changes(
    current: Mapping[int, int | None],
    target: Mapping[int, int],
    n_types: int,
    *,
    pt_max: int = 1,
    allow_mult_default_type: bool = False,
) -> list[tuple[int, int]]:
    """``(unum, type)`` substitutions in an order the server accepts one by one, reaching ``target``.

    ``current`` holds each player's type, None for one the server has not substituted yet (it counts for no
    type). The server refuses a type already on the field ``pt_max`` times, so a player holding a type that
    another needs moves first; a cycle of swaps goes through a free type. ValueError if no order exists.
    """
    held: dict[int, int | None] = {u: current.get(u) for u in set(current) | set(target)}
    count: dict[int, int] = {}
    for t in held.values():
        if t is not None:
            count[t] = count.get(t, 0) + 1

    def free(t: int) -> bool:
        return (t == 0 and allow_mult_default_type) or count.get(t, 0) < pt_max

    def move(u: int, t: int) -> None:
        old = held[u]
        if old is not None:
            count[old] -= 1
        count[t] = count.get(t, 0) + 1
        held[u] = t
        plan.append((u, t))

    for u, t in target.items():
        if not 0 <= t < n_types:
            raise ValueError(f"type {t} for player {u} is outside 0..{n_types - 1}")
    plan: list[tuple[int, int]] = []
    pending = sorted(u for u, t in target.items() if held[u] != t)
    while pending:
        ready = [u for u in pending if free(target[u])]
        if ready:
            move(ready[0], target[ready[0]])
            pending.remove(ready[0])
            continue
        wanted = {target[u] for u in pending}
        temp = [t for t in range(n_types) if free(t) and t not in wanted]
        if not temp:
            raise ValueError(f"no order of substitutions reaches the target for players {pending}")
        move(pending[0], temp[0])
    return plan


def substitute_types(
    player_types: Mapping[int, PlayerType],
    roles: Sequence[Role],
    used: Mapping[int, int],
    *,
    pt_max: int = 1,
    allow_mult_default_type: bool = False,
) -> dict[int, int]:
    """Types for in-game substitutes of the field players ``roles``: the best assignment (assign_types) among
    the types used fewer than ``pt_max`` times so far (``used``: type -> count, the kick-off's types on the
    field plus every later substitution's; rcssserver refuses the rest with ``no_left_of_that_type``), each
    at most once. Players left without a type are missing."""
    free = {
        t: pt
        for t, pt in player_types.items()
        if used.get(t, 0) < pt_max or (t == 0 and allow_mult_default_type)
    }
    field_roles = [r for r in roles if r.type != "G"]
    if not free or not field_roles:
        return {}
    return assign_types(free, field_roles, pt_max=1, allow_mult_default_type=allow_mult_default_type)
