"""Offside lines (doc §6) in our frame, and capping of waiting positions at them.

A player beyond max(second-last opponent's x, ball x, 0) when a teammate kicks is an offside candidate.
"""

from __future__ import annotations

from collections.abc import Iterable

PITCH_HALF_LENGTH = 52.5
OFFSIDE_MODES_EXEMPT = ("goal_kick", "kick_in", "corner_kick")  # restarts from which offside is not called


def _second(values: list[float], default: float) -> float:
    """Second value of a list sorted deepest first; missing players are assumed at `default` (the deepest
    possible x, i.e. in front of the list)."""
    if len(values) < 2:
        values = [default] * (2 - len(values)) + values
    return values[1]


def offside_line_for_us(opponent_xs: Iterable[float], ball_x: float) -> float:
    """The x our attackers must not pass: max(second-last opponent, ball, 0).

    With fewer than two opponents known the missing ones are assumed on their goal line, so the line is the
    seen opponent's x (or the ball/0): never looser than what was actually seen.
    """
    xs = sorted(opponent_xs, reverse=True)
    return max(_second(xs, PITCH_HALF_LENGTH), ball_x, 0.0)


def offside_line_for_them(our_xs: Iterable[float], ball_x: float) -> float:
    """The x their attackers must not pass (towards our goal): min(our second-last player, ball, 0)."""
    xs = sorted(our_xs)
    return min(_second(xs, -PITCH_HALF_LENGTH), ball_x, 0.0)


def is_offside_position(x: float, line: float) -> bool:
    """True when an attacker of ours at x stands beyond the line (would be an offside candidate)."""
    return x > line


def cap_at_offside(x: float, y: float, line: float, margin: float = 0.5) -> tuple[float, float]:
    """A waiting target (x, y) moved back to `margin` behind our offside line when it lies beyond it."""
    lim = line - margin
    return (x if x <= lim else lim, y)


def offside_applies(play_mode: str) -> bool:
    """False for restarts that exempt the receiver from offside (goal kick, kick-in, corner)."""
    return not play_mode.startswith(OFFSIDE_MODES_EXEMPT)
