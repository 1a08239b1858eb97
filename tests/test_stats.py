"""Match statistics: a scripted synthetic match with hand-counted events, and the real reference half."""

from __future__ import annotations

import gzip
import json
import math

import pytest

from team.replay.rcg import read_rcg, slot_index
from team.replay.stats import is_shot, match_stats, referee_key, touch_valid
from team.replay.synth import SynthLog

L = lambda u: slot_index("l", u)  # noqa: E731
R = lambda u: slot_index("r", u)  # noqa: E731

SLOW = (0.0, 0.0, 0.3, 0.2)  # a kicked ball that goes nowhere near a goal


def scripted_match() -> SynthLog:
    """The timeline of the module docstring table below; every count in the tests is read off it.

    t1 kick_off_l | t2 l10 kick | t5 l9 kick (pass l10->l9) | t8 l9 kick | t10 r5 kick (intercept) |
    t11-13,15 r5 dribble | t18 r7 kick (pass r5->r7) | t20 r7 shot | t23 l1 catch, free_kick_l (save) |
    t26 l1 kick | t30 l2 kick (pass l1->l2) | t31 l2 kick out | t35-37 kick_in_r | t38 r8 kick-in |
    t40 r8 shot | t44 goal_r x3 (0-1) | t45 kick_off_l | t46 l10 kick | t50 l9+r9 contested |
    t53 r9 kick | t60 time_over.
    l7 runs 0.5 m/cycle in x over t2..t22, teleports (move) 10 m at t27; r3 runs 0.3 m/cycle over t38..t43
    with a 5 m jump at t41 (no move: excluded as a teleport). r11 has stamina 2000 for t2..t6.
    """
    g = SynthLog("Lions", "Tigers")
    l7x = -20.0
    r3x = 10.0
    for t in range(1, 61):
        kw: dict = {}
        kicks: list[int] = []
        moves: dict[int, tuple[float, float]] = {}
        if t == 1:
            kw["playmode"] = "kick_off_l"
            moves = {L(7): (l7x, 0.0), R(3): (r3x, 5.0)}
        elif t == 2:
            kw["playmode"] = "play_on"
        if 3 <= t <= 22:
            l7x += 0.5
            moves[L(7)] = (l7x, 0.0)
        kick_at = {2: L(10), 5: L(9), 8: L(9), 10: R(5), 11: R(5), 12: R(5), 13: R(5), 15: R(5), 18: R(7),
                   26: L(1), 30: L(2), 38: R(8), 46: L(10), 53: R(9)}
        if t in kick_at:
            kicks.append(kick_at[t])
            kw["ball"] = SLOW
        if t == 20:
            kicks.append(R(7))
            kw["ball"] = (-40.0, 0.0, -2.5, 0.0)
        if t == 23:
            kw["catches"] = [L(1)]
            kw["playmode"] = "free_kick_l"
            kw["ball"] = (-49.0, 0.0, 0.0, 0.0)
        if t == 26:
            kw["playmode"] = "play_on"
        if t == 27:
            l7x += 10.0
            moves[L(7)] = (l7x, 0.0)
            kw["teleports"] = [L(7)]
        if t == 31:
            kicks.append(L(2))
            kw["ball"] = (0.0, 30.0, 0.0, 2.0)  # sideways: out for a kick-in
        if t == 35:
            kw["playmode"] = "kick_in_r"
        if t == 38:
            kw["playmode"] = "play_on"
        if 39 <= t <= 43:
            r3x += 5.0 if t == 41 else 0.3
            moves[R(3)] = (r3x, 5.0)
        if t == 40:
            kicks.append(R(8))
            kw["ball"] = (-45.0, 3.0, -2.0, -0.2)
        if t == 44:
            kw["playmode"] = "goal_r"
            kw["score"] = (0, 1)
        if t == 45:
            kw["playmode"] = "kick_off_l"
            kw["ball"] = (0.0, 0.0, 0.0, 0.0)
        if t == 46:
            kw["playmode"] = "play_on"
        if t == 50:
            kicks += [L(9), R(9)]
            kw["ball"] = SLOW
        if t == 60:
            kw["playmode"] = "time_over"
        if 2 <= t <= 6:
            kw["stamina"] = {R(11): 2000.0}
        elif t == 7:
            kw["stamina"] = {R(11): 8000.0}
        kw["stamina"] = {**kw.get("stamina", {}), L(7): 8000.0 - 10.0 * t}
        g.show(kicks=kicks, moves=moves, **kw)
        if t == 44:  # the goal pause: same T twice more
            g.show()
            g.show()
    return g


