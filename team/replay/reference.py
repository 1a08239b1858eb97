"""Compare decide_with_ball with what real players did: every play_on kick in a game log (rcg) is classified
by what happened next (shot / pass to a teammate / dribble = the kicker's own next touch / lost), and our
decision for the kicker in the show before the kick is set beside it.

Used by scripts/bench_tactics.py --reference; pure analysis, no effect on play.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from team.body import BodyParams, body_params_from
from team.replay import rcg as R
from team.replay.stats import is_shot
from team.tactics.decide import decide_with_ball, rank_actions
from team.tactics.evaluate import InterceptFn
from team.tactics.snapshot import PlayerInfo, Snapshot

PREP_CYCLES = 3  # the kicker's own next touch within this many cycles: a preparatory kick (skipped)
OUR_CLASS = {"pass": "pass", "through": "pass", "dribble": "dribble", "hold": "dribble", "shoot": "shoot",
             "clear": "clear"}


@dataclass
class ReferenceReport:
    """Counts of (their action, our action) pairs and the receiver agreement on their successful passes."""

    pairs: Counter = field(default_factory=Counter)
    passes: int = 0
    same_receiver: int = 0
    skipped_prep: int = 0
    seconds: float = 0.0
    decisions: int = 0

    def agreement(self) -> float:
        """Share of kicks (excluding 'lost') where our class equals theirs."""
        n = sum(v for (t, _), v in self.pairs.items() if t != "lost")
        ok = sum(v for (t, o), v in self.pairs.items() if t == o)
        return ok / n if n else 0.0


def log_types(game: R.GameLog) -> tuple[dict[int, BodyParams], float]:
    """(player types as BodyParams by type id, ball decay) of a game log's headers."""
    types = {int(t): body_params_from(game.server_param, d) for t, d in game.player_types.items()}
    return types, game.param("ball_decay", 0.94)


def note_goalies(f: R.ShowFrame, goalie: list[bool]) -> None:
    """Mark in `goalie` (one flag per slot) the slots whose state in show f has the goalie bit."""
    st = f.ints[:, R.T_STATE]
    for i in range(R.N_SLOTS):
        if int(st[i]) & R.STATE_GOALIE:
            goalie[i] = True


def snapshot_at(f: R.ShowFrame, slot: int, types: dict, goalie: list[bool]) -> Snapshot:
    """Snapshot of the player in `slot` from show f, every player known exactly, in his team's frame (the
    right team is rotated)."""
    side = "l" if slot < 11 else "r"
    k = R.side_sign(side)
    turn = 0.0 if side == "l" else 180.0

    def own_angle(deg: float) -> float:  # a logged body angle in the side's frame, in [-180, 180)
        return (deg + turn + 180.0) % 360.0 - 180.0

    fl = f.floats
    st = f.ints[:, R.T_STATE]
    mates, opps = [], []
    for i in range(R.N_SLOTS):
        if i == slot or st[i] == 0:
            continue
        s2, unum = R.slot_player(i)
        pb = own_angle(float(fl[i, 4]))
        p = PlayerInfo(unum, k * float(fl[i, 0]), k * float(fl[i, 1]), 1.0, k * float(fl[i, 2]),
                       k * float(fl[i, 3]), pb, goalie[i], int(f.ints[i, R.T_TYPE]))
        (mates if s2 == side else opps).append(p)
    body = own_angle(float(fl[slot, 4]))
    b = f.ball
    return Snapshot(x=k * float(fl[slot, 0]), y=k * float(fl[slot, 1]), vx=k * float(fl[slot, 2]),
                    vy=k * float(fl[slot, 3]), body=body, ball_x=k * b[0], ball_y=k * b[1],
                    ball_vx=k * b[2], ball_vy=k * b[3], teammates=tuple(mates), opponents=tuple(opps),
                    unum=R.slot_player(slot)[1], ptype=int(f.ints[slot, R.T_TYPE]), types=types)


@dataclass
class LoggedKick:
    """A final play_on kick of the log: show index, kicker slot, what followed, the next touch (k, slot)."""

    k: int
    slot: int
    theirs: str  # shoot | pass | dribble | lost
    next_touch: tuple[int, int] | None


