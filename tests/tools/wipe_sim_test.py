#!/usr/bin/env python3
"""Tests of `wipe sim`: a plan executed closed loop on the simulated LWR4 through the bus —
swept coverage, the pressing force, a 5 cm push that halts the phase and the stroke resuming —
the log.csv and JSON contracts, teaching by hand, and one line on stderr, a non-zero exit and no
output file for bad input.

  wipe_sim_test.py WIPE_BINARY
"""
import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

WIPE = None
DATA = pathlib.Path(__file__).parent / "data"
DEMO = DATA / "elliptic_stroke.csv"
TABLE = DATA / "arm_table.json"
TABLE_CUP = DATA / "arm_table_cup.json"
LOG_COLUMNS = ["t", "x_des", "y_des", "x_meas", "y_meas", "phase", "brake", "placement", "force_n"]


def run(*args):
    return subprocess.run([WIPE, *args], capture_output=True, text=True, timeout=600)


def last_json(result):
    return json.loads(result.stdout.strip().splitlines()[-1])


def read_log(path):
    with open(path) as file:
        rows = list(csv.DictReader(file))
    return [{k: float(v) for k, v in row.items()} for row in rows]


def disc_union_coverage(log, width, depth, radius, pressing_n, step=0.004):
    """A reference for the swept coverage of a plain width x depth table at the origin: the
    samples of a square grid within `radius` of a logged tool point pressing with `pressing_n`
    or more (discs at the 1 kHz samples, no segments between them)."""
    columns, rows = round(width / step), round(depth / step)
    covered = set()
    reach = int(radius / step) + 1
    for row in log:
        if row["force_n"] < pressing_n or row["force_n"] <= 0.0:
            continue
        x, y = row["x_meas"], row["y_meas"]
        c0, r0 = int(x / step), int(y / step)
        for r in range(max(0, r0 - reach), min(rows, r0 + reach + 1)):
            for c in range(max(0, c0 - reach), min(columns, c0 + reach + 1)):
                if ((c + 0.5) * step - x) ** 2 + ((r + 0.5) * step - y) ** 2 <= radius ** 2:
                    covered.add((r, c))
    return len(covered) / (columns * rows)


