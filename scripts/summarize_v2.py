#!/usr/bin/env python3
"""Seed spread of the study with today's defaults (results/sweep-v2) beside the original study
(results/sweep): greedy success and moves / optimum as median (min–max) per (target, model), the unstuck
success, globally illegal moves, the runs' training time, and the misses against issue 10's targets.
usage: scripts/summarize_v2.py [NEW_DIR [OLD_DIR]]   (markdown on stdout)"""
import csv
import statistics
import sys

new_dir = sys.argv[1] if len(sys.argv) > 1 else "results/sweep-v2"
old_dir = sys.argv[2] if len(sys.argv) > 2 else "results/sweep"
TARGETS = ["line", "table", "chair", "sunshield"]


def rows(path):
    try:
        with open(path + "/results.csv") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        return []


def model_of(r):
    return f"{r['family']}{r['kernel']}-{r['channels']}"


def number(v):
    return float(v) if v not in ("", None) else None


def spread(values, scale=1.0, digits=1):
    values = [v * scale for v in values if v is not None]
    if not values:
        return "–"
    f = f"{{:.{digits}f}}"
    return f"{f.format(statistics.median(values))} ({f.format(min(values))}–{f.format(max(values))})"


def group(table):
    out = {}
    for r in table:
        out.setdefault((r["target"], model_of(r)), []).append(r)
    return out


new, old = group(rows(new_dir)), group(rows(old_dir))
keys = sorted(new, key=lambda k: (TARGETS.index(k[0]) if k[0] in TARGETS else 9, k[1]))
print("| target | model | old: seeds, greedy success % | old: moves / optimum | new: seeds, greedy success % "
      "| new: moves / optimum | new: unstuck success % | new: globally illegal moves | new: train s per run |")
print("|---|---|---|---|---|---|---|---|---|")
total_seconds, misses = 0.0, []
for key in keys:
    n, o = new[key], old.get(key, [])
    total_seconds += sum(number(r["train_seconds"]) or 0 for r in n)
    ratio_limit = 1.10 if key[1].startswith("mr") else 1.30
    for r in n:
        success, ratio = number(r["success_rate"]), number(r["optimal_ratio"])
        if success is not None and success < 0.95:
            misses.append(f"{key[0]} {key[1]} seed {r['seed']}: greedy {100 * success:.1f}% < 95%")
        if ratio is not None and ratio > ratio_limit:
            misses.append(f"{key[0]} {key[1]} seed {r['seed']}: {ratio:.2f}× the optimum > {ratio_limit:.2f}×")
    print(f"| {key[0]} | {key[1]} | {len(o)}: {spread([number(r['success_rate']) for r in o], 100)} "
          f"| {spread([number(r['optimal_ratio']) for r in o], 1, 2)} "
          f"| {len(n)}: {spread([number(r['success_rate']) for r in n], 100)} "
          f"| {spread([number(r['optimal_ratio']) for r in n], 1, 2)} "
          f"| {spread([number(r.get('success_rate_unstuck')) for r in n], 100)} "
          f"| {sum(int(number(r['globally_illegal_moves']) or 0) for r in n)} "
          f"| {spread([number(r['train_seconds']) for r in n], 1, 0)} |")
print(f"\nRuns: {sum(len(v) for v in new.values())}; training time {total_seconds:.0f} s "
      f"= {total_seconds / 3600:.2f} core-hours (one thread per run).")
print(f"\nMisses against issue 10's targets ({len(misses)}):")
for m in misses:
    print(f"- {m}")
