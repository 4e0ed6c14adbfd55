#!/usr/bin/python3
"""Picks a training run's checkpoint by greedy success on validation starts, then evaluates the pick on
the test starts: the model selection a run that keeps its checkpoints allows after the fact.

Every checkpoint from update FROM on (checkpoints/update-*/model.pt, with the run's model/model.json) is
evaluated greedily with --end-loops on EPISODES random-growth starts drawn with --seed VALIDATION (the
sweep's test starts use the default seed 1000000, so the two sets differ); the best (ties: the later
update) is evaluated on TEST_EPISODES starts of the default seed. Prints one JSON object and writes it to
RUN/checkpoint-selection.json (training's own model selection, train --select-every, writes RUN/selection.json).

--target T validates and tests on another target (eval --target: the same weights at another size, e.g.
a line:9-25 range model picked by its success at line:50), and the output file is then
RUN/checkpoint-selection-T.json. --averages also offers every checkpoint's weight average
(checkpoints/update-*/average.pt, written with train --select-average) as a candidate.

--ensemble K also offers snapshot ensembles: the k best candidates by validation (k = 2 … K, ties: the
later update) acting as one policy on their mean logits (eval --ensemble), each validated on the same
starts; the best of all (ties: fewer members) is the one tested. --validated takes the single
candidates' validation from training's own RUN/selection.json (train --select-every: the same greedy
rule, so only when its starts are these) instead of evaluating every checkpoint again.

usage: scripts/select_checkpoint.py RUN [--from 50] [--episodes 100] [--validation-seed 2000000]
                                        [--test-episodes 200] [--planner-episodes 20] [--target T]
                                        [--averages] [--ensemble K] [--validated]
Uses build/bin/cubeswarm; CUBESWARM_BIN overrides it."""
import argparse, glob, json, os, shutil, subprocess, sys, tempfile

parser = argparse.ArgumentParser(usage=__doc__)
parser.add_argument("run")
parser.add_argument("--from", dest="first", type=int, default=50)
parser.add_argument("--episodes", type=int, default=100)
parser.add_argument("--validation-seed", type=int, default=2000000)
parser.add_argument("--test-episodes", type=int, default=200)
parser.add_argument("--planner-episodes", type=int, default=20)
parser.add_argument("--target")
parser.add_argument("--averages", action="store_true")
parser.add_argument("--ensemble", type=int, default=1)
parser.add_argument("--validated", action="store_true")
args = parser.parse_args()
if args.ensemble < 1:
    sys.exit("--ensemble K needs K >= 1")
target_options = ["--target", args.target] if args.target else []
binary = os.environ.get("CUBESWARM_BIN", os.path.join(os.path.dirname(__file__), "..", "build", "bin", "cubeswarm"))


def evaluate(model_dirs, *options):
    members = ["--ensemble", ",".join(model_dirs[1:])] if len(model_dirs) > 1 else []
    out = subprocess.run([binary, "eval", "--model", model_dirs[0], *members, "--end-loops", *target_options, *options],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"cubeswarm eval failed on {', '.join(model_dirs)}: {out.stderr.strip()}")
    return json.loads(out.stdout)


updates = sorted(int(c.rsplit("-", 1)[1]) for c in glob.glob(os.path.join(args.run, "checkpoints", "update-*")))
updates = [u for u in updates if u >= args.first]
if not updates:
    sys.exit(f"no checkpoints from update {args.first} on in {args.run}/checkpoints")