class SimClosedLoop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.primitive = cls.path("primitive.json")
        learned = run("learn", "--demo", str(DEMO), "--out", cls.primitive)
        assert learned.returncode == 0, learned.stderr
        cls.plans = {}
        # The closed-loop figure here is the hull swept along the measured path (issue 18 makes
        # it the tool's own): 0.98, since layouts with a quarter less overlap and a third less
        # spill (issue 17's cells by centre) leave the 0.5 m table's edges less margin for the
        # tracking error (the plain plan covers 0.9965 of the real table, judged by plan_judge).
        cls.hull = 0.98
        # What the tool really swept (its 2 cm disc along the measured path) on plans made
        # with the stroke's hull: the elliptic stroke's loop leaves its middle unwiped. A floor
        # against regressions until the planner plans with the swept footprint (issue 18).
        cls.swept = {"plain": 0.55, "cup": 0.80}  # plans made with the hull
        for name, table in (("plain", TABLE), ("cup", TABLE_CUP)):
            for model in ("hull", "swept"):
                out = cls.path(f"plan_{name}_{model}.json")
                # No time budget: each search ends on its own target (0.1 to 2.3 s here), so
                # the plan is the seed's on any machine, however busy.
                planned = run("plan", "--region", str(table), "--primitive", cls.primitive,
                              "--seed", "1", "--out", out, "--footprint", model,
                              "--budget-ms", "0")
                assert planned.returncode == 0, planned.stderr
                cls.plans[name if model == "hull" else f"{name}_swept"] = out

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def path(cls, name):
        return os.path.join(cls.directory.name, name)

    def assert_force_held(self, summary):
        # Issue 18: over every sample in contact, transits included, the RMS error within 5 %
        # of the 10 N set-point and the mean within 2 % (0.26 to 0.31 N and 10.01 N measured).
        self.assertLessEqual(summary["force_rms_err_contact_n"], 0.5)
        self.assertAlmostEqual(summary["force_mean_contact_n"], 10.0, delta=0.2)
        self.assertLessEqual(summary["force_rms_err_n"], summary["force_rms_err_contact_n"] + 0.1)

    def sim(self, plan, *extra, log="log.csv"):
        out = self.path(log)
        result = run("sim", "--primitive", self.primitive, "--plan", plan, "--out", out, *extra)
        self.assertEqual(result.returncode, 0, result.stderr)
        return last_json(result), read_log(out)

    def test_a_plan_is_wiped_with_the_force_and_the_contracts_hold(self):
        summary, log = self.sim(self.plans["plain"])
        for key in ("swept_coverage", "hull_coverage", "missed_area_m2", "tool_radius_m",
                    "force_mean_n", "force_rms_err_n", "duration_s", "phase_advance_during_push"):
            self.assertIn(key, summary)
        self.assertTrue(summary["completed"])
        self.assertGreaterEqual(summary["hull_coverage"], self.hull)
        self.assertGreaterEqual(summary["swept_coverage"], self.swept["plain"])
        self.assertEqual(summary["tool_radius_m"], 0.02)  # the plan gives none: the default
        # The table is 0.5 m x 0.26 m, all of it wipeable.
        self.assertAlmostEqual(summary["missed_area_m2"],
                               (1.0 - summary["swept_coverage"]) * 0.5 * 0.26, delta=1e-6)
        self.assert_force_held(summary)
        self.assertIsNone(summary["phase_advance_during_push"])
        self.assertEqual(summary["bus_crc_errors"] + summary["bus_lost"], 0)
        self.assertEqual(list(log[0].keys())[:len(LOG_COLUMNS)], LOG_COLUMNS)
        # 1 kHz, from t = 0 to the end.
        self.assertAlmostEqual(log[1]["t"] - log[0]["t"], 0.001, places=6)
        self.assertAlmostEqual(log[-1]["t"], summary["duration_s"] + 0.5, delta=0.01)
        # Every copy is wiped, in order.
        placements = [int(row["placement"]) for row in log]
        self.assertEqual(placements, sorted(placements))
        self.assertEqual(max(placements) + 1, summary["copies"])
        # Same inputs, same run.
        again = run("sim", "--primitive", self.primitive, "--plan", self.plans["plain"])
        self.assertEqual(last_json(again)["swept_coverage"], summary["swept_coverage"])

    def test_the_swept_coverage_is_the_tools_disc_along_the_measured_path(self):
        figures = {}
        for radius in (0.01, 0.02, 0.03):
            summary, log = self.sim(self.plans["plain"], "--tool-radius", str(radius),
                                    "--out-map", self.path("map.json"), log=f"r{radius}.csv")
            self.assertEqual(summary["tool_radius_m"], radius)
            reference = disc_union_coverage(log, 0.5, 0.26, radius, 0.2 * 10.0)
            self.assertAlmostEqual(summary["swept_coverage"], reference, delta=0.01)
            with open(self.path("map.json")) as file:
                wiped = json.load(file)
            cells = "".join(wiped["rows"])
            self.assertEqual(set(cells) - {"0", "1", "2"}, set())
            self.assertAlmostEqual(cells.count("1") / (cells.count("1") + cells.count("2")),
                                   summary["swept_coverage"], places=9)
            figures[radius] = summary
        # A wider tool sweeps more; the hull model does not depend on it.
        self.assertLess(figures[0.01]["swept_coverage"], figures[0.02]["swept_coverage"])
        self.assertLess(figures[0.02]["swept_coverage"], figures[0.03]["swept_coverage"])
        self.assertEqual(figures[0.01]["hull_coverage"], figures[0.03]["hull_coverage"])

    def test_planned_with_the_swept_footprint_a_2cm_tool_wipes_the_table(self):
        # The tool's disc along the stroke, its path kept on the table and 2.5 cm clear of the
        # cup: 99 % of each table really swept in one pass (0.997 and 0.994 measured).
        for name in ("plain_swept", "cup_swept"):
            summary, log = self.sim(self.plans[name], log=f"{name}.csv")
            self.assertTrue(summary["completed"], name)
            # The force over every sample in contact, transits included, from the log: the
            # same samples (up to the log's rounding) as the JSON's.
            contact = [row["force_n"] for row in log if row["force_n"] > 0.0 and row["state"] < 2]
            self.assertEqual(len(contact), summary["contact_samples"])
            rms = (sum((f - 10.0) ** 2 for f in contact) / len(contact)) ** 0.5
            self.assertAlmostEqual(rms, summary["force_rms_err_contact_n"], delta=1e-3)
            self.assertAlmostEqual(sum(contact) / len(contact), summary["force_mean_contact_n"],
                                   delta=1e-3)
            self.assertEqual(summary["tool_radius_m"], 0.02)  # the plan's tool
            self.assertGreaterEqual(summary["swept_coverage"], 0.99, name)
            self.assert_force_held(summary)
            # The estimate the force loop closes on (log's force_est_n) follows the table's push.
            felt = [(row["force_n"], row["force_est_n"]) for row in log
                    if row["force_n"] > 0.0 and row["state"] < 2]
            estimate_rms = (sum((f - e) ** 2 for f, e in felt) / len(felt)) ** 0.5
            self.assertLess(estimate_rms, 0.5, name)
        with open(self.plans["cup_swept"]) as file:
            plan = json.load(file)
        # Beside the cup: the band of the plan's clearance is not judged, and the pressing
        # tool's disc, copies and transits, kept off the cup (2 mm at the closest, measured).
        self.assertEqual(plan["keep_out_clearance_m"], 0.01)
        self.assertEqual(summary["keep_out_band_m"], 0.01)
        self.assertGreater(summary["keep_out_closest_m"], 0.0)
        self.assertEqual(plan["footprint_model"], "swept")
        self.assertEqual(plan["tool"], {"shape": "disc", "radius_m": 0.02})
        self.assertEqual(plan["tracking_margin_m"], 0.005)
        self.assertEqual(len(plan["swept_path"]), 128)

    def test_a_rewipe_plans_what_the_wipe_missed_and_wipes_it(self):
        # The hull plan leaves the elliptic loop's middle unwiped (0.59 of the table swept by a
        # 2 cm tool); the re-wipe plans the missed cells with the swept footprint, the rest of the
        # table free to cover, and wipes them from where the tool is.
        summary, log = self.sim(self.plans["plain"], "--rewipe", "--rewipe-footprint", "swept",
                                "--out-map", self.path("rewiped.json"), log="rewipe.csv")
        self.assertTrue(summary["completed"])
        self.assertTrue(summary["rewipe_completed"])
        self.assertGreater(summary["rewipe_copies"], 0)
        self.assertGreater(summary["rewipe_cells_to_wipe"], 0)
        self.assertGreaterEqual(summary["rewipe_swept_coverage"], 0.999)
        self.assertLess(summary["swept_coverage"], 0.7)  # the first pass's own, as before
        self.assertAlmostEqual(summary["rewipe_missed_area_m2"],
                               (1.0 - summary["rewipe_swept_coverage"]) * 0.5 * 0.26, delta=1e-6)
        self.assertLessEqual(summary["rewipe_force_rms_err_contact_n"], 1.0)
        # log.csv: a pass column, 1 then 2; each pass's coverage recomputed from its rows.
        self.assertEqual(list(log[0].keys())[-1], "pass")
        passes = [int(row["pass"]) for row in log]
        self.assertEqual(passes, sorted(passes))
        self.assertEqual(set(passes), {1, 2})
        first = [row for row in log if row["pass"] == 1]
        self.assertAlmostEqual(disc_union_coverage(first, 0.5, 0.26, 0.02, 2.0),
                               summary["swept_coverage"], delta=0.01)
        self.assertAlmostEqual(disc_union_coverage(log, 0.5, 0.26, 0.02, 2.0),
                               summary["rewipe_swept_coverage"], delta=0.01)
        with open(self.path("rewiped.json")) as file:
            self.assertEqual(json.load(file)["passes"], 2)
        # wipe plan --wiped: a map with nothing missed leaves nothing to re-wipe (exit 1, one
        # line); a map that is not one is refused.
        with open(self.path("rewiped.json")) as file:
            clean = json.load(file)
        clean["rows"] = [row.replace("2", "1") for row in clean["rows"]]
        with open(self.path("clean.json"), "w") as file:
            json.dump(clean, file)
        for wiped, message in (("clean.json", "nothing to re-wipe"),
                               ("primitive.json", "not a wiped map")):
            refused = run("plan", "--region", str(TABLE), "--primitive", self.primitive,
                          "--wiped", self.path(wiped), "--out", self.path("never.json"))
            self.assertEqual(refused.returncode, 1, wiped)
            self.assertIn(message, refused.stderr)
            self.assertEqual(len(refused.stderr.strip().splitlines()), 1)
            self.assertFalse(os.path.exists(self.path("never.json")))

    def test_a_rewipe_beside_a_cup_reaches_what_the_wipe_missed(self):
        # The swept plan round the cup (0.997 swept in one pass): its misses — the scallops
        # between copies, the corners — planned with copies down to 0.3 of the stroke and
        # wiped, the tool still kept off the cup: 99.9 % over both passes (0.9997 measured).
        summary, _ = self.sim(self.plans["cup_swept"], "--rewipe", log="cup_rewipe.csv")
        self.assertTrue(summary["rewipe_completed"])
        self.assertGreater(summary["rewipe_copies"], 0)
        self.assertGreaterEqual(summary["swept_coverage"], 0.99)
        self.assertGreaterEqual(summary["rewipe_swept_coverage"], 0.999)
        self.assertGreater(summary["keep_out_closest_m"], 0.0)
        self.assertAlmostEqual(summary["rewipe_plan"]["copies"], summary["rewipe_copies"])

    def test_a_table_with_a_keep_out(self):
        summary, _ = self.sim(self.plans["cup"], log="cup.csv")
        self.assertTrue(summary["completed"])
        self.assert_force_held(summary)  # routed transits round the cup included
        self.assertGreaterEqual(summary["hull_coverage"], self.hull)
        self.assertGreaterEqual(summary["swept_coverage"], self.swept["cup"])

    def test_a_five_centimetre_push_halts_the_phase_and_the_stroke_resumes(self):
        quiet_summary, quiet = self.sim(self.plans["plain"], log="quiet.csv")
        # Push in the middle of a stroke, for 1 s.
        strokes = [row for row in quiet if row["t"] > 4.0 and row["phase"] > 0.2]
        t0 = round(strokes[0]["t"], 3)
        summary, log = self.sim(self.plans["plain"], "--push", f"{t0},{t0 + 1.0},0.05,0",
                                log="push.csv")
        self.assertTrue(summary["completed"])
        self.assertLessEqual(summary["phase_advance_during_push"], 0.01)
        self.assertGreaterEqual(summary["phase_advance_during_push"], 0.0)
        # The tool was really pulled away: 4 cm or more from the set-point.
        held = [row for row in log if t0 + 0.3 <= row["t"] < t0 + 1.0]
        worst = min(((r["x_des"] - r["x_meas"]) ** 2 + (r["y_des"] - r["y_meas"]) ** 2) ** 0.5
                    for r in held)
        self.assertGreater(worst, 0.03)
        # After the release the phase moves on within half a second, and every copy is wiped.
        at = {round(row["t"], 3): row for row in log}
        before = at[round(t0 + 1.0, 3)]
        after = at[round(t0 + 1.5, 3)]
        moved = (after["placement"] - before["placement"]) + (after["phase"] - before["phase"])
        self.assertGreater(moved, 0.1)
        self.assertGreaterEqual(summary["hull_coverage"], self.hull)
        self.assertGreater(summary["duration_s"], quiet_summary["duration_s"])

    def test_a_resume_wipes_the_copies_left_as_the_whole_plan_wipes_them(self):
        full, full_log = self.sim(self.plans["plain"], log="full.csv")
        copies = full["copies"]
        first = copies // 2
        summary, log = self.sim(self.plans["plain"], "--resume-from", str(first),
                                log="resumed.csv")
        self.assertTrue(summary["completed"])
        self.assertEqual(summary["first_copy"], first)
        self.assertEqual(summary["copies"], copies)
        self.assertEqual(summary["periods"], copies - first)  # one period per copy left
        placements = [int(row["placement"]) for row in log]
        self.assertEqual(placements, sorted(placements))
        self.assertEqual((min(placements), max(placements)), (first, copies - 1))
        self.assert_force_held(summary)
        # The same copies under the same H: each stroke set-point of the resumed run lies on
        # the full run's path of that copy (within the filter's lag; the first copy left starts
        # from rest where the full run carried the set-point over from the copy before).
        stroke = 1  # ExecutionState::stroke
        for copy in range(first + 1, copies):
            reference = [(r["x_des"], r["y_des"]) for r in full_log
                         if int(r["placement"]) == copy and int(r["state"]) == stroke]
            resumed = [(r["x_des"], r["y_des"]) for r in log
                       if int(r["placement"]) == copy and int(r["state"]) == stroke]
            self.assertTrue(reference and resumed)
            farthest = max(min(math.hypot(x - u, y - v) for u, v in reference[::5])
                           for x, y in resumed[::25])
            self.assertLess(farthest, 0.01, f"copy {copy}")
        # What the resumed run swept is a part of what the whole plan sweeps.
        self.assertGreater(summary["swept_coverage"], 0.2)
        self.assertLess(summary["swept_coverage"], full["swept_coverage"])
        for bad in ("-1", str(copies), "1.5", "x"):
            with self.subTest(resume_from=bad):
                result = run("sim", "--primitive", self.primitive, "--plan", self.plans["plain"],
                             "--resume-from", bad)
                self.assertEqual(result.returncode, 2, result.stderr)
                self.assertIn("--resume-from", result.stderr.strip().splitlines()[0])


