#!/usr/bin/env python3
"""Plans the benchmark tables (tools/bench/tables/*.json) with `wipe plan` for several seeds
and judges each plan on the real geometry with plan_judge; prints a Markdown table of the
means (and worst) per table, then SA against GA at equal time. Prints, asserts nothing.

  planner_tables.py WIPE PLAN_JUDGE STROKE_CSV [SEEDS]
"""
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

TABLES = pathlib.Path(__file__).parent / "tables"


def run(*args):
    result = subprocess.run(list(args), capture_output=True, text=True, timeout=600)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: {result.stderr.strip()}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def main():
    wipe, judge, stroke = sys.argv[1:4]
    seeds = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    with tempfile.TemporaryDirectory() as directory:
        primitive = f"{directory}/primitive.json"
        run(wipe, "learn", "--demo", stroke, "--out", primitive)
        print("| table | copies | raster coverage (required) | true coverage (worst) | "
              "overlap (true) | spill (true) | path m | host ms |")
        print("|---|---|---|---|---|---|---|---|")
        comparisons = []
        for table in sorted(TABLES.glob("*.json")):
            rows = []
            for seed in range(1, seeds + 1):
                out = f"{directory}/plan.json"
                plan = run(wipe, "plan", "--region", str(table), "--primitive", primitive,
                           "--seed", str(seed), "--out", out)
                verdict = run(judge, "--plan", out)
                assert verdict["keep_out_copies"] == 0 and verdict["keep_out_transitions"] == 0
                rows.append((plan, verdict))
                if table.stem in ("default_table", "vase_and_laptop") and seed <= 3:
                    comparisons.append((table.stem, seed, plan, primitive, table))
            mean = lambda f: statistics.mean(f(p, v) for p, v in rows)
            worst = min(v["true_coverage"] for _, v in rows)
            print(f"| {table.stem} | {mean(lambda p, v: p['copies']):.1f} "
                  f"| {mean(lambda p, v: p['coverage']):.4f} "
                  f"({mean(lambda p, v: p['required_coverage']):.4f}) "
                  f"| {mean(lambda p, v: v['true_coverage']):.4f} ({worst:.4f}) "
                  f"| {mean(lambda p, v: p['overlap']):.3f} ({mean(lambda p, v: v['true_overlap']):.3f}) "
                  f"| {mean(lambda p, v: p['spill']):.3f} ({mean(lambda p, v: v['true_spill']):.3f}) "
                  f"| {mean(lambda p, v: p['path_length_m']):.2f} "
                  f"| {mean(lambda p, v: p['time_ms']):.0f} |")
        print()
        print("SA against GA, same N (SA's), same wall time (SA's):")
        print()
        print("| table | seed | N | SA: ERR, coverage, ms | GA: ERR, coverage, ms, children |")
        print("|---|---|---|---|---|")
        for name, seed, plan, primitive, table in comparisons:
            out = f"{directory}/ga.json"
            ga = run(wipe, "plan", "--region", str(table), "--primitive", primitive, "--seed",
                     str(seed), "--optimizer", "ga", "--copies", str(plan["copies"]),
                     "--iterations", "100000000", "--budget-ms", str(int(plan["time_ms"])),
                     "--out", out)
            print(f"| {name} | {seed} | {plan['copies']} | {plan['err']}, "
                  f"{plan['required_coverage']:.4f}, {plan['time_ms']:.0f} | {ga['err']}, "
                  f"{ga['required_coverage']:.4f}, {ga['time_ms']:.0f}, {ga['iterations']} |")


if __name__ == "__main__":
    main()
