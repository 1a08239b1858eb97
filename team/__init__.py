"""Delaunay FC: the player agent (rcssserver client, world model, behaviours) and its tools."""