class SimSurfaces(unittest.TestCase):
    """Issue 20: a table inclined by 30 degrees wiped with the force and coverage bounds of the
    horizontal table (SimClosedLoop's), the arm's weight along the surface compensated so the
    tool neither slides down it nor presses harder going up. (A vertical surface does not hold
    the force bounds yet: 0.97-1.46 N RMS, docs/arm-control.md.)"""

    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.primitive = os.path.join(cls.directory.name, "primitive.json")
        assert run("learn", "--demo", str(DEMO), "--out", cls.primitive).returncode == 0

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def plan(self, name, *arguments):
        out = os.path.join(self.directory.name, name)
        planned = run("plan", "--region", str(TABLE), "--primitive", self.primitive, "--seed",
                      "1", "--out", out, "--footprint", "swept", "--budget-ms", "0", *arguments)
        self.assertEqual(planned.returncode, 0, planned.stderr)
        return out

    def wipe(self, plan, *arguments):
        log = os.path.join(self.directory.name, "log.csv")
        result = run("sim", "--primitive", self.primitive, "--plan", plan, "--out", log,
                     *arguments)
        self.assertEqual(result.returncode, 0, result.stderr)
        return last_json(result), read_log(log)

    def assert_wiped_as_a_horizontal_table(self, summary, log):
        self.assertTrue(summary["completed"])
        self.assertGreaterEqual(summary["swept_coverage"], 0.99)
        self.assertGreaterEqual(summary["hull_coverage"], 0.98)
        SimClosedLoop.assert_force_held(self, summary)
        # Along the surface the arm's weight is the law's to carry (g(q) of the model): over
        # the strokes in contact the tool lags its set-point by the stroke's speed, not by a
        # sag down the slope: the mean lag in plane y (up the slope) within 2 mm.
        pressing = [r for r in log if r["force_n"] > 2.0 and r["state"] == 1]
        lag_y = sum(r["y_des"] - r["y_meas"] for r in pressing) / len(pressing)
        self.assertLess(abs(lag_y), 0.002)

    def test_a_table_inclined_by_30_degrees(self):
        # Rising away from the arm; the plan made for a horizontal table, centred in the arm's
        # band (wipe sim --table-normal).
        plan = self.plan("plain.json")
        flat, flat_log = self.wipe(plan)
        self.assert_wiped_as_a_horizontal_table(flat, flat_log)
        tilt = math.radians(30.0)
        summary, log = self.wipe(plan, "--table-normal",
                                 f"{-math.sin(tilt)},0,{math.cos(tilt)}")
        self.assert_wiped_as_a_horizontal_table(summary, log)
        self.assertEqual(summary["copies"], flat["copies"])
        # The same plan, the same set-points in the plane: tilting the table changes the arm's
        # motion, not the stroke.
        self.assertAlmostEqual(summary["duration_s"], flat["duration_s"], delta=0.05)

    def test_a_vertical_surface_planned_for_the_arm_is_wiped_where_it_was_planned(self):
        # A window 0.7 m in front of the base, facing it, 0.25 m to 0.51 m up: planned with the
        # arm's reach on it (wipe plan --arm lwr4 --table-normal), wiped there (plan.json's
        # arm.table_normal), with the horizontal table's force and coverage bounds, the tool
        # pressing on the window (height_m is along the normal, base -x, within 5 mm).
        plan = self.plan("window.json", "--arm", "lwr4", "--table-origin", "0.7,0.25,0.25",
                         "--table-normal", "-1,0,0")
        with open(plan) as file:
            arm = json.load(file)["arm"]
        self.assertEqual(arm["table_origin"], [0.7, 0.25, 0.25])
        self.assertEqual(arm["table_normal"], [-1.0, 0.0, 0.0])
        summary, log = self.wipe(plan)
        self.assert_wiped_as_a_horizontal_table(summary, log)
        pressing = [r for r in log if r["force_n"] > 2.0]
        self.assertLess(max(abs(r["height_m"]) for r in pressing), 0.005)

    def test_a_surface_beyond_the_arm_is_refused(self):
        plan = self.plan("plain.json")
        for normal, status, words in (("0,0,0", 2, "--table-normal"),
                                      ("1,0,x", 2, "--table-normal"),
                                      ("1,0,0", 1, "reach")):  # facing away from the arm
            with self.subTest(normal=normal):
                result = run("sim", "--primitive", self.primitive, "--plan", plan,
                             "--table-normal", normal)
                self.assertEqual(result.returncode, status, result.stderr)
                lines = result.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, result.stderr)
                self.assertIn(words, lines[0])
        refused = run("plan", "--region", str(TABLE), "--primitive", self.primitive, "--out",
                      os.path.join(self.directory.name, "never.json"), "--table-normal",
                      "0,0,1")
        self.assertEqual(refused.returncode, 2)
        self.assertIn("--table-normal needs --arm lwr4", refused.stderr)


