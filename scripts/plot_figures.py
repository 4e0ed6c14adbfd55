#!/usr/bin/python3
"""The study's line charts, drawn with matplotlib from the results tables.

`cubeswarm figures` runs this script for its charts (it writes the tables Table 1 and summary.md and the
morph animation itself); the script can also be run on its own. Every subcommand prints
{"written": [paths]} on stdout. Charts are SVG, deterministic for the same input (fixed hash salt, no date).

  study    fig4-success.svg, fig4-moves.svg, fig4-optimal-ratio.svg (against the local radius),
           fig5-return.svg, fig5-success.svg (training curves), fig6-repair.svg, from a sweep's results.json
           and the run directories' metrics.csv (docs/RESULTS.md)
  scaling  scale-success.svg, scale-moves.svg, scale-ratios.svg, scale-cost.svg and the table scaling.md
           against the number of cubes N (docs/SCALING.md)
  swarm    swarm-parallelism.svg from `cubeswarm swarm` results (docs/swarm.md)
  curve    RUN/curve.svg from a training run's metrics.csv

Needs Debian's python3-matplotlib (scripts/setup installs it), hence /usr/bin/python3 in the first line.
"""
import argparse
import csv
import json
import math
import os
import pathlib
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"plot_figures.py: error: matplotlib is missing for {sys.executable}: run scripts/setup "
             "(it installs Debian's python3-matplotlib for /usr/bin/python3)")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)
import matplotlib.ticker  # noqa: E402

matplotlib.rcParams.update({
    "svg.hashsalt": "cubeswarm",  # element ids independent of the run
    "svg.fonttype": "none",       # text stays text: smaller files, labels searchable
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.grid": True,
    "grid.color": "#dddddd",
    "legend.frameon": False,
})

PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#e377c2", "#bcbd22"]
PANEL_SIZE = (3.6, 2.9)  # inches per panel
KMAX_SOLVER_CUBES = 11   # env::kMaxSolverCubes: the exact solver's limit; series that pass it "scale"
FIGURE_CUBES = 100       # the scaling figures show N <= 100 (the n² references would flatten them)
PAPER_MOVES_PER_CUBE = {"line": 1.89, "table": 2.17, "chair": 1.43, "sunshield": 1.01}  # mr 5×5, r = 4
NAN = float("nan")


class InputError(Exception):
    """A results table or file that cannot be drawn; the message says what is missing."""


# --- Reading rows --------------------------------------------------------------------------------------

def number(row, key):
    """The numeric column `key` of a row (NaN for null); InputError when the row lacks it."""
    if key not in row:
        raise InputError(f'results row lacks the column "{key}"')
    value = row[key]
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else NAN


def text(row, key):
    """The text column `key` of a row; InputError when the row lacks it."""
    if not isinstance(row.get(key), str):
        raise InputError(f'results row lacks the text column "{key}"')
    return row[key]


def model_label(row):
    """The sweep's model label (study/sweep.hpp model_label): cnn3-1-64-512-32, variant appended."""
    label = text(row, "family") + str(int(number(row, "kernel")))
    label += "".join("-" + str(int(c)) for c in text(row, "channels").split("-"))
    return label if text(row, "variant") == "exact" else label + "-" + text(row, "variant")


def family_label(row):
    """The paper's series: one per tying and kernel ("cnn 3×3", variant in brackets)."""
    k = int(number(row, "kernel"))
    label = f"{text(row, 'family')} {k}×{k}"
    return label if text(row, "variant") == "exact" else label + f" ({text(row, 'variant')})"


def path_safe(name):
    """A target name as the sweep's directory name (study/sweep.cpp path_safe)."""
    return "".join(c if c.isascii() and (c.isalnum() or c in "-_.") else "_" for c in name)


def run_dir(runs_dir, row):
    """The run directory of a row under the sweep's --out (study/sweep.hpp run_subdir)."""
    return os.path.join(runs_dir, path_safe(text(row, "target")), model_label(row),
                        f"seed-{int(number(row, 'seed'))}")


def in_order_of_appearance(items, key):
    """The distinct keys of `items`, first appearance first."""
    keys = []
    for item in items:
        if key(item) not in keys:
            keys.append(key(item))
    return keys


