"""Mean time per world-model update over the real transcript messages (sense_body + see), and the share of
localisation, compared with a baseline measured in the same run (parsing the same messages).

Usage: python scripts/bench_world.py [--transcript PATH] [--repeat N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from team import messages as m
from team.landmarks import landmarks_for_side
from team.parse import parse
from team.world import WorldModel
from team.world.localization import localize

DEFAULT = Path(__file__).resolve().parent.parent.parent / "shared/reference/transcripts/player-v19-sample.txt"


def load(path: Path) -> list[tuple[str, str]]:
    """(client, message text) for every RECV sense_body/see line of clients P1, G and O."""
    out = []
    for line in path.read_text().splitlines():
        parts = line.split(None, 3)
        if (len(parts) == 4 and parts[2] == "RECV" and parts[1] in ("P1", "G", "O")
                and parts[3].startswith(("(sense_body", "(see"))):
            out.append((parts[1], parts[3]))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--transcript", type=Path, default=DEFAULT)
    ap.add_argument("--repeat", type=int, default=300)
    args = ap.parse_args(argv)
    if not args.transcript.is_file():
        print(f"bench_world: transcript not found: {args.transcript}", file=sys.stderr)
        return 2
    if args.repeat < 1:
        print(f"bench_world: --repeat must be >= 1, got {args.repeat}", file=sys.stderr)
        return 2
    raw = load(args.transcript)
    msgs = [(who, parse(text)) for who, text in raw]
    sb = [(w, x) for w, x in msgs if isinstance(x, m.SenseBody)]
    sees = [(w, x) for w, x in msgs if isinstance(x, m.See)]
    n_obj = sum(len(s.flags) + len(s.goals) + len(s.lines) + len(s.players) + (s.ball is not None)
                for _, s in sees) / max(len(sees), 1)

    def fresh() -> dict[str, WorldModel]:
        return {"P1": WorldModel("PyTeam", "l"), "G": WorldModel("PyTeam", "l"),
                "O": WorldModel("OppTeam", "r")}

    def world_pass() -> None:
        wms = fresh()
        for who, msg in msgs:
            wms[who].update(msg)

    t0 = time.perf_counter()
    for _ in range(args.repeat):
        for _, text in raw:
            parse(text)
    t_parse = (time.perf_counter() - t0) / args.repeat

    t0 = time.perf_counter()
    for _ in range(args.repeat):
        wm = WorldModel("PyTeam", "l")
        for _, s in sb:
            wm.update_sense_body(s)
    t_sb = (time.perf_counter() - t0) / args.repeat / max(len(sb), 1)

    t0 = time.perf_counter()
    for _ in range(args.repeat):
        world_pass()
    t_all = (time.perf_counter() - t0) / args.repeat

    t0 = time.perf_counter()
    for _ in range(args.repeat):
        wms = fresh()
        for who, s in sees:
            wms[who].update_see(s)
    t_see = (time.perf_counter() - t0) / args.repeat / max(len(sees), 1)

    lm = {"l": landmarks_for_side("l"), "r": landmarks_for_side("r")}
    obs = [[(*lm["r" if w == "O" else "l"][f.name], f.dist, f.dir) for f in [*s.flags, *s.goals]]
           for w, s in sees]
    t0 = time.perf_counter()
    for _ in range(args.repeat):
        for o in obs:
            localize(o)
    t_loc = (time.perf_counter() - t0) / args.repeat / max(len(obs), 1)

    # Dense case: the largest real see plus 20 named/unnamed players (a crowded midfield view).
    big = max((x for _, x in sees), key=lambda s: len(s.flags) + len(s.goals))
    extra = []
    for i in range(20):
        near = i < 12  # near players carry number, velocity and facing
        extra.append(m.SeenPlayer("OppTeam" if i % 2 else "PyTeam", (i % 11) + 1 if near else None, False,
                                  5.0 + 2.0 * i, -50.0 + 5.0 * i, 0.1 if near else None,
                                  0.2 if near else None, 10.0 if near else None, 0.0 if near else None))
    dense = m.See(big.time, big.flags, big.goals, big.lines, big.ball, [*big.players, *extra], big.unknown)
    n_dense = len(dense.flags) + len(dense.goals) + len(dense.lines) + len(dense.players) + 1
    wm = WorldModel("PyTeam", "l")
    t0 = time.perf_counter()
    for _ in range(args.repeat):
        wm.update_sense_body(sb[0][1])
        wm.update_see(dense)
    t_dense = (time.perf_counter() - t0) / args.repeat

    per_msg_parse = t_parse / len(raw)
    cycle = t_sb + t_see  # a cycle with a see (every 2nd cycle at normal view width)
    print(f"messages: {len(sb)} sense_body, {len(sees)} see (mean {n_obj:.1f} objects per see)")
    print(f"baseline parse: {per_msg_parse * 1e3:.4f} ms per message")
    print(f"update_sense_body: {t_sb * 1e3:.4f} ms   update_see: {t_see * 1e3:.4f} ms"
          f"   (localize alone: {t_loc * 1e3:.4f} ms)")
    print(f"world update per cycle with a see: {cycle * 1e3:.4f} ms (target <= 0.3 ms); "
          f"mean per cycle at normal view (see every 2nd): {(t_sb + t_see / 2) * 1e3:.4f} ms")
    print(f"dense cycle (sense_body + see of {n_dense} objects, {len(wm.players.all())} tracks): "
          f"{t_dense * 1e3:.4f} ms")
    print(f"whole replay (all messages): {t_all * 1e3:.3f} ms; world/parse ratio per cycle: "
          f"{cycle / (2 * per_msg_parse):.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
