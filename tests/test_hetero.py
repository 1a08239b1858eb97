"""team.hetero: optimal, limit-respecting type assignment and a server-acceptable substitution order.

Oracles: exhaustive enumeration and scipy's Hungarian solver on the same score matrix, the top-speed formula
of the protocol doc (§5.6) computed from the raw fields, the server's substitution rule (rcssserver
coach.cpp: a type already on the field pt_max times is refused) replayed step by step, and the 18 real types
recorded in the reference game log.
"""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

import formations
from formations.model import Role
from team.hetero import (
    NONE,
    SPEED,
    STAMINA,
    assign_types,
    best_assignment,
    plan_changes,
    role_criterion,
    score_matrix,
    total_score,
)
from team.params import PlayerType

ROOT = Path(__file__).resolve().parent.parent
NORMAL = ROOT / "conf" / "formations" / "normal.yaml"


def random_type(rng: random.Random, tid: int) -> PlayerType:
    """A type drawn from rcssserver 19's ranges (protocol doc §5.6); id 0 is the default type."""
    if tid == 0:
        return PlayerType(id=0)
    d_dpr = rng.uniform(-0.0012, 0.0008)
    d_decay = rng.uniform(-0.1, 0.1)
    d_extra = rng.uniform(0.0, 50.0)
    return PlayerType(
        id=tid,
        dash_power_rate=0.006 + d_dpr,
        stamina_inc_max=45.0 - 6000.0 * d_dpr,
        player_decay=0.4 + d_decay,
        inertia_moment=5.0 + 25.0 * d_decay,
        extra_stamina=50.0 + d_extra,
        effort_max=1.0 - 0.004 * d_extra,
        effort_min=0.6 - 0.004 * d_extra,
    )


def random_types(rng: random.Random, n: int) -> dict[int, PlayerType]:
    return {t: random_type(rng, t) for t in range(n)}


def doc_top_speed(pt: PlayerType) -> float:
    """Protocol doc: min(player_speed_max, max_dash_power * dash_power_rate * effort_max / (1 - decay))."""
    return min(pt.player_speed_max, 100.0 * pt.dash_power_rate * pt.effort_max / (1.0 - pt.player_decay))


def random_roles(rng: random.Random, n_field: int, goalie: bool = True) -> list[Role]:
    kinds = [
        ("CenterBack", "DF", "C"), ("SideBack", "DF", "L"), ("DefensiveHalf", "MF", "C"),
        ("OffensiveHalf", "MF", "R"), ("SideForward", "FW", "L"), ("CenterForward", "FW", "C"),
    ]  # fmt: skip
    roles = [Role(1, "Goalie", "G", "C")] if goalie else []
    start = len(roles) + 1
    for u in range(start, start + n_field):
        name, typ, side = rng.choice(kinds)
        roles.append(Role(u, name, typ, side))
    return roles


def check_limits(result: dict[int, int], roles: list[Role], pt_max: int, mult_default: bool) -> None:
    for r in roles:
        if r.type == "G":
            assert result[r.unum] == 0
    counts: dict[int, int] = {}
    for t in result.values():
        counts[t] = counts.get(t, 0) + 1
    for t, c in counts.items():
        if not (t == 0 and mult_default):
            assert c <= pt_max, (t, c, result)


def brute_force_best(matrix) -> float:
    """Best total over every injective map rows -> columns (as many rows as possible)."""
    n, m = len(matrix.unums), len(matrix.slot_types)
    k = min(n, m)
    best = -1.0
    for rows in itertools.combinations(range(n), k):
        for cols in itertools.permutations(range(m), k):
            best = max(best, sum(matrix.scores[i][j] for i, j in zip(rows, cols, strict=True)))
    return best


def hungarian_best(matrix) -> float:
    s = np.array(matrix.scores, dtype=float).reshape(len(matrix.unums), len(matrix.slot_types))
    r, c = linear_sum_assignment(s, maximize=True)
    return float(s[r, c].sum())


# ------------------------------------------------------------------------------------------------ roles


def test_role_criteria_of_the_team_formation() -> None:
    roles = formations.load(str(NORMAL)).roles
    got = {r.name: role_criterion(r) for r in roles}
    assert got == {"Goalie": NONE, "CenterBack": NONE, "SideBack": SPEED, "DefensiveHalf": STAMINA,
                   "OffensiveHalf": STAMINA, "SideForward": SPEED, "CenterForward": SPEED}  # fmt: skip
    # an unnamed wide defender counts as a side back, a central one not
    assert role_criterion(Role(4, "Defender", "DF", "L")) == SPEED
    assert role_criterion(Role(2, "Defender", "DF", "C")) == NONE


