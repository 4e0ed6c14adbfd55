#!/usr/bin/env python3
"""Markdown table of the runs behind the training defaults (results/defaults/NAME/, scripts/default_study).

usage: scripts/summarize_defaults.py [results/defaults]
One row per run: the settings that differ from SPEC §6's plain PPO, greedy success (500 starts), moves
over the exact optimum, the share of greedy moves that were optimal, unstuck success where measured,
training time (one thread, usually beside another run), and the solver-labelled states."""
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "results/defaults"


def settings(c):
    parts = []
    if c.get("curriculum"):
        spm = c.get("curriculum_steps_per_move", 0)
        parts.append("curriculum" + (f" (limit {spm}·m)" if spm else " (limit S_max)"))
    if c.get("imitation_coef", 0) > 0:
        parts.append(f"imitation {c['imitation_coef']:g}" + (" decaying" if c.get("imitation_decay") else ""))
    if c.get("imitation_greedy_rows", 0) > 0:
        parts.append(f"greedy rows {c['imitation_greedy_rows']}")
    if c.get("anneal_lr"):
        parts.append("lr annealed")
    if c.get("num_envs", 1) != 1:
        parts.append(f"{c['num_envs']} envs × {c['n_steps']} steps")
    return ", ".join(parts) or "plain PPO"


def pct(x):
    return "–" if x is None else f"{100 * x:.1f}%"


def num(x, fmt="{:.2f}"):
    return "–" if x is None else fmt.format(x)


rows = []
for name in sorted(os.listdir(root)):
    d = os.path.join(root, name)
    try:
        c = json.load(open(os.path.join(d, "config.json")))
        e = json.load(open(os.path.join(d, "eval.json")))
        t = json.load(open(os.path.join(d, "train.json")))
    except (OSError, ValueError):
        continue
    unstuck = None
    if os.path.exists(os.path.join(d, "eval-unstuck.json")):
        unstuck = json.load(open(os.path.join(d, "eval-unstuck.json")))["success_rate"]
    labelled = None
    with open(os.path.join(d, "metrics.csv")) as f:
        header = f.readline().strip().split(",")
        last = None
        for line in f:
            last = line.strip().split(",")
        if last and "labelled_states" in header:
            labelled = int(float(last[header.index("labelled_states")]))
    rows.append((c["target"], settings(c), c["seed"], name, e["success_rate"], e.get("optimal_ratio"),
                 e.get("optimal_move_share"), unstuck, t["seconds"], labelled))

print("| target | settings | seed | run | greedy success | moves / optimum | optimal moves | unstuck | train s | labelled states |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in sorted(rows, key=lambda r: (r[0], r[1], r[2])):
    print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {pct(r[4])} | {num(r[5])} | {pct(r[6])} | {pct(r[7])} | {r[8]:.0f} | "
          f"{'–' if not r[9] else r[9]} |")
