#!/usr/bin/env python3
"""Tests of `wipe demo`: the whole pipeline on the shipped demonstration and table ends with the
summary on stdout, summary.json whose figures hold (the swept coverage, the force, the push
halting the phase) and the three figures as PNG files; bad input gives one line on stderr, a
non-zero exit and no output directory.

  wipe_demo_test.py WIPE_BINARY
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

WIPE = None
PNG = b"\x89PNG\r\n\x1a\n"


def run(*args):
    return subprocess.run([WIPE, "demo", *args], capture_output=True, text=True, timeout=900)


class Demo(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.directory.name, "demo")

    def tearDown(self):
        self.directory.cleanup()

    def test_the_pipeline_ends_with_the_summary_and_the_figures(self):
        result = run("--out", self.out)
        self.assertEqual(result.returncode, 0, result.stderr)
        for words in ("period", "nRMS", "coverage", "overlap", "spill", "path", "swept coverage",
                      "force", "phase advance during the 1 s push"):
            self.assertIn(words, result.stdout)
        with open(os.path.join(self.out, "summary.json")) as file:
            summary = json.load(file)
        self.assertAlmostEqual(summary["period_s"], 1.3, delta=0.1)  # the stroke's ~1.3 s turn
        self.assertLess(summary["nrms"], 0.05)
        self.assertGreaterEqual(summary["copies"], 3)
        self.assertGreaterEqual(summary["hull_coverage"], 0.97)
        # The 2 cm tool along the measured path, planned with its disc swept along the stroke
        # (issue 18): 99 % of the table really wiped in one pass (0.998 measured).
        self.assertGreaterEqual(summary["swept_coverage"], 0.99)
        self.assertEqual(summary["tool_radius_m"], 0.02)
        self.assertAlmostEqual(summary["force_mean_n"], 10.0, delta=1.0)
        self.assertLess(summary["phase_advance_during_push"], 0.1)
        self.assertEqual(summary["stop_phase_advance_sawtooth"], 0.0)
        self.assertGreater(summary["stop_phase_advance_ijspeert"], 0.05)
        zigzag = summary["zigzag"]
        self.assertAlmostEqual(zigzag["period_s"], 1.6, delta=0.1)  # the zigzag's ~1.6 s period
        self.assertGreaterEqual(zigzag["hull_coverage"], 0.97)
        self.assertGreaterEqual(zigzag["swept_coverage"], 0.99)  # 0.997 measured
        self.assertAlmostEqual(zigzag["force_mean_n"], 10.0, delta=1.0)
        for name in ("stroke.png", "coverage.png", "round.png", "zigzag.png", "push.png",
                     "oscillator.png", "wiped_round.png", "wiped_zigzag.png"):
            with open(os.path.join(self.out, name), "rb") as file:
                self.assertEqual(file.read(8), PNG, name)
        self.assertFalse(os.path.exists(self.out + ".partial"))
        # Again into the same directory: an earlier demo's output is replaced.
        again = run("--out", self.out, "--figures", "off")
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.out, "push.png")))

    def test_bad_input_leaves_nothing(self):
        missing = run("--out", self.out, "--demo", os.path.join(self.directory.name, "none.csv"))
        self.assertEqual(missing.returncode, 1)
        self.assertEqual(len(missing.stderr.strip().splitlines()), 1, missing.stderr)
        self.assertFalse(os.path.exists(self.out))
        usage = run("--out", self.out, "--figures", "maybe")
        self.assertEqual(usage.returncode, 2)
        self.assertIn("--figures", usage.stderr.splitlines()[0])
        self.assertFalse(os.path.exists(self.out))
        with open(self.out, "w") as file:
            file.write("someone's file\n")
        taken = run("--out", self.out)
        self.assertEqual(taken.returncode, 1)
        with open(self.out) as file:
            self.assertEqual(file.read(), "someone's file\n")


class Oscillator(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.directory.cleanup()

    def oscillator(self, *args):
        return subprocess.run([WIPE, "oscillator", "--out", self.directory.name, *args],
                              capture_output=True, text=True, timeout=60)

    def test_the_limit_cycle_and_the_full_stop(self):
        result = self.oscillator("--period", "1.5", "--stop", "3.4,4.4")
        self.assertEqual(result.returncode, 0, result.stderr)
        summary = json.loads(result.stdout.strip().splitlines()[-1])
        # Eq. (4): e = inf gives no phase step at all. Eq. (2) only stops u; Eq. (1) moves z on.
        self.assertEqual(summary["phase_advance_in_stop_sawtooth"], 0.0)
        self.assertGreater(summary["phase_advance_in_stop_ijspeert"], 0.05)
        with open(os.path.join(self.directory.name, "limit_cycle.csv")) as file:
            rows = list(csv.DictReader(file))
        for run in ("inside", "outside"):
            energies = [float(r["energy"]) for r in rows if r["run"] == run]
            self.assertGreater(abs(energies[0] - 0.5), 0.3)  # E0 = 0.5: started off the cycle
            self.assertAlmostEqual(energies[-1], 0.5, delta=0.01)  # and converged onto it
        with open(os.path.join(self.directory.name, "braking.csv")) as file:
            rows = list(csv.DictReader(file))
        stopped = [float(r["phase_sawtooth"]) for r in rows if r["stop"] == "1"]
        self.assertEqual(min(stopped), max(stopped))
        free = [float(r["phase_sawtooth"]) for r in rows if float(r["t"]) < 1.0]
        advance = sum((b - a) % 1.0 for a, b in zip(free, free[1:]))  # across the wrap
        self.assertAlmostEqual(advance, 0.999 / 1.5, delta=0.01)  # a turn takes the 1.5 s period

    def test_bad_options_write_nothing(self):
        result = self.oscillator("--stop", "2,1")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(os.listdir(self.directory.name), [])
        missing = subprocess.run([WIPE, "oscillator", "--out",
                                  os.path.join(self.directory.name, "none")],
                                 capture_output=True, text=True, timeout=60)
        self.assertEqual(missing.returncode, 1)
        self.assertEqual(len(missing.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    WIPE = sys.argv.pop(1)
    unittest.main()