# ------------------------------------------------------------------------------------------------ optimality


@pytest.mark.parametrize("seed", range(30))
def test_small_instances_are_optimal_against_brute_force_and_hungarian(seed: int) -> None:
    rng = random.Random(seed)
    n_types = rng.randint(2, 7)
    roles = random_roles(rng, rng.randint(1, 5), goalie=rng.random() < 0.7)
    pt_max = rng.choice([1, 1, 2])
    mult = rng.random() < 0.3
    types = random_types(rng, n_types)
    matrix = score_matrix(types, roles, pt_max=pt_max, allow_mult_default_type=mult)
    result = assign_types(types, roles, pt_max=pt_max, allow_mult_default_type=mult)
    check_limits(result, roles, pt_max, mult)
    got = total_score(matrix, result)
    assert got == pytest.approx(brute_force_best(matrix), abs=1e-9)
    if matrix.slot_types:
        assert got == pytest.approx(hungarian_best(matrix), abs=1e-9)
    n_field = sum(r.type != "G" for r in roles)
    assert len(result) == sum(r.type == "G" for r in roles) + min(n_field, len(matrix.slot_types))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_field=st.integers(1, 10), n_types=st.integers(1, 18),
       pt_max=st.integers(1, 3), mult=st.booleans())  # fmt: skip
def test_limits_always_hold_and_the_total_matches_hungarian(
    seed: int, n_field: int, n_types: int, pt_max: int, mult: bool
) -> None:
    rng = random.Random(seed)
    roles = random_roles(rng, n_field)
    types = random_types(rng, n_types)
    result = assign_types(types, roles, pt_max=pt_max, allow_mult_default_type=mult)
    check_limits(result, roles, pt_max, mult)
    matrix = score_matrix(types, roles, pt_max=pt_max, allow_mult_default_type=mult)
    if matrix.slot_types:
        assert total_score(matrix, result) == pytest.approx(hungarian_best(matrix), abs=1e-9)
    capacity = len(matrix.slot_types)
    assert len(result) == 1 + min(n_field, capacity)  # everyone who can get a type gets one


