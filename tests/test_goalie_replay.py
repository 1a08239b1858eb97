"""scripts/goalie_replay.py on the reference helios-vs-helios half: the replay's bookkeeping checked against
its own direct evaluation (a goalie who only coasts from the kick is the real one), and its CLI errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from script_module import load_script

from team.replay.rcg import read_rcg


def _rcg(shared_dir: Path) -> Path:
    return shared_dir / "reference" / "matches" / "helios-vs-helios-synch-half.rcg.gz"


def test_a_coasting_goalie_replayed_from_the_kick_is_the_real_one(shared_dir: Path) -> None:
    """lead 0 and a policy that only coasts ("(turn 0)"): the simulated state is the real state one coasting
    step on, so both verdicts agree for every conceded shot; the guard policy itself is asked once a cycle."""
    gr, rp = load_script("goal_report"), load_script("goalie_replay")
    rcg = _rcg(shared_dir)
    frames = {f.time: f for f in read_rcg(rcg, strict=False) if not f.stime}
    rows = gr.goal_report(rcg, "l")
    assert rows
    for r in rows:
        res = rp.replay(frames, r.shot_time, "l", 0, step=lambda *a: "(turn 0)")
        assert res is not None and res[0] == res[1]
        kinds = rp.Counter()
        assert rp.replay(frames, r.shot_time, "l", 12, kinds=kinds) is not None
        assert sum(kinds.values()) == 13 and set(kinds) <= {"dash", "turn"}


def test_apply_moves_like_the_body_model() -> None:
    rp = load_script("goalie_replay")
    x, y, vx, vy, body = rp.apply("(dash 100 0)", (0.0, 0.0, 0.0, 0.0, 90.0))
    assert body == 90.0
    assert (x, y) == pytest.approx((0.0, 0.6 * 1.0)) and (vx, vy) == pytest.approx((0.0, 0.6 * 0.4))
    assert rp.apply("(turn 60)", (0.0, 0.0, 0.0, 0.0, 0.0))[4] == pytest.approx(60.0)
    assert rp.apply("(kick 50 0)", (1.0, 2.0, 0.5, 0.0, 10.0)) == pytest.approx((1.5, 2.0, 0.2, 0.0, 10.0))


def test_cli_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rp = load_script("goalie_replay")
    assert rp.main([str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "none" in err[0]
    with pytest.raises(SystemExit):
        rp.main(["--lead", "-3", str(tmp_path)])
    assert "--lead must be >= 0" in capsys.readouterr().err


def test_all_shots_and_a_perfect_belief(shared_dir: Path, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    """--all-shots replays every shot on target of the other side (team.replay.stats, an independent
    count) and --beliefs, given a belief log written from the rcg's own truth, finds zero errors and sees each
    shot in the first cycle that the truth's shot_path does."""
    from team.replay.belief import BeliefWriter
    from team.replay.rcg import slot_index
    from team.replay.stats import match_stats

    rp = load_script("goalie_replay")
    src = _rcg(shared_dir)
    rcg = tmp_path / src.name
    rcg.symlink_to(src)
    frames = {f.time: f for f in read_rcg(src, strict=False) if not f.stime}
    with BeliefWriter(tmp_path, "Truth", 1) as w:
        for t in sorted(frames):
            f = frames[t]
            k = f.player(slot_index("l", 1))
            w.write(t, k.x, k.y, k.body, f.ball[0], f.ball[1], 1.0, ball_vx=f.ball[2], ball_vy=f.ball[3])
    shots = rp.shots_against(rcg, "l", all_shots=True)
    stats = [s for s in match_stats(src, None, strict=False).shot_list if s.side == "r"]
    assert shots and [t for t, _ in shots] == [s.time for s in stats]
    belief = rp._belief_rows(rcg)
    checked = 0
    for t, _ in shots:
        got = rp.perception(frames, belief, t, "l", 5)
        if got is None:
            continue
        checked += 1
        errs, seen = got
        # the belief file rounds to 3 decimals (velocity 4): errors are rounding only
        assert all(v < 0.01 for e in errs.values() for v in e.values())
        first = next((d for d in range(4) if rp.gk.shot_path(frames[t + d].ball[:2], frames[t + d].ball[2:])),
                     None)
        assert seen == first
    assert checked > 0
    assert rp.main([str(rcg), "--all-shots", "--beliefs", "--lead", "5"]) == 0
    out = capsys.readouterr().out
    replayed = sum(rp.replay(frames, t, "l", 5) is not None for t, _ in shots)
    assert f"{replayed} shots on target replayed" in out
    assert "first cycle his belief shows the shot on target (0 = the first cycle the ball flies): " in out
    # a second goalie's file beside it (a self-play dir): the team's own is taken, no name means ambiguous
    with BeliefWriter(tmp_path, "Other", 1) as w:
        w.write(min(frames), 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    assert _same_rows(rp._belief_rows(rcg, "Truth"), belief)
    assert len(rp._belief_rows(rcg, "Other")) == 1
    assert rp._belief_rows(rcg) is None


def _same_rows(a: dict | None, b: dict | None) -> bool:
    return a is not None and b is not None and a.keys() == b.keys() and all((a[k] == b[k]).all() for k in a)
