"""The reach evaluation against what really happened in the reference helios-vs-helios half: after each
final play_on kick, did the kicker's side touch the ball next? (oracle: the server's own game log)"""

from __future__ import annotations

import pytest

from team.replay.reference import calibrate, compare_with_log, logged_kicks

RCG = "reference/matches/helios-vs-helios-synch-half.rcg.gz"


@pytest.fixture(scope="module")
def rcg(shared_dir):
    path = shared_dir / RCG
    if not path.is_file():
        pytest.skip(f"reference half not found at {path}")
    return path


def test_kicks_are_found_and_classified(rcg):
    _, kicks, types, goalie, decay = logged_kicks(rcg)
    kinds = {k.theirs for k in kicks}
    assert {"pass", "dribble", "lost", "prep", "shoot"} <= kinds
    assert sum(k.theirs == "shoot" for k in kicks) >= 3  # the log has 5 shots, 2 goals (README)
    assert len(types) == 18 and decay == pytest.approx(0.94)
    assert goalie[0] and goalie[11] and sum(goalie) == 2


def test_reach_model_predicts_who_touches_next_better_than_the_base_rate(rcg):
    (builtin, skill) = calibrate(rcg, opp_delays=(1.0,), skill=True)
    for cal in (builtin, skill):
        ours = sum(b[1] for b in cal.bins)
        rate = ours / cal.n
        constant = rate * (1.0 - rate)  # Brier score of always predicting the base rate
        assert cal.n > 250
        assert cal.brier < 0.85 * constant, cal.label
        assert cal.first_ok / cal.n > 0.85, cal.label  # the predicted first toucher is the real one
        # what we call likely (> 0.8) happens in at least 90% of the cases
        top = cal.bins[4]
        assert top[0] > 100 and top[1] / top[0] > 0.9, cal.label


def test_decisions_on_logged_situations(rcg):
    rep = compare_with_log(rcg, limit=120)
    assert rep.decisions == 120
    assert sum(rep.pairs.values()) == 120
    # most logged dribbles (the kicker touches the ball again) are situations where we keep the ball too
    drib = {o: n for (t, o), n in rep.pairs.items() if t == "dribble"}
    assert drib.get("dribble", 0) > 0.5 * sum(drib.values())
