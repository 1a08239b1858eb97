"""Live runs of the experiment runner: two 100-cycle halves through the local pool and through Dask."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from team.experiment.config import load_experiment
from team.experiment.runner import read_results, run_experiment
from team.replay.rcg import read_rcg

ROOT = Path(__file__).resolve().parent.parent
FORMS = ROOT / "conf" / "formations"

pytestmark = pytest.mark.live


def _experiment(tmp_path: Path, name: str, keep: str) -> Path:
    data = {
        "name": name, "halves": 1, "cycles": 100, "synch": True, "seed": 5,
        "sets": {"all": str(FORMS / "paper-all.yaml"), "biased": str(FORMS / "paper-biased.yaml")},
        "configurations": [{"method": "delaunay", "set": "all"}, {"method": "ngnet", "set": "biased"}],
        "opponent": {"name": "Opp", "method": "sbsp", "set": "all"},
        "kick_off_formation": str(FORMS / "before-kick-off.yaml"), "keep_logs": keep,
    }  # fmt: skip
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


def _check(records: list[dict], cycles: int = 100) -> None:
    assert sorted(r["id"] for r in records) == ["delaunay-all-000", "ngnet-biased-000"]
    for r in records:
        assert r["status"] == "ok", r.get("error")
        assert r["seed"] == 5
        game = read_rcg(r["rcg"])  # the server's own log (gzipped): teams and final score
        frames = list(game)
        assert frames[-1].time >= cycles - 1
        _, left, right, sl, sr = game.team_changes[-1]
        assert (left, right) == ("DelaunayFC", "Opp")
        assert r["score"] == [sl, sr] == [r["goals_for"], r["goals_against"]]
        assert r["stats"]["shows"] >= cycles


def test_two_short_matches_local_pool(rcssserver: str, tmp_path: Path) -> None:
    exp = load_experiment(_experiment(tmp_path, "live", "games"))
    out = tmp_path / "live.jsonl"
    s = run_experiment(exp, out, jobs=2, executor="local", progress=None)
    assert (s.ok, s.failed) == (2, 0)
    recs = read_results(out)
    _check(recs)
    for r in recs:
        kept = sorted(p.name for p in Path(r["log_dir"]).iterdir())
        assert len(kept) == 2 and all(n.endswith((".rcg.gz", ".rcl.gz")) for n in kept)
    # a re-run finds both recorded and plays nothing
    s = run_experiment(exp, out, jobs=2, executor="local", progress=None)
    assert (s.skipped, s.ok) == (2, 0)


def test_two_short_matches_on_a_dask_local_cluster(rcssserver: str, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    exp = load_experiment(_experiment(tmp_path, "dask", "all"))
    out = tmp_path / "dask.jsonl"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:  # fmt: skip
        address = cluster.scheduler_address.removeprefix("tcp://")
        s = run_experiment(exp, out, executor=f"dask://{address}", progress=None)
    assert (s.ok, s.failed) == (2, 0)
    recs = read_results(out)
    _check(recs)
    for r in recs:
        d = Path(r["log_dir"])
        assert (d / "left-team.yaml").is_file() and (d / "rcssserver.out").is_file()
        method = yaml.safe_load((d / "left-formation.yaml").read_text())["method"]
        assert method == r["method"]