validation = []
with tempfile.TemporaryDirectory() as scratch:
    # A model directory per checkpoint: the run's model.json beside the checkpoint's weights, and the
    # run's config.json, which eval reads for the trained target.
    def model_of(update, weights):
        checkpoint = os.path.join(args.run, "checkpoints", f"update-{update:05d}")
        d = os.path.join(scratch, f"{os.path.basename(checkpoint)}-{weights}")
        os.makedirs(os.path.join(d, "model"), exist_ok=True)
        shutil.copy(os.path.join(args.run, "model", "model.json"), os.path.join(d, "model", "model.json"))
        shutil.copy(os.path.join(checkpoint, weights + ".pt"), os.path.join(d, "model", "model.pt"))
        shutil.copy(os.path.join(args.run, "config.json"), os.path.join(d, "config.json"))
        return d
    validation_options = ["--episodes", str(args.episodes), "--seed", str(args.validation_seed), "--planner-episodes", "0"]
    if args.validated:
        # Training validated every K-th update on its own starts: usable only if they are these.
        selection_file = os.path.join(args.run, "selection.json")
        if not os.path.isfile(selection_file):
            sys.exit(f"--validated: {selection_file} does not exist (the run was trained without --select-every)")
        with open(selection_file) as f:
            selection = json.load(f)
        if (selection["episodes"], selection["seed"]) != (args.episodes, args.validation_seed) or args.target:
            sys.exit(f"{args.run}/selection.json validated on {selection['episodes']} starts of seed "
                     f"{selection['seed']} at the trained target, not on the starts asked for")
        for v in selection["validations"]:
            if v["update"] not in updates:
                continue
            validation.append({"update": v["update"], "weights": "model", "success_rate": v["success_rate"]})
            if args.averages and "average_success_rate" in v:
                validation.append({"update": v["update"], "weights": "average", "success_rate": v["average_success_rate"]})
    else:
        for update in updates:
            for weights in ["model", "average"] if args.averages else ["model"]:
                r = evaluate([model_of(update, weights)], *validation_options)
                validation.append({"update": update, "weights": weights, "success_rate": r["success_rate"]})
                print(f"update {update} {weights}: {100 * r['success_rate']:.1f}% on validation starts", file=sys.stderr)
    if not validation:
        sys.exit(f"no validation of the checkpoints from update {args.first} on")
    # Ranked best first; ties: the later update, and at one update the policy (as training's selection).
    ranked = sorted(validation, key=lambda v: (v["success_rate"], v["update"], v["weights"] == "model"), reverse=True)
    candidates = [{"members": ranked[:1], "success_rate": ranked[0]["success_rate"]}]
    for k in range(2, min(args.ensemble, len(ranked)) + 1):
        members = ranked[:k]
        r = evaluate([model_of(m["update"], m["weights"]) for m in members], *validation_options)
        candidates.append({"members": members, "success_rate": r["success_rate"]})
        print(f"ensemble of the best {k}: {100 * r['success_rate']:.1f}% on validation starts", file=sys.stderr)
    best = max(candidates, key=lambda c: (c["success_rate"], -len(c["members"])))
    test = evaluate([model_of(m["update"], m["weights"]) for m in best["members"]],
                    "--episodes", str(args.test_episodes), "--planner-episodes", str(args.planner_episodes))
selected = best["members"]
result = {"run": args.run, "target": args.target, "validation_episodes": args.episodes,
          "validation_seed": args.validation_seed, "validation": validation,
          "ensembles": [{"members": len(c["members"]), "success_rate": c["success_rate"]} for c in candidates[1:]],
          "selected_update": selected[0]["update"], "selected_weights": selected[0]["weights"],
          "selected_members": [{"update": m["update"], "weights": m["weights"]} for m in selected],
          "validation_success": best["success_rate"], "test": test}
name = ("checkpoint-selection" + (f"-{args.target.replace(':', '')}" if args.target else "")
        + (f"-ensemble{args.ensemble}" if args.ensemble > 1 else "") + ".json")
with open(os.path.join(args.run, name) + ".tmp", "w") as f:
    json.dump(result, f, indent=1)
os.replace(os.path.join(args.run, name) + ".tmp", os.path.join(args.run, name))
print(json.dumps({"run": args.run, "selected_update": selected[0]["update"], "selected_weights": selected[0]["weights"],
                  "members": len(selected), "validation_success": best["success_rate"], "test_success": test["success_rate"],
                  "test_looped": test.get("looped_episodes", 0), "lower_bound_ratio": test.get("lower_bound_ratio"),
                  "planner_ratio": test.get("planner_ratio")}))
