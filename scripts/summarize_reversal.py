#!/usr/bin/env python3
"""Reversal loss against the issue-10 defaults: cnn 3×3 rows of results/sweep-v2 beside the rows of
results/reversal-<coef>/ (same grid, train.reversal_coef set), per target and seed.
usage: scripts/summarize_reversal.py [COEF ...]   (default: every results/reversal-* present)"""
import glob, json, os, statistics, sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
def rows(path):
    if not os.path.exists(path): return {}
    return {(r["target"], r["seed"]): r for r in json.load(open(path))["rows"]
            if r["family"] == "cnn" and r["kernel"] == 3}
base = rows(os.path.join(root, "results/sweep-v2/results.json"))
coefs = sys.argv[1:] or sorted(p.split("reversal-")[1] for p in glob.glob(os.path.join(root, "results/reversal-*")))
for coef in coefs:
    new = rows(os.path.join(root, f"results/reversal-{coef}/results.json"))
    print(f"\n### reversal_coef {coef}\n")
    print("| target | seed | defaults: greedy | moves / optimum | with reversal loss: greedy | moves / optimum | unstuck | train s |")
    print("|---|---|---|---|---|---|---|---|")
    for key in sorted(new, key=lambda k: (["line", "table", "chair", "sunshield"].index(k[0]), k[1])):
        b, r = base.get(key), new[key]
        f = lambda x, d="%.1f%%", s=100: (d % (s * x)) if isinstance(x, (int, float)) else "–"
        print(f"| {key[0]} | {key[1]} | {f(b['success_rate']) if b else '–'} | {f(b['optimal_ratio'], '%.2f', 1) if b else '–'} | "
              f"{f(r['success_rate'])} | {f(r['optimal_ratio'], '%.2f', 1)} | {f(r.get('success_rate_unstuck'))} | {r['train_seconds']:.0f} |")
    for target in ["line", "table", "chair", "sunshield"]:
        got = [new[k]["success_rate"] for k in new if k[0] == target]
        was = [base[k]["success_rate"] for k in new if k[0] == target and k in base]
        if got:
            print(f"\n{target}: median greedy {100*statistics.median(was):.1f}% → {100*statistics.median(got):.1f}% "
                  f"({len(got)} seeds; below 95%: {sum(w < 0.95 for w in was)} → {sum(g < 0.95 for g in got)})", end="")
    print()