def test_real_server_types_team_formation(shared_dir: Path) -> None:
    """The 18 types of the reference game: fastest types up front and wide, most stamina in midfield."""
    from team.messages import PlayerTypeMsg
    from team.replay.rcg import read_rcg

    game = read_rcg(shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz")
    assert len(game.player_types) == 18
    types = {
        t: PlayerType.from_message(PlayerTypeMsg(t, {k: v for k, v in p.items() if k != "id"}))
        for t, p in game.player_types.items()
    }
    roles = list(formations.load(str(NORMAL)).roles)
    result = assign_types(types, roles)
    check_limits(result, roles, 1, False)
    assert len(set(result.values())) == 11 and result[1] == 0
    used = set(result.values())
    speed_roles = [r.unum for r in roles if role_criterion(r) == SPEED]
    # no unused non-default type is strictly faster (doc formula) than the slowest type given to a speed role
    slowest = min(doc_top_speed(types[result[u]]) for u in speed_roles)
    unused = [t for t in types if t not in used and t != 0]
    assert all(doc_top_speed(types[t]) <= slowest + 1e-9 for t in unused)
    # exchange argument: swapping any two field players never raises the total
    matrix = score_matrix(types, roles)
    base = total_score(matrix, result)
    field = [r.unum for r in roles if r.type != "G"]
    for a, b in itertools.combinations(field, 2):
        swapped = dict(result)
        swapped[a], swapped[b] = result[b], result[a]
        assert total_score(matrix, swapped) <= base + 1e-9
    assert base == pytest.approx(hungarian_best(matrix), abs=1e-9)


def test_one_forward_gets_the_fastest_type_by_the_doc_formula() -> None:
    rng = random.Random(7)
    for _ in range(20):
        types = random_types(rng, 18)
        roles = [Role(1, "Goalie", "G"), Role(2, "CenterForward", "FW", "C")]
        result = assign_types(types, roles)
        fastest = max(
            (t for t in types if t != 0),
            key=lambda t: (doc_top_speed(types[t]), types[t].dash_power_rate * types[t].effort_max),
        )
        assert doc_top_speed(types[result[2]]) == pytest.approx(doc_top_speed(types[fastest]))


def test_one_midfielder_gets_the_most_stamina() -> None:
    rng = random.Random(8)
    for _ in range(20):
        types = random_types(rng, 18)
        result = assign_types(types, [Role(1, "Goalie", "G"), Role(6, "DefensiveHalf", "MF")])
        stamina = {t: types[t].effort_max * (types[t].stamina_inc_max + types[t].extra_stamina / 100.0)
                   for t in types if t != 0}  # fmt: skip
        assert result[6] == max(stamina, key=lambda t: stamina[t])


def test_too_few_types_assigns_as_many_as_possible() -> None:
    types = random_types(random.Random(3), 4)  # types 0..3; goalie takes 0 -> 3 left for 5 field players
    roles = random_roles(random.Random(4), 5)
    result = assign_types(types, roles)
    assert result[1] == 0 and len(result) == 4 and sorted(result.values()) == [0, 1, 2, 3]


def test_default_type_multiple_when_allowed() -> None:
    types = {0: PlayerType(id=0)}
    roles = random_roles(random.Random(5), 4)
    assert assign_types(types, roles, allow_mult_default_type=True) == {1: 0, 2: 0, 3: 0, 4: 0, 5: 0}
    assert assign_types(types, roles) == {1: 0}


def test_bad_inputs_are_value_errors() -> None:
    types = random_types(random.Random(1), 3)
    with pytest.raises(ValueError, match="pt_max"):
        assign_types(types, random_roles(random.Random(1), 2), pt_max=0)
    with pytest.raises(ValueError, match="goalie"):
        assign_types(types, [Role(1, "Goalie", "G"), Role(2, "Goalie", "G")])
    with pytest.raises(ValueError, match="duplicate"):
        assign_types(types, [Role(2, "A", "MF"), Role(2, "B", "FW")])
    with pytest.raises(ValueError, match="no player types"):
        assign_types({}, [Role(2, "A", "MF")])


def test_best_assignment_beats_greedy_on_a_hand_made_matrix() -> None:
    from team.hetero import ScoreMatrix

    # greedy (highest score first) gives row 0 column 0 (1.0) and row 1 column 1 (0.0): 1.0; optimum 1.85
    m = ScoreMatrix((2, 3), (1, 2), ((1.0, 0.9), (0.95, 0.0)))
    assert best_assignment(m) == {0: 1, 1: 0}


# --------------------------------------------------------------------------------------- substitution order


def replay_server(
    current: dict[int, int | None], plan: list[tuple[int, int]], pt_max: int, mult: bool
) -> dict[int, int | None]:
    """rcssserver's OnlineCoach::change_player_type check, applied to each step; AssertionError if refused."""
    held = dict(current)
    for u, t in plan:
        on_field = sum(1 for v in held.values() if v == t)
        exempt = (t == 0 and mult) or (held.get(u) == t)
        assert exempt or on_field < pt_max, f"server refuses ({u} -> {t}) in {held}"
        held[u] = t
    return held


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 11), spare=st.integers(1, 7))
def test_plan_changes_is_accepted_step_by_step_and_reaches_the_target(seed: int, n: int, spare: int) -> None:
    """With at least one type more than players (the server: 18 types, 11 players) an order always exists."""
    n_types = n + spare
    rng = random.Random(seed)
    unums = list(range(1, n + 1))
    cur_types = rng.sample(range(n_types), n)
    current: dict[int, int | None] = {
        u: (t if rng.random() < 0.7 else None) for u, t in zip(unums, cur_types, strict=True)
    }
    target = dict(zip(unums, rng.sample(range(n_types), n), strict=True))
    plan = plan_changes(current, target, n_types)
    final = replay_server(current, plan, 1, False)
    assert {u: final[u] for u in unums} == target
    assert len(plan) <= 2 * n


def test_plan_changes_swap_goes_through_a_free_type() -> None:
    plan = plan_changes({2: 3, 3: 4}, {2: 4, 3: 3}, 18)
    assert len(plan) == 3 and plan[0][1] not in (3, 4)
    assert replay_server({2: 3, 3: 4}, plan, 1, False) == {2: 4, 3: 3}


def test_plan_changes_skips_players_already_right_and_rejects_bad_types() -> None:
    assert plan_changes({2: 5}, {2: 5}, 18) == []
    with pytest.raises(ValueError, match="outside"):
        plan_changes({}, {2: 18}, 18)
    with pytest.raises(ValueError, match="no order"):
        plan_changes({2: 0, 3: 1}, {2: 1, 3: 0}, 2)