def model_labels(rows):
    """Model labels with a family's models together and by radius (the order of summary.md)."""
    families = in_order_of_appearance(rows, family_label)
    order = {}
    for row in rows:
        label = model_label(row)
        if label not in order:
            order[label] = (families.index(family_label(row)), number(row, "radius"), len(order))
    return sorted(order, key=order.get)


def quantile(values, q):
    """Linear interpolation between order statistics (NumPy's default) over the finite values; NaN if none."""
    v = sorted(x for x in values if math.isfinite(x))
    if not v:
        return NAN
    pos = q * (len(v) - 1)
    i = int(pos)
    return v[i] + (pos - i) * (v[i + 1] - v[i]) if i + 1 < len(v) else v[i]


def quartiles(values_at_x):
    """Per x (sorted): x, median, lower and upper quartile, and how many finite values it has."""
    xs = sorted(values_at_x)
    return {"x": xs,
            "median": [quantile(values_at_x[x], 0.5) for x in xs],
            "low": [quantile(values_at_x[x], 0.25) for x in xs],
            "high": [quantile(values_at_x[x], 0.75) for x in xs],
            "count": [sum(math.isfinite(v) for v in values_at_x[x]) for x in xs]}


def read_json(path, what):
    """A JSON file; InputError naming `what` and the path when it cannot be read or parsed."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"cannot read {what} {path}: {e.strerror}") from e
    except json.JSONDecodeError as e:
        raise InputError(f"{what} {path} is not valid JSON: {e}") from e


def read_rows(path):
    """The rows of a sweep's results.json."""
    results = read_json(path, "--results")
    if not isinstance(results, dict) or not isinstance(results.get("rows"), list):
        raise InputError(f'--results {path} has no "rows" array (is it a sweep\'s results.json?)')
    return results["rows"]


def read_metrics(path):
    """metrics.csv as columns: name -> list of floats (one per update)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            table = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from e
    if not table:
        raise InputError(f"{path} is empty")
    columns = {name: [] for name in table[0]}
    for line_number, line in enumerate(table[1:], start=2):
        if len(line) != len(table[0]):
            raise InputError(f"{path}:{line_number}: expected {len(table[0])} columns")
        for name, cell in zip(table[0], line):
            try:
                columns[name].append(float(cell))
            except ValueError as e:
                raise InputError(f"{path}:{line_number}: column {name} is not a number") from e
    return columns


# --- Drawing -------------------------------------------------------------------------------------------

def panels(count, title):
    """A figure of `count` panels side by side, with `title` above them."""
    fig, axes = plt.subplots(1, count, figsize=(PANEL_SIZE[0] * count, PANEL_SIZE[1]), squeeze=False)
    fig.suptitle(title, fontsize=9, color="#444444")
    return fig, list(axes[0])


def thousands(value, _position):
    """A tick label in thousands (40k): steps written out would run into each other."""
    return f"{value / 1000:g}k" if value else "0"


def steps_axis(ax):
    """The x axis of environment steps."""
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(thousands))
    ax.set_xlabel("environment steps")


def rate_axis(ax):
    """A rate's axis: from 0 to 1 whatever the data (panels read alike)."""
    ax.set_ylim(-0.03, 1.03)


def median_with_whiskers(ax, q, label, colour):
    """Points at the medians joined by a line; quartile whiskers only where two or more values exist."""
    ax.plot(q["x"], q["median"], "o-", color=colour, label=label, markersize=4, linewidth=1.5)
    spread = [i for i, n in enumerate(q["count"]) if n >= 2]
    if spread:
        x = [q["x"][i] for i in spread]
        m = [q["median"][i] for i in spread]
        ax.errorbar(x, m, yerr=[[m_ - q["low"][i] for m_, i in zip(m, spread)],
                                [q["high"][i] - m_ for m_, i in zip(m, spread)]],
                    fmt="none", ecolor=colour, elinewidth=1.2, capsize=3)


def median_with_band(ax, q, label, colour):
    """A median line with the quartiles as a band, drawn only between x values with two or more values
    (a single run has no spread: no band, and no wedge from such a point to its neighbours)."""
    ax.plot(q["x"], q["median"], "-", color=colour, label=label, linewidth=1.5)
    spread = [n >= 2 for n in q["count"]]
    if sum(spread) >= 2:
        ax.fill_between(q["x"], q["low"], q["high"], where=spread, interpolate=False, color=colour, alpha=0.18,
                        linewidth=0)


