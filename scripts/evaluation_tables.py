#!/usr/bin/env python3
"""Markdown tables for docs/evaluation.md from `burrow sim` results.json files.

usage: scripts/evaluation_tables.py MAIN_RESULTS.json [BASELINE_RESULTS.json ...]
The first file is the planner reported per environment; every file gets a row in the summary.
"""
import json
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def summary(runs):
    print("| planner | successful | collided | stuck | timeout | met expectation | suite wall time [s] | real-time factor per core |")
    print("|---|---|---|---|---|---|---|---|")
    for d in runs:
        res = d["results"]
        planner = res[0]["planner"] if res else "?"
        c = {k: 0 for k in ("successful", "collided", "stuck", "timeout")}
        for r in res:
            c[r["status"]] = c.get(r["status"], 0) + 1
        met = sum(1 for r in res if r["met"])
        sim = sum(r["sim_time_s"] for r in res)
        cpu = sum(r["cpu_time_s"] for r in res)
        print(f"| {planner} | {c['successful']} | {c['collided']} | {c['stuck']} | {c['timeout']} | "
              f"{met}/{len(res)} | {d['wall_time_s']:.1f} | {sim / cpu:.0f}x |")


def per_environment(main, others):
    head = "| environment | mode | expected | status | event [s] | distance [m] | energy [J] | min clearance [m] |"
    sep = "|---|---|---|---|---|---|---|---|"
    for o in others:
        head += f" {o['results'][0]['planner']} |"
        sep += "---|"
    print(head)
    print(sep)
    index = [{r["id"]: r for r in o["results"]} for o in others]
    for r in main["results"]:
        status = r["status"] if r["met"] else f"**{r['status']}**"
        row = (f"| {r['name']} | {r['mode']} | {r['expected']} | {status} | {r['event_time_s']:.1f} | "
               f"{r['distance_m']:.1f} | {r['energy_j']:.0f} | {r['min_clearance_m']:.2f} |")
        for idx in index:
            b = idx.get(r["id"])
            row += f" {b['status']} ({b['event_time_s']:.1f} s) |" if b else " – |"
        print(row)


def roll_fly_hybrid(main):
    """One row per environment that has a hybrid run: roll-only, fly-only and hybrid side by side."""
    by = {}
    for r in main["results"]:
        by.setdefault(r["name"], {})[r["mode"]] = r
    print("| environment | roll only | fly only | hybrid | hybrid take-offs / landings | "
          "hybrid energy / fly-only energy |")
    print("|---|---|---|---|---|---|")

    def cell(r):
        if r is None:
            return "–"
        status = r["status"] if r["met"] else f"**{r['status']}**"
        return f"{status}, {r['event_time_s']:.1f} s, {r['distance_m']:.1f} m, {r['energy_j']:.0f} J"

    for name, modes in by.items():
        h = modes.get("hybrid")
        if h is None:
            continue
        a = modes.get("aerial")
        ratio = f"{h['energy_j'] / a['energy_j']:.2f}" if a and a["energy_j"] > 0 else "–"
        print(f"| {name} | {cell(modes.get('ground'))} | {cell(a)} | {cell(h)} | "
              f"{h.get('take_offs', 0)} / {h.get('landings', 0)} | {ratio} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    data = [load(p) for p in sys.argv[1:]]
    print("## Planners on the same suite\n")
    summary(data)
    print("\n## Per environment and mode\n")
    per_environment(data[0], data[1:])
    print("\n## Roll only, fly only and hybrid\n")
    roll_fly_hybrid(data[0])
