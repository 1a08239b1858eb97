"""Play-mode analysis: normalised (base, ours) of a mode, what kind of situation it is, which formation.

Works on raw server strings ("kick_off_l", "goal_r_2") and on the world model's normalised ones
("kick_off_our"); the tactics get the normalised form.
"""

from __future__ import annotations

SETPLAY_BASES = ("free_kick", "kick_in", "corner_kick", "goal_kick", "indirect_free_kick")
PAUSE_BASES = ("offside", "foul_charge", "back_pass", "free_kick_fault", "catch_fault", "illegal_defense",
               "goalie_catch_ball", "foul_push", "foul_multiple_attack", "foul_ballout")
_SIDED = ("kick_off", "goal", *SETPLAY_BASES, *PAUSE_BASES, "penalty_setup", "penalty_ready",
          "penalty_taken", "penalty_miss", "penalty_score", "penalty_kick")
_SIDED_SORTED = tuple(sorted(_SIDED, key=len, reverse=True))


def split(play_mode: str, side: str) -> tuple[str, bool | None]:
    """(base, ours) of a raw or normalised play mode; ours None for side-less modes."""
    for base in _SIDED_SORTED:
        if play_mode.startswith(base + "_"):
            rest = play_mode[len(base) + 1:]
            if base == "goal" and rest.startswith("kick"):
                continue
            if rest.startswith("our"):
                return base, True
            if rest.startswith("their"):
                return base, False
            if rest[:1] in ("l", "r"):
                return base, rest[:1] == side
    return play_mode, None


def normalised(play_mode: str, side: str) -> str:
    """The world model's form, e.g. "free_kick_our" (what team.tactics expects)."""
    base, ours = split(play_mode, side)
    if ours is None:
        return base
    return f"{base}_{'our' if ours else 'their'}"


def kind_of(base: str) -> str:
    """move | kick_off | setplay | pause | penalty | over | play."""
    if base in ("before_kick_off", "goal"):
        return "move"
    if base == "kick_off":
        return "kick_off"
    if base in SETPLAY_BASES:
        return "setplay"
    if base in PAUSE_BASES:
        return "pause"
    if base.startswith("penalty"):
        return "penalty"
    if base == "time_over":
        return "over"
    return "play"  # play_on, drop_ball and anything unknown


def ours_next(base: str, ours: bool | None) -> bool:
    """Whose ball it is when play resumes after a pause: the catcher's side after goalie_catch_ball, the
    other side after an offence (``ours`` is the side the play mode names)."""
    return bool(ours) if base == "goalie_catch_ball" else not ours


def formation_situation(base: str, ours: bool | None, our_ball: bool, goalie_ball: bool = False) -> str:
    """Name of the formation situation (a key of conf/team.yaml's formations; fallbacks in FALLBACK)."""
    if base == "kick_off":
        return "normal"
    if goalie_ball and ours:
        return "goalie_catch_our"
    if base == "goal_kick":
        return "goal_kick_our" if ours else "goal_kick_their"
    if base == "kick_in" or base == "corner_kick":
        return "kick_in_our" if ours else "kick_in_their"
    if base in SETPLAY_BASES:
        return "setplay_our" if ours else "setplay_their"
    if base == "goalie_catch_ball":  # the catching side's free kick follows
        return "goalie_catch_our" if ours else "setplay_their"
    if base in PAUSE_BASES:  # the free kick that follows goes to the side that did not offend
        return "setplay_their" if ours else "setplay_our"
    return "offense" if our_ball else "defense"


#: Where a missing situation falls back to (followed until a formation is found; "normal" always exists).
FALLBACK = {
    "goalie_catch_our": "setplay_our",
    "goal_kick_our": "setplay_our",
    "goal_kick_their": "setplay_their",
    "kick_in_our": "setplay_our",
    "kick_in_their": "setplay_their",
    "setplay_our": "setplay",
    "setplay_their": "setplay",
    "setplay": "normal",
    "offense": "normal",
    "defense": "normal",
    "before_kick_off": "normal",
}


def resolve(formations: dict, situation: str) -> object:
    """The formation for ``situation`` following FALLBACK (formations must contain "normal")."""
    name: str | None = situation
    while name is not None:
        f = formations.get(name)
        if f is not None:
            return f
        name = FALLBACK.get(name)
    return formations["normal"]
