#!/usr/bin/env python3
"""Tables of docs/swarm.md from results/swarm/ (scripts/swarm_study) and the greedy evaluation of the
same models (seed 0 of a sweep's results.csv).
usage: scripts/summarize_swarm.py [KEEP [RESULTS.csv]]   (default: results/swarm results/sweep-v2/results.csv)"""
import csv
import glob
import json
import os
import sys

keep = sys.argv[1] if len(sys.argv) > 1 else "results/swarm"
sweep_results = sys.argv[2] if len(sys.argv) > 2 else "results/sweep-v2/results.csv"


def load(name):
    path = os.path.join(keep, name + ".json")
    return json.load(open(path)) if os.path.exists(path) else None


def pct(v):
    return "–" if v is None else f"{100 * v:.1f}%"


def num(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


greedy = {}
for row in csv.DictReader(open(sweep_results)):
    if row["seed"] == "0":
        greedy[(row["target"], row["family"] + row["kernel"])] = float(row["success_rate"])

print("| target | model | eval greedy | global: success, identical / splits (max margin) | local: success, moves/round, makespan/moves | gate 2: success, makespan/moves | async: success | async, 1% loss, 1 failed: success |")
print("|---|---|---|---|---|---|---|---|")
totals = {"collisions": 0, "globally_illegal_moves": 0, "cube_steps": 0}
for target in ["line", "table", "chair", "sunshield"]:
    for model in ["cnn3", "mr5"]:
        g, l, q, a, al = (load(f"{target}-{model}-{kind}") for kind in ["global", "local", "gate2", "async", "async-loss"])
        for r in (g, l, q, a, al):
            if r:
                for k in totals:
                    totals[k] += r.get(k, 0)
        cmp = g["compare_eval"] if g else None
        split = "–" if not cmp else f"{pct(g['success_rate'])}, {cmp['identical']} / {cmp['splits']}" + (
            f" ({cmp['max_margin_at_split']:.1e})" if cmp["splits"] else "")
        print(f"| {target} | {model} | {pct(greedy.get((target, model)))} | {split} | "
              f"{pct(l and l['success_rate'])}, {num(l and l['moves_per_round'])}, {num(l and l['makespan_ratio'])} | "
              f"{pct(q and q['success_rate'])}, {num(q and q['makespan_ratio'])} | {pct(a and a['success_rate'])} | "
              f"{pct(al and al['success_rate'])} |")
print()
print(f"collisions {totals['collisions']}, globally illegal moves {totals['globally_illegal_moves']}, "
      f"asynchronous cube-steps {totals['cube_steps']:,}")
print()
print("| target | cubes | voting | success | moves per round | makespan / moves | rounds per cube | messages per cube per decision | bytes per cube per decision |")
print("|---|---|---|---|---|---|---|---|---|")
scale = [json.load(open(p)) for p in glob.glob(os.path.join(keep, "scale-*.json"))]
family = lambda r: r["target"].split(":")[0].split("*")[0]  # line:N, SHAPE*k
for r in sorted(scale, key=lambda r: (family(r) != "line", family(r), r["cubes"], r["voting"], "gate" in r)):
    mode = r["voting"] + (f", gate {r['gate']:g}" if "gate" in r else "")
    print(f"| {r['target']} | {r['cubes']} | {mode} | {pct(r['success_rate'])} | {num(r['moves_per_round'])} | "
          f"{num(r['makespan_ratio'])} | {num(r['rounds_per_cube'], 1)} | {num(r['messages_per_cube_per_decision'], 1)} | "
          f"{num(r['bytes_per_cube_per_decision'], 0)} |")