class SimDuration(unittest.TestCase):
    def test_the_plans_duration_is_what_the_wipe_takes(self):
        # metrics.duration_s of wipe plan (the periods, the transits at their speed, the
        # filter's crossings) against the time the simulated arm takes to wipe the plan, from
        # the plan's start, on the shipped tables: within 2 % (0.4 % measured; issue 20 asks 5).
        with tempfile.TemporaryDirectory() as directory:
            primitive = os.path.join(directory, "primitive.json")
            self.assertEqual(run("learn", "--demo", str(DEMO), "--out", primitive).returncode, 0)
            for table in (TABLE, TABLE_CUP):
                with self.subTest(table=table.name):
                    plan = os.path.join(directory, "plan.json")
                    planned = run("plan", "--region", str(table), "--primitive", primitive,
                                  "--out", plan, "--seed", "1", "--budget-ms", "0", "--start",
                                  "0.05,0.05")
                    self.assertEqual(planned.returncode, 0, planned.stderr)
                    estimate = last_json(planned)["duration_s"]
                    wiped = run("sim", "--primitive", primitive, "--plan", plan)
                    self.assertEqual(wiped.returncode, 0, wiped.stderr)
                    summary = last_json(wiped)
                    self.assertTrue(summary["completed"])
                    self.assertAlmostEqual(estimate, summary["duration_s"],
                                           delta=0.02 * summary["duration_s"])