@pytest.fixture(scope="module")
def synth_stats(tmp_path_factory: pytest.TempPathFactory):
    path = scripted_match().write(tmp_path_factory.mktemp("synth") / "m.rcg")
    return match_stats(path)


def test_scripted_goals_and_clock(synth_stats) -> None:
    s = synth_stats
    assert s.score == (0, 1)
    assert s.right.goal_cycles == [44] and s.left.goal_cycles == []
    assert s.left.goals_against == 1
    assert s.shows == 62 and (s.first_time, s.last_time) == (1, 60)
    assert s.playmode_shows == {"kick_off_l": 2, "play_on": 50, "free_kick_l": 3, "kick_in_r": 3,
                                "goal_r": 3, "time_over": 1}
    assert s.play_on_cycles == 50


def test_scripted_passes_intercepts_shots(synth_stats) -> None:
    s = synth_stats
    assert (s.left.passes, s.right.passes) == (2, 1)
    assert (s.left.intercepts, s.right.intercepts) == (0, 1)
    assert (s.left.passes_intercepted, s.right.passes_intercepted) == (1, 0)
    assert s.player("l", 9).passes_intercepted == 1 and s.player("r", 5).intercepts == 1
    assert s.player("l", 10).passes == 1 and s.player("l", 9).passes_received == 1
    assert s.player("l", 1).passes == 1 and s.player("l", 2).passes_received == 1
    assert s.player("r", 5).passes == 1 and s.player("r", 7).passes_received == 1
    assert (s.left.shots, s.right.shots) == (0, 2)
    assert [(x.time, x.unum, x.outcome) for x in s.shot_list] == [(20, 7, "saved"), (40, 8, "goal")]
    assert (s.left.kicks, s.right.kicks) == (8, 11)
    assert (s.left.catches, s.right.catches) == (1, 0)
    assert s.contested_touches == 1
    assert s.touches == 8 + 11 + 1 - 1  # the contested show is one touch event


def test_scripted_possession(synth_stats) -> None:
    s = synth_stats
    # left owns t2-9 (8), t26-34 (9), t46-49 (4); right t10-22 (13), t38-43 (6), t53-59 (7)
    assert (s.left.possession_cycles, s.right.possession_cycles) == (21, 26)
    assert s.left.possession_share == pytest.approx(21 / 47)


def test_scripted_distance_and_stamina(synth_stats) -> None:
    s = synth_stats
    assert s.player("l", 7).distance == pytest.approx(20 * 0.5)  # t2->t22; the t27 move is excluded
    assert s.player("r", 3).distance == pytest.approx(4 * 0.3)  # the 5 m jump at t41 is excluded
    assert s.player("l", 5).distance == 0.0
    p = s.player("l", 7)
    assert p.stamina_min == 8000 - 600 and p.stamina_final == 8000 - 600
    assert p.stamina_mean == pytest.approx(sum(8000 - 10 * t for t in [*range(1, 61), 44, 44]) / 62)
    assert s.player("r", 11).tired_shows == 5 and s.player("l", 7).tired_shows == 0
    assert s.player("l", 1).goalie and not s.player("l", 2).goalie


@pytest.mark.parametrize("version", [4, 5, -1])
def test_scripted_same_in_every_format(tmp_path, synth_stats, version: int) -> None:
    path = scripted_match().write(tmp_path / f"m{version}.rcg", version=version, compress=True)
    other = match_stats(path).to_dict()
    base = synth_stats.to_dict()
    for d in (other, base):
        d.pop("rcg")
        d.pop("version")
        if version == 4:  # ULG4 has no stamina capacity
            assert all(p.pop("capacity_final") in (None, 130600.0) for p in d["players"])
    assert other == base


def test_to_dict_is_json(synth_stats) -> None:
    d = json.loads(json.dumps(synth_stats.to_dict()))
    assert d["score"] == [0, 1] and d["right"]["goal_cycles"] == [44]
    assert len(d["players"]) == 22


def test_shot_geometry() -> None:
    # straight at the goal from 12.5 m at 1 m/cycle: reach 1/0.06 = 16.7 m > 12.5
    assert is_shot(40.0, 0.0, 1.0, 0.0, "l", 0.94, 7.01, 52.5)
    assert not is_shot(40.0, 0.0, 0.5, 0.0, "l", 0.94, 7.01, 52.5)  # stops after 8.3 m
    assert not is_shot(40.0, 0.0, 2.0, 2.0, "l", 0.94, 7.01, 52.5)  # crosses at y = 12.5, wide
    assert not is_shot(40.0, 0.0, -2.0, 0.0, "l", 0.94, 7.01, 52.5)  # own direction
    assert is_shot(-40.0, 0.0, -2.0, 1.0, "r", 0.94, 7.01, 52.5)  # y at the line = 6.25
    assert is_shot(53.0, 1.0, 0.0, 0.0, "l", 0.94, 7.01, 52.5)  # already in the goal


