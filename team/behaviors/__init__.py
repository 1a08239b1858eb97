"""Behaviours of the playing agent: situation analysis, play with and without the ball, goalie, set plays."""
