"""scripts/bench_play.py: its SBSP variant of our team (every situation formation replaced by its SBSP fit),
and how it stops when terminated."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from live_support import processes_mentioning
from script_module import load_script

import formations
from team.config import load_config

ROOT = Path(__file__).resolve().parents[1]


def _bench_play():
    return load_script("bench_play")


def test_sbsp_variant_fits_every_situation_formation_by_least_squares(tmp_path: Path) -> None:
    """The written team config loads; each formation but the kick-off spots is SBSP whose home/attraction
    are the least-squares fit x = hx + ax * bx (y likewise) of the source samples (numpy lstsq oracle)."""
    path = _bench_play().sbsp_team(tmp_path)
    ours = load_config(ROOT / "conf" / "team.yaml")
    variant = load_config(path)
    assert variant.team == "DelaunaySBSP"
    for situation, src in ours.formations.items():
        dst = variant.formations.get(situation)
        assert (src is None) == (dst is None), situation
        if src is None:
            continue
        f_src, f_dst = formations.load(str(src)), formations.load(str(dst))
        if situation == "before_kick_off":
            assert f_dst.method == f_src.method
            continue
        assert f_dst.method == "sbsp", situation
        balls = np.asarray(f_src.balls, dtype=float)
        players = np.asarray(f_src.players, dtype=float)
        for k, p in enumerate(f_dst.sbsp):
            for axis in (0, 1):
                b = balls[:, axis]
                if np.ptp(b) < 1e-9:
                    continue
                a = np.column_stack([np.ones_like(b), b])
                (h, s), *_ = np.linalg.lstsq(a, players[:, k, axis], rcond=None)
                assert abs(p.home[axis] - h) < 1e-3 and abs(p.attraction[axis] - s) < 1e-4, (situation, k)


@pytest.mark.live
def test_a_terminated_bench_says_so_in_one_line_and_stops_all(rcssserver: str, tmp_path: Path) -> None:
    """SIGTERM during a half (a user stopping a long bench): exit 130, one stderr line, nothing left over."""
    logs = tmp_path / "bench"
    proc = subprocess.Popen(
        [sys.executable, str(ROOT / "scripts" / "bench_play.py"), "--halves", "2", "--cycles", "3000",
         "--log-dir", str(logs)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        out = logs / "half1" / "rcssserver.out"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if out.exists() and "player (DelaunayFC 3) connected" in out.read_text():
                break
            time.sleep(0.1)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["bench_play: interrupted in half 1; all processes stopped"]
    assert processes_mentioning(str(logs)) == []


def test_conceded_times_read_the_referee_goals_only(tmp_path: Path) -> None:
    """Hand-written rcl lines: goal_r_N counts against the left side (goal_kick_r, a say mentioning a goal
    and the left's own goals do not), goal_l_N against the right."""
    bp = _bench_play()
    rcl = tmp_path / "m.rcl"
    rcl.write_text("\n".join([
        "0,0\t(referee kick_off_l)",
        "120,0\t(referee goal_kick_r)",
        '130,0\tRecv Foo_2: (say "goal_r_9")',
        "400,0\t(referee goal_r_1)",
        "400,1\t(referee kick_off_l)",
        "2999,0\t(referee goal_l_1)",
        "3000,0\t(referee goal_r_12)",
        "3000,0\t(referee time_over)",
    ]) + "\n")
    events = bp.referee_events(rcl)
    assert events[:2] == [(0, "kick_off_l"), (120, "goal_kick_r")] and len(events) == 7
    assert bp.conceded_times(events) == [400, 3000]
    assert bp.conceded_times(events, "r") == [2999]
    # per sixth of a 3000-cycle half (0-499, 500-999, ...): 2999 and 3000 (the final whistle) in the last
    assert bp.by_period([400, 2999, 3000, 500, 1499], 3000) == [1, 1, 1, 0, 0, 2]
    assert bp.by_period([], 300) == [0] * 6


def test_a_half_that_fails_to_start_is_skipped_and_the_others_are_counted(monkeypatch, capsys) -> None:
    """A MatchError in one half (a player not ready in time) costs that half only: the figures cover the
    halves played, the failure is one stderr line, and the exit status is 1; all failing gives 2."""
    from team.match import MatchError

    bp = _bench_play()
    played = iter([bp.Half(ours=1, theirs=0, shots=2), None, bp.Half(ours=0, theirs=3, their_shots=4)])

    beliefs = []

    def fake_half(cycles, log_dir, opponent, level, timeout, belief_logs, left="ours", swap=False):
        beliefs.append(belief_logs)
        h = next(played)
        if h is None:
            raise MatchError("left team DelaunayFC exited: team start: player 1: no 'ready' within 180 s")
        return h

    monkeypatch.setattr(bp, "play_half", fake_half)
    assert bp.main(["--halves", "3", "--beliefs"]) == 1
    assert beliefs == [True, True, True]  # --beliefs reaches every half
    out, err = capsys.readouterr()
    assert err.strip().splitlines() == [
        "bench_play: half 2: left team DelaunayFC exited: team start: player 1: no 'ready' within 180 s "
        "(half skipped)"]
    assert "2 half/halves of 3000 cycles (synch); 1 more failed and are not counted" in out
    assert "scored 0.50, conceded 1.50" in out  # (1 + 0) / 2 and (0 + 3) / 2: the failed half left out
    monkeypatch.setattr(bp, "play_half", lambda *a, **k: (_ for _ in ()).throw(MatchError("no server")))
    assert bp.main(["--halves", "2"]) == 2
    assert "all 2 halves failed" in capsys.readouterr().err


def test_run_figures_count_the_servers_pushes_after_our_offence_only(tmp_path: Path) -> None:
    """By hand: l9 runs 1 m a show in play_on; later in our foul's pause (foul_charge_l, the clock stopped)
    the server moves him 8 m (a push: counted, not run); in their foul's pause the same jump of l10 is no
    push of ours; nor is l7's jump as our offside is called (the server places offside players at once);
    a jump of l11 in play_on is neither run nor push."""
    from team.replay.rcg import slot_index
    from team.replay.synth import SynthLog

    g = SynthLog("DelaunayFC", "Other")
    l9, l10, l11 = slot_index("l", 9), slot_index("l", 10), slot_index("l", 11)
    for k in range(3):
        g.show(playmode="play_on", moves={l9: (float(k), 0.0)})
    g.show(playmode="foul_charge_l")
    g.show(moves={l9: (2.0, 8.0)})
    g.show(playmode="free_kick_r")
    g.show(playmode="foul_charge_r")
    g.show(moves={l10: (20.0, 8.0)})
    g.show(playmode="play_on")
    g.show(playmode="offside_l", moves={slot_index("l", 7): (10.0, -20.0)})
    g.show(playmode="play_on", moves={l11: (30.0, 30.0)})
    run, _out, pushed = _bench_play().run_figures(g.write(tmp_path / "p.rcg"))
    assert pushed == 1
    assert run[8] == pytest.approx(2.0)  # the two metres run, not the push
    assert run[9] == pytest.approx(0.0) and run[10] == pytest.approx(0.0)


def test_run_figures_leave_out_our_kick_in_taker_only(tmp_path: Path) -> None:
    """By hand: at our kick-in l5 stands beside the ball outside the touchline (its taker, by rule: not
    counted) and l6 stands outside 10 m away (counted); once play is on l5 outside counts; at their
    kick-in our l7 outside beside the ball counts too. Counts are shows of distinct cycles."""
    from team.replay.rcg import slot_index
    from team.replay.synth import SynthLog

    g = SynthLog("DelaunayFC", "Other")
    l5, l6, l7 = slot_index("l", 5), slot_index("l", 6), slot_index("l", 7)
    for _ in range(4):
        g.show(playmode="kick_in_l", ball=(0.3, 34.0, 0.0, 0.0), moves={l5: (0.0, 34.4), l6: (10.0, 34.5)})
    for _ in range(3):
        g.show(playmode="play_on", ball=(0.3, 33.0, 0.0, 0.0))
    g.show(playmode="play_on", moves={l5: (0.0, 20.0), l6: (10.0, 20.0)})
    for _ in range(2):
        g.show(playmode="kick_in_r", ball=(20.0, -34.0, 0.0, 0.0), moves={l7: (20.0, -34.5)})
    _run, out, _pushed = _bench_play().run_figures(g.write(tmp_path / "k.rcg"))
    assert out[4] == 3  # l5: the three play_on shows only
    assert out[5] == 7  # l6: four kick-in shows and three play_on
    assert out[6] == 2  # l7 beside the ball at their kick-in


def test_helios_is_found_by_its_env_var_and_its_absence_is_one_line(monkeypatch, tmp_path: Path,
                                                                    capsys) -> None:
    """$HELIOS_BASE names helios-base's build directory; with no start script there the bench refuses in one
    stderr line naming the path and the variable, before any half is played."""
    bp = _bench_play()
    monkeypatch.setenv("HELIOS_BASE", str(tmp_path / "hb"))
    assert bp.helios_start() == tmp_path / "hb" / "src" / "start.sh"
    monkeypatch.setattr(bp, "play_half", lambda *a: pytest.fail("no half may start without helios-base"))
    assert bp.main(["--opponent", "helios"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(tmp_path / "hb" / "src" / "start.sh") in err[0] and "$HELIOS_BASE" in err[0]
    assert bp.main(["--left", "helios"]) == 2  # helios-base on the left needs it as much
    assert str(tmp_path / "hb" / "src" / "start.sh") in capsys.readouterr().err
    monkeypatch.delenv("HELIOS_BASE")
    assert bp.helios_start() == Path("/opt/src/helios-base/src/start.sh")


def test_left_helios_puts_helios_base_on_the_left_with_its_own_name(monkeypatch, tmp_path: Path) -> None:
    """--left helios: the match's left command is helios-base's start script (not our team) under a name
    other than the right one's, also when the opponent is helios-base too (a name clash is a MatchError)."""
    bp = _bench_play()
    import team.match as tm

    seen = {}

    def fake_match(cycles, log_dir, **kw):
        seen.update(kw)
        raise tm.MatchError("stop here")

    monkeypatch.setattr(tm, "run_match", fake_match)
    monkeypatch.setenv("HELIOS_BASE", str(tmp_path / "hb"))
    with pytest.raises(tm.MatchError):
        bp.play_half(300, tmp_path / "h", "helios", left="helios")
    start = str(tmp_path / "hb" / "src" / "start.sh")
    assert seen["left"].startswith(start) and seen["right"].startswith(start)
    assert seen["left_name"] != seen["right_name"]
    seen.clear()
    with pytest.raises(tm.MatchError):
        bp.play_half(300, tmp_path / "h2", "self")
    assert "start.sh" not in seen["left"] and "left_name" not in seen  # ours, under our default name
    seen.clear()
    with pytest.raises(tm.MatchError):
        bp.play_half(300, tmp_path / "h3", "helios", left="sbsp")
    config = seen["left"].split("--config ")[1].split()[0]
    assert seen["left_name"] == load_config(Path(config)).team == "DelaunaySBSP"  # the SBSP variant's file


def test_the_sbsp_variant_twice_is_refused_in_one_line(monkeypatch, capsys) -> None:
    """--left sbsp --opponent sbsp would be one team name on both sides: refused before any half starts."""
    bp = _bench_play()
    monkeypatch.setattr(bp, "play_half", lambda *a, **k: pytest.fail("no half may start"))
    assert bp.main(["--left", "sbsp", "--opponent", "sbsp"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--left sbsp" in err[0]


def test_exceptions_are_counted_in_every_side_that_runs_our_code(monkeypatch, tmp_path: Path) -> None:
    """--left helios --opponent self: our players are on the right and their tracebacks count; helios-base's
    logs never do (the count used to read the left team's logs only)."""
    bp = _bench_play()
    import team.match as tm

    def fake_match(cycles, log_dir, **kw):
        log_dir.mkdir(parents=True, exist_ok=True)
        left, right = kw.get("left_name", "DelaunayFC"), kw.get("right_name", "DelaunayFC2")
        (log_dir / f"{left}-1.err").write_text("Traceback (most recent call last):\n")
        (log_dir / f"{right}-7.err").write_text("Traceback (most recent call last):\nTraceback (most\n")
        return tm.MatchResult(left, right, 0, 0, cycles, None, None, log_dir, 1.0, 1.0)

    monkeypatch.setattr(tm, "run_match", fake_match)
    monkeypatch.setenv("HELIOS_BASE", str(tmp_path / "hb"))
    assert bp.play_half(300, tmp_path / "a", "self", left="helios").exceptions == 2  # the right side's only
    assert bp.play_half(300, tmp_path / "b", "helios").exceptions == 1  # ours on the left only
    assert bp.play_half(300, tmp_path / "c", "self").exceptions == 3  # both sides are ours


def test_swap_plays_the_named_team_on_the_right_and_keeps_its_figures(monkeypatch, tmp_path: Path) -> None:
    """--swap: our command and name go to the right, helios-base's to the left; the half's score, goals
    against and set plays are read for the right side (hand-written referee lines as the server's log)."""
    bp = _bench_play()
    import team.match as tm

    seen = {}

    def fake_match(cycles, log_dir, **kw):
        seen.update(kw)
        log_dir.mkdir(parents=True, exist_ok=True)
        rcl = log_dir / "m.rcl"
        rcl.write_text("\n".join([
            "0,0\t(referee kick_off_l)", "300,0\t(referee goal_l_1)", "300,1\t(referee kick_off_r)",
            "305,0\t(referee play_on)", "700,0\t(referee free_kick_r)", "720,0\t(referee play_on)",
            "900,0\t(referee goal_r_1)", "950,0\t(referee goal_l_2)"]) + "\n")
        names = kw.get("left_name", "DelaunayFC"), kw.get("right_name", "DelaunayFC2")
        return tm.MatchResult(*names, 2, 1, cycles, None, rcl, log_dir, 1.0, 1.0)

    monkeypatch.setattr(tm, "run_match", fake_match)
    monkeypatch.setenv("HELIOS_BASE", str(tmp_path / "hb"))
    h = bp.play_half(1000, tmp_path / "s", "helios", swap=True)
    assert seen["left"].startswith(str(tmp_path / "hb")) and seen["left_name"] == "HELIOS_base"
    assert "start.sh" not in seen["right"] and seen["right_name"] == "DelaunayFC"
    assert (h.ours, h.theirs) == (1, 2)  # the right side's score first
    assert h.conceded_at == [300, 950]  # goal_l_N: scored by the left side, against us on the right
    assert (h.setplays, h.slowest) == (2, 20)  # our kick_off_r and free_kick_r, taken 5 and 20 cycles later
    seen.clear()
    h = bp.play_half(1000, tmp_path / "n", "helios")
    assert "start.sh" not in seen["left"] and seen["right_name"] == "HELIOS_base"
    assert (h.ours, h.theirs) == (2, 1) and h.conceded_at == [900]


def test_swap_against_ourselves_puts_our_measured_team_on_the_right(monkeypatch, tmp_path: Path) -> None:
    """--swap --opponent self: the measured team (with its log level) goes right, the plain opponent left."""
    bp = _bench_play()
    import team.match as tm

    seen = {}

    def fake_match(cycles, log_dir, **kw):
        seen.update(kw)
        raise tm.MatchError("stop here")

    monkeypatch.setattr(tm, "run_match", fake_match)
    with pytest.raises(tm.MatchError):
        bp.play_half(300, tmp_path / "h", "self", player_log_level="INFO", swap=True)
    assert "--log-level INFO" in seen["right"] and "--log-level" not in seen["left"]
    assert (seen["left_name"], seen["right_name"]) == (tm.RIGHT_NAME, tm.LEFT_NAME)
