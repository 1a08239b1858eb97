"""Game-log tools: .rcg/.rcl readers, match statistics, formation replay, belief checks, pictures."""

from team.replay.belief import BeliefWriter
from team.replay.rcg import GameLog, LogError, PlayerState, ShowFrame, read_rcg
from team.replay.rcl import RclEntry, read_rcl
from team.replay.stats import MatchStats, match_stats

__all__ = ["BeliefWriter", "GameLog", "LogError", "MatchStats", "PlayerState", "RclEntry", "ShowFrame",
           "match_stats", "read_rcg", "read_rcl"]