def legend_below(fig, axes, series_order=()):
    """One legend for the figure, below the panels (never over data), each label once: those of
    `series_order` first in that order (a series missing from the first panel keeps its place), then the
    others as they appear."""
    entries = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    labels = [label for label in series_order if label in entries]
    labels += [label for label in entries if label not in labels]
    handles = [entries[label] for label in labels]
    fig.tight_layout()
    if labels:
        fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=min(len(labels), 4))
    return fig


def write_atomically(out_dir, name, write):
    """Calls write(temporary path), then renames the file to out_dir/name (never a half-written file there);
    returns the path."""
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name)
    temporary = f"{path}.tmp.{os.getpid()}"
    write(temporary)
    os.replace(temporary, path)
    return path


def save(fig, out_dir, name):
    """The figure as out_dir/name, SVG."""
    path = write_atomically(out_dir, name,
                            lambda temporary: fig.savefig(temporary, format="svg", bbox_inches="tight",
                                                          metadata={"Date": None}))
    plt.close(fig)
    return path


def write_text(out_dir, name, content):
    """`content` as out_dir/name."""
    return write_atomically(out_dir, name, lambda temporary: pathlib.Path(temporary).write_text(content, encoding="utf-8"))


# --- The study (Fig. 4, 5, 6) --------------------------------------------------------------------------

def locality_figure(rows, column, y_label, min_success):
    """Fig. 4: one metric against the local radius, a panel per target and a series per family (same colour
    in every panel), for runs with at least `min_success` greedy success; the paper's value on moves."""
    max_radius = max([4.0] + [number(row, "radius") for row in rows])  # the paper's axis, or the grid's
    targets = in_order_of_appearance(rows, lambda r: text(r, "target"))
    families = in_order_of_appearance(rows, family_label)
    title = "median and quartiles over seeds"
    if min_success > 0:
        title += f"; runs with success rate ≥ {round(100 * min_success)}%"
    fig, axes = panels(len(targets), title)
    for ax, target in zip(axes, targets):
        for k, family in enumerate(families):
            # Families side by side around each radius, so that equal values do not hide each other.
            dodge = 0.08 * (k - 0.5 * (len(families) - 1))
            by_radius = {}
            for row in rows:
                if (text(row, "target") == target and family_label(row) == family
                        and number(row, "success_rate") >= min_success):
                    by_radius.setdefault(number(row, "radius") + dodge, []).append(number(row, column))
            if by_radius:
                median_with_whiskers(ax, quartiles(by_radius), family, PALETTE[k % len(PALETTE)])
        if column == "moves_per_cube" and target in PAPER_MOVES_PER_CUBE:
            ax.plot([4], [PAPER_MOVES_PER_CUBE[target]], "D", color="#888888", markersize=5,
                    label="paper, best model (mr 5×5, r = 4)")
        ax.set(title=target, xlabel="local radius", ylabel=y_label, xlim=(0.5, max_radius + 0.5))
        ax.set_xticks(range(1, int(max_radius) + 1))
        if column == "success_rate":
            rate_axis(ax)
    return legend_below(fig, axes, series_order=families)


def training_figure(rows, logs, metric, y_label):
    """Fig. 5: a training metric against environment steps, a panel per target, a series per model: the
    median over seeds and, where two or more seeds logged the step, their quartiles as a band."""
    labels = model_labels(rows)
    targets = in_order_of_appearance(rows, lambda r: text(r, "target"))
    fig, axes = panels(len(targets), "training episodes; median (line) and quartiles (band) over seeds")
    for ax, target in zip(axes, targets):
        for k, label in enumerate(labels):
            by_steps = {}
            for row, log in zip(rows, logs):
                if text(row, "target") == target and model_label(row) == label:
                    for steps, value in zip(log["steps"], log[metric]):
                        by_steps.setdefault(steps, []).append(value)
            if by_steps:
                median_with_band(ax, quartiles(by_steps), label, PALETTE[k % len(PALETTE)])
        ax.set(title=target, ylabel=y_label)
        steps_axis(ax)
        if metric == "success_rate":
            rate_axis(ax)
    return legend_below(fig, axes, series_order=labels)


def repair_perturbations(rows):
    """The perturbations m of the repair test in any row (columns repair_moves_mM)."""
    prefix = "repair_moves_m"
    return sorted({int(key[len(prefix):]) for row in rows for key in row if key.startswith(prefix)})


