"""Self localisation vs an independent observation generator (doc §2.1, §2.2, §3.1) and real see messages."""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from team.landmarks import landmarks_for_side, line_normals_for_side
from team.world.localization import distance_interval, head_from_line, localize


# ---- oracle: landmark coordinates typed from the doc table, and the server's see formulas ----
def doc_landmarks() -> dict[str, tuple[float, float]]:
    t = {"f c": (0, 0), "f c t": (0, -34), "f c b": (0, 34), "f l t": (-52.5, -34), "f l b": (-52.5, 34),
         "f r t": (52.5, -34), "f r b": (52.5, 34), "f t 0": (0, -39), "f b 0": (0, 39), "g l": (-52.5, 0),
         "g r": (52.5, 0), "f g l t": (-52.5, -7.01), "f g l b": (-52.5, 7.01), "f g r t": (52.5, -7.01),
         "f g r b": (52.5, 7.01), "f p l t": (-36, -20.16), "f p l c": (-36, 0), "f p l b": (-36, 20.16),
         "f p r t": (36, -20.16), "f p r c": (36, 0), "f p r b": (36, 20.16), "f l 0": (-57.5, 0),
         "f r 0": (57.5, 0)}
    for n in range(10, 51, 10):
        t |= {f"f t l {n}": (-n, -39), f"f t r {n}": (n, -39), f"f b l {n}": (-n, 39), f"f b r {n}": (n, 39)}
    for n in range(10, 31, 10):
        t |= {f"f l t {n}": (-57.5, -n), f"f l b {n}": (-57.5, n), f"f r t {n}": (57.5, -n),
              f"f r b {n}": (57.5, n)}
    return {k: (float(x), float(y)) for k, (x, y) in t.items()}


DOC = doc_landmarks()


def q_dist(d: float, step: float) -> float:
    """reported = Q(exp(Q(ln(d + 1e-10), step)), 0.1)  (focus point at the observer)."""
    qd = math.exp(round(math.log(d + 1e-10) / step) * step)
    return round(qd / 0.1) * 0.1


def norm(a: float) -> float:
    a = math.fmod(a, 360.0)
    if a > 180:
        a -= 360
    if a <= -180:
        a += 360
    return a


def synth_flags(x, y, head, view=120.0):
    """Visible landmarks as the server reports them to a player at absolute (x, y) with absolute head."""
    out = []
    for name, (lx, ly) in DOC.items():
        d = math.hypot(lx - x, ly - y)
        rel = norm(math.degrees(math.atan2(ly - y, lx - x)) - head)
        if abs(rel) < view / 2:
            out.append((name, round(q_dist(d, 0.01), 1), float(norm(round(rel)))))
    return out


def synth_line(x, y, head):
    """The first of l, r, t, b crossed by the central sight ray inside its length: (name, dist, dir)."""
    c, s = math.cos(math.radians(head)), math.sin(math.radians(head))
    for name, axis, val, normal in (("l l", 0, -52.5, 180), ("l r", 0, 52.5, 0), ("l t", 1, -34, -90),
                                    ("l b", 1, 34, 90)):
        comp = c if axis == 0 else s
        if abs(comp) < 1e-9:
            continue
        t = (val - (x if axis == 0 else y)) / comp
        if t <= 0:
            continue
        other = (y + t * s) if axis == 0 else (x + t * c)
        if abs(other) > (34 if axis == 0 else 52.5):
            continue
        u = norm(normal - head)
        d = u - 90 if u > 0 else u + 90
        return (name, round(q_dist(t, 0.01), 1), float(round(d)))
    return None


def _obs(flags, side="l"):
    lm = landmarks_for_side(side)
    return [(*lm[n], d, a) for n, d, a in flags]


# ---- quantisation interval -----------------------------------------------------------------------
@given(st.floats(0.1, 130.0))
def test_distance_interval_contains_truth(d):
    rep = q_dist(d, 0.01)
    lo, hi = distance_interval(round(rep, 1))
    assert lo - 1e-9 <= d <= hi + 1e-9
    assert hi - lo <= 0.012 * hi + 0.11  # about +-0.5% plus one 0.1 step


@given(st.floats(0.5, 130.0))
def test_distance_interval_is_tight(d):
    """Both ends of the interval quantise to the same report (the interval is not just wide)."""
    rep = round(q_dist(d, 0.01), 1)
    lo, hi = distance_interval(rep)
    assert round(q_dist(lo * 1.0000001, 0.01), 1) == rep
    assert round(q_dist(hi * 0.9999999, 0.01), 1) == rep


