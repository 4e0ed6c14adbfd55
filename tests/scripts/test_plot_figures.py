"""scripts/plot_figures.py on small synthetic results tables (ctest label "plot"): the files it writes, the
series and labels in them, where quartiles are drawn, where the legends sit, and its errors."""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = pathlib.Path(__file__).resolve().parents[2] / "scripts"
SCRIPT = str(SCRIPTS / "plot_figures.py")
sys.path.insert(0, str(SCRIPTS))
import plot_figures as pf  # noqa: E402

from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.container import ErrorbarContainer  # noqa: E402


def run_script(*arguments, python=(sys.executable,)):
    return subprocess.run([*python, SCRIPT, *arguments], capture_output=True, text=True)


def study_row(target, family, kernel, channels, radius, seed, success, moves):
    """A results row as `cubeswarm sweep` writes it (the columns the figures read)."""
    return {"target": target, "family": family, "kernel": kernel, "channels": channels, "variant": "exact",
            "radius": radius, "seed": seed, "success_rate": success, "moves_per_cube": moves,
            "optimal_ratio": moves / 1.5, "repair_success_m1": 1.0, "repair_moves_m1": 1.0 + seed,
            "repair_optimal_moves_m1": 1.0, "repair_success_m3": 1.0, "repair_moves_m3": 3.0,
            "repair_optimal_moves_m3": 2.5}


def write_metrics(path, updates, offset):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("update,steps,episode_return,success_rate,episode_length\n")
        for u in range(updates):
            f.write(f"{u + 1},{2048 * (u + 1)},{u + offset},{min(1, 0.2 * u)},{30 - u}\n")


