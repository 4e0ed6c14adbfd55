#!/usr/bin/python3
"""Loop lengths of greedy evaluations: for each `cubeswarm eval --end-loops --out FILE.json` given, the
success rate, the looped episodes, how many of them closed a loop longer than WINDOW moves (default 8,
the revisit window of the shadow runs), and the histogram {loop length: episodes}, as one JSON line.

usage: scripts/loop_lengths.py [--window W] EVAL.json ..."""
import collections, json, sys

args = sys.argv[1:]
window = 8
if args[:1] == ["--window"]:
    window, args = int(args[1]), args[2:]
if not args:
    sys.exit(__doc__)
for path in args:
    with open(path) as f:
        summary = json.load(f)
    lengths = collections.Counter(r["loop_length"] for r in summary["results"] if r["looped"])
    print(json.dumps({"file": path, "model": summary.get("model"), "target": summary.get("target"),
                      "success_rate": summary["success_rate"], "looped": sum(lengths.values()),
                      f"longer_than_{window}": sum(n for length, n in lengths.items() if length > window),
                      "loop_lengths": {str(k): lengths[k] for k in sorted(lengths)}}))
