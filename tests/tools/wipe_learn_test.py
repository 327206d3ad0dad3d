#!/usr/bin/env python3
"""Tests of `wipe learn`: the primitive.json contract on real and synthetic recordings, and one
line on stderr, a non-zero exit and no output file for every kind of bad input.

  wipe_learn_test.py WIPE_BINARY SHARED_DATA_DIR
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

WIPE = None
SHARED = None
DATA = pathlib.Path(__file__).parent / "data"


def run(*args):
    return subprocess.run([WIPE, "learn", *args], capture_output=True, text=True, timeout=120)


def cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


class LearnContract(unittest.TestCase):
    def learn(self, demo, *extra):
        with tempfile.TemporaryDirectory() as directory:
            out = os.path.join(directory, "primitive.json")
            result = run("--demo", str(demo), "--out", out, *extra)
            self.assertEqual(result.returncode, 0, result.stderr)
            summary = json.loads(result.stdout.strip().splitlines()[-1])
            with open(out) as file:
                primitive = json.load(file)
        return summary, primitive

    def check_primitive(self, primitive, kernels):
        for key in ("period_s", "kernels", "cycles_found", "nrms", "hull", "cycle", "model",
                    "parameters"):
            self.assertIn(key, primitive)
        self.assertEqual(primitive["kernels"], kernels)
        self.assertGreaterEqual(len(primitive["cycle"]), 100)
        self.assertEqual(len(primitive["cycle"]), len(primitive["model"]))
        for row_cycle, row_model in zip(primitive["cycle"], primitive["model"]):
            self.assertEqual(len(row_cycle), 3)
            self.assertEqual(row_cycle[0], row_model[0])  # the same phases
        phases = [row[0] for row in primitive["cycle"]]
        self.assertTrue(all(0 <= p < 1 for p in phases))
        self.assertTrue(all(b > a for a, b in zip(phases, phases[1:])))
        for axis in ("x", "y"):
            self.assertEqual(len(primitive["parameters"][axis]), kernels)
            for kernel in primitive["parameters"][axis]:
                self.assertEqual(set(kernel), {"w", "c", "h"})
        hull = primitive["hull"]
        self.assertGreaterEqual(len(hull), 3)
        for i in range(len(hull)):  # convex, counter-clockwise
            self.assertGreater(cross(hull[i], hull[(i + 1) % len(hull)], hull[(i + 2) % len(hull)]), 0)
        for _, x, y in primitive["model"]:  # holds every listed point of the model period
            for i in range(len(hull)):
                a, b = hull[i], hull[(i + 1) % len(hull)]
                outside = -cross(a, b, (x, y)) / math.dist(a, b)
                self.assertLessEqual(outside, 1e-12)
        # nrms is what the file's own cycle and model say it is (worse axis).
        worst = 0.0
        for axis in (1, 2):
            values = [row[axis] for row in primitive["cycle"]]
            errors = [m[axis] - c[axis] for m, c in zip(primitive["model"], primitive["cycle"])]
            rms = math.sqrt(sum(e * e for e in errors) / len(errors))
            worst = max(worst, rms / (max(values) - min(values)))
        self.assertAlmostEqual(primitive["nrms"], worst, delta=1e-9 + 1e-6 * worst)

    def test_synthetic_stroke(self):
        summary, primitive = self.learn(DATA / "synthetic_stroke.csv")
        self.check_primitive(primitive, 25)
        self.assertAlmostEqual(summary["period_s"], 1.0, delta=0.005)
        self.assertGreaterEqual(summary["cycles_found"], 2)
        self.assertLessEqual(summary["nrms"], 0.005)
        # The extracted cycle is the synthetic stroke (shifted in phase at most, and centred).
        xs = [row[1] for row in primitive["cycle"]]
        # x = 0.10·cos 2πt + 0.02·cos 6πt spans 0.12 − (−0.1185) (minimum at cos 2πt ≈ −0.96).
        expected = max(0.10 * math.cos(2 * math.pi * t / 1000) + 0.02 * math.cos(6 * math.pi * t / 1000)
                       for t in range(1000)) - min(0.10 * math.cos(2 * math.pi * t / 1000) +
                                                    0.02 * math.cos(6 * math.pi * t / 1000)
                                                    for t in range(1000))
        self.assertAlmostEqual(max(xs) - min(xs), expected, delta=0.002)

    def test_one_demonstrated_stroke(self):
        # The paper's teaching (§II): the arm guided once round a 24 cm x 10 cm ellipse in
        # 1.4 s, still 0.3 s before and after, ending 6 mm off its start. That period, closed.
        summary, primitive = self.learn(DATA / "one_stroke.csv")
        self.check_primitive(primitive, 25)
        self.assertEqual(summary["cycles_found"], 1)
        self.assertTrue(primitive["one_stroke"])
        # The rests trimmed where the hand starts and stops: within a 100 Hz grid step either end.
        self.assertAlmostEqual(summary["period_s"], 1.4, delta=0.02)
        self.assertAlmostEqual(primitive["closure_gap_m"], 0.006, delta=0.002)
        self.assertEqual(primitive["periodicity"], 0.0)
        xs = [row[1] for row in primitive["cycle"]]
        ys = [row[2] for row in primitive["cycle"]]
        self.assertAlmostEqual(max(xs) - min(xs), 0.24, delta=0.005)
        self.assertAlmostEqual(max(ys) - min(ys), 0.10, delta=0.005)
        # A demonstration of several cycles says it was not one stroke.
        _, several = self.learn(DATA / "synthetic_stroke.csv")
        self.assertFalse(several["one_stroke"])

    def test_robot_recording(self):
        demo = pathlib.Path(SHARED) / "robot_wipe_circles.csv"
        if not demo.exists():
            self.skipTest(f"{demo} not found")
        summary, primitive = self.learn(demo)
        self.check_primitive(primitive, 25)
        self.assertAlmostEqual(summary["period_s"], 2.5, delta=0.15)
        self.assertGreaterEqual(summary["cycles_found"], 3)
        self.assertLessEqual(summary["nrms"], 0.01)

    def test_human_recording_with_ten_kernels(self):
        demo = pathlib.Path(SHARED) / "human_wipe_circles.csv"
        if not demo.exists():
            self.skipTest(f"{demo} not found")
        summary, primitive = self.learn(demo, "--kernels", "10")
        self.check_primitive(primitive, 10)
        self.assertAlmostEqual(summary["period_s"], 0.45, delta=0.03)
        self.assertGreaterEqual(summary["cycles_found"], 7)


class LearnRefusals(unittest.TestCase):
    def refuse(self, args, expected_status, text):
        with tempfile.TemporaryDirectory() as directory:
            out = os.path.join(directory, "primitive.json")
            result = run(*args, "--out", out)
            self.assertEqual(result.returncode, expected_status, result.stderr)
            self.assertEqual(len(result.stderr.strip().splitlines()[:1]), 1)
            self.assertIn(text, result.stderr.strip().splitlines()[0])
            self.assertEqual(os.listdir(directory), [])  # no output, no leftover

    def test_bad_recordings(self):
        cases = {
            "one_cycle.csv": "partial_cycle",  # 1.19 periods of a circle
            "open_stroke.csv": "open_stroke",  # half a circle
            "nan_value.csv": "non_finite_input",
            "repeated_time.csv": "non_increasing_time",
            "constant.csv": "constant_signal",
            "no_y_column.csv": "no column 'y'",
            "not_a_number.csv": "is not a number",
        }
        for name, text in cases.items():
            with self.subTest(name=name):
                self.refuse(["--demo", str(DATA / name)], 1, text)

    def test_control_characters_in_the_input_are_quoted_escaped_on_one_line(self):
        # A carriage return inside a number (a file saved on another system, cut mid-line) and
        # an escape byte: the message quotes the field escaped, one line, no raw control byte.
        with tempfile.TemporaryDirectory() as directory:
            demo = pathlib.Path(directory) / "carriage_return.csv"
            demo.write_bytes(b"t,x,y\n0,0.1\r5,0\n0.01,\x1b0,0\n")
            result = subprocess.run([WIPE, "learn", "--demo", str(demo), "--out",
                                     str(pathlib.Path(directory) / "p.json")],
                                    capture_output=True, timeout=120)
            self.assertEqual(result.returncode, 1)
            message = result.stderr.rstrip(b"\n")
            self.assertNotIn(b"\n", message)
            self.assertTrue(all(0x20 <= b <= 0x7E for b in message), message)
            self.assertIn(b"'0.1\\r5' in column 'x' is not a number", message)

    def test_missing_file(self):
        self.refuse(["--demo", str(DATA / "no_such_file.csv")], 1, "cannot read")

    def test_usage_errors(self):
        self.refuse(["--demo", str(DATA / "synthetic_stroke.csv"), "--kernels", "0"], 2,
                    "--kernels must be an integer from 1 to 64")
        self.refuse(["--demo", str(DATA / "synthetic_stroke.csv"), "--kernels", "65"], 2,
                    "--kernels")
        self.refuse(["--demo", str(DATA / "synthetic_stroke.csv"), "--speed", "2"], 2,
                    "unknown option '--speed'")
        self.refuse([], 2, "missing --demo")


if __name__ == "__main__":
    WIPE, SHARED = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"])