def legend_overlaps_a_panel(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(renderer)
    return any(legend.overlaps(ax.get_window_extent(renderer)) for ax in fig.axes)


def line_labelled(ax, label):
    (line,) = [line for line in ax.get_lines() if line.get_label() == label]
    return line


class Quantiles(unittest.TestCase):
    def test_numpys_linear_interpolation_over_finite_values(self):
        self.assertEqual(pf.quantile([4, 1, 3, 2], 0.25), 1.75)
        self.assertEqual(pf.quantile([1, float("nan"), 3], 0.5), 2)
        self.assertTrue(math.isnan(pf.quantile([float("nan")], 0.5)))
        self.assertEqual(pf.quartiles({2: [1, 3], 1: [5, float("nan")]})["count"], [1, 2])


class StudyFigures(unittest.TestCase):
    """Two targets; cnn 3×3 at radius 1 with three seeds (success 0.5, 0.7, 0.9) and at radius 2 with one;
    mr 5×5 with two seeds whose logs have different lengths (4 and 6 updates)."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        self.rows = []
        for target in ("line", "chair"):
            for seed, (success, moves) in enumerate([(0.5, 2), (0.7, 3), (0.9, 4)]):
                self.rows.append(study_row(target, "cnn", 3, "1-8-32", 1, seed, success, moves))
            self.rows.append(study_row(target, "cnn", 3, "1-8-8-32", 2, 0, 0.95, 1.8))
            for seed in (0, 1):
                self.rows.append(study_row(target, "mr", 5, "1-8-32", 2, seed, 1.0, 1.2 + 0.1 * seed))
        self.logs = []
        for row in self.rows:
            updates = 6 if row["family"] == "mr" and row["seed"] == 1 else 4
            write_metrics(os.path.join(pf.run_dir(str(self.root), row), "metrics.csv"), updates, row["seed"])
            self.logs.append(pf.read_metrics(os.path.join(pf.run_dir(str(self.root), row), "metrics.csv")))
        self.results = self.root / "results.json"
        self.results.write_text(json.dumps({"rows": self.rows}))

    def tearDown(self):
        self.tmp.cleanup()

    def test_writes_every_chart_with_its_series_and_lists_them(self):
        out = self.root / "figures"
        r = run_script("study", "--results", str(self.results), "--out", str(out))
        self.assertEqual(r.returncode, 0, r.stderr)
        names = ["fig4-success.svg", "fig4-moves.svg", "fig4-optimal-ratio.svg", "fig5-return.svg",
                 "fig5-success.svg", "fig6-repair.svg"]
        self.assertEqual(json.loads(r.stdout)["written"], [str(out / n) for n in names])
        svg = {n: (out / n).read_text() for n in names}
        for name in names[:3]:
            self.assertIn("cnn 3×3", svg[name])
            self.assertIn("mr 5×5", svg[name])
        self.assertIn("paper, best model (mr 5×5, r = 4)", svg["fig4-moves.svg"])
        self.assertIn("success rate ≥ 80%", svg["fig4-moves.svg"])
        for label in ("cnn3-1-8-32", "cnn3-1-8-8-32", "mr5-1-8-32"):
            self.assertIn(label, svg["fig5-return.svg"])
        self.assertIn("exact optimum (same starts)", svg["fig6-repair.svg"])
        self.assertIn("m (the moves that perturbed it)", svg["fig6-repair.svg"])

    def test_the_same_input_gives_the_same_file(self):
        first = pf.save(pf.repair_figure(self.rows, 0.99), self.tmp.name, "a.svg")
        second = pf.save(pf.repair_figure(self.rows, 0.99), self.tmp.name, "b.svg")
        self.assertEqual(pathlib.Path(first).read_bytes(), pathlib.Path(second).read_bytes())

    def test_moves_only_for_successful_runs(self):
        ax = pf.locality_figure(self.rows, "moves_per_cube", "moves per cube", 0.8).axes[0]
        cnn = line_labelled(ax, "cnn 3×3")
        # radius 1: the single run at >= 80% (4 moves); radius 2: the one-seed model (1.8 moves)
        self.assertEqual(list(cnn.get_ydata()), [4, 1.8])
        self.assertEqual(list(line_labelled(ax, "paper, best model (mr 5×5, r = 4)").get_ydata()), [1.89])

    def test_whiskers_only_where_two_or_more_seeds(self):
        ax = pf.locality_figure(self.rows, "success_rate", "success rate", 0).axes[0]
        whiskers = [c for c in ax.containers if isinstance(c, ErrorbarContainer)]
        # cnn 3×3: three seeds at radius 1, one at radius 2; mr 5×5: two seeds at radius 2
        segments = [c.lines[2][0].get_segments() for c in whiskers]
        self.assertEqual([len(s) for s in segments], [1, 1])
        dodge = 0.04
        self.assertAlmostEqual(segments[0][0][0][0], 1 - dodge)
        low, high = segments[0][0][0][1], segments[0][0][1][1]
        self.assertAlmostEqual(low, 0.6)
        self.assertAlmostEqual(high, 0.8)

    def test_a_band_only_where_two_or_more_seeds_logged_the_step(self):
        ax = pf.training_figure(self.rows, self.logs, "episode_return", "return").axes[0]
        bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
        # cnn3-1-8-32 (three seeds) and mr5-1-8-32 (two) have bands, cnn3-1-8-8-32 (one seed) none
        self.assertEqual(len(bands), 2)
        # mr 5×5's second seed logged two more updates: its band stops where the first seed's log ends.
        mr_band_x = max(v[0] for path in bands[1].get_paths() for v in path.vertices)
        self.assertEqual(mr_band_x, 4 * 2048)
        self.assertEqual(max(line_labelled(ax, "mr5-1-8-32").get_xdata()), 6 * 2048)

    def test_legends_sit_outside_the_panels(self):
        for fig in (pf.locality_figure(self.rows, "moves_per_cube", "moves", 0.8),
                    pf.training_figure(self.rows, self.logs, "success_rate", "success"),
                    pf.repair_figure(self.rows, 0.99)):
            self.assertEqual(len(fig.legends), 1)
            self.assertFalse(legend_overlaps_a_panel(fig))

    def test_the_legend_lists_models_in_their_order_also_when_the_first_panel_lacks_one(self):
        for row in self.rows:
            if row["target"] == "line" and row["channels"] == "1-8-8-32":
                row["repair_success_m1"] = row["repair_success_m3"] = 0.5  # below 99%: not in the line's panel
        legend = pf.repair_figure(self.rows, 0.99).legends[0]
        self.assertEqual([t.get_text() for t in legend.get_texts()],
                         ["cnn3-1-8-32", "cnn3-1-8-8-32", "mr5-1-8-32", "exact optimum (same starts)",
                          "m (the moves that perturbed it)"])

    def test_a_row_without_a_column_is_an_error_and_nothing_is_written(self):
        del self.rows[1]["radius"]
        self.results.write_text(json.dumps({"rows": self.rows}))
        out = self.root / "never"
        r = run_script("study", "--results", str(self.results), "--out", str(out))
        self.assertEqual(r.returncode, 1)
        self.assertIn('results row lacks the column "radius"', r.stderr)
        self.assertFalse(out.exists())

    def test_without_matplotlib_it_says_to_run_setup_and_writes_nothing(self):
        out = self.root / "never"
        without = ("-c", "import runpy, sys; sys.modules['matplotlib'] = None; sys.argv = sys.argv[1:]; "
                   "runpy.run_path(sys.argv[0], run_name='__main__')")
        r = run_script("study", "--results", str(self.results), "--out", str(out), python=(sys.executable, *without))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("matplotlib is missing", r.stderr)
        self.assertIn("run scripts/setup", r.stderr)
        self.assertFalse(out.exists())


class ScalingFigures(unittest.TestCase):
    """Own-size rows of one shape family form a series (with the 9-cube rows of the small study), a range
    model's zero-shot evaluations another; series that never leave N <= 11 and the range run's own row
    are left out; the table lists every point with its ratios."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)
        rows = [dict(study_row("line", "cnn", 3, "1-8-32", 1, seed, 0.5 + 0.2 * seed, 2 + seed), cubes=9)
                for seed in range(3)]
        rows.append(dict(rows[0], family="rot"))  # a second family only at N = 9
        for n in (16, 25):
            rows.append(dict(rows[0], target=f"line:{n}", cubes=n, success_rate=0.8, moves_per_cube=0.5 * n,
                             lower_bound_ratio=1.25, planner_ratio=0.75, lower_bound_per_cube=0.4 * n, steps=1000 * n))
        self.range_row = dict(rows[-1], target="line:9-25")
        rows.append(self.range_row)
        (self.root / "results.json").write_text(json.dumps({"rows": rows}))
        (self.root / "zero-shot").mkdir()
        for n in (50, 100):
            (self.root / "zero-shot" / f"line{n}.json").write_text(json.dumps(
                {"trained_target": "line:9-25", "target": f"line:{n}", "cubes": n, "family": "mr", "kernel": 5,
                 "variant": "exact", "success_rate": 0.6, "moves_per_cube": 0.3 * n, "lower_bound_ratio": 1.5,
                 "planner_ratio": 0.9}))
        # The same model with another tie rule: its own series.
        (self.root / "zero-shot" / "line100-stale.json").write_text(json.dumps(
            dict(json.loads((self.root / "zero-shot" / "line100.json").read_text()), ties="stale", success_rate=0.7)))

    def tearDown(self):
        self.tmp.cleanup()

    def test_series_against_n_and_the_table(self):
        out = self.root / "scale"
        r = run_script("scaling", "--results", str(self.root / "results.json"), "--zero-shot",
                       str(self.root / "zero-shot"), "--out", str(out))
        self.assertEqual(r.returncode, 0, r.stderr)
        names = ["scale-success.svg", "scale-moves.svg", "scale-ratios.svg", "scale-cost.svg", "scaling.md"]
        self.assertEqual(json.loads(r.stdout)["written"], [str(out / n) for n in names])
        md = (out / "scaling.md").read_text()
        self.assertEqual(md.count("| line, own size · cnn 3×3 |"), 5, md)  # 3 seeds at 9, then 16 and 25
        self.assertEqual(md.count("| line:9-25, zero-shot · mr 5×5 |"), 2, md)
        self.assertEqual(md.count("| line:9-25, zero-shot · mr 5×5, stale ties |"), 1, md)
        self.assertNotIn("rot 3×3", md)  # a series only at N <= 11
        self.assertNotIn("| line:9-25 |", md)  # the range run's own row
        self.assertIn("| line:25 | 25 | 80.0% | 12.50 | 10.00 | 1.25 |", md)
        moves = (out / "scale-moves.svg").read_text()
        for label in ("0.68·n²", "line: lower bound", "line, own size · cnn 3×3", "line:9-25, zero-shot · mr 5×5"):
            self.assertIn(label, moves)

    def test_nothing_to_draw_is_an_error(self):
        (self.root / "range.json").write_text(json.dumps({"rows": [self.range_row]}))
        r = run_script("scaling", "--results", str(self.root / "range.json"), "--out", str(self.root / "never"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("no rows to draw against N", r.stderr)
        self.assertFalse((self.root / "never").exists())


class SwarmFigures(unittest.TestCase):
    def test_families_and_voting_modes_apart_with_gaps_at_null(self):
        results = [{"target": f"line:{n}", "cubes": n, "voting": voting,
                    "moves_per_round": 2.5 if voting == "local" else 1.0, "success_rate": 0.5, "makespan_ratio": None}
                   for n in (16, 36) for voting in ("local", "global")]
        # a table*2 point at 36 cubes does not overwrite the line's
        results.append({"target": "table*2", "cubes": 36, "voting": "local", "moves_per_round": 1.5,
                        "success_rate": 0.0, "makespan_ratio": None, "gate": 2.0})
        fig = pf.swarm_figure(results)
        moves, _, makespan = fig.axes
        self.assertEqual([line.get_label() for line in moves.get_lines()],
                         ["line, global voting", "line, local voting", "table, local voting, gate 2.0"])
        self.assertEqual(list(line_labelled(moves, "line, local voting").get_ydata()), [2.5, 2.5])
        self.assertTrue(all(math.isnan(y) for y in line_labelled(makespan, "line, local voting").get_ydata()))
        self.assertFalse(legend_overlaps_a_panel(fig))
        with self.assertRaises(pf.InputError):
            pf.swarm_figure([{"cubes": 9}])
        with self.assertRaises(pf.InputError):
            pf.swarm_figure([])


class TrainingCurve(unittest.TestCase):
    def test_curriculum_and_demonstration_panels_when_the_run_had_them(self):
        with tempfile.TemporaryDirectory() as run:
            with open(os.path.join(run, "metrics.csv"), "w") as f:
                f.write("update,steps,success_rate,episode_return,episode_length,optimal_action_share,"
                        "start_random_share,start_share_m1,start_share_m2,start_share_m64\n"
                        "1,2048,0.2,-1,30,0.5,0.8,0.2,0,0\n2,4096,0.6,0.5,20,0.7,0.6,0.3,0.1,0\n")
            with open(os.path.join(run, "config.json"), "w") as f:
                json.dump({"target": "chair"}, f)
            r = run_script("curve", run)
            self.assertEqual(r.returncode, 0, r.stderr)
            svg = pathlib.Path(run, "curve.svg").read_text()
        for text in ("cubeswarm training: chair", "success rate", "episode return", "episode length",
                     "demonstrations", "start distribution", "random growth", "m = 1", "m = 2"):
            self.assertIn(text, svg)
        self.assertNotIn("m = 64", svg)  # never drawn from


class Comparison(unittest.TestCase):
    """Three runs: seeds 0 and 1 with target_kl, seed 0 without it (unwritten); validation every 2 updates."""

    def write_run(self, root, name, config, validations):
        run = os.path.join(root, name)
        os.makedirs(run)
        with open(os.path.join(run, "metrics.csv"), "w") as f:
            f.write("update,steps,validation_success,random_growth_success\n")
            for u, v in enumerate(validations, start=1):
                f.write(f"{u},{2048 * u},{v},{0.25 * u}\n")
        with open(os.path.join(run, "config.json"), "w") as f:
            json.dump(config, f)
        return run

    def test_labels_name_the_settings_that_differ_and_every_run_is_drawn(self):
        self.assertEqual(pf.differing_settings([{"seed": 0, "target": "line:25", "target_kl": 0.02},
                                                {"seed": 1, "target": "line:25", "target_kl": 0.02},
                                                {"seed": 0, "target": "line:25"}]),
                         ["seed 0, target_kl 0.02", "seed 1, target_kl 0.02", "seed 0, target_kl –"])
        self.assertEqual(pf.differing_settings([{"seed": 3, "model": {"kernel": 3}}, {"seed": 3, "model": {"kernel": 5}}]),
                         ['model {"kernel": 3}', 'model {"kernel": 5}'])
        with tempfile.TemporaryDirectory() as root:
            runs = [self.write_run(root, "a", {"seed": 0, "target": "line:25", "target_kl": 0.02}, ["nan", 0.5, "nan", 0.9]),
                    self.write_run(root, "b", {"seed": 1, "target": "line:25", "target_kl": 0.02}, ["nan", 0.0, "nan", 0.1]),
                    self.write_run(root, "c", {"seed": 0, "target": "line:25"}, ["nan", 0.2, "nan", 0.3])]
            logs = [pf.read_metrics(os.path.join(run, "metrics.csv")) for run in runs]
            fig = pf.comparison_figure(logs, ["seed 0", "seed 1", "seed 0 off"], "t")
            validation, random_growth = fig.axes[:2]
            self.assertEqual(list(line_labelled(validation, "seed 1").get_ydata()), [0.0, 0.1])  # NaN rows skipped
            self.assertEqual(list(line_labelled(validation, "seed 1").get_xdata()), [4096, 8192])
            self.assertEqual(list(line_labelled(random_growth, "seed 0 off").get_ydata()), [0.25, 0.5, 0.75, 1.0])
            self.assertFalse(legend_overlaps_a_panel(fig))
            r = run_script("compare", "--out", root, "--name", "seeds", *runs)
            self.assertEqual(r.returncode, 0, r.stderr)
            svg = pathlib.Path(root, "seeds.svg").read_text()
            for text in ("cubeswarm training: line:25", "seed 1, target_kl 0.02", "seed 0, target_kl –",
                         "validation starts: greedy success"):
                self.assertIn(text, svg)
            r = run_script("compare", "--out", root, runs[0])
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("two or more runs", r.stderr)
            r = run_script("compare", "--out", root, runs[0], os.path.join(root, "missing"))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("missing/metrics.csv", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(root, "compare.svg")))


if __name__ == "__main__":
    unittest.main()
