#!/usr/bin/env python3
"""Reversal loss against the issue-10 defaults: rows of results/sweep-v2 beside the rows of
results/reversal-<coef>/ (cnn 3×3) and results/reversal-<coef>-mr5/ (mr 5×5; same grid, train.reversal_coef
set), per target and seed, then the 40-run summary of every model present.
usage: scripts/summarize_reversal.py [COEF[-mr5] ...]   (default: every results/reversal-* present)"""
import glob, json, os, statistics, sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
def rows(path, family, kernel):
    if not os.path.exists(path): return {}
    return {(r["target"], r["seed"]): r for r in json.load(open(path))["rows"]
            if r["family"] == family and r["kernel"] == kernel}
summary = []
coefs = sys.argv[1:] or sorted(p.split("reversal-")[1] for p in glob.glob(os.path.join(root, "results/reversal-*")))
for coef in coefs:
    family, kernel = ("mr", 5) if coef.endswith("-mr5") else ("cnn", 3)
    base = rows(os.path.join(root, "results/sweep-v2/results.json"), family, kernel)
    new = rows(os.path.join(root, f"results/reversal-{coef}/results.json"), family, kernel)
    summary.append((f"{family}{kernel}", coef, new))
    print(f"\n### reversal_coef {coef.replace('-mr5', '')}, {family} {kernel}×{kernel}\n")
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

# The grid with the reversal loss, model by model: median (min–max) over seeds, as docs/RESULTS.md.
print("\n| target | model | seeds | greedy success % | moves / optimum | unstuck % | below 95% | train s |")
print("|---|---|---|---|---|---|---|---|")
span = lambda xs, s=1, d=1: f"{statistics.median(xs)*s:.{d}f} ({min(xs)*s:.{d}f}–{max(xs)*s:.{d}f})"
for target in ["line", "table", "chair", "sunshield"]:
    for model, coef, new in summary:
        got = [r for k, r in new.items() if k[0] == target]
        if not got: continue
        print(f"| {target} | {model} (reversal {coef.replace('-mr5', '')}) | {len(got)} | {span([r['success_rate'] for r in got], 100)} | "
              f"{span([r['optimal_ratio'] for r in got], 1, 2)} | {span([r['success_rate_unstuck'] for r in got], 100)} | "
              f"{sum(r['success_rate'] < 0.95 for r in got)} | {span([r['train_seconds'] for r in got], 1, 0)} |")
