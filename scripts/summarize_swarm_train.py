#!/usr/bin/env python3
"""A swarm training study's table (scripts/swarm_train_study): one row per results/SWARM/*.json eval file."""
import json
import pathlib
import sys

rows = []
for path in sorted(pathlib.Path(sys.argv[1]).glob("*.json")):
    r = json.loads(path.read_text())
    rows.append((r["target"], path.stem.rsplit("-seed-", 1)[-1], r))

print("| target | seed | cubes | greedy success | moves / optimum | moves per cube | globally illegal | episodes |")
print("|---|---|---|---|---|---|---|---|")
for target, seed, r in rows:
    ratio = r.get("optimal_ratio")
    print(f"| {target} | {seed} | {r['cubes']} | {100 * r['success_rate']:.1f}% | "
          f"{'—' if ratio is None else f'{ratio:.2f}×'} | {r['moves_per_cube']:.2f} | "
          f"{r['globally_illegal_moves']} | {r['episodes']} |")