def repair_figure(rows, min_success):
    """Fig. 6: moves to repair m random moves against m, a series per model for runs repairing at least
    `min_success` of the starts, with the exact optimum on the same starts and m itself."""
    ms = repair_perturbations(rows)
    labels = model_labels(rows)
    targets = in_order_of_appearance(rows, lambda r: text(r, "target"))
    fig, axes = panels(len(targets), f"median and quartiles over seeds of runs repairing ≥ {100 * min_success:.0f}% "
                                     "of the starts")
    for ax, target in zip(axes, targets):
        optimum = {}
        for k, label in enumerate(labels):
            by_m = {}
            for row in rows:
                if text(row, "target") != target or model_label(row) != label:
                    continue
                for m in ms:
                    # Grids without this m (or without a repair test) share the table.
                    if f"repair_success_m{m}" in row and number(row, f"repair_success_m{m}") >= min_success:
                        by_m.setdefault(m, []).append(number(row, f"repair_moves_m{m}"))
                        optimum.setdefault(m, []).append(number(row, f"repair_optimal_moves_m{m}"))
            if by_m:
                median_with_whiskers(ax, quartiles(by_m), label, PALETTE[k % len(PALETTE)])
        if optimum:
            exact = quartiles(optimum)
            ax.plot(exact["x"], exact["median"], "o--", color="#444444", markersize=3,
                    label="exact optimum (same starts)")
        if ms:
            ax.plot(ms, ms, ":", color="#aaaaaa", label="m (the moves that perturbed it)")
            ax.set_xticks(ms)
        ax.set(title=target, xlabel="perturbation m (random moves)", ylabel="moves to repair")
        ax.set_ylim(bottom=0)
    return legend_below(fig, axes, series_order=labels)


def study(args):
    """The sweep's figures (Fig. 4, 5, 6) into --out."""
    rows = read_rows(args.results)
    if not rows:
        raise InputError("the results table has no rows (no finished runs)")
    runs = args.runs if args.runs is not None else (os.path.dirname(args.results) or ".")
    logs = [read_metrics(os.path.join(run_dir(runs, row), "metrics.csv")) for row in rows]
    for row, log in zip(rows, logs):
        for column in ("steps", "episode_return", "success_rate"):
            if column not in log:
                raise InputError(f"{run_dir(runs, row)}/metrics.csv has no column {column}")
    figures = {
        "fig4-success.svg": locality_figure(rows, "success_rate", "success rate", 0),
        "fig4-moves.svg": locality_figure(rows, "moves_per_cube", "moves per cube", args.moves_min_success),
        "fig4-optimal-ratio.svg": locality_figure(rows, "optimal_ratio", "moves / exact optimum",
                                                  args.moves_min_success),
        "fig5-return.svg": training_figure(rows, logs, "episode_return", "mean episode return"),
        "fig5-success.svg": training_figure(rows, logs, "success_rate", "training success rate"),
        "fig6-repair.svg": repair_figure(rows, args.repair_min_success),
    }
    return [save(fig, args.out, name) for name, fig in figures.items()]


# --- Against the number of cubes (docs/SCALING.md) -----------------------------------------------------

def shape_family(target):
    """"line" for line:N and line, "table" for table*k: the shape family a series follows over N."""
    cut = min((i for i in (target.find(":"), target.find("*")) if i >= 0), default=len(target))
    return target[:cut]


def scale_points(rows, zero_shot):
    """Sweep rows trained at their own size (not on a size range), then zero-shot evaluations, each as one
    point (series, N, row), a series per tie rule (`eval --ties`); only series that pass the exact solver's
    size have something to scale."""
    points = [(shape_family(text(r, "target")) + ", own size · " + family_label(r), number(r, "cubes"), r)
              for r in rows if not (text(r, "target").startswith("line:") and "-" in text(r, "target"))]
    points += [(text(e, "trained_target") + ", zero-shot · " + family_label(e) +
                (", " + text(e, "ties") + " ties" if "ties" in e else ""), number(e, "cubes"), e)
               for e in zero_shot]
    scaled = {series for series, cubes, _ in points if cubes > KMAX_SOLVER_CUBES}
    return [p for p in points if p[0] in scaled]


