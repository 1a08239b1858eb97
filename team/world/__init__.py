"""The player's world model: self localisation, ball, other players, game state and own body state."""
