"""Game-log tools: .rcg/.rcl readers, match statistics, formation replay, belief checks, pictures."""

from team.replay.rcg import GameLog, LogError, PlayerState, ShowFrame, read_rcg

__all__ = ["GameLog", "LogError", "PlayerState", "ShowFrame", "read_rcg"]
