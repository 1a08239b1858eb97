"""Tactics: with-ball decisions (pass, through pass, dribble, shot, clear, hold), offside lines, marking and
tackling, as pure functions of a small immutable Snapshot (see snapshot.py)."""

from team.tactics.decide import decide_with_ball, rank_actions
from team.tactics.mark import mark_point, mark_target
from team.tactics.offside import cap_at_offside, offside_line_for_them, offside_line_for_us
from team.tactics.shoot import best_shot
from team.tactics.snapshot import Action, PlayerInfo, Snapshot, snapshot_from_world
from team.tactics.tackle import should_tackle, tackle_probability

__all__ = [
    "Action", "PlayerInfo", "Snapshot", "best_shot", "cap_at_offside", "decide_with_ball", "mark_point",
    "mark_target", "offside_line_for_them", "offside_line_for_us", "rank_actions", "should_tackle",
    "snapshot_from_world", "tackle_probability",
]