def mean_series(points, series, column):
    """Mean of `column` per N of one series (seeds together; NaN values left out): (N list, mean list)."""
    by_n = {}
    for name, cubes, row in points:
        if name == series and column in row:
            by_n.setdefault(cubes, []).append(number(row, column))
    xs = sorted(by_n)
    means = []
    for n in xs:
        finite = [v for v in by_n[n] if math.isfinite(v)]
        means.append(sum(finite) / len(finite) if finite else NAN)
    return xs, means


def reference_series(points, family, column, total):
    """Median over one shape family's rows of a per-start reference (the bound, the planner), per N;
    per episode (times N) when `total`."""
    by_n = {}
    for name, cubes, row in points:
        if name.startswith(family) and isinstance(row.get(column), (int, float)):
            by_n.setdefault(cubes, []).append(row[column] * (cubes if total else 1))
    xs = sorted(by_n)
    return xs, [quantile(by_n[n], 0.5) for n in xs]


def scale_panel(ax, points, column, title, y_label, per_episode=False):
    """One series per scaled series name (palette in order of appearance), mean per N."""
    for k, series in enumerate(in_order_of_appearance(points, lambda p: p[0])):
        xs, ys = mean_series(points, series, column)
        if per_episode:
            ys = [y * n for n, y in zip(xs, ys)]
        ax.plot(xs, ys, "o-", color=PALETTE[k % len(PALETTE)], label=series, markersize=4)
    ax.set(title=title, xlabel="cubes N", ylabel=y_label)


def finish_scale_figure(fig, axes):
    """y from 0 (set once everything is drawn: fixing the range stops autoscaling), legend below."""
    for ax in axes:
        ax.set_ylim(bottom=0)
    return legend_below(fig, axes)


def line_references(ax, points, total):
    """The line's lower bound and planner (the family every size of the study has), dashed."""
    for column, label, colour in (("lower_bound_per_cube", "line: lower bound (mean of starts)", "#000000"),
                                  ("planner_moves_per_cube", "line: planner (mean of starts)", "#8c564b")):
        xs, ys = reference_series(points, "line", column, total)
        ax.plot(xs, ys, "--", color=colour, label=label)


def scaling_moves_figure(points):
    """Moves per cube and per episode against N, with the line's references, Sung et al. 2015's measured
    0.68·n² and the O(n²) worst case drawn as n², on log axes."""
    fig, (per_cube, total) = panels(2, "Moves against N (dashed: references; log scale)")
    scale_panel(per_cube, points, "moves_per_cube", "moves per cube", "moves per cube (successes)")
    scale_panel(total, points, "moves_per_cube", "moves per episode", "moves (successes)", per_episode=True)
    n_max = max(cubes for _, cubes, _ in points)
    step = max(1.0, (n_max - 9) / 40)
    ns = [9 + i * step for i in range(int((n_max - 9) / step + 1e-9) + 1)]
    total.plot(ns, [0.68 * n * n for n in ns], "--", color="#555555", label="Sung et al. 2015 (line, measured): 0.68·n²")
    total.plot(ns, [n * n for n in ns], "--", color="#999999", label="worst case O(n²), drawn as n²")
    line_references(per_cube, points, False)
    line_references(total, points, True)
    for ax in (per_cube, total):
        ax.set_yscale("log")  # the planner's and n²'s growth would flatten the measured series
    return legend_below(fig, [per_cube, total])


def cell(v, fmt):
    """A table cell: `v` formatted, a dash when it is not a number."""
    return "–" if not math.isfinite(v) else fmt % v


