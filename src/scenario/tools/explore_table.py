#!/usr/bin/env python3
"""Table of exploration runs (issue 19) per mode and strategy, from one or more results.json.

  python3 src/scenario/tools/explore_table.py [--runs] /tmp/explore_*/results.json

Columns: runs, collisions, returned to base, centre line seen (mean share of the reachable centre
line), explored volume rate (known m^3 per simulated minute, over the run), explored length per kJ
(reachable centre line seen [m] per kJ spent), outcomes, why the runs went home. --runs adds one
line per run (environment, mode, outcome, return reason, seen share, energy left). A run (name,
mode) found again in a later file replaces the earlier one (a re-run)."""
import collections
import json
import sys


def main(args):
    per_run = "--runs" in args
    paths = [a for a in args if a != "--runs"]
    # A run (name, mode) in a later file replaces the same run of an earlier one (a re-run).
    runs_by_id = {}
    for p in paths:
        with open(p) as f:
            doc = json.load(f)
        for r in doc["results"]:
            x = r.get("exploration")
            if x is None:
                continue
            runs_by_id[(r["name"], r["mode"])] = (r, x)
    rows = collections.defaultdict(list)
    for r, x in runs_by_id.values():
        rows[(r["mode"], x["strategy"])].append((r, x))
    print("| mode | strategy | runs | collisions | returned | centre line seen | "
          "volume rate [m³/min] | seen length per kJ [m/kJ] | outcomes | went home for |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for mode in ("ground", "aerial", "hybrid"):
        for strategy in ("frontier_score", "nearest_frontier", "wall_following"):
            runs = rows.get((mode, strategy))
            if not runs:
                continue
            n = len(runs)
            collided = sum(1 for r, _ in runs if r["status"] == "collided")
            returned = sum(1 for _, x in runs if x["returned"])
            seen = sum(x["seen_share"] for _, x in runs) / n
            rate = sum(x["known_volume_m3"] / max(r["sim_time_s"], 1e-9) * 60.0
                       for r, x in runs) / n
            per_kj = sum(x["seen_centreline_m"] / max(r["energy_j"] / 1000.0, 1e-9)
                         for r, x in runs) / n
            outcomes = collections.Counter(x["outcome"] for _, x in runs)
            text = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
            reasons = collections.Counter(x.get("return_reason", "?") for _, x in runs)
            why = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
            print(f"| {mode} | {strategy} | {n} | {collided} | {returned}/{n} | "
                  f"{100.0 * seen:.0f} % | {rate:.0f} | {per_kj:.2f} | {text} | {why} |")
    if per_run:
        print()
        print("| run | mode | outcome | went home for | seen | energy left [kJ] | time [s] |")
        print("|---|---|---|---|---|---|---|")
        for key in sorted(rows):
            for r, x in sorted(rows[key], key=lambda rx: rx[0]["name"]):
                print(f"| {r['name']} | {r['mode']} | {x['outcome']} | "
                      f"{x.get('return_reason', '?')} | {100.0 * x['seen_share']:.0f} % | "
                      f"{x['energy_left_j'] / 1000.0:.1f} | {r['sim_time_s']:.0f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
