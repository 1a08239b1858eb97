"""The player's world model: self localisation, ball, other players, game state and own body state."""

from team.world.world_model import WorldModel

__all__ = ["WorldModel"]
