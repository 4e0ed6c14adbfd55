#!/usr/bin/env python3
"""Markdown table of a scripts/line_study result folder: one row per seed and action mode.

usage: scripts/summarize_line_study.py results/line-40k
"""
import json
import pathlib
import statistics
import sys


def main(folder: str) -> None:
    root = pathlib.Path(folder)
    rows, greedy_success = [], []
    for seed_dir in sorted(root.glob("seed-*"), key=lambda p: int(p.name.split("-")[1])):
        timing = seed_dir / "train-time.txt"
        train_time = (timing.read_text().split() or ["?"])[0] if timing.exists() else "?"
        for mode in ("greedy", "sample", "unstuck"):
            path = seed_dir / f"eval-{mode}.json"
            if not path.exists():
                continue
            e = json.loads(path.read_text())
            fmt = lambda v, spec: "–" if v is None else format(v, spec)
            rows.append(f"| {seed_dir.name[5:]} | {mode} | {100 * e['success_rate']:.1f}% | {fmt(e['moves_per_cube'], '.3f')} | "
                        f"{fmt(e['optimal_moves_per_cube'], '.3f')} | {fmt(e['optimal_ratio'], '.3f')} | "
                        f"{e['globally_illegal_moves']} | {train_time if mode == 'greedy' else ''} |")
            if mode == "greedy":
                greedy_success.append(e["success_rate"])
    print("| seed | mode | success | moves/cube | optimum/cube | moves/optimum | globally illegal | train s |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    if greedy_success:
        print(f"\nGreedy success: median {100 * statistics.median(greedy_success):.1f}%, "
              f"seeds at ≥ 98%: {sum(s >= 0.98 for s in greedy_success)} of {len(greedy_success)}.")


if __name__ == "__main__":
    main(sys.argv[1])
