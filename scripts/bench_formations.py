#!/usr/bin/env python3
"""Benchmark the formation positioners on helios-base's normal-formation.conf (115 samples).

Prints single-query latency (all 11 players) and batch throughput of the Delaunay positioner, each
beside a naive reference measured in the same run (per query: scipy ``find_simplex`` + barycentric
interpolation in numpy), with ratios; then the baselines (SBSP, NGnet) for context. Figures are the
best of several repeats (the machine is shared), so they are optimistic but comparable.
Usage: python scripts/bench_formations.py [formation-file] [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import formations  # noqa: E402
from formations.delaunay import DelaunayPositioner  # noqa: E402
from formations.model import FormationError  # noqa: E402
from formations.ngnet import NGnetPositioner  # noqa: E402
from formations.sbsp import SBSPPositioner, fit_sbsp  # noqa: E402

DEFAULT = ROOT.parent / "shared/reference/formations/helios-base/formations-dt/normal-formation.conf"


class NaiveDelaunay:
    """The straightforward implementation: scipy find_simplex + barycentric weights, per query."""

    def __init__(self, balls: np.ndarray, players: np.ndarray) -> None:
        self.tri = Delaunay(balls)
        self.players = players

    def positions(self, ball: tuple[float, float]) -> np.ndarray:
        p = np.array(ball, dtype=float)
        s = int(self.tri.find_simplex(p))
        t = self.tri.transform[s]
        b = t[:2] @ (p - t[2])
        w = np.array([b[0], b[1], 1.0 - b[0] - b[1]])
        return np.tensordot(w, self.players[self.tri.simplices[s]], axes=1)


def best_of(fn: Callable[[], object], repeats: int) -> float:
    """Smallest wall time of ``repeats`` calls (seconds)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def per_query_us(positions: Callable[[tuple[float, float]], object], queries: list, repeats: int) -> float:
    def run() -> None:
        for q in queries:
            positions(q)

    return best_of(run, repeats) / len(queries) * 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("path", nargs="?", default=str(DEFAULT), help="formation file (default: helios normal)")
    ap.add_argument("--quick", action="store_true", help="fewer queries and repeats")
    args = ap.parse_args(argv)
    try:
        f = formations.load(args.path)
    except (FormationError, OSError) as e:
        print(f"bench_formations: {e}", file=sys.stderr)
        return 2
    n_single = 2000 if args.quick else 20000
    n_batch = 200_000 if args.quick else 1_000_000
    repeats = 3 if args.quick else 5
    rng = np.random.default_rng(0)
    pitch = rng.uniform([-52.5, -34.0], [52.5, 34.0], (n_batch, 2))  # inside the helios hull
    wide = rng.uniform([-65.0, -45.0], [65.0, 45.0], (n_batch, 2))  # ~30% outside the hull
    print(f"formation: {args.path} ({f.n_samples} samples, method {f.method})")

    t0 = time.perf_counter()
    pos = DelaunayPositioner(f.balls, f.players)
    build_ms = (time.perf_counter() - t0) * 1e3
    naive = NaiveDelaunay(f.balls, f.players)
    print(f"delaunay: {len(pos.triangles)} triangles, grid {pos._nx}x{pos._ny}, build {build_ms:.1f} ms")
    check = pitch[:2000]
    err = max(np.abs(pos.positions(tuple(q)) - naive.positions(tuple(q))).max() for q in check)
    print(f"agreement with the naive reference on 2000 balls: max |diff| {err:.2e} m")

    queries = [tuple(q) for q in pitch[:n_single].tolist()]
    wide_q = [tuple(q) for q in wide[:n_single].tolist()]
    ours = per_query_us(pos.positions, queries, repeats)
    ours_wide = per_query_us(pos.positions, wide_q, repeats)
    n_naive = max(n_single // 10, 200)
    ref = per_query_us(naive.positions, queries[:n_naive], repeats)
    one = per_query_us(lambda q: pos.player_at(7, q[0], q[1]), queries, repeats)
    print("\nsingle query, all 11 players (us per ball):")
    print(f"  ours (in pitch)          {ours:8.2f}")
    print(f"  ours (incl. off-hull)    {ours_wide:8.2f}")
    print(f"  naive scipy reference    {ref:8.2f}   ratio naive/ours {ref / ours:6.1f}x")
    print(f"  ours, one player only    {one:8.2f}   (player_at)")

    ours_b = n_batch / best_of(lambda: pos.positions(pitch), repeats)
    ours_bw = n_batch / best_of(lambda: pos.positions(wide), repeats)
    naive_b = n_naive / best_of(lambda: [naive.positions(q) for q in queries[:n_naive]], repeats)
    tri = naive.tri

    def scipy_vectorised() -> np.ndarray:
        s = tri.find_simplex(pitch)
        t = tri.transform[s]
        b = np.einsum("nij,nj->ni", t[:, :2], pitch - t[:, 2])
        w = np.c_[b, 1.0 - b.sum(axis=1)]
        return np.einsum("nk,nkpc->npc", w, f.players[tri.simplices[s]])

    vec_b = n_batch / best_of(scipy_vectorised, max(repeats - 2, 1))
    print(f"\nbatch of {n_batch} balls (ball positions per second):")
    print(f"  ours (in pitch)          {ours_b:12.0f}")
    print(f"  ours (incl. off-hull)    {ours_bw:12.0f}")
    print(f"  naive per-query loop     {naive_b:12.0f}   ratio ours/naive {ours_b / naive_b:8.1f}x")
    print(f"  scipy vectorised         {vec_b:12.0f}   ratio ours/vectorised {ours_b / vec_b:5.1f}x")

    print("\nbaselines on the same samples:")
    sb = SBSPPositioner(fit_sbsp(f))
    print(f"  sbsp single query        {per_query_us(sb.positions, queries[:n_naive], repeats):8.2f} us")
    for scale in (1.0, 2.8):
        net = NGnetPositioner(f.balls, f.players, sigma_scale=scale)
        t0 = time.perf_counter()
        net.train()
        train_s = time.perf_counter() - t0
        lat = per_query_us(net.positions, queries[:n_naive], repeats)
        print(
            f"  ngnet sigma_scale {scale}: train {train_s:.2f} s ({net.epochs} epochs, RMS error "
            f"{net.training_error:.3f} m), single query {lat:.2f} us"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
