"""scripts/plot_zero_shot.py on small synthetic eval files (ctest label "plot"): the table of means it
prints, the figure it writes, and its errors (no file written then)."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = str(pathlib.Path(__file__).resolve().parents[2] / "scripts" / "plot_zero_shot.py")


def run_script(*arguments):
    return subprocess.run([sys.executable, SCRIPT, *arguments], capture_output=True, text=True)


class PlotZeroShot(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def eval_file(self, name, cubes, success):
        path = os.path.join(self.dir.name, name)
        with open(path, "w") as f:
            json.dump({"cubes": cubes, "success_rate": success, "results": []}, f)
        return path

    def test_means_per_group_and_size(self):
        for seed, (at50, at100) in enumerate([(0.9, 0.5), (0.7, 0.3)]):
            self.eval_file(f"a-s{seed}-line50.json", 50, at50)
            self.eval_file(f"a-s{seed}-line100.json", 100, at100)
        self.eval_file("b-s0-line50.json", 50, 0.6)
        out = os.path.join(self.dir.name, "success.svg")
        result = run_script(out, f"first={self.dir.name}/a-*.json", f"second={self.dir.name}/b-*.json")
        self.assertEqual(result.returncode, 0, result.stderr)
        lines = result.stdout.strip().splitlines()
        self.assertEqual(lines[0], "| group | N = 50 | N = 100 |")
        self.assertEqual(lines[2], "| first | 80.0% (2) | 40.0% (2) |")
        self.assertEqual(lines[3], "| second | 60.0% (1) | – |")
        with open(out) as f:
            svg = f.read()
        self.assertIn("first", svg)
        self.assertIn("second", svg)

    def test_bad_input_says_what_and_writes_nothing(self):
        out = os.path.join(self.dir.name, "never.svg")
        missing = run_script(out, f"none={self.dir.name}/missing-*.json")
        self.assertNotEqual(missing.returncode, 0)
        self.assertIn("no file matches", missing.stderr)
        not_eval = os.path.join(self.dir.name, "other.json")
        with open(not_eval, "w") as f:
            json.dump({"rows": []}, f)
        wrong = run_script(out, f"x={not_eval}")
        self.assertIn("is not an eval result", wrong.stderr)
        usage = run_script(out, "no-equals-sign")
        self.assertNotEqual(usage.returncode, 0)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