def logged_kicks(rcg_path: str | Path) -> tuple[list[R.ShowFrame], list[LoggedKick], dict, list[bool], float]:
    """(frames, final kicks, player types as BodyParams, goalie flags per slot, ball decay) of a game log."""
    game = R.read_rcg(rcg_path)
    frames = list(game.frames())
    types, decay = log_types(game)
    goalie = [False] * R.N_SLOTS
    touches: list[tuple[int, int]] = []  # (frame index, slot) of every kick / tackle / catch
    kicks: list[tuple[int, int]] = []
    for k, f in enumerate(frames):
        note_goalies(f, goalie)
        st = f.ints[:, R.T_STATE]
        for i in range(R.N_SLOTS):
            s = int(st[i])
            kick = s & R.STATE_KICK and not s & R.STATE_KICK_FAULT
            other = (s & R.STATE_CATCH and not s & R.STATE_CATCH_FAULT) or (
                s & R.STATE_TACKLE and not s & R.STATE_TACKLE_FAULT)
            if kick or other:
                touches.append((k, i))
            if kick and f.playmode == "play_on" and k > 0 and frames[k - 1].playmode == "play_on":
                kicks.append((k, i))
    out: list[LoggedKick] = []
    j = 0
    for k, i in kicks:
        while j < len(touches) and touches[j][0] <= k:
            j += 1
        n = touches[j] if j < len(touches) else None
        if n is not None and n[1] == i and n[0] - k <= PREP_CYCLES:
            out.append(LoggedKick(k, i, "prep", n))
            continue
        f = frames[k]
        side = "l" if i < 11 else "r"
        if is_shot(f.ball[0], f.ball[1], f.ball[2], f.ball[3], side, decay, 7.01, 52.5):
            theirs = "shoot"
        elif n is None:
            continue
        elif n[1] == i:
            theirs = "dribble"
        elif (n[1] < 11) == (i < 11):
            theirs = "pass"
        else:
            theirs = "lost"
        out.append(LoggedKick(k, i, theirs, n))
    return frames, out, types, goalie, decay


def compare_with_log(rcg_path: str | Path, limit: int | None = None) -> ReferenceReport:
    """Run decide_with_ball at every final play_on kick of the log (at most `limit`) and count agreements."""
    frames, kicks, types, goalie, _ = logged_kicks(rcg_path)
    rep = ReferenceReport()
    for kk in kicks:
        if kk.theirs == "prep":
            rep.skipped_prep += 1
            continue
        snap = snapshot_at(frames[kk.k - 1], kk.slot, types, goalie)
        t0 = time.process_time()
        a = decide_with_ball(snap)
        rep.seconds += time.process_time() - t0
        rep.decisions += 1
        ours = OUR_CLASS[a.kind]
        rep.pairs[(kk.theirs, ours)] += 1
        if kk.theirs == "pass" and kk.next_touch is not None:
            rep.passes += 1
            rep.same_receiver += a.receiver == R.slot_player(kk.next_touch[1])[1] and ours == "pass"
        if limit is not None and rep.decisions >= limit:
            break
    return rep


@dataclass
class Calibration:
    """Predicted P(our side touches the kicked ball next) against what happened, for one reach model."""

    label: str
    n: int = 0
    brier: float = 0.0
    first_ok: int = 0  # predicted first toucher == actual next toucher
    bins: list[list[int]] = field(default_factory=lambda: [[0, 0] for _ in range(5)])  # [count, ours]


def calibrate(rcg_path: str | Path, opp_delays: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0),
              skill: bool = True) -> list[Calibration]:
    """Re-evaluate every logged non-shot final kick with its actual first velocity (show after the kick,
    undone by one decay) under several opponent delays (and the ball-skills model): Brier score, bins and
    how often the predicted first toucher is the real next toucher."""
    from team.tactics.evaluate import NEVER, Evaluator, self_reacher
    from team.tactics.reach import skill_intercept

    frames, kicks, types, goalie, decay = logged_kicks(rcg_path)
    models: list[tuple[str, float, bool]] = [(f"built-in, opp delay {d:g}", d, False) for d in opp_delays]
    if skill:
        models.append(("skill intercept", 1.0, True))
    out = [Calibration(label) for label, _, _ in models]
    for kk in kicks:
        if kk.theirs in ("prep", "shoot") or kk.next_touch is None:
            continue
        before, after = frames[kk.k - 1], frames[kk.k]
        snap = snapshot_at(before, kk.slot, types, goalie)
        sign = R.side_sign(R.slot_player(kk.slot)[0])
        vx, vy = sign * after.ball[2] / decay, sign * after.ball[3] / decay
        v0 = math.hypot(vx, vy)
        if v0 < 0.3:
            continue
        ux, uy = vx / v0, vy / v0
        actual_ours = (kk.next_touch[1] < 11) == (kk.slot < 11)
        actual_unum = R.slot_player(kk.next_touch[1])[1]
        for cal, (_, delay, use_skill) in zip(out, models, strict=True):
            ev = Evaluator(snap, skill_intercept(snap) if use_skill else None, opp_delay=delay)
            ours = [*ev.mates, self_reacher(snap, math.degrees(math.atan2(uy, ux)))]
            t_ours, who_ours = ev.first_of(ours, snap.ball_x, snap.ball_y, ux, uy, v0, 40)
            t_opp, who_opp = ev.first_of(ev.opps, snap.ball_x, snap.ball_y, ux, uy, v0, 40)
            if t_ours >= NEVER and t_opp >= NEVER:
                continue
            p = 1.0 if t_opp >= NEVER else 0.0 if t_ours >= NEVER else ev.success(t_opp - t_ours)
            cal.n += 1
            cal.brier += (p - actual_ours) ** 2
            pred_ours = t_ours <= t_opp
            cal.first_ok += pred_ours == actual_ours and (who_ours if pred_ours else who_opp) == actual_unum
            b = cal.bins[min(4, int(p * 5))]
            b[0] += 1
            b[1] += actual_ours
    for cal in out:
        cal.brier = cal.brier / cal.n if cal.n else math.nan
    return out