def scaling_table(points):
    """Every point (series in order of appearance, each by N) with its ratios, as markdown."""
    names = in_order_of_appearance(points, lambda p: p[0])
    md = ["| series | target | N | success | moves/cube | lower bound/cube | moves / lower bound | planner/cube |"
          " moves / planner | looped | frozen | train steps | train time |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for series, cubes, r in sorted(points, key=lambda p: (names.index(p[0]), p[1])):
        def value(key):
            return number(r, key) if key in r else NAN
        md.append(f"| {series} | {text(r, 'target')} | {cubes:g} | {cell(100 * value('success_rate'), '%.1f%%')} | "
                  f"{cell(value('moves_per_cube'), '%.2f')} | {cell(value('lower_bound_per_cube'), '%.2f')} | "
                  f"{cell(value('lower_bound_ratio'), '%.2f')} | {cell(value('planner_moves_per_cube'), '%.2f')} | "
                  f"{cell(value('planner_ratio'), '%.2f')} | {cell(value('looped_episodes'), '%.0f')} | "
                  f"{cell(value('frozen_starts'), '%.0f')} | {cell(value('steps'), '%.0f')} | "
                  f"{cell(value('train_seconds'), '%.0f s')} |")
    return "\n".join(md) + (
        "\n\nGreedy evaluation; moves per cube and the ratios over successful episodes (moves / planner on the starts\n"
        "the planner was also given); lower bound and planner per cube over all starts (env/lower_bound.hpp,\n"
        "env/planner.hpp); looped: greedy episodes ended on a repeated configuration; frozen: starts without a\n"
        "legal move, left out of the success rate. Zero-shot rows: the model of the named training target run\n"
        "unchanged on a target of another size (no train steps of their own).\n")


def scaling(args):
    """The figures against N and scaling.md into --out."""
    rows = [row for path in args.results.split(",") for row in read_rows(path)]
    zero_shot = []
    if args.zero_shot:
        directory = pathlib.Path(args.zero_shot)
        zero_shot = [read_json(str(p), "--zero-shot file") for p in sorted(directory.glob("*.json"))]
    every = scale_points(rows, zero_shot)
    if not every:
        raise InputError("no rows to draw against N (only size-range runs and no zero-shot results)")
    points = [p for p in every if p[1] <= FIGURE_CUBES]
    trained = [p for p in points if "steps" in p[2]]
    success_fig, (success,) = panels(1, "Greedy success against N")
    scale_panel(success, points, "success_rate", "greedy success", "success rate")
    rate_axis(success)
    ratios_fig, ratio_axes = panels(2, "Moves against the lower bound and the planner")
    scale_panel(ratio_axes[0], points, "lower_bound_ratio", "moves / lower bound", "moves / lower bound")
    scale_panel(ratio_axes[1], points, "planner_ratio", "moves / planner", "moves / planner (same starts)")
    figures = {"scale-success.svg": legend_below(success_fig, [success]),
               "scale-moves.svg": scaling_moves_figure(points),
               "scale-ratios.svg": finish_scale_figure(ratios_fig, ratio_axes)}
    if trained:
        cost_fig, cost_axes = panels(2, "Training cost against N")
        scale_panel(cost_axes[0], trained, "steps", "training steps", "environment steps")
        cost_axes[0].yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(thousands))
        scale_panel(cost_axes[1], trained, "train_seconds", "training wall time", "seconds (one thread)")
        figures["scale-cost.svg"] = finish_scale_figure(cost_fig, cost_axes)
    table = scaling_table(every)
    return [save(fig, args.out, name) for name, fig in figures.items()] + [write_text(args.out, "scaling.md", table)]


# --- The decentralised runtime (docs/swarm.md) ---------------------------------------------------------

def swarm_series(results):
    """`cubeswarm swarm` results as series: (shape family, voting mode[, gate]) -> {N: result}, sorted."""
    by_mode = {}
    for r in results:
        if not all(key in r for key in ("cubes", "voting", "moves_per_round")):
            raise InputError("a swarm result without cubes, voting or moves_per_round")
        mode = shape_family(r.get("target", "")) + ", " + r["voting"] + (
            " voting, gate " + json.dumps(r["gate"]) if "gate" in r else " voting")
        by_mode.setdefault(mode, {})[float(r["cubes"])] = r
    return dict(sorted(by_mode.items()))


def swarm_figure(results):
    """Moves per round, success and makespan / moves against N, a series per shape family and voting mode;
    null values (no success) are gaps."""
    if not results:
        raise InputError("no swarm results to draw")
    series = swarm_series(results)
    fig, axes = panels(3, "Decentralised runtime against N (same model, same starts)")
    for ax, key, title, y_label in zip(
            axes, ("moves_per_round", "success_rate", "makespan_ratio"),
            ("moves per round", "success", "makespan / moves"),
            ("moves per round with a move (all episodes)", "success rate", "rounds with a move / moves (successes)")):
        for k, (mode, points) in enumerate(series.items()):
            ns = sorted(points)
            ys = [float(points[n][key]) if isinstance(points[n].get(key), (int, float)) else NAN for n in ns]
            ax.plot(ns, ys, "o-", color=PALETTE[k % len(PALETTE)], label=mode, markersize=4)
        ax.set(title=title, xlabel="cubes N", ylabel=y_label)
        ax.set_ylim(bottom=0)
    rate_axis(axes[1])
    return legend_below(fig, axes)


