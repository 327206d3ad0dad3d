#!/usr/bin/env python3
"""Tests of `wipe plan`: the plan.json contract, the plan judged on the real geometry by
plan_judge (true coverage, keep-outs untouched by copies and transitions), reproducibility, and
one line on stderr, a non-zero exit and no output file for every kind of bad input.

  wipe_plan_test.py WIPE_BINARY PLAN_JUDGE_BINARY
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
JUDGE = None
DATA = pathlib.Path(__file__).parent / "data"
PLAIN = DATA / "table_plain.json"
VASE_LAPTOP = DATA / "table_vase_laptop.json"


def run(*args):
    return subprocess.run([WIPE, *args], capture_output=True, text=True, timeout=300)


class PlanContract(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.primitive = os.path.join(cls.directory.name, "primitive.json")
        learned = run("learn", "--demo", str(DATA / "elliptic_stroke.csv"), "--out", cls.primitive)
        assert learned.returncode == 0, learned.stderr
        with open(cls.primitive) as file:
            cls.taught_period_s = json.load(file)["period_s"]

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    def plan(self, region, *extra, name="plan.json"):
        out = os.path.join(self.directory.name, name)
        result = run("plan", "--region", str(region), "--primitive", self.primitive, "--out", out,
                     *extra)
        self.assertEqual(result.returncode, 0, result.stderr)
        summary = json.loads(result.stdout.strip().splitlines()[-1])
        with open(out) as file:
            plan = json.load(file)
        return summary, plan, out

    def judge(self, path):
        result = subprocess.run([JUDGE, "--plan", path], capture_output=True, text=True,
                                timeout=300)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_contract_and_true_coverage_on_the_plain_table(self):
        summary, plan, path = self.plan(PLAIN, "--seed", "3")
        for key in ("coverage", "overlap", "spill", "err", "path_length_m", "iterations",
                    "time_ms"):
            self.assertIn(key, plan["metrics"])
            self.assertEqual(summary[key], plan["metrics"][key])
        self.assertEqual(plan["region"], json.loads(PLAIN.read_text()))
        self.assertGreaterEqual(len(plan["placements"]), 20)
        for placement in plan["placements"]:
            for key in ("x", "y", "theta", "scale", "hull", "via"):
                self.assertIn(key, placement)
            self.assertGreaterEqual(placement["scale"], 0.9 - 1e-6)
            self.assertLessEqual(placement["scale"], 1.3 + 1e-6)
            self.assertGreaterEqual(len(placement["hull"]), 3)
            # H of Eq. (7) maps the stroke's phase-0 point (the anchor) to (x, y).
            (a, b_neg, tx), (b, a2, ty) = placement["h"]
            ax, ay = plan["anchor"]
            self.assertAlmostEqual(a * ax + b_neg * ay + tx, placement["x"], places=5)
            self.assertAlmostEqual(b * ax + a2 * ay + ty, placement["y"], places=5)
        self.assertTrue(plan["metrics"]["reached_target"])
        verdict = self.judge(path)
        self.assertGreaterEqual(verdict["true_coverage"], 0.995)
        self.assertLessEqual(plan["metrics"]["overlap"], 0.30)
        # The path length is the sum of the straight transitions (no keep-outs here), each from
        # where the last stroke was entered (and so ended) to where the next is entered.
        length = 0.0
        previous = None
        for placement in plan["placements"]:
            self.assertEqual(placement["via"], [])
            if previous is not None:
                length += ((placement["entry"][0] - previous[0]) ** 2 +
                           (placement["entry"][1] - previous[1]) ** 2) ** 0.5
            previous = placement["entry"]
        self.assertAlmostEqual(length, plan["metrics"]["path_length_m"], places=4)
        self.assertLess(plan["metrics"]["path_length_m"], plan["metrics"]["anchor_path_length_m"])
        self.assertEqual(verdict["entries_off_hull"], 0)
        # The duration: its parts add up; no waypoints and no --start, so no transits; each
        # copy one period, the crossings between them each at least nothing and at most the
        # jump at the filter's 0.5 m/s plus its 6 m/s² ramp (their lengths sum to path_length_m).
        m = plan["metrics"]
        self.assertAlmostEqual(m["duration_s"], m["duration_strokes_s"] + m["duration_transits_s"]
                               + m["duration_crossings_s"], places=9)
        self.assertEqual(m["duration_transits_s"], 0.0)
        period = m["duration_strokes_s"] / m["copies"]
        self.assertGreaterEqual(period, self.taught_period_s - 1e-9)
        self.assertGreater(m["duration_crossings_s"], 0.0)
        self.assertLess(m["duration_crossings_s"],
                        m["path_length_m"] / 0.5 + (m["copies"] - 1) * 0.5 / 6.0)

    def test_keep_outs_are_never_touched_and_the_start_is_honoured(self):
        summary, plan, path = self.plan(VASE_LAPTOP, "--start", "0.05,0.75", "--end", "1.1,0.05",
                                        name="vase.json")
        self.assertAlmostEqual(plan["start"][0], 0.05, places=6)
        self.assertAlmostEqual(plan["start"][1], 0.75, places=6)
        self.assertAlmostEqual(plan["end"][0], 1.1, places=6)
        self.assertAlmostEqual(plan["end"][1], 0.05, places=6)
        verdict = self.judge(path)  # transitions between entries and to the end included
        self.assertEqual(verdict["keep_out_copies"], 0)
        self.assertEqual(verdict["keep_out_transitions"], 0)
        self.assertEqual(verdict["entries_off_hull"], 0)
        self.assertTrue(summary["reached_target"])
        self.assertGreaterEqual(summary["required_coverage"], 0.995)

    def test_same_seed_same_plan_other_seed_other_plan(self):
        _, first, _ = self.plan(PLAIN, "--seed", "9", "--iterations", "100000", name="a.json")
        _, again, _ = self.plan(PLAIN, "--seed", "9", "--iterations", "100000", name="b.json")
        _, other, _ = self.plan(PLAIN, "--seed", "10", "--iterations", "100000", name="c.json")
        self.assertEqual(first["placements"], again["placements"])
        self.assertNotEqual(first["placements"], other["placements"])

    def test_time_budget_stops_the_search_with_a_valid_plan(self):
        summary, plan, path = self.plan(VASE_LAPTOP, "--budget-ms", "50", "--iterations",
                                        "100000000", name="short.json")
        self.assertTrue(summary["search_stopped"])
        self.assertEqual(self.judge(path)["keep_out_copies"], 0)

    def test_genetic_optimiser_with_a_fixed_count(self):
        summary, plan, path = self.plan(PLAIN, "--optimizer", "ga", "--copies", "30",
                                        "--iterations", "300", name="ga.json")
        self.assertEqual(summary["optimizer"], "ga")
        self.assertEqual(len(plan["placements"]), 30)

    def test_capacity_for_256_copies(self):
        summary, plan, _ = self.plan(PLAIN, "--copies", "256", "--iterations", "20000",
                                     name="many.json")
        self.assertEqual(len(plan["placements"]), 256)
        self.expect_failure(PLAIN.read_text(), "--copies", "257", exit_code=2)

    def test_scale_range(self):
        summary, plan, _ = self.plan(PLAIN, "--scale-range", "1.1,1.1", "--iterations", "20000",
                                     name="scaled.json")
        self.assertEqual(len(plan["scale_range"]), 2)
        for bound in plan["scale_range"]:
            self.assertAlmostEqual(bound, 1.1, places=5)
        for placement in plan["placements"]:
            self.assertAlmostEqual(placement["scale"], 1.1, places=5)
        square = json.dumps({"outline": [[0, 0], [1, 0], [1, 1], [0, 1]]})
        for bad in ("1.3,0.9", "0,1", "1", "a,b", "1,11"):
            self.expect_failure(square, "--scale-range", bad, exit_code=2)

    def test_a_table_too_large_for_the_footprint_says_how_many_copies_it_needs(self):
        # 4 m x 4 m on 1.1 cm cells: no copy wipes more than the stroke's hull at scale 1.3, so
        # about the table's area over that many copies are needed, more than the 256 it holds.
        # A copy counts the cells whose centre it holds: they lie within its hull grown by half
        # a cell's diagonal h, of area A + P·h + πh² (Steiner), which bounds the count from below.
        with open(self.primitive) as file:
            hull = json.load(file)["hull"]
        hull_area = abs(sum(a[0] * b[1] - b[0] * a[1]
                            for a, b in zip(hull, hull[1:] + hull[:1]))) / 2
        perimeter = sum(math.dist(a, b) for a, b in zip(hull, hull[1:] + hull[:1]))
        h = 4.0 / 350 / math.sqrt(2)
        grown = 1.3 * 1.3 * hull_area + 1.3 * perimeter * h + math.pi * h * h
        by_area = 16.0 * 0.995 / grown
        self.assertGreater(by_area, 256)
        line = self.expect_failure(
            json.dumps({"outline": [[0, 0], [4, 0], [4, 4], [0, 4]]}), "--raster", "350")
        needed = int(line.split("at least ")[1].split()[0])
        self.assertGreaterEqual(needed, by_area)
        self.assertLessEqual(needed, 2 * by_area)
        self.assertIn("more than the planner holds (256)", line)

    def test_a_mask_region(self):
        rows = ["0000000000"] + ["0111111110"] * 6 + ["0000000000"]
        rows[3] = "0111221110"
        mask = os.path.join(self.directory.name, "mask.json")
        with open(mask, "w") as file:
            json.dump({"mask": {"cell_m": 0.1, "origin": [0.0, 0.0], "rows": rows}}, file)
        summary, plan, _ = self.plan(mask, "--iterations", "50000", name="mask_plan.json")
        self.assertGreater(len(plan["placements"]), 0)

    def test_reach_aware_planning_is_wiped_by_the_simulation(self):
        # A 0.9 m × 0.5 m desk: the LWR4 reaches a band about 0.35 m deep with the tool down.
        # Without --arm the simulation refuses the plan; with it the cells beyond reach are
        # blocked (metrics.unreachable), and wipe sim, asking the same reach check at the table
        # origin the plan records, wipes what was planned.
        desk = os.path.join(self.directory.name, "reach_desk.json")
        with open(desk, "w") as file:
            json.dump({"outline": [[0, 0], [0.9, 0], [0.9, 0.5], [0, 0.5]]}, file)
        _, blind, blind_path = self.plan(desk, "--iterations", "30000", name="blind.json")
        self.assertIsNone(blind["arm"])
        self.assertEqual(blind["metrics"]["unreachable"], 0.0)
        refused = run("sim", "--primitive", self.primitive, "--plan", blind_path,
                      "--out", os.path.join(self.directory.name, "blind.csv"))
        self.assertEqual(refused.returncode, 1, refused.stderr)
        self.assertIn("beyond the LWR4's reach", refused.stderr)
        # No time budget: the search ends on its own target, so the plan is the seed's however
        # busy the machine (one stopped early by the wall clock under load left a copy's hull
        # corner beyond reach, which wipe plan --arm then refused).
        summary, plan, path = self.plan(desk, "--arm", "lwr4", "--budget-ms", "0",
                                        name="reach.json")
        self.assertEqual(plan["arm"]["model"], "lwr4")
        self.assertEqual(len(plan["arm"]["table_origin"]), 3)
        self.assertGreater(summary["unreachable"], 0.05)
        self.assertLess(summary["unreachable"], 0.95)
        self.assertEqual(summary["unreachable"], plan["metrics"]["unreachable"])
        wiped = run("sim", "--primitive", self.primitive, "--plan", path,
                    "--out", os.path.join(self.directory.name, "reach.csv"))
        self.assertEqual(wiped.returncode, 0, wiped.stderr)
        result = json.loads(wiped.stdout.strip().splitlines()[-1])
        self.assertTrue(result["completed"])
        self.assertEqual(result["copies"], summary["copies"])
        # Usage: another arm, or a table origin without an arm.
        self.assertEqual(run("plan", "--region", desk, "--primitive", self.primitive, "--arm",
                             "ur5").returncode, 2)
        self.assertEqual(run("plan", "--region", desk, "--primitive", self.primitive,
                             "--table-origin", "0.5,0,0.2").returncode, 2)

    def expect_failure(self, region_text, *extra, exit_code=1):
        with tempfile.TemporaryDirectory() as directory:
            region = os.path.join(directory, "region.json")
            with open(region, "w") as file:
                file.write(region_text)
            out = os.path.join(directory, "plan.json")
            result = run("plan", "--region", region, "--primitive", self.primitive, "--out", out,
                         *extra)
            self.assertEqual(result.returncode, exit_code, result.stderr)
            self.assertFalse(os.path.exists(out))
            self.assertFalse(os.path.exists(out + ".partial"))
            lines = [line for line in result.stderr.splitlines() if line.strip()]
            self.assertGreaterEqual(len(lines), 1)
            return lines[0]

    def test_bad_regions(self):
        square = [[0, 0], [1, 0], [1, 1], [0, 1]]
        cases = {
            "too_few_vertices": {"outline": [[0, 0], [1, 0]]},
            "self_intersecting": {"outline": [[0, 0], [1, 1], [1, 0], [0, 1]]},
            "zero_area": {"outline": [[0, 0], [1, 0], [2, 0]]},
            "outside_region": {"outline": square,
                               "keep_out": [[[2, 2], [3, 2], [3, 3], [2, 3]]]},
            "unreachable": {"outline": square,
                            "keep_out": [[[0.45, -0.1], [0.55, -0.1], [0.55, 1.1], [0.45, 1.1]]]},
        }
        for cause, region in cases.items():
            line = self.expect_failure(json.dumps(region))
            self.assertIn(cause, line)
        self.assertIn("not JSON", self.expect_failure("{\"outline\": [[0, NaN]"))
        self.assertIn("points", self.expect_failure(json.dumps({"outline": [[0, "a"], [1, 0], [1, 1]]})))
        self.assertIn("outline", self.expect_failure(json.dumps({"keep_out": []})))
        self.assertIn("non_finite_input",
                      self.expect_failure(json.dumps({"outline": [[0, 0], [1e300, 0], [1, 1]]})))

    def test_entries_at_the_anchor_are_the_papers_plan_and_any_entry_shortens_it(self):
        _, anchored, _ = self.plan(PLAIN, "--end", "0.0,0.0", "--entries", "anchor",
                                   name="anchored.json")
        _, entered, _ = self.plan(PLAIN, "--end", "0.0,0.0", name="entered.json")
        for placement in anchored["placements"]:
            self.assertEqual(placement["entry_phase"], 0.0)
            self.assertFalse(placement["reversed"])
            self.assertAlmostEqual(placement["entry"][0], placement["x"], places=6)
            self.assertAlmostEqual(placement["entry"][1], placement["y"], places=6)
        # The same layout (the same seed), ordered with entries: shorter by a tenth at least.
        self.assertEqual(sorted((p["x"], p["y"]) for p in anchored["placements"]),
                         sorted((p["x"], p["y"]) for p in entered["placements"]))
        self.assertAlmostEqual(anchored["metrics"]["path_length_m"],
                               anchored["metrics"]["anchor_path_length_m"], places=4)
        self.assertLess(entered["metrics"]["path_length_m"],
                        0.9 * anchored["metrics"]["path_length_m"])
        phases = {p["entry_phase"] for p in entered["placements"]}
        self.assertGreater(len(phases), 1)
        for phase in phases:
            self.assertAlmostEqual(phase * 16, round(phase * 16), places=4)  # k/16
        # The path is entry to entry (no keep-outs here: straight), then to the end point.
        self.assertEqual(entered["end_via"], [])
        points = [p["entry"] for p in entered["placements"]] + [entered["end"]]
        length = sum(((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5
                     for a, b in zip(points, points[1:]))
        self.assertAlmostEqual(length, entered["metrics"]["path_length_m"], places=4)

    def test_the_spill_limit_takes_copies_until_the_tool_stays_on_the_table(self):
        # The plain table's polished N spills more than 5 %: the default limit adds copies, one
        # a stage, until a layout keeps it; with no limit the same search stops at that N.
        free, _, _ = self.plan(PLAIN, "--seed", "1", "--spill-limit", "1", name="free.json")
        self.assertEqual(free["spill_copies"], 0)
        self.assertTrue(free["within_spill_limit"])
        self.assertGreater(free["spill"], 0.05)
        limited, plan, path = self.plan(PLAIN, "--seed", "1", name="limited.json")
        self.assertEqual(plan["metrics"]["spill_limit"], 0.05)
        self.assertTrue(limited["within_spill_limit"])
        self.assertLessEqual(limited["spill"], 0.05)
        self.assertGreater(limited["spill_copies"], 0)
        self.assertEqual(limited["copies"], free["copies"] + limited["spill_copies"])
        self.assertTrue(limited["reached_target"])
        self.assertLess(self.judge(path)["true_spill"], free["spill"])
        # A limit no layout keeps: the N found stands, and the plan says so.
        none, _, _ = self.plan(PLAIN, "--seed", "1", "--spill-limit", "0", name="none.json")
        self.assertFalse(none["within_spill_limit"])
        self.assertEqual(none["spill_copies"], 0)
        self.assertEqual(none["copies"], free["copies"])

    def test_the_raster_fits_the_grid_a_keep_out_past_the_edge_widens(self):
        # A 1.0 x 0.6 m table with a box reaching 0.1 m past its far edge: the grid spans
        # 1.0 x 0.7 m, and its cells are chosen so that both sides are whole cells.
        region = os.path.join(self.directory.name, "past_edge.json")
        with open(region, "w") as file:
            json.dump({"outline": [[0, 0], [1.0, 0], [1.0, 0.6], [0, 0.6]],
                       "keep_out": [[[0.4, 0.5], [0.6, 0.5], [0.6, 0.7], [0.4, 0.7]]]}, file)
        _, plan, _ = self.plan(region, "--iterations", "20000", name="past_edge_plan.json")
        raster = plan["raster"]
        self.assertAlmostEqual(raster["columns"] * raster["cell_m"], 1.0, places=4)
        self.assertAlmostEqual(raster["rows"] * raster["cell_m"], 0.7, places=4)

    def test_the_swept_footprint_is_the_tools_disc_along_the_stroke(self):
        _, plan, path = self.plan(PLAIN, "--footprint", "swept", name="swept.json")
        self.assertEqual(plan["footprint_model"], "swept")
        self.assertEqual(plan["tool"], {"shape": "disc", "radius_m": 0.02})
        self.assertEqual(plan["tool_radius_m"], 0.02)
        self.assertEqual(plan["tracking_margin_m"], 0.005)
        self.assertEqual(len(plan["swept_path"]), 128)
        # plan_judge, on its own geometry: the 2 cm disc along each copy's placed path (the
        # planner planned 1.5 cm for the tracking error) covers the table; the paths keep on it
        # but for the overhang, half the tool's radius (and the raster's half cell).
        verdict = self.judge(path)
        self.assertGreaterEqual(verdict["true_coverage"], 0.995)
        self.assertEqual(verdict["keep_out_copies"], 0)
        outline = json.loads(PLAIN.read_text())["outline"]
        x0 = min(p[0] for p in outline)
        x1 = max(p[0] for p in outline)
        y0 = min(p[1] for p in outline)
        y1 = max(p[1] for p in outline)
        slack = 0.01 + plan["raster"]["cell_m"]
        for placement in plan["placements"]:
            (a, b_neg, tx), (b, a2, ty) = placement["h"]
            for qx, qy in plan["swept_path"]:
                x = a * qx + b_neg * qy + tx
                y = b * qx + a2 * qy + ty
                self.assertTrue(x0 - slack <= x <= x1 + slack and y0 - slack <= y <= y1 + slack)
        # The paper's model: no tool unless given, no path; the default without a tool.
        _, hull_plan, _ = self.plan(PLAIN, "--footprint", "hull", name="hull.json")
        self.assertEqual(hull_plan["footprint_model"], "hull")
        self.assertEqual(hull_plan["tool_radius_m"], 0.0)
        self.assertNotIn("swept_path", hull_plan)
        _, default_plan, _ = self.plan(PLAIN, name="default.json")
        self.assertEqual(default_plan["footprint_model"], "hull")
        # A tool given: the swept footprint is the default (issue 18), the hull on request.
        _, tool_plan, _ = self.plan(PLAIN, "--tool-radius", "0.03", name="tool.json")
        self.assertEqual(tool_plan["footprint_model"], "swept")
        self.assertEqual(tool_plan["tool"], {"shape": "disc", "radius_m": 0.03})
        _, grown, _ = self.plan(PLAIN, "--tool-radius", "0.03", "--footprint", "hull",
                                name="grown.json")
        self.assertEqual(grown["footprint_model"], "hull")
        self.assertEqual(grown["tool_radius_m"], 0.03)

    def test_a_strip_narrower_than_the_stroke_is_wiped_by_smaller_copies(self):
        # A 0.5 x 0.1 m strip: the elliptic loop (25 x 15 cm, its 2 cm tool's path at most 1 cm
        # off the table) fits across it at no scale of the paper's 0.9-1.3. Asked for that range,
        # the plan is refused (one line, no file); by default the low end is lowered until the
        # target is reached, and plan.json says which range it took.
        strip = os.path.join(self.directory.name, "strip.json")
        with open(strip, "w") as file:
            json.dump({"outline": [[0, 0], [0.5, 0], [0.5, 0.1], [0, 0.1]]}, file)
        out = os.path.join(self.directory.name, "never.json")
        refused = run("plan", "--region", strip, "--primitive", self.primitive, "--tool-radius",
                      "0.02", "--scale-range", "0.9,1.3", "--budget-ms", "0", "--out", out)
        self.assertEqual(refused.returncode, 1)
        self.assertIn("no copy fits on the table", refused.stderr)
        self.assertEqual(len(refused.stderr.strip().splitlines()), 1)
        self.assertFalse(os.path.exists(out))
        summary, plan, path = self.plan(strip, "--tool-radius", "0.02", "--budget-ms", "0",
                                        name="strip_plan.json")
        self.assertTrue(summary["reached_target"])
        self.assertLess(plan["scale_range"][0], 0.9)
        self.assertAlmostEqual(plan["scale_range"][1], 1.3, places=6)
        self.assertTrue(any(p["scale"] < 0.9 for p in plan["placements"]))
        self.assertTrue(all(plan["scale_range"][0] - 1e-6 <= p["scale"] <= 1.3 + 1e-6
                            for p in plan["placements"]))
        self.assertGreaterEqual(self.judge(path)["true_coverage"], 0.99)

    def test_usage_errors(self):
        square = json.dumps({"outline": [[0, 0], [1, 0], [1, 1], [0, 1]]})
        self.expect_failure(square, "--raster", "2", exit_code=2)
        self.expect_failure(square, "--start", "0.5", exit_code=2)
        self.expect_failure(square, "--end", "0.5,nan", exit_code=2)
        self.expect_failure(square, "--entries", "all", exit_code=2)
        self.expect_failure(square, "--optimizer", "ga", exit_code=2)
        self.expect_failure(square, "--optimizer", "tabu", exit_code=2)
        self.expect_failure(square, "--frobnicate", "1", exit_code=2)
        self.expect_failure(square, "--coverage", "1.5", exit_code=2)
        self.expect_failure(square, "--spill-limit", "-0.1", exit_code=2)
        self.expect_failure(square, "--spill-limit", "nan", exit_code=2)
        self.expect_failure(square, "--footprint", "disc", exit_code=2)
        self.expect_failure(square, "--footprint", "swept", "--tool-radius", "0", exit_code=2)
        self.expect_failure(square, "--footprint", "swept", "--tracking-margin", "0.02",
                            exit_code=2)
        # The keep-out clearance: at least the tracking margin, finite, for swept plans only.
        self.expect_failure(square, "--tool-radius", "0.02", "--keep-out-clearance", "0.004",
                            exit_code=2)
        self.expect_failure(square, "--tool-radius", "0.02", "--keep-out-clearance", "nan",
                            exit_code=2)
        self.expect_failure(square, "--footprint", "hull", "--keep-out-clearance", "0.01",
                            exit_code=2)
        result = run("plan", "--primitive", self.primitive)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--region", result.stderr)


if __name__ == "__main__":
    WIPE, JUDGE = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1], verbosity=2)
