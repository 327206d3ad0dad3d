#!/usr/bin/env python3
"""The planner's quality on the real geometry (issue 17): plans tables with `wipe plan` at its
defaults for several seeds and judges each plan with plan_judge at 1 mm: true coverage, true
overlap and spill, keep-out contacts, host time. Prints a Markdown table, one row per table
(means, the worst in brackets).

  planner_quality.py WIPE PLAN_JUDGE STROKE_CSV [--seeds N] [--tables DIR] [--only A,B,...]
                     [--compare-start] [--assert [--bounds BOUNDS.json]]
                     [-- EXTRA wipe plan OPTIONS]

--compare-start adds the rows of `--start-layout gaps` (the first planner's start).
--assert fails (exit 1) unless every plan meets the bounds: true coverage >= 99.5 %, overlap
<= 35 %, spill <= 5 % (issue 17's), no copy or transition touching a keep-out, the target
reached. BOUNDS.json may set other bounds per table ({"table": {"true_coverage": …,
"true_overlap": …, "true_spill": …}}): where a table does not reach issue 17's yet, the ones it
reaches, so that a regression fails.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

TABLES = pathlib.Path(__file__).parent / "quality_tables"
BOUNDS = {"true_coverage": 0.995, "true_overlap": 0.35, "true_spill": 0.05}


def run(*args):
    result = subprocess.run(list(args), capture_output=True, text=True, timeout=900)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: {result.stderr.strip()}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def judge_rows(wipe, judge, primitive, table, seeds, extra, directory):
    rows = []
    for seed in range(1, seeds + 1):
        out = f"{directory}/{table.stem}_{seed}.json"
        plan = run(wipe, "plan", "--region", str(table), "--primitive", primitive, "--seed",
                   str(seed), "--out", out, *extra)
        verdict = run(judge, "--plan", out)
        rows.append((plan, verdict))
    return rows


def failures(name, rows, bounds):
    found = []
    for seed, (plan, verdict) in enumerate(rows, start=1):
        where = f"{name} seed {seed}"
        if verdict["true_coverage"] < bounds["true_coverage"]:
            found.append(f"{where}: true coverage {verdict['true_coverage']:.4f} "
                         f"< {bounds['true_coverage']}")
        if verdict["true_overlap"] > bounds["true_overlap"]:
            found.append(f"{where}: overlap {verdict['true_overlap']:.3f} "
                         f"> {bounds['true_overlap']}")
        if verdict["true_spill"] > bounds["true_spill"]:
            found.append(f"{where}: spill {verdict['true_spill']:.3f} > {bounds['true_spill']}")
        if verdict["keep_out_copies"] or verdict["keep_out_transitions"]:
            found.append(f"{where}: a copy or a transition touches a keep-out")
        if not plan["reached_target"]:
            found.append(f"{where}: the raster target was not reached")
    return found


def row(name, rows):
    mean = lambda f: statistics.mean(f(p, v) for p, v in rows)
    worst = lambda key, pick: pick(v[key] for _, v in rows)
    return (f"| {name} | {mean(lambda p, v: p['copies']):.1f} "
            f"| {mean(lambda p, v: v['true_coverage']):.4f} ({worst('true_coverage', min):.4f}) "
            f"| {mean(lambda p, v: v['true_overlap']):.3f} ({worst('true_overlap', max):.3f}) "
            f"| {mean(lambda p, v: v['true_spill']):.3f} ({worst('true_spill', max):.3f}) "
            f"| {mean(lambda p, v: p['time_ms']):.0f} |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("wipe")
    parser.add_argument("judge")
    parser.add_argument("stroke")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--tables", default=str(TABLES))
    parser.add_argument("--only", default="")
    parser.add_argument("--compare-start", action="store_true")
    parser.add_argument("--assert", dest="check", action="store_true")
    parser.add_argument("--bounds", default="")
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    arguments = parser.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    arguments.extra = extra
    tables = sorted(pathlib.Path(arguments.tables).glob("*.json"))
    if arguments.only:
        wanted = arguments.only.split(",")
        tables = [t for t in tables if t.stem in wanted]
        missing = set(wanted) - {t.stem for t in tables}
        if missing:
            raise SystemExit(f"no such table: {', '.join(sorted(missing))}")
    per_table = json.loads(pathlib.Path(arguments.bounds).read_text()) if arguments.bounds else {}
    found = []
    with tempfile.TemporaryDirectory() as directory:
        primitive = f"{directory}/primitive.json"
        run(arguments.wipe, "learn", "--demo", arguments.stroke, "--out", primitive)
        print("| table | copies | true coverage (worst) | overlap (worst) | spill (worst) | host ms |")
        print("|---|---|---|---|---|---|")
        for table in tables:
            rows = judge_rows(arguments.wipe, arguments.judge, primitive, table, arguments.seeds,
                              arguments.extra, directory)
            print(row(table.stem, rows), flush=True)
            found += failures(table.stem, rows, {**BOUNDS, **per_table.get(table.stem, {})})
            if arguments.compare_start:
                gaps = judge_rows(arguments.wipe, arguments.judge, primitive, table,
                                  arguments.seeds, ["--start-layout", "gaps", *arguments.extra],
                                  directory)
                print(row(f"{table.stem}, gaps start", gaps), flush=True)
    if arguments.check and found:
        print("\n".join(found), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