def swarm(args):
    """swarm-parallelism.svg into --out from DIR/scale-*.json."""
    paths = sorted(pathlib.Path(args.results).glob("scale-*.json"))
    results = [read_json(str(p), "--swarm file") for p in paths]
    return [save(swarm_figure(results), args.out, "swarm-parallelism.svg")]


# --- A training run ------------------------------------------------------------------------------------

def curve_figure(log, title, selection=None):
    """Success rate, return and episode length against steps; greedy success on the validation starts
    with the update chosen (selection.json) when the run selected its model; the share of sampled moves
    that were optimal when the run imitated the exact optimum; the start distribution when the curriculum
    moved."""
    steps = log["steps"]
    validated = [(u, s, v) for u, s, v in zip(log["update"], steps, log.get("validation_success", []))
                 if math.isfinite(v)]
    shown = [("success_rate", "success rate", "fraction"),
             ("episode_return", "episode return", "return"),
             ("episode_length", "episode length", "steps")]
    if any(math.isfinite(v) for v in log.get("optimal_action_share", [])):
        shown.append(("optimal_action_share", "demonstrations: sampled moves that were optimal", "fraction"))
    curriculum = any(v < 1 for v in log.get("start_random_share", []))
    fig, axes = panels(len(shown) + bool(validated) + curriculum, title)
    if validated:
        ax = axes[len(shown)]
        ax.plot([s for _, s, _ in validated], [v for _, _, v in validated], color=PALETTE[0], marker=".",
                label="validation")
        chosen = [(s, v) for u, s, v in validated if selection and u == selection.get("selected_update")]
        if chosen:
            ax.plot([s for s, _ in chosen], [v for _, v in chosen], color=PALETTE[1], marker="o", linestyle="none",
                    label=f"chosen: update {selection['selected_update']}")
        ax.set(title="validation starts: greedy success", ylabel="fraction")
        steps_axis(ax)
        rate_axis(ax)
    for ax, (column, panel_title, y_label) in zip(axes, shown):
        ax.plot(steps, log[column], color=PALETTE[0])
        ax.set(title=panel_title, ylabel=y_label)
        steps_axis(ax)
        if y_label == "fraction":
            rate_axis(ax)
        elif column == "episode_length":
            ax.set_ylim(bottom=0)
    if curriculum:
        ax = axes[-1]
        ax.plot(steps, log["start_random_share"], color=PALETTE[0], label="random growth")
        levels = sorted((int(name[len("start_share_m"):]), name) for name in log if name.startswith("start_share_m"))
        for k, (m, name) in enumerate(levels):
            if any(v > 0 for v in log[name]):
                ax.plot(steps, log[name], color=PALETTE[(k + 1) % len(PALETTE)], label=f"m = {m}")
        ax.set(title="start distribution (share of episodes)", ylabel="share")
        steps_axis(ax)
        rate_axis(ax)
    return legend_below(fig, axes)


def curve(args):
    """RUN/curve.svg for every RUN."""
    written = []
    for run in args.runs:
        log = read_metrics(os.path.join(run, "metrics.csv"))
        for column in ("steps", "success_rate", "episode_return", "episode_length"):
            if column not in log:
                raise InputError(f"{run}/metrics.csv has no column {column}")
        config = read_json(os.path.join(run, "config.json"), "the run's config")
        selection_path = os.path.join(run, "selection.json")
        selection = read_json(selection_path, "the run's model selection") if os.path.exists(selection_path) else None
        written.append(save(curve_figure(log, "cubeswarm training: " + str(config.get("target", run)), selection), run,
                            "curve.svg"))
    return written


def differing_settings(configs):
    """For each config, its settings that not every config shares (seed first), as "key value" strings: the
    labels that tell runs of one comparison apart. Nested settings (the model) count as one value; a
    setting a config lacks (unwritten: its default) shows as "–"."""
    keys = sorted({key for config in configs for key in config}, key=lambda k: (k != "seed", k))
    differing = [k for k in keys if len({json.dumps(c.get(k), sort_keys=True) for c in configs}) > 1]
    def shown(value):
        return "–" if value is None else json.dumps(value) if isinstance(value, (dict, list)) else str(value)
    return [", ".join(f"{k} {shown(c.get(k))}" for k in differing) for c in configs]


