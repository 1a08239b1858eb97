"""Generate Delaunay FC's own formation files in conf/formations/ from a hand-designed rule set.

A 1-4-3-3 whose three lines (defence, midfield, attack) follow the ball in x, shift towards it in
y and narrow when it is deep in either penalty area; the goalie stands on the line from the goal
centre to the ball. Samples are computed for balls with y >= 0 and mirrored (pairs swap, y flips),
so every file is exactly symmetric. Run: ``python scripts/make_formations.py [--out DIR]``.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from formations import io
from formations.model import Formation, FormationError, Role
from formations.symmetry import mirror_samples

ROOT = Path(__file__).resolve().parent.parent

#: unum, name, type, side, pair, base y (lateral spot at full width)
ROLES = (
    (1, "Goalie", "G", "C", 0, 0.0),
    (2, "CenterBack", "DF", "L", 3, -6.5),
    (3, "CenterBack", "DF", "R", 2, 6.5),
    (4, "SideBack", "DF", "L", 5, -21.0),
    (5, "SideBack", "DF", "R", 4, 21.0),
    (6, "DefensiveHalf", "MF", "C", 0, 0.0),
    (7, "OffensiveHalf", "MF", "L", 8, -11.5),
    (8, "OffensiveHalf", "MF", "R", 7, 11.5),
    (9, "SideForward", "FW", "L", 10, -23.0),
    (10, "SideForward", "FW", "R", 9, 23.0),
    (11, "CenterForward", "FW", "C", 0, 0.0),
)

#: Ball sample grid (y >= 0; mirrored later): goal lines, box lines (x = +-36, y = 20.16), corners.
SAMPLE_X = (-52.5, -45.0, -36.0, -26.0, -16.0, -8.0, 0.0, 8.0, 16.0, 26.0, 36.0, 45.0, 52.5)
SAMPLE_Y = (0.0, 10.0, 20.16, 34.0)
EXTRA_BALLS = ((-41.5, 0.0), (41.5, 0.0), (-47.0, 9.16), (47.0, 9.16))  # penalty spots, goal-area corners

GOAL_X = -52.5
HALF_W = 34.0


@dataclass(frozen=True)
class Style:
    """How high, wide and compact the team plays (the knobs of the rule set)."""

    name: str
    push: float = 0.0  # metres all three lines move up (+) or back (-)
    width: float = 1.0  # scale of the lateral spots
    shift: float = 1.0  # scale of the sideways shift towards the ball
    gap: float = 11.0  # defence-to-midfield distance when the ball is central
    goal_side: bool = True  # defenders stay goal-side of a ball in our half (not at our own restarts)


STYLES = (
    Style("normal"),
    Style("offense", push=4.0, width=1.06, shift=0.9, gap=12.0),
    Style("defense", push=-8.0, width=0.9, shift=1.1, gap=9.0),
    # set-play situations (cf. helios-base's situation files, but from our own rule set): our restarts
    # spread out and push up to offer passes; theirs pack the lines behind the ball
    Style("setplay-our", push=5.0, width=1.12, shift=0.8, gap=12.5, goal_side=False),
    Style("setplay-their", push=-7.0, width=0.85, shift=1.15, gap=9.0),
    Style("kick-in-our", push=3.0, width=1.0, shift=1.3, gap=11.5),
    Style("kick-in-their", push=-5.0, width=0.88, shift=1.35, gap=9.0),
    Style("goal-kick-our", push=8.0, width=1.15, shift=0.7, gap=13.0, goal_side=False),
    Style("goal-kick-their", push=-11.0, width=0.9, shift=1.0, gap=9.5),
    Style("goalie-catch-our", push=6.0, width=1.15, shift=0.7, gap=13.0, goal_side=False),
)


def clamp(v: float, lo: float, hi: float) -> float:
    """``v`` limited to [lo, hi]."""
    return lo if v < lo else hi if v > hi else v


def goalie(bx: float, by: float) -> tuple[float, float]:
    """On the goal-centre-to-ball line, further out the further away the ball is (1 .. 7 m)."""
    dx, dy = bx - GOAL_X, by
    dist = math.hypot(dx, dy)
    d = clamp(0.08 * dist + 0.5, 1.0, 7.0)
    if dist < 1e-9:
        return (GOAL_X + d, 0.0)
    t = d / dist
    if dx > 0.0 and GOAL_X + t * dx < -51.5:  # not on the goal line: slide out along the same line
        t = 1.0 / dx
    return (max(GOAL_X + t * dx, -51.5), clamp(t * dy, -6.5, 6.5))


def positions(bx: float, by: float, style: Style) -> list[tuple[float, float]]:
    """The 11 targets for a ball at (bx, by): the rule set."""
    attack = clamp((bx - 30.0) / 22.5, 0.0, 1.0)  # ball in the opponent's penalty area: 1
    defend = clamp((-bx - 30.0) / 22.5, 0.0, 1.0)  # ball in our penalty area: 1
    # three lines follow the ball in x; defenders stay goal-side of a ball in our half
    dl = clamp(0.55 * bx - 13.0 + style.push, -47.0, 6.0 + style.push)
    if style.goal_side:
        dl = max(-47.0, min(dl, bx - 4.0))
    ml = max(clamp(0.7 * bx - 2.0 + style.push, -38.0, 36.0), dl + style.gap - 4.0 * defend)
    fl = max(clamp(0.75 * bx + 8.0 + style.push, -14.0, 44.0), ml + 5.0)
    # narrower near either box, wider in attack; everybody slides towards the ball's side
    width = style.width * (0.85 + 0.15 * (bx + 52.5) / 105.0) * (1.0 - 0.3 * defend)
    out: list[tuple[float, float]] = []
    for unum, _name, rtype, _side, _pair, base_y in ROLES:
        s = math.copysign(1.0, base_y) if base_y else 0.0
        ball_side = max(0.0, s * by / HALF_W)  # 0 .. 1 for the player on the ball's side
        if rtype == "G":
            out.append(goalie(bx, by))
            continue
        if rtype == "DF":
            central = abs(base_y) < 10.0
            x = dl if central else dl + 2.0 + 5.0 * clamp(bx / 40.0, 0.0, 1.0) + 4.0 * ball_side
            if not central:
                x -= 2.0 * max(0.0, -s * by / HALF_W)  # the far full back tucks in behind
            if bx < 0.0 and style.goal_side:  # in our half every defender stays goal-side of the ball
                x = min(x, max(bx - 1.0, dl))
            y = base_y * width * (1.0 - (0.35 if not central else 0.2) * defend) + 0.45 * style.shift * by
        elif unum == 6:  # holding midfielder: between the lines, tracks the ball sideways
            x = (dl + ml) / 2.0 + 1.5
            y = 0.55 * style.shift * by * width
        elif rtype == "MF":
            x = ml + 2.0 * ball_side
            y = base_y * width + 0.5 * style.shift * by
        elif unum == 11:  # centre forward: leads the line, penalty spot at most
            x = min(fl, 46.0)
            y = 0.3 * style.shift * by
        else:  # wingers: a little behind the striker, cut inside when the ball is in the box
            x = min(fl - 3.0 + 2.0 * ball_side, 47.0)
            y = base_y * width * (1.0 - 0.45 * attack) + 0.35 * style.shift * by
        out.append((clamp(x, -51.0, 50.0), clamp(y, -32.5, 32.5)))
    return out


def roles() -> tuple[Role, ...]:
    """The 11 roles (with mirror pairs) of the 1-4-3-3."""
    return tuple(Role(u, name, t, side, pair) for u, name, t, side, pair, _ in ROLES)


def ball_samples() -> list[tuple[float, float]]:
    """Ball positions with y >= 0 over the whole field (the other half comes from mirroring)."""
    return [(x, y) for x in SAMPLE_X for y in SAMPLE_Y] + list(EXTRA_BALLS)


def dynamic_formation(style: Style) -> Formation:
    """A symmetric Delaunay formation for ``style``: rule set on the y >= 0 half, then mirrored."""
    balls = ball_samples()
    players = np.round(np.array([positions(bx, by, style) for bx, by in balls]), 2)
    half = Formation(
        name=style.name, method="delaunay", roles=roles(), balls=np.array(balls), players=players
    )
    return mirror_samples(half, keep="positive")


#: Kick-off positions: our half (x < 0) and outside the centre circle (r 9.15, plus margin), so the
#: same spots are legal for either side's kick-off; the agent walks the taker to the ball.
KICK_OFF = (
    (-49.0, 0.0),
    (-25.0, -6.5),
    (-25.0, 6.5),
    (-22.0, -20.0),
    (-22.0, 20.0),
    (-18.0, 0.0),
    (-11.0, -9.0),
    (-11.0, 9.0),
    (-2.0, -22.0),
    (-2.0, 22.0),
    (-10.5, 0.0),
)


def before_kick_off() -> Formation:
    """The static kick-off formation."""
    return Formation(
        name="before-kick-off",
        method="static",
        roles=roles(),
        balls=np.zeros((1, 2)),
        players=np.array([KICK_OFF], dtype=float),
    )


HEADER = (
    "# Generated by scripts/make_formations.py (rule set: 1-4-3-3, {style}). Edit by hand or change\n"
    "# the rules and re-run; `python -m formations check` validates the file.\n"
)


def main(argv: list[str] | None = None) -> int:
    """Write one file per style (normal, offense, defense, set plays) and before-kick-off.yaml."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "conf" / "formations", help="output directory")
    args = ap.parse_args(argv)
    try:
        args.out.mkdir(parents=True, exist_ok=True)
        made = [dynamic_formation(s) for s in STYLES] + [before_kick_off()]
        for f in made:
            path = args.out / f"{f.name}.yaml"
            text = HEADER.format(style=f.name) + io.dumps(f, "yaml")
            io.loads(text, source=str(path))  # validate before writing
            path.write_text(text)
            print(f"{path}: {f.method}, {f.n_samples} samples")
    except (FormationError, OSError) as e:
        print(f"make_formations: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
