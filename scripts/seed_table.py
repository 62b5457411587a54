#!/usr/bin/env python3
"""Markdown table of a suite run over several seeds (docs/evaluation.md, "Over seeds").

usage: scripts/seed_table.py RESULTS_SEED1.json RESULTS_SEED2.json ...
Each file is `burrow sim SUITE --seed S --out DIR`'s DIR/results.json for one seed. Prints, per
environment and mode, how many seeds met the expected status (and the statuses seen), then the
totals. Runs whose outcome differs between seeds are the ones a single-seed table over- or
under-sells.
"""
import json
import sys
from collections import Counter, OrderedDict


def main(paths):
    runs = OrderedDict()
    for p in paths:
        with open(p) as f:
            for r in json.load(f)["results"]:
                runs.setdefault((r["name"], r["mode"], r["expected"]), []).append(r)
    n = len(paths)
    print(f"| environment | mode | expected | met (of {n} seeds) | statuses | mean event time [s] |")
    print("|---|---|---|---|---|---|")
    met_total = 0
    always = 0
    never = 0
    for (name, mode, expected), rs in runs.items():
        met = sum(1 for r in rs if r["met"])
        met_total += met
        always += met == len(rs)
        never += met == 0
        statuses = ", ".join(f"{s} {c}" for s, c in Counter(r["status"] for r in rs).most_common())
        mean_t = sum(r["event_time_s"] for r in rs) / len(rs)
        cell = f"{met}/{len(rs)}" if met == len(rs) else f"**{met}/{len(rs)}**"
        print(f"| {name} | {mode} | {expected} | {cell} | {statuses} | {mean_t:.1f} |")
    total = sum(len(rs) for rs in runs.values())
    print(f"\n{met_total}/{total} runs met their expectation over {n} seeds; "
          f"{always} of {len(runs)} environment-modes met it on every seed, {never} on none.")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
