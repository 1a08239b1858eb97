"""Possession chains (team/replay/possession.py) and scripts/attack_report.py."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from script_module import load_script

from team.replay import outcomes as oc
from team.replay import possession as ps
from team.replay.outcomes import Frame, Touch


def _frames(xs: list[float]) -> dict[int, Frame]:
    return {t: Frame(t, "play_on", (x, 0.0), {}) for t, x in enumerate(xs, 1)}


def test_chains_by_hand() -> None:
    """A, A, B, A, B, B, A: A has three chains, B two; max x runs to the ending touch, right side negated."""
    xs = [-30.0, -20.0, 5.0, 0.0, 10.0, 12.0, 20.0, 25.0, 30.0, 35.0]
    fr = _frames(xs)
    seq = [(1, "A"), (2, "A"), (5, "B"), (6, "A"), (7, "B"), (8, "B"), (10, "A")]
    touches = [Touch(t, team, 7) for t, team in seq]
    a = ps.chains(touches, fr, "A", "l")
    assert [(c.start, c.last, c.end, c.touches) for c in a] == [(1, 2, 5, 2), (6, 6, 7, 1), (10, 10, None, 1)]
    assert a[0].start_x == -30.0 and a[0].max_x == 10.0 and a[0].lost_x == 10.0 and a[0].gain == 40.0
    assert a[1].max_x == 20.0 and a[2].lost_x is None and a[2].max_x == 35.0
    b = ps.chains(touches, fr, "B", "r")  # B attacks -x: its frame negates the rcg's x
    assert [(c.start, c.end) for c in b] == [(5, 6), (7, 10)]
    assert b[0].start_x == -10.0 and b[0].max_x == -10.0 and b[0].lost_x == -12.0
    assert b[1].start_x == -20.0 and b[1].max_x == -20.0


@settings(max_examples=100, deadline=None)
@given(teams=st.lists(st.sampled_from("AB"), min_size=1, max_size=40),
       xs=st.lists(st.floats(-52.5, 52.5), min_size=40, max_size=40))
def test_chains_are_the_maximal_runs(teams: list[str], xs: list[float]) -> None:
    """Oracle: itertools.groupby's runs of one team's touches are its chains (count, touches, first/last);
    max_x is the largest x of the frames a chain spans, at least its start."""
    fr = _frames(xs)
    touches = [Touch(t, team, 1) for t, team in enumerate(teams, 1)]
    got = ps.chains(touches, fr, "A", "l")
    runs = []
    for team, grp in itertools.groupby(touches, key=lambda t: t.team):
        g = list(grp)
        if team == "A":
            runs.append((g[0].time, g[-1].time, len(g)))
    assert [(c.start, c.last, c.touches) for c in got] == runs
    for c in got:
        stop = c.end if c.end is not None else len(xs)
        assert c.max_x == max(xs[t - 1] for t in range(c.start, stop + 1)) >= c.start_x


def test_zones_and_reach_shares() -> None:
    """by_zone counts each chain in its start zone once; the reach shares: chains passing x 17.5 / 30."""
    mk = lambda sx, mx: ps.Chain("A", 1, 1, 2, 2, sx, mx, sx)  # noqa: E731
    cs = [mk(-40.0, -20.0), mk(-10.0, 20.0), mk(-5.0, 31.0), mk(5.0, 5.0), mk(20.0, 40.0), mk(52.5, 52.5)]
    rows = {r.zone: r for r in ps.by_zone(cs)}
    assert sum(r.n for r in rows.values()) == len(cs)
    assert rows["own third"].n == 1 and rows["own third"].reach == (0.0, 0.0)
    assert rows["own half"].n == 2 and rows["own half"].reach == (1.0, 0.5) and rows["own half"].gain == 33.0
    assert rows["their third"].n == 2 and rows["their third"].reach == (1.0, 1.0)
    assert rows["their half"].n == 1 and rows["their half"].reach == (0.0, 0.0)


def test_report_on_the_reference_half(shared_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """On the helios-vs-helios half: every touch of each side lies in exactly one of its chains, the two
    sides' chain counts differ by at most one (they alternate), and the script prints both tables."""
    ar = load_script("attack_report")
    rcg = shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"
    a, b = ar.match_chains(*ar.match_files(str(rcg)), "HELIOS_A")
    frames, _, _ = oc.read_frames(rcg)
    touches = oc.find_touches(oc.read_contacts(rcg.with_name("helios-vs-helios-synch-half.rcl.gz")), frames,
                              {"HELIOS_A": "l", "HELIOS_B": "r"})
    assert sum(c.touches for c in a) == sum(t.team == "HELIOS_A" for t in touches if t.time in frames)
    assert sum(c.touches for c in b) == sum(t.team == "HELIOS_B" for t in touches if t.time in frames)
    assert abs(len(a) - len(b)) <= 1 and len(a) >= 10
    assert ar.main([str(rcg), "--team", "HELIOS_A"]) == 0
    out = capsys.readouterr().out
    assert "HELIOS_A:" in out and "opponents:" in out and "per match:" in out
    assert "where the opponents' offside line and our most advanced player stood" in out
    assert out.count("from x = 0..26.25") == 2  # the forward-play lines of both sides
    rep = ar.read_match(*ar.match_files(str(rcg)), "HELIOS_A")
    for st_ in (*rep.our_forward, *rep.their_forward):
        assert 0 < st_.forward + st_.back <= st_.passes <= st_.touches


def test_report_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A missing path, an rcg without its rcl and an empty directory: exit 2 with one error line naming it."""
    ar = load_script("attack_report")
    lonely = tmp_path / "x.rcg"
    lonely.write_text("ULG5\n")
    cases = ((tmp_path / "nope", "no such file"), (lonely, "no x.rcl beside it"), (tmp_path, str(tmp_path)))
    for arg, says in cases:
        assert ar.main([str(arg)]) == 2
        err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("attack_report:")]
        assert len(err) == 1 and "error:" in err[0] and says in err[0]