class SimTeach(unittest.TestCase):
    def test_teaching_by_hand_learns_what_the_demonstration_shows(self):
        with tempfile.TemporaryDirectory() as directory:
            taught = os.path.join(directory, "taught.json")
            direct = os.path.join(directory, "direct.json")
            result = run("sim", "--teach", str(DEMO), "--out-primitive", taught)
            self.assertEqual(result.returncode, 0, result.stderr)
            summary = last_json(result)
            self.assertLess(summary["teach_rms_error_m"], 0.02)
            self.assertEqual(run("learn", "--demo", str(DEMO), "--out", direct).returncode, 0)
            with open(taught) as file:
                a = json.load(file)
            with open(direct) as file:
                b = json.load(file)
            self.assertEqual(a["format"], b["format"])
            self.assertEqual(sorted(a.keys() - {"taught_on"}), sorted(b.keys()))
            self.assertAlmostEqual(a["period_s"], b["period_s"], delta=0.02 * b["period_s"])

            def extent(primitive, axis):
                values = [point[axis] for point in primitive["hull"]]
                return max(values) - min(values)

            for axis in (0, 1):
                self.assertAlmostEqual(extent(a, axis), extent(b, axis),
                                       delta=0.1 * extent(b, axis))


    def test_one_stroke_guided_by_hand_is_learnt_as_that_period(self):
        # The paper's teaching (§II) on the simulated arm: the hand guides it once round a
        # 24 cm x 10 cm ellipse in 1.4 s. The board learns what the arm did: the arm lags the
        # hand (teach_rms_error_m) and comes to rest up to 0.1 s after it, so the period lies
        # between the hand's and that (7 %); the shape is the ellipse's within 1 cm.
        with tempfile.TemporaryDirectory() as directory:
            taught = os.path.join(directory, "taught.json")
            result = run("sim", "--teach", str(DATA / "one_stroke.csv"), "--out-primitive", taught)
            self.assertEqual(result.returncode, 0, result.stderr)
            summary = last_json(result)
            self.assertEqual(summary["cycles_found"], 1)
            self.assertGreaterEqual(summary["period_s"], 1.4)
            self.assertLessEqual(summary["period_s"], 1.4 * 1.07)
            with open(taught) as file:
                primitive = json.load(file)
            self.assertTrue(primitive["one_stroke"])
            self.assertLess(primitive["closure_gap_m"], 0.015)
            for axis, size in ((1, 0.24), (2, 0.10)):
                values = [row[axis] for row in primitive["cycle"]]
                self.assertAlmostEqual(max(values) - min(values), size, delta=0.01)
            # Refused as the host refuses it: half a circle does not return to its start.
            result = run("sim", "--teach", str(DATA / "open_stroke.csv"), "--out-primitive",
                         os.path.join(directory, "open.json"))
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("open_stroke", result.stderr)


