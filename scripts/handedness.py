#!/usr/bin/python3
"""Which way round each model turns, against a reference model: on seeded random-growth ensembles,
the correlation of the reference's ccw − cw logits with each model's, and with its mirror image's
(the model on the mirrored ensemble μE, μ(x, y) = (−x, y), cube order kept, senses exchanged: what
`cubeswarm mirror` writes). The larger of the two says whether the model shares the reference's
handedness ("same") or turns the other way ("mirrored": mirror it before `eval --ensemble`).
Prints one JSON line per model.
usage: scripts/handedness.py REFERENCE MODEL... [--cubes 20] [--ensembles 10] [--seed 1]
Models are model directories (RUN/model) or run directories; uses build/bin/cubeswarm (CUBESWARM_BIN
overrides it)."""
import argparse, json, os, random, statistics, subprocess, sys

parser = argparse.ArgumentParser(usage=__doc__)
parser.add_argument("reference")
parser.add_argument("models", nargs="+")
parser.add_argument("--cubes", type=int, default=20)
parser.add_argument("--ensembles", type=int, default=10)
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args()
binary = os.environ.get("CUBESWARM_BIN", os.path.join(os.path.dirname(__file__), "..", "build", "bin", "cubeswarm"))


def grow(rng, n):  # SPEC §3's random growth
    cells, seen = [(0, 0)], {(0, 0)}
    while len(cells) < n:
        x, y = rng.choice(cells)
        dx, dy = rng.choice([(1, 0), (-1, 0), (0, 1), (0, -1)])
        if (x + dx, y + dy) not in seen:
            seen.add((x + dx, y + dy))
            cells.append((x + dx, y + dy))
    return cells


def model_dir(path):
    return path if os.path.exists(os.path.join(path, "model.json")) else os.path.join(path, "model")


def senses(model, ensembles):  # ccw − cw of every cube of every ensemble
    queries = "".join(json.dumps({"cells": [list(c) for c in e]}) + "\n" for e in ensembles)
    out = subprocess.run([binary, "policy", "--model", model_dir(model)], input=queries, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"cubeswarm policy failed on {model}: {out.stderr.strip() or out.stdout.strip()}")
    return [row[0] - row[1] for line in out.stdout.splitlines() for row in json.loads(line)["logits"]]


rng = random.Random(args.seed)
ensembles = [grow(rng, args.cubes) for _ in range(args.ensembles)]
mirrored = [[(-x, y) for x, y in e] for e in ensembles]
reference = senses(args.reference, ensembles)
for model in args.models:
    same = statistics.correlation(reference, senses(model, ensembles))
    image = statistics.correlation(reference, [-d for d in senses(model, mirrored)])
    print(json.dumps({"model": model, "same": round(same, 3), "mirrored": round(image, 3),
                      "handedness": "same" if same >= image else "mirrored"}))
