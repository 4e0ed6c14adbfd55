#!/usr/bin/python3
"""Greedy success against N for groups of eval files (cubeswarm eval --out): one line per group through
the mean over its files at each N (the files' "cubes"), each file a dot. Prints the means as a Markdown
table and writes OUT.svg whole or not at all.
usage: scripts/plot_zero_shot.py OUT.svg "LABEL=GLOB[,GLOB...]" ...   (e.g. "memory=results/x/moved-s*-line*-stale.json")"""
import glob, os, sys, tempfile
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker
import json

def main(argv):
    if len(argv) < 2 or any("=" not in g for g in argv[1:]):
        sys.exit(__doc__)
    out, groups = argv[0], []
    for spec in argv[1:]:
        label, patterns = spec.split("=", 1)
        files = sorted(f for p in patterns.split(",") for f in glob.glob(p))
        if not files:
            sys.exit(f"plot_zero_shot: no file matches {patterns}")
        by_n = {}
        for f in files:
            with open(f) as handle:
                d = json.load(handle)
            if "cubes" not in d or "success_rate" not in d:
                sys.exit(f"plot_zero_shot: {f} is not an eval result (no cubes or success_rate)")
            by_n.setdefault(int(d["cubes"]), []).append(100 * float(d["success_rate"]))
        groups.append((label, by_n))
    sizes = sorted({n for _, by_n in groups for n in by_n})
    print("| group | " + " | ".join(f"N = {n}" for n in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, (label, by_n) in enumerate(groups):
        colour = f"C{k}"
        ns = sorted(by_n)
        means = [sum(by_n[n]) / len(by_n[n]) for n in ns]
        ax.plot(ns, means, "-o", color=colour, label=label)
        for n in ns:
            ax.plot([n] * len(by_n[n]), by_n[n], ".", color=colour, alpha=0.5)
        cells = [f"{sum(by_n[n]) / len(by_n[n]):.1f}% ({len(by_n[n])})" if n in by_n else "–" for n in sizes]
        print(f"| {label} | " + " | ".join(cells) + " |")
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xticks(sizes)
    ax.set_xticklabels([str(n) for n in sizes])
    ax.set_xlabel("cubes N (line)")
    ax.set_ylabel("greedy success, % (mean over seeds; dots: seeds)")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    directory = os.path.dirname(os.path.abspath(out))
    with tempfile.NamedTemporaryFile(dir=directory, suffix=".svg", delete=False) as tmp:
        fig.savefig(tmp.name, format="svg")
    os.replace(tmp.name, out)

if __name__ == "__main__":
    main(sys.argv[1:])
