"""Tactics: with-ball decisions (pass, through pass, dribble, shot, clear, hold), offside lines, marking and
tackling, as pure functions of a small immutable Snapshot (see snapshot.py)."""

from team.tactics.decide import decide_with_ball, rank_actions
from team.tactics.snapshot import Action, PlayerInfo, Snapshot, snapshot_from_world

__all__ = ["Action", "PlayerInfo", "Snapshot", "decide_with_ball", "rank_actions", "snapshot_from_world"]
