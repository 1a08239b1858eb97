"""Parse speed per message type over the real v19 transcript: team.parse.parse against a naive baseline
(recursive S-expression tree, then conversion) measured in the same run.

Usage: python scripts/bench_parse.py [TRANSCRIPT] [--repeat N]
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import defaultdict
from pathlib import Path

from team import messages as m
from team.parse import _parse_sense_body_generic, parse

DEFAULT = Path(__file__).resolve().parent.parent.parent / "shared/reference/transcripts/player-v19-sample.txt"
RECV = re.compile(r"^\s*\d+\s+\S+\s+RECV\s+(.*)$")
TOKEN = re.compile(r'\(|\)|"[^"]*"|[^\s()"]+')


def naive_tree(text: str) -> list:
    """Textbook recursive-descent S-expression reader (the baseline)."""
    tokens = TOKEN.findall(text)

    def walk(i: int) -> tuple[list, int]:
        out: list = []
        i += 1
        while tokens[i] != ")":
            if tokens[i] == "(":
                sub, i = walk(i)
                out.append(sub)
            else:
                out.append(tokens[i])
                i += 1
        return out, i + 1

    return walk(0)[0]


def naive_see(text: str) -> m.See:
    """Baseline see: generic tree, then a straightforward walk building the same records."""
    tree = naive_tree(text)
    see = m.See(int(tree[1]))
    for obj in tree[2:]:
        name, vals = obj[0], obj[1:]
        key = " ".join(name)
        nums = [float(v) for v in vals if v not in ("t", "k")]
        if name[0] == "f" or name[0] == "g":
            item = m.SeenFlag(key, nums[0], nums[1], *(nums[2:4] if len(nums) == 4 else (None, None)))
            (see.flags if name[0] == "f" else see.goals).append(item)
        elif name[0] == "l":
            see.lines.append(m.SeenLine(key, nums[0], nums[1]))
        elif name[0] == "b":
            object.__setattr__(see, "ball", m.SeenBall(nums[0], nums[1], *(nums[2:4] or (None, None))))
        elif name[0] == "p":
            team = name[1].strip('"') if len(name) > 1 else None
            unum = int(name[2]) if len(name) > 2 else None
            full = len(nums) >= 6
            see.players.append(
                m.SeenPlayer(
                    team, unum, "goalie" in name, nums[0], nums[1],
                    nums[2] if full else None, nums[3] if full else None,
                    nums[4] if full else None, nums[5] if full else None,
                    nums[-1] if len(nums) in (3, 7) else None, "t" in vals, "k" in vals,
                )
            )  # fmt: skip
        else:
            see.unknown.append(m.SeenUnknown(name[0], nums[0], nums[1]))
    return see


def naive(text: str) -> object:
    if text.startswith("(see "):
        return naive_see(text)
    if text.startswith("(sense_body "):
        return _parse_sense_body_generic(text)
    return naive_tree(text)  # tree only: a lower bound of the baseline for the rare messages


def per_call_us(fn, texts: list[str], repeat: int) -> float:
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeat):
            for t in texts:
                fn(t)
        best = min(best, time.perf_counter() - t0)
    return best / (repeat * len(texts)) * 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("transcript", nargs="?", type=Path, default=DEFAULT)
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args(argv)
    if not args.transcript.is_file():
        print(f"bench_parse: transcript not found: {args.transcript}", file=sys.stderr)
        return 2
    groups: dict[str, list[str]] = defaultdict(list)
    for line in args.transcript.read_text().splitlines():
        mt = RECV.match(line)
        if mt and not mt.group(1).startswith("[..."):
            text = mt.group(1)
            groups[text[1:].split(" ", 1)[0].rstrip(")")].append(text)
    for texts in groups.values():  # both parsers must agree before they are timed
        for t in texts:
            if t.startswith(("(see ", "(sense_body ")):
                assert parse(t) == naive(t), t[:60]
    print(f"{'type':<20}{'n':>4}{'objects':>9}{'fast us':>10}{'naive us':>10}{'speed-up':>10}")
    for head in sorted(groups, key=lambda h: -len(groups[h])):
        texts = groups[head]
        rep = max(1, args.repeat // (1 + sum(map(len, texts)) // 20000))
        fast = per_call_us(parse, texts, rep)
        slow = per_call_us(naive, texts, rep)
        objs = sum(t.count("((") for t in texts) / len(texts) if head == "see" else 0
        print(f"{head:<20}{len(texts):>4}{objs:>9.1f}{fast:>10.1f}{slow:>10.1f}{slow / fast:>9.1f}x")
    big = max(groups["see"], key=lambda t: t.count("(("))
    fast, slow = per_call_us(parse, [big], args.repeat * 5), per_call_us(naive, [big], args.repeat * 5)
    n = big.count("((")
    print(f"largest see ({n} objects): fast {fast:.1f} us, naive {slow:.1f} us ({slow / fast:.1f}x)")
    print("(naive = tree only for the rare types, so it is a lower bound there)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