def format_calibration(cals: list[Calibration]) -> str:
    """One line per model: Brier score, first-toucher accuracy, observed rate per predicted-P bin."""
    lines = ["model                      n   Brier  first-toucher  observed P(ours) for predicted "
             "0-.2 .2-.4 .4-.6 .6-.8 .8-1"]
    for c in cals:
        rates = " ".join(f"{b[1] / b[0]:.2f}({b[0]})" if b[0] else "  -  " for b in c.bins)
        ok = c.first_ok / max(c.n, 1)
        lines.append(f"{c.label:<24} {c.n:>4}  {c.brier:.3f}  {ok:>6.0%}        {rates}")
    return "\n".join(lines)


def format_report(rep: ReferenceReport) -> str:
    """Confusion table (rows: what the logged player did, columns: our decision) and agreement figures."""
    cols = ["pass", "dribble", "shoot", "clear"]
    rows = ["pass", "dribble", "shoot", "lost"]
    lines = ["their \\ ours " + "".join(f"{c:>9}" for c in cols)]
    for r in rows:
        lines.append(f"{r:<13}" + "".join(f"{rep.pairs.get((r, c), 0):>9}" for c in cols))
    ms = rep.seconds / rep.decisions * 1e3 if rep.decisions else math.nan
    lines.append(f"kicks compared {rep.decisions} (preparatory kicks skipped {rep.skipped_prep}); same class "
                 f"{rep.agreement():.0%} (excluding lost balls); same receiver on their completed passes "
                 f"{rep.same_receiver}/{rep.passes}; mean decide {ms:.3f} ms CPU")
    return "\n".join(lines)


FORWARD_AHEAD = 5.0  # m: a forward pass is taken this much nearer their goal line than the ball
CHANCE_BAND = (0.0, 26.25)  # ball x of the kicks looked at (the kicker's frame): their half up to x = 26


def best_forward_pass(snap: Snapshot, intercept: InterceptFn | None = None,
                      ahead: float = FORWARD_AHEAD) -> float:
    """Highest success our decision gives a pass or through pass taken at least `ahead` m up the pitch from
    the ball (0 when there is none): is a forward pass on for the kicker at all?"""
    best = 0.0
    for a in rank_actions(snap, intercept):
        if a.kind in ("pass", "through") and a.receive_at[0] >= snap.ball_x + ahead and a.success > best:
            best = a.success
    return best


def forward_chances(rcg_path: str | Path, band: tuple[float, float] = CHANCE_BAND,
                    ahead: float = FORWARD_AHEAD) -> dict[str, list[float]]:
    """Team name -> best_forward_pass (with the skills' reach model, as the agent decides) at each of its
    final play_on kicks from `band` in the log, every player known exactly (the show before the kick).

    Why: against helios our passes from their half went back; this tells whether forward passes were on
    (session 26: at 8 % of our kicks there, at 26 % of helios' against us)."""
    from team.tactics.reach import skill_intercept

    frames, kicks, types, goalie, _ = logged_kicks(rcg_path)
    out: dict[str, list[float]] = {}
    for kk in kicks:
        if kk.theirs == "prep":
            continue
        f = frames[kk.k - 1]
        snap = snapshot_at(f, kk.slot, types, goalie)
        if not band[0] <= snap.ball_x < band[1]:
            continue
        name = (f.team_l if kk.slot < 11 else f.team_r) or ("left" if kk.slot < 11 else "right")
        out.setdefault(name, []).append(best_forward_pass(snap, skill_intercept(snap), ahead))
    return out
