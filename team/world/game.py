"""Game state: play mode normalised to our/their side, score, time, half, referee events (doc §2.4, §6)."""

from __future__ import annotations

import re

# Play modes that carry a side suffix _l/_r (doc §6, plus strings the auto referee never sends).
SIDED_MODES = frozenset(
    {
        "kick_off", "kick_in", "corner_kick", "free_kick", "indirect_free_kick", "goal_kick", "goal",
        "offside", "foul_charge", "back_pass", "free_kick_fault", "catch_fault", "illegal_defense",
        "penalty_setup", "penalty_ready", "penalty_taken", "penalty_miss", "penalty_score",
        "goalie_catch_ball", "foul_push", "foul_multiple_attack", "foul_ballout", "penalty_kick",
    }
)
SIDELESS_MODES = frozenset(
    {"before_kick_off", "play_on", "drop_ball", "time_over", "first_half_over", "pause", "human_judge"}
)
# Referee events that imply a mode (the server follows them with the next mode anyway).
EVENT_MODES = {
    "half_time": "before_kick_off",
    "time_extended": "before_kick_off",
    "time_up": "time_over",
    "time_up_without_a_team": "time_over",
}
# Modes in which the ball lies still (dead ball) until the taker kicks.
DEAD_BALL = frozenset(
    {"before_kick_off", "kick_off", "kick_in", "corner_kick", "free_kick", "indirect_free_kick", "goal_kick",
     "goal", "offside", "foul_charge", "back_pass", "free_kick_fault", "catch_fault", "illegal_defense",
     "goalie_catch_ball", "time_over"}
)
# Modes where the clock T stands still (doc §6 ⏸).
CLOCK_STOPPED = frozenset(
    {"before_kick_off", "time_over", "goal", "offside", "foul_charge", "back_pass", "free_kick_fault",
     "catch_fault", "illegal_defense"}
)

_GOAL_RE = re.compile(r"goal_([lr])_(\d+)$")
_CARD_RE = re.compile(r"(yellow|red)_card_([lr])_(\d+)$")


def split_mode(raw: str, side: str) -> tuple[str, str | None]:
    """Server mode string -> (base, "our" | "their" | None) for a player on `side`; unknown -> (raw, None)."""
    if raw in SIDELESS_MODES:
        return raw, None
    if len(raw) > 2 and raw[-2] == "_" and raw[-1] in "lr" and raw[:-2] in SIDED_MODES:
        return raw[:-2], ("our" if raw[-1] == side else "their")
    return raw, None


def join_mode(base: str, who: str | None) -> str:
    """Normalised mode name, e.g. ("kick_off", "our") -> "kick_off_our"."""
    return base if who is None else f"{base}_{who}"


class GameState:
    """Play mode, score, time and referee events, everything seen from our side."""

    __slots__ = (
        "cards",
        "events",
        "extra_half_cycles",
        "half_cycles",
        "mode_base",
        "mode_raw",
        "mode_side",
        "mode_since",
        "nr_normal_halfs",
        "our_score",
        "side",
        "their_score",
        "time",
    )

    def __init__(self, side: str = "l", half_cycles: int = 3000, extra_half_cycles: int = 1000,
                 nr_normal_halfs: int = 2) -> None:
        self.side = side
        self.time = 0
        self.mode_raw = "before_kick_off"
        self.mode_base = "before_kick_off"
        self.mode_side: str | None = None
        self.mode_since = 0
        self.our_score = 0
        self.their_score = 0
        self.half_cycles = half_cycles
        self.extra_half_cycles = extra_half_cycles
        self.nr_normal_halfs = nr_normal_halfs
        self.events: list[tuple[int, str]] = []
        self.cards: dict[tuple[str, int], str] = {}

    @property
    def play_mode(self) -> str:
        """Normalised play mode: "play_on", "kick_off_our", "free_kick_their", ..."""
        return join_mode(self.mode_base, self.mode_side)

    @property
    def half(self) -> int:
        """1 and 2 for the normal halves, 3, 4, ... for extra halves (from the time)."""
        normal = self.half_cycles * self.nr_normal_halfs
        if self.time < normal or self.half_cycles <= 0:
            return min(self.nr_normal_halfs, self.time // max(self.half_cycles, 1) + 1)
        return self.nr_normal_halfs + 1 + (self.time - normal) // max(self.extra_half_cycles, 1)

    @property
    def dead_ball(self) -> bool:
        """True while the ball is placed and still (set plays, pauses)."""
        return self.mode_base in DEAD_BALL

    def set_mode(self, raw: str, time: int | None = None) -> None:
        """Enter the server play mode `raw` (e.g. from init or a referee message)."""
        base, who = split_mode(raw, self.side)
        if base != self.mode_base or who != self.mode_side:
            self.mode_since = self.time if time is None else time
        self.mode_raw, self.mode_base, self.mode_side = raw, base, who

    def referee(self, time: int, event: str) -> None:
        """Apply one referee message: play-mode change, goal with the new score, card, or plain event."""
        self.time = max(self.time, time)
        self.events.append((time, event))
        if len(self.events) > 64:
            del self.events[:32]
        if m := _GOAL_RE.match(event):
            score = int(m.group(2))
            if m.group(1) == self.side:
                self.our_score = score
            else:
                self.their_score = score
            self.set_mode(f"goal_{m.group(1)}", time)
            return
        if m := _CARD_RE.match(event):
            who = "our" if m.group(2) == self.side else "their"
            self.cards[(who, int(m.group(3)))] = m.group(1)
            return
        if event in EVENT_MODES:
            self.set_mode(EVENT_MODES[event], time)
            return
        base, who = split_mode(event, self.side)
        if base in SIDED_MODES or base in SIDELESS_MODES:
            self.set_mode(event, time)
