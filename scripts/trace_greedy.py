#!/usr/bin/python3
"""Traces one greedy episode of a trained pivot2d model move by move, as `cubeswarm eval` plays it
(arg-max of the logits over the moves legal at the local radius, the first maximum on ties), printing
each move with its probability, the runner-up's, and the admissible lower bound, until the episode
reaches the target, returns to a configuration it had (the loop, with its length and the cubes that made
it), or runs out of steps. A move tied with others (logits within 1e-5, the ties `eval --ties` breaks)
is marked with their number. For a model with memory (model.json "memory": "moved") the policy is told
which cubes have moved, and a loop is a return with as many cubes moved (as eval has it).

usage: scripts/trace_greedy.py MODEL_DIR START.jsonl TARGET [STEPS] [RADIUS] [LOOP.jsonl]
  START.jsonl: one line {"cells": [[x, y], ...]} (e.g. a start of `eval --out F --write-starts`); TARGET
  as for `cubeswarm bound --target`; LOOP.jsonl, when the episode loops: the loop's configurations, one
  per line from its first to the repeated one (`cubeswarm render` draws them as an animation).
Uses build/bin/cubeswarm (policy, legal, bound, overlap) over JSON lines; CUBESWARM_BIN overrides it."""
import collections, json, math, os, subprocess, sys

if len(sys.argv) < 4:
    sys.exit(__doc__)
binary = os.environ.get("CUBESWARM_BIN", os.path.join(os.path.dirname(__file__), "..", "build", "bin", "cubeswarm"))
model, start_file, target = sys.argv[1:4]
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
radius = sys.argv[5] if len(sys.argv) > 5 else "2"
loop_file = sys.argv[6] if len(sys.argv) > 6 else None


def server(*args):
    return subprocess.Popen([binary, *args], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)


def ask(process, cells, **fields):
    process.stdin.write(json.dumps({"cells": cells, **fields}) + "\n")
    process.stdin.flush()
    answer = json.loads(process.stdout.readline())
    if "error" in answer:
        sys.exit(answer["error"])
    return answer


policy, legal = server("policy", "--model", model), server("legal", "--radius", radius)
bound, overlap = server("bound", "--target", target), server("overlap", "--target", target)
with open(start_file) as f:
    cells = [list(c) for c in json.loads(f.readline())["cells"]]
with open(os.path.join(model, "model.json")) as f:
    memory = json.load(f).get("memory", "none") == "moved"
moved = [0] * len(cells)
seen = {}
movers = []  # the cube of every move
history = []  # every configuration, for LOOP.jsonl
for t in range(steps):
    key = (tuple(sorted(map(tuple, cells))), sum(moved) if memory else 0)
    lower = ask(bound, cells)["lower_bound"]
    if lower == 0:
        print(f"{t}: reached the target")
        break
    if key in seen:
        loop = movers[seen[key]:]
        counts = collections.Counter(loop).most_common()
        print(f"{t}: back at the configuration of move {seen[key]}: a loop of {t - seen[key]} moves by "
              f"{len(counts)} cube(s): " + ", ".join(f"cube {c} {n}" for c, n in counts[:5]))
        if loop_file:
            with open(loop_file, "w") as f:
                for configuration in history[seen[key]:] + [cells]:
                    f.write(json.dumps({"cells": configuration}) + "\n")
        break
    seen[key] = t
    history.append([list(c) for c in cells])
    logits = ask(policy, cells, **({"moved": moved} if memory else {}))["logits"]
    moves = ask(legal, cells)["moves"]
    if not moves:
        print(f"{t}: stuck (no locally legal move)")
        break
    ranked = sorted(moves, key=lambda m: (-logits[m[0]][m[1]], m[0], m[1]))
    top = max(logits[i][d] for i, d, _, _ in moves)
    norm = sum(math.exp(logits[i][d] - top) for i, d, _, _ in moves)
    p = [math.exp(logits[i][d] - top) / norm for i, d, _, _ in ranked[:2]] + [0]
    i, d, x, y = ranked[0]
    tied = sum(logits[j][e] >= top - 1e-5 for j, e, _, _ in moves)
    print(f"{t}: bound {lower}, overlap {ask(overlap, cells)['overlap']}: cube {i} {cells[i]} -> {[x, y]} "
          f"(p {p[0]:.2f}, next best {p[1]:.2f})" + (f", tied with {tied - 1}" if tied > 1 else ""))
    movers.append(i)
    moved[i] = 1
    cells[i] = [x, y]