def test_touch_modes_and_referee_keys() -> None:
    assert touch_valid("play_on", "l") and touch_valid("free_kick_r", "r")
    assert not touch_valid("free_kick_r", "l") and not touch_valid("foul_charge_r", "r")
    assert touch_valid("goal_kick_l", "l") and touch_valid("goal_l", "r")
    assert referee_key("foul_charge_r") == ("r", "foul_charge")
    assert referee_key("yellow_card_r_11") == ("r", "yellow_card")
    assert referee_key("goal_l_2") == ("l", "goal")
    assert referee_key("play_on") is None and referee_key("time_over") is None


# ------------------------------------------------------------------------------------ reference log

def _ref(shared_dir, ext: str):
    return shared_dir / "reference" / "matches" / f"helios-vs-helios-synch-half.{ext}.gz"


@pytest.fixture(scope="module")
def ref_stats(shared_dir):
    return match_stats(_ref(shared_dir, "rcg"), _ref(shared_dir, "rcl"))


def test_reference_goals(ref_stats) -> None:
    s = ref_stats
    assert s.score == (0, 2)
    assert (s.left.name, s.right.name) == ("HELIOS_A", "HELIOS_B")
    assert s.right.goal_cycles == [1140, 2472]  # README.txt and the rcl '(referee goal_r_N)'
    assert s.right.referee["goal"] == 2
    assert s.shows == 3280 and s.last_time == 3000  # README: 3280 show lines, T 1..3000
    # every intercept is the other side's lost pass, and a pass needs a kick
    assert s.left.intercepts == s.right.passes_intercepted and s.right.intercepts == s.left.passes_intercepted
    for side in ("l", "r"):
        t = s.team(side)
        assert t.passes + t.passes_intercepted + t.shots <= t.kicks
    # every goal was scored by a shot
    assert [x.time for x in s.shot_list if x.outcome == "goal"] == [1134, 2464]


def test_reference_kicks_against_the_rcl(shared_dir, ref_stats) -> None:
    """Valid kicks (rcg flags) against the raw kick commands in the rcl: at most the commands, and the
    flags must equal the kick-count increments of the (c ...) lists, an independent field of the log."""
    s = ref_stats
    with gzip.open(_ref(shared_dir, "rcl"), "rt") as fh:
        kick_cmds = sum(line.count("(kick ") for line in fh)
    assert s.left.kick_commands + s.right.kick_commands == kick_cmds
    assert s.left.kicks + s.right.kicks <= kick_cmds
    frames = list(read_rcg(_ref(shared_dir, "rcg")))
    total_inc = int((frames[-1].ints[:, 5] - frames[0].ints[:, 5]).sum())
    flags = sum(int(((f.state & 2 != 0) & (f.state & 4 == 0)).sum()) for f in frames[1:])
    assert flags == total_inc
    # 4 of the flagged kicks fall in modes where they don't count (e.g. during a foul call)
    assert 0 <= flags - (s.left.kicks + s.right.kicks) <= 10
    # goalie catches: rcl referee calls goalie_catch_ball_X vs rcg catches
    assert s.left.catches == s.left.referee["goalie_catch_ball"]
    assert s.right.catches == s.right.referee["goalie_catch_ball"]


def test_reference_distance_is_physical(ref_stats) -> None:
    """Distance run against the cap of player_speed_max (1.05 m/cycle) times the play_on cycles."""
    s = ref_stats
    for p in s.players:
        assert 0 <= p.distance <= 1.05 * s.play_on_cycles * 1.1
        assert p.stamina_min >= 0 and p.stamina_final <= 8000 + 1e-6
    assert s.left.possession_share + s.right.possession_share == pytest.approx(1.0)
    assert not math.isnan(s.left.possession_share)


def test_one_pass_gives_what_two_reads_give(shared_dir) -> None:
    """game_stats handing each show to a FrameCollector (defence_report's single read) yields the same
    statistics as match_stats and the same frames as read_frames, each reading the file on its own."""
    from team.replay import outcomes as oc
    from team.replay.rcg import read_rcg
    from team.replay.stats import game_stats, match_stats

    rcg = shared_dir / "reference/matches/helios-vs-helios-synch-half.rcg.gz"
    fc = oc.FrameCollector()
    one = game_stats(read_rcg(rcg), on_show=fc)
    frames, left, right = oc.read_frames(rcg)
    assert one == match_stats(rcg)
    assert (fc.left, fc.right) == (left, right) and left and right
    assert fc.frames == frames and len(frames) > 1000