def test_line_rule_examples_from_doc():
    assert head_from_line(68, -30, 90.0) == pytest.approx(30.0)  # (l b) 68 -30 with head 30
    assert head_from_line(102.5, 90, 0.0) == pytest.approx(0.0)  # goalie's (l r) 102.5 90


@settings(max_examples=200, deadline=None)
@given(st.floats(-51, 51), st.floats(-33, 33), st.floats(-180, 180))
def test_line_oracle_round_trip(x, y, head):
    line = synth_line(x, y, head)
    if line is None:
        return
    normals = line_normals_for_side("l")
    assert abs(norm(head_from_line(line[1], line[2], normals[line[0]]) - head)) <= 0.5 + 1e-9


# ---- localisation on synthetic observations ------------------------------------------------------
@settings(max_examples=300, deadline=None)
@given(st.floats(-52, 52), st.floats(-33, 33), st.floats(-180, 180))
def test_localize_error_bound(x, y, head):
    flags = synth_flags(x, y, head)
    line = synth_line(x, y, head)
    lh = None if line is None else head_from_line(line[1], line[2], line_normals_for_side("l")[line[0]])
    # nearly always the outer flags give two, but not everywhere: at (52, 30) facing +x only "f r b 30" is in
    # the 120 deg cone (hypothesis found it); one flag needs a head (test_localize_one_flag_needs_a_head)
    assume(len(flags) >= 2)
    pose = localize(_obs(flags), lh, None)
    assert pose is not None
    err = math.hypot(pose.x - x, pose.y - y)
    # typical poses (3+ landmarks): 0.3 m / 1.5 deg; two near landmarks only (facing a touchline): looser
    bound, head_bound = (0.3, 1.5) if len(flags) >= 3 else (1.0, 3.0)
    assert err < bound, (err, len(flags))
    assert abs(norm(pose.head - head)) < head_bound


@settings(max_examples=100, deadline=None)
@given(st.floats(-52, 52), st.floats(-33, 33), st.floats(-180, 180))
def test_localize_right_side_own_frame(x, y, head):
    """A right-side player: observations are absolute, the result must be the negated pose (own frame)."""
    flags = synth_flags(x, y, head)
    assume(len(flags) >= 2)  # one flag needs a head (see test_localize_error_bound)
    pose = localize(_obs(flags, "r"), None, None)
    assert pose is not None
    assert math.hypot(pose.x + x, pose.y + y) < 0.3
    assert abs(norm(pose.head - (head + 180))) < 1.5


def test_localize_one_flag_needs_a_head():
    flags = synth_flags(-10, 0, 0.0)[:1]
    assert localize(_obs(flags), None, None) is None
    pose = localize(_obs(flags), 0.0, None)
    assert pose is not None and pose.n_flags == 1


# ---- real see messages: the true pose is known from the (move ...) commands ----------------------
def _transcript_sees(shared_dir, who):
    text = (shared_dir / "reference/transcripts/player-v19-sample.txt").read_text()
    for line in text.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[1] == who and parts[3].startswith("(see "):
            yield int(parts[0]), parts[3]


def _flags_of(see_text):
    return [(m.group(1), float(m.group(2)), float(m.group(3)))
            for m in re.finditer(r"\(\((f [^)]*|g [lr])\) ([-\d.]+) ([-\d.]+)", see_text)]


@pytest.mark.parametrize(
    ("who", "side", "after_ms", "x", "y", "head"),
    [
        ("P1", "l", 935, -10.0, 0.0, 0.0),  # (move -10 0), body 0, neck 0
        ("G", "l", 935, -50.0, 0.0, 0.0),  # (move -50 0)
        ("P1", "l", 0, -3.0, -37.0, 0.0),  # before the move: unconnected spot (-3*unum, -37)
        ("O", "r", 0, -10.0, 0.0, None),  # right side, (move -10 0) = absolute (10, 0); head unknown
    ],
)
def test_localize_real_transcript(shared_dir, who, side, after_ms, x, y, head):
    n = 0
    for ms, see in _transcript_sees(shared_dir, who):
        if ms <= after_ms or (who == "P1" and after_ms == 0 and ms > 935) or (who == "P1" and ms > 5000):
            continue
        pose = localize(_obs(_flags_of(see), side), None, None)
        assert pose is not None
        assert math.hypot(pose.x - x, pose.y - y) < 0.1
        if head is not None:
            assert abs(norm(pose.head - head)) < 0.5
        n += 1
    assert n >= 1