class SimErrors(unittest.TestCase):
    def test_bad_input_gives_one_line_a_non_zero_exit_and_no_file(self):
        with tempfile.TemporaryDirectory() as directory:
            primitive = os.path.join(directory, "p.json")
            self.assertEqual(run("learn", "--demo", str(DEMO), "--out", primitive).returncode, 0)
            far = os.path.join(directory, "far.json")
            planned = run("plan", "--region", str(DATA / "table_plain.json"), "--primitive",
                          primitive, "--out", far)
            self.assertEqual(planned.returncode, 0, planned.stderr)
            log = os.path.join(directory, "log.csv")
            cases = [
                (["--primitive", primitive, "--plan", far, "--out", log], 1, "reach"),
                (["--primitive", primitive, "--plan", os.path.join(directory, "none.json"),
                  "--out", log], 1, "none.json"),
                (["--primitive", primitive, "--plan", primitive, "--out", log], 1, "not a plan"),
                (["--primitive", far, "--plan", far, "--out", log], 1, "not a primitive"),
                (["--primitive", primitive, "--plan", far, "--push", "1,0.5,0.05,0"], 2, "--push"),
                (["--primitive", primitive, "--plan", far, "--push", "1,2,x,0"], 2, "--push"),
                (["--primitive", primitive, "--plan", far, "--force", "-1"], 2, "--force"),
                (["--teach", str(DATA / "nan_value.csv"), "--out-primitive", log], 1, "NaN"),
                (["--teach", str(DEMO)], 2, "out-primitive"),
                (["--primitive", primitive], 2, "plan"),
            ]
            for arguments, status, words in cases:
                with self.subTest(arguments=arguments):
                    result = run("sim", *arguments)
                    self.assertEqual(result.returncode, status, result.stderr)
                    lines = result.stderr.strip().splitlines()
                    self.assertIn(words, lines[0])
                    if status == 1:
                        self.assertEqual(len(lines), 1, result.stderr)
                    self.assertFalse(os.path.exists(log))


if __name__ == "__main__":
    WIPE = sys.argv.pop(1)
    unittest.main()