def comparison_figure(logs, labels, title):
    """Runs side by side against steps: greedy success on the validation starts (runs that selected) and
    the share of random-growth starts the sampled policy solved in training, a series per run."""
    shown = [("validation_success", "validation starts: greedy success"),
             ("random_growth_success", "random-growth starts solved in training (sampled)")]
    fig, axes = panels(len(shown), title)
    for ax, (column, panel_title) in zip(axes, shown):
        for k, (log, label) in enumerate(zip(logs, labels)):
            points = [(s, v) for s, v in zip(log["steps"], log.get(column, [])) if math.isfinite(v)]
            ax.plot([s for s, _ in points], [v for _, v in points], color=PALETTE[k % len(PALETTE)],
                    marker="." if column == "validation_success" else None, label=label)  # in the legend even without points
        ax.set(title=panel_title, ylabel="fraction")
        steps_axis(ax)
        rate_axis(ax)
    return legend_below(fig, axes, labels)


def compare(args):
    """--out/NAME.svg comparing the runs."""
    if len(args.runs) < 2:
        raise InputError("compare needs two or more runs")
    if "/" in args.name or not args.name:
        raise InputError(f"--name {args.name!r}: a file name without folders")
    logs, configs = [], []
    for run in args.runs:
        log = read_metrics(os.path.join(run, "metrics.csv"))
        if "steps" not in log:
            raise InputError(f"{run}/metrics.csv has no column steps")
        logs.append(log)
        configs.append(read_json(os.path.join(run, "config.json"), "the run's config"))
    labels = differing_settings(configs)
    labels = [label or run for label, run in zip(labels, args.runs)]  # identical settings: the directory
    targets = sorted({str(c.get("target")) for c in configs})
    return [save(comparison_figure(logs, labels, "cubeswarm training: " + ", ".join(targets)), args.out,
                 args.name + ".svg")]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="plot_figures.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("study", help="Fig. 4, 5, 6 from a sweep's results.json")
    p.add_argument("--results", required=True, help="results.json written by cubeswarm sweep")
    p.add_argument("--runs", help="the sweep's --out holding the run directories (default: the folder of --results)")
    p.add_argument("--out", required=True, help="where the figures go")
    p.add_argument("--moves-min-success", type=float, default=0.8,
                   help="Fig. 4 shows moves only for runs at least this successful (the paper's 0.8)")
    p.add_argument("--repair-min-success", type=float, default=0.99,
                   help="Fig. 6 shows runs repairing at least this share of the starts (the paper's 0.99)")
    p.set_defaults(draw=study)
    p = commands.add_parser("scaling", help="the figures against N and scaling.md")
    p.add_argument("--results", required=True, help="results.json files of sweeps, comma-separated")
    p.add_argument("--zero-shot", help="a folder of `cubeswarm eval --out` files (*.json) of models run on other sizes")
    p.add_argument("--out", required=True, help="where the figures go")
    p.set_defaults(draw=scaling)
    p = commands.add_parser("swarm", help="the decentralised runtime against N")
    p.add_argument("--results", required=True, help="a folder of `cubeswarm swarm` results scale-*.json")
    p.add_argument("--out", required=True, help="where the figure goes")
    p.set_defaults(draw=swarm)
    p = commands.add_parser("curve", help="RUN/curve.svg from RUN/metrics.csv")
    p.add_argument("runs", nargs="+", metavar="RUN", help="a training run's directory (cubeswarm train --out)")
    p.set_defaults(draw=curve)
    p = commands.add_parser("compare", help="runs side by side: validation and random-growth success against steps")
    p.add_argument("runs", nargs="+", metavar="RUN", help="training runs' directories (cubeswarm train --out)")
    p.add_argument("--out", required=True, help="where the figure goes")
    p.add_argument("--name", default="compare", help="the figure's file name without .svg")
    p.set_defaults(draw=compare)
    args = parser.parse_args(argv)
    try:
        written = args.draw(args)
    except InputError as e:
        sys.exit(f"plot_figures.py {args.command}: error: {e}")
    print(json.dumps({"written": written}, ensure_ascii=False))


if __name__ == "__main__":
    main()
