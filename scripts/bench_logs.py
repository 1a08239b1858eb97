"""Benchmark the game-log tools: rcg reading, rcg + stats, rcl reading, beside ``gzip -dc FILE | wc -l``.

Usage: python scripts/bench_logs.py [RCG [RCL]]   (default: the reference helios half in ../shared)
Prints wall times and the ratio to the shell baseline measured in the same run.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
REF = ROOT.parent / "shared/reference/matches/helios-vs-helios-synch-half"


def timed(fn, repeat: int) -> tuple[float, object]:
    best = float("inf")
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def shell_baseline(path: Path) -> tuple[float, int]:
    cat = "gzip -dc" if path.read_bytes()[:2] == b"\x1f\x8b" else "cat"
    t0 = time.perf_counter()
    r = subprocess.run(f"{cat} '{path}' | wc -l", shell=True, capture_output=True, text=True, check=True)
    return time.perf_counter() - t0, int(r.stdout.split()[0])


def to_json_log(rcg: Path, out: Path) -> None:
    """Rewrite a text rcg as a JSON game log with the server's keys (to time the JSON reader)."""
    from team.replay.rcg import COUNT_NAMES, read_rcg, slot_player

    game = read_rcg(rcg)
    with out.open("w") as fh:
        fh.write("[\n" + json.dumps({"version": "19.0.0"}))
        for key, val in (("server_param", game.server_param), ("player_param", game.player_param)):
            fh.write(",\n" + json.dumps({key: val}))
        for t in game.player_types.values():
            fh.write(",\n" + json.dumps({"player_type": t}))
        mode = None
        for f in game:
            tm = {"time": f.time, **({"stime": f.stime} if f.stime else {})}
            if f.playmode != mode:
                fh.write(",\n" + json.dumps({"playmode": {**tm, "mode": f.playmode}}))
                mode = f.playmode
            players = []
            for i in range(22):
                side, unum = slot_player(i)
                v = f.floats[i].tolist()
                c = f.ints[i].tolist()
                p = {"side": side, "unum": unum, "type": c[0], "state": c[1], "x": v[0], "y": v[1],
                     "vx": v[2], "vy": v[3], "body": v[4], "neck": v[5], "vq": "h" if c[2] else "l",
                     "vw": v[8], "stamina": v[11], "effort": v[12], "recovery": v[13], "capacity": v[14]}
                p.update(zip(COUNT_NAMES, c[5:], strict=True))
                players.append(p)
            b = f.ball
            ball = {"x": b[0], "y": b[1], "vx": b[2], "vy": b[3]}
            show = {"show": {**tm, "ball": ball, "players": players}}
            fh.write(",\n" + json.dumps(show, separators=(",", ":")))
        fh.write("\n]\n")


def main() -> int:
    from team.replay.rcg import read_rcg
    from team.replay.rcl import read_rcl
    from team.replay.stats import match_stats

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rcg", nargs="?", default=str(REF) + ".rcg.gz")
    ap.add_argument("rcl", nargs="?", default=None)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rcg = Path(args.rcg)
    rcl = Path(args.rcl) if args.rcl else None
    if rcl is None and args.rcg.startswith(str(REF)):
        rcl = Path(str(REF) + ".rcl.gz")
    if not rcg.is_file():
        print(f"error: {rcg}: no such file", file=sys.stderr)
        return 2

    base_t, lines = min((shell_baseline(rcg) for _ in range(args.repeat)), key=lambda x: x[0])
    read_t, n = timed(lambda: sum(1 for _ in read_rcg(rcg)), args.repeat)
    stats_t, _ = timed(lambda: match_stats(rcg), args.repeat)
    print(f"rcg {rcg.name}: {lines} lines, {n} shows, {rcg.stat().st_size / 1e6:.1f} MB on disk")
    print(f"  gzip -dc | wc -l       {base_t:7.3f} s   (baseline)")
    print(f"  read_rcg (all frames)  {read_t:7.3f} s   {read_t / base_t:6.1f} x baseline, "
          f"{1e6 * read_t / max(n, 1):.0f} us/show")
    print(f"  match_stats            {stats_t:7.3f} s   {stats_t / base_t:6.1f} x baseline   "
          f"(target <= 2 s for a 3000-cycle half)")
    with tempfile.TemporaryDirectory() as tmp:
        jpath = Path(tmp) / "log.json"
        to_json_log(rcg, jpath)
        jbase, _ = min((shell_baseline(jpath) for _ in range(args.repeat)), key=lambda x: x[0])
        json_t, jn = timed(lambda: sum(1 for _ in read_rcg(jpath)), args.repeat)
        print(f"same log as JSON ({jpath.stat().st_size / 1e6:.1f} MB):")
        print(f"  cat | wc -l            {jbase:7.3f} s   (baseline)")
        print(f"  read_rcg (all frames)  {json_t:7.3f} s   {json_t / read_t:6.2f} x the text log, {jn} shows")
    if rcl is not None and rcl.is_file():
        rbase, rlines = min((shell_baseline(rcl) for _ in range(args.repeat)), key=lambda x: x[0])
        rcl_t, m = timed(lambda: sum(1 for _ in read_rcl(rcl)), args.repeat)
        both_t, _ = timed(lambda: match_stats(rcg, rcl), 1)
        print(f"rcl {rcl.name}: {rlines} lines")
        print(f"  gzip -dc | wc -l       {rbase:7.3f} s   (baseline)")
        print(f"  read_rcl               {rcl_t:7.3f} s   {rcl_t / rbase:6.1f} x baseline, {m} entries")
        print(f"  match_stats(rcg, rcl)  {both_t:7.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
