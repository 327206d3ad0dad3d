#!/usr/bin/env python3
"""Performance gates: runs a benchmark image in QEMU under `-icount shift=0` (one virtual
nanosecond per instruction, the same count on every run and every machine) and checks each
figure the gates file names for this preset and image against its budget. A figure is a
benchmark line `NAME: N ns/op` or `NAME: N` (instructions). Fails on a figure over its budget
or missing from the output; prints every figure with its budget and headroom.

    perf_gate.py GATES_JSON BOARD IMAGE QEMU [QEMU_ARGS...]

GATES_JSON (tests/perf/gates.json): {"BOARD": {"IMAGE_NAME": {"FIGURE": {"budget": N,
"measured": M, "about": "..."}}}}. The budgets are the measured figures with about 5 %
headroom: a change that costs more fails CI and says so; one that saves lowers the measured
figure in the same commit.
"""
import json
import os
import re
import subprocess
import sys

LINE = re.compile(r"^\s*(?P<name>[^:]+):\s*(?P<value>[0-9]+(?:\.[0-9]+)?)(?: ns/op)?")


def main(argv):
    if len(argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    gates_path, preset, image, qemu = argv[1:5]
    with open(gates_path) as f:
        gates = json.load(f)
    name = os.path.splitext(os.path.basename(image))[0]
    wanted = gates.get(preset, {}).get(name)
    if not wanted:
        print(f"perf_gate: no gates for {name} on {preset} in {gates_path}", file=sys.stderr)
        return 2
    command = [qemu, *argv[5:], "-serial", "none", "-icount", "shift=0", "-kernel", image]
    run = subprocess.run(command, capture_output=True, text=True, timeout=1500)
    figures = {}
    for line in (run.stdout + run.stderr).splitlines():
        match = LINE.match(line)
        if match:
            figures[match.group("name").strip()] = float(match.group("value"))
    if run.returncode != 0:
        print(run.stdout + run.stderr)
        print(f"FAILED: {name} exited with {run.returncode}")
        return 1
    failed = 0
    for figure, gate in wanted.items():
        budget = gate["budget"]
        if figure not in figures:
            print(f"FAILED: '{figure}' is not in {name}'s output")
            failed += 1
            continue
        value = figures[figure]
        verdict = "ok" if value <= budget else "FAILED"
        failed += verdict != "ok"
        print(f"{verdict}: {figure}: {value:.0f} instructions, budget {budget} "
              f"({100.0 * (budget - value) / budget:+.1f} % headroom; measured "
              f"{gate.get('measured', '?')} when the budget was set)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
