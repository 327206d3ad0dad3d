#!/usr/bin/env python3
"""Firmware in the loop: the board's image in QEMU, its joint-torque bus on the emulator's
simulation bus (two host FIFOs opened by semihosting: board::simulation_bus, arm_sim --fifo;
QEMU 7.2 feeds the emulated UART one byte per main-loop turn, about 30 bus cycles/s, so the
UART path has its own slower test, bus.uart_against_simulated_joints) to the host's simulated
LWR4 (arm_sim --plant lwr4), its command port on the same link, typed through arm_sim (`say`)
and driven here over docs/commands.md: teach from a recorded demonstration, learn, plan a table,
wipe with a push in the middle of a stroke; then stop, a bus dropout that faults the link, and
the reset.

Pacing is the board's: the tick interrupt (SysTick, 1 kHz of QEMU's virtual time) runs the
control loop, the deferred interrupt the damping design, the main loop learning and planning,
preempted by ticks as on hardware. QEMU runs with `-icount shift=2,sleep=off`: 4 ns of virtual
time per instruction, a 250 MHz controller (the stm32h743 runs at 480 MHz, a Cortex-M4 at
168-250), and idle time skipped. The tick's reading of the arm's answer blocks in semihosting,
host time that the virtual clock does not see: the arm steps once per tick, on the board's time.

    sil_test.py ARM_SIM IMAGE PRESET DEMO_CSV [--region R.json] [--tick-budget N] [--runs N]
                [--tool R]

--region: the table (`outline`, optional `keep_out`, table-plane metres: the format of `wipe
plan --region`); default a 0.4 m x 0.2 m table on the table frame's origin. --tick-budget: the
worst tick allowed, in instructions (default 20,000: docs/firmware.md, "Tick budget").
--runs: the whole script this many times (default 1); each run must give the same figures
(forces to 1e-3 N, everything else exactly, wall time aside). --tool R: `tool R` before the plan
(the board plans the tool's swept footprint), then `rewipe` after the wipe.

Checks (each printed, and the figures as one JSON line whose keys stay): the hull coverage (the
paper's model: each stroke's hull along the measured path) >= 98 % of the table on a hull plan,
the swept coverage (a 2 cm tool's contact disc along the measured path, where it pressed with a
fifth of the force or more) >= 70 % on a hull plan (its loop's middle stays unwiped; 0.78 on the
m4, 0.75 on the m7) and >= 99 % with --tool; with --tool also the board's record of what it
wiped (`ok rewipe … swept_coverage=`) within 0.005 of the bench's measure, >= 99.9 % after the
re-wipe (the bench's maps go on over both passes) and the re-wipe's own force as below; the mean
normal force within 2 % of the target on the strokes and over every sample in contact (transits
included, up to the last stroke's end) with its RMS error there within 5 % (issue 18: the board's
force loop on the force estimated from the joint torques), the learnt period within 2 % of
the demonstration's (autocorrelation of the recording, computed here), the phase advance during a 1
s push that starts half a period after a wrap at most 1 % of a period, every copy wiped after the
push, the worst tick within the budget over the whole run (the fault and the reset included), no
overrun, no frame lost and at most 3 answers missed until the dropout, the link back after the
reset, a clean exit. The hull coverage and the stroke force are judged on the board's strokes only:
each `event wrap` gives the period's begin and end on the bus clock (the transits to a copy are
before the begin).

The bench runs on the board's time (arm_sim --bench-clock board): after a cycle in which
arm_sim printed a board line or a bench event, it holds the board's answer, so the board's time
stands still, until this script says `go`; every command here is sent while it is held, in reply
to what was read. The script acts only on what it read, so two runs are the same run.

WIPER_SIL_TRACE=PATH keeps arm_sim's per-cycle trace (arm_sim --trace); WIPER_SIL_ICOUNT
replaces the -icount option (e.g. "shift=0,sleep=off": 1 ns per instruction).
"""
import argparse
import json
import os
import select
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
from qemu_session import QemuSession  # noqa: E402

FORCE_N = 10.0  # the firmware's default normal force
TOOL_RADIUS_M = 0.02  # the tool's contact disc the bench measures the swept area with
# A 0.4 m × 0.2 m table, centred on the table frame's origin (table-plane metres): within the
# LWR4's reach with the tool down (the board refuses a 0.5 m × 0.3 m one: its corners stretch
# the arm).
DEFAULT_REGION = {"outline": [[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]]}
ICOUNT = os.environ.get("WIPER_SIL_ICOUNT", "shift=2,sleep=off")
DROPOUT_CYCLES = 40  # commands answered by nothing: HOLD after 3, FAULT after 20 (bus rules)


def ns_per_instruction(icount):
    for part in icount.split(","):
        if part.startswith("shift=") and part[6:].isdigit():
            return 2 ** int(part[6:])
    raise SystemExit(f"sil_test: -icount '{icount}' needs a fixed shift=N")


def demonstration_period(path):
    """The recording's period from its upward crossings of the mean, in x and in y (with a
    hysteresis of a fifth of the amplitude against noise): the mean spacing of the crossings,
    averaged over the two axes. Independent of the board's period extraction."""
    rows = []
    with open(path) as f:
        header = f.readline().strip().split(",")
        it, ix, iy = header.index("t"), header.index("x"), header.index("y")
        for line in f:
            cells = line.strip().split(",")
            if len(cells) == len(header):
                rows.append((float(cells[it]), float(cells[ix]), float(cells[iy])))
    periods = []
    for axis in (1, 2):
        values = [r[axis] for r in rows]
        mean = sum(values) / len(values)
        band = 0.2 * (max(values) - min(values)) / 2
        crossings, armed = [], False
        for a, b in zip(rows, rows[1:]):
            if a[axis] < mean - band:
                armed = True
            if armed and a[axis] < mean <= b[axis]:
                crossings.append(a[0] + (mean - a[axis]) / (b[axis] - a[axis]) * (b[0] - a[0]))
                armed = False
        if len(crossings) >= 2:
            periods.append((crossings[-1] - crossings[0]) / (len(crossings) - 1))
    if not periods:
        raise SystemExit(f"sil_test: '{path}' holds less than one period")
    return sum(periods) / len(periods)


class Failure(Exception):
    pass


class SimulationSession(QemuSession):
    """QemuSession whose semihosting carries `argument` as the image's command line."""

    def __init__(self, image, preset, argument, output):
        # -icount: the board's clock counts instructions (2^shift ns each), so its longest tick
        # (status tick_max_ns) is the tick's cost in instructions; sleep=off skips idle time.
        super().__init__(image, preset=preset, output=output, extra_args=["-icount", ICOUNT])
        self.argument = argument

    def command(self):
        argv = super().command()
        at = argv.index("-semihosting-config") + 1
        argv[at] += ",arg=firmware,arg=" + self.argument.replace(",", ",,")
        return argv


class Bench:
    """arm_sim's end of the bench: its stdout (the board's lines as `board: LINE`, the bench's
    replies and events, `@ N` when it holds the board's time) and its stdin. wait_for takes the
    first line with a prefix and leaves the others queued for later waits (an event is never
    lost while a reply is awaited); it says `go` only when it needs more lines, so whatever the
    script sends in reply to a line reaches the board at the tick that line was printed."""

    BOARD = "board: "

    def __init__(self, arm, log):
        self.arm, self.log, self.buffer, self.queue, self.held = arm, log, b"", [], False
        self.tolerated = ()  # board error lines that do not fail a wait (a chaos run's refusals)

    def _write(self, text):
        self.arm.stdin.write((text + "\n").encode())
        self.arm.stdin.flush()

    def say(self, text):
        """A command line for the board's command port."""
        self.log(f"> {text}")
        self._write("say " + text)

    def script(self, text):
        """A bench line for arm_sim's person (BenchScript) or the bus (silence)."""
        self.log(f"bench> {text}")
        self._write(text)

    def ask(self, text, prefix, timeout=10):
        """A bench line and arm_sim's reply to it, which comes while the board's time is held:
        no `go` for it."""
        self.script(text)
        return self.wait_for(prefix, timeout, resume=False)

    def forget_board_lines(self):
        self.queue = [text for text in self.queue if not text.startswith(self.BOARD)]

    def board(self, prefix, timeout):
        return self.wait_for(self.BOARD + prefix, timeout)[len(self.BOARD):]

    def wait_for(self, prefix, timeout, resume=True):
        deadline = time.monotonic() + timeout
        while True:
            for i, text in enumerate(self.queue):
                if text.startswith(prefix):
                    del self.queue[i]
                    return text
                if (text.startswith(self.BOARD + "error") or text.startswith(
                        self.BOARD + "event error")) and not text.startswith(self.tolerated):
                    raise Failure(f"the board answered '{text}' while waiting for '{prefix}'")
            if self.held and resume:
                self._write("go")
                self.held = False
            left = deadline - time.monotonic()
            if left <= 0:
                raise Failure(f"no '{prefix}' from arm_sim in {timeout:.0f} s")
            ready, _, _ = select.select([self.arm.stdout], [], [], min(left, 1.0))
            if ready:
                data = os.read(self.arm.stdout.fileno(), 65536)
                if not data:
                    raise Failure(f"arm_sim closed while waiting for '{prefix}'")
                self.buffer += data
                while b"\n" in self.buffer:
                    line, self.buffer = self.buffer.split(b"\n", 1)
                    text = line.decode(errors="replace").strip()
                    if text.startswith("@ "):
                        self.held = True
                    elif text:
                        self.log(text if text.startswith(self.BOARD) else f"arm: {text}")
                        self.queue.append(text)


def field(line, key):
    for word in line.split():
        if word.startswith(key + "="):
            return float(word.split("=", 1)[1].split(",")[0])
    raise Failure(f"no {key}= in '{line}'")


def follow_wipe(bench, on_wrap):
    """EXECUTE to its end: each stroke told to the bench's measure as the board reports it
    (`event wrap`), then on_wrap(line); returns `event state done`."""
    while True:
        line = bench.board("event", 900)
        if line.startswith("event wrap"):
            bench.ask(f"stroke-end {int(field(line, 'time_us'))} {int(field(line, 'begin_us'))}",
                      "stroke ")
            on_wrap(line)
        elif line.startswith("event state done"):
            return line
        elif line.startswith("event state") and not line.startswith("event state execute"):
            raise Failure(f"the wipe ended in '{line}'")


def run(arm_sim, image, preset, demo, region, tick_budget, tool_m):
    log = lambda text: print(text, flush=True)  # noqa: E731
    started = time.monotonic()
    # The simulation bus: two FIFOs the firmware opens by semihosting (-append-like argument).
    fifo_dir = tempfile.mkdtemp(prefix="wiper-sil-")
    to_arm, from_arm = os.path.join(fifo_dir, "to_arm"), os.path.join(fifo_dir, "from_arm")
    os.mkfifo(to_arm)
    os.mkfifo(from_arm)
    # WIPER_SIL_TRACE=PATH keeps the arm's per-cycle trace (arm_sim --trace) for a look.
    trace = ["--trace", os.environ["WIPER_SIL_TRACE"]] if os.environ.get("WIPER_SIL_TRACE") else []
    with SimulationSession(image, preset, f"bus={to_arm},{from_arm}",
                           output=lambda line: log("qemu: " + line.rstrip())) as session:
        session.start()  # its UARTs stay idle: the bus and the command port are on the link
        arm = subprocess.Popen([arm_sim, "--fifo", f"{to_arm},{from_arm}", "--plant", "lwr4",
                                "--bench-clock", "board", "--idle-timeout-ms", "600000"] + trace,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0)
        session._peers.append(arm)
        bench = Bench(arm, log)
        send = bench.say

        bench.board("event ready", 30)

        def link_up(when):
            """Polls `status` until the link is ACTIVE (it arms once the arm answers): a poll
            every few ticks of the board's time, a few seconds of it at most."""
            for _ in range(2000):
                send("status")
                status = bench.board("ok status", 10)
                if "link=active" in status:
                    return status
            raise Failure(f"the bus link did not come up {when}")

        link_up("at start")

        # TEACH: the hand replays the recorded demonstration.
        send("teach")
        bench.board("event state teach", 10)
        bench.ask(f"demo {demo}", "demo started")
        bench.wait_for("demo done", 300)
        send("learn")
        learned = bench.board("event learned", 300)
        bench.board("event state idle", 30)

        # PLAN the table.
        send("table " + " ".join(f"{x},{y}" for x, y in region["outline"]))
        bench.board("ok table", 10)
        for keep_out in region.get("keep_out", []):
            send("keepout " + " ".join(f"{x},{y}" for x, y in keep_out))
            bench.board("ok keepout", 10)
        if tool_m > 0:  # the board plans what the tool's disc sweeps along the stroke
            send(f"tool {tool_m}")
            bench.board("ok tool", 10)
        send("plan 1 100000")  # (a bound on the search: its run time under QEMU)
        planned = bench.board("event planned", 600)
        bench.board("event state idle", 30)
        copies = int(field(planned, "copies"))
        cell_m = field(planned, "cell_m")

        # EXECUTE, measured by the bench; a push 5 cm aside for a second, half a period into
        # the stroke after the third wrap (on the bus clock: mid-stroke whatever the bench's
        # own timing).
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as region_file:
            json.dump(region, region_file)
        bench.ask(f"measure {region_file.name} {cell_m} {FORCE_N} {TOOL_RADIUS_M}", "measuring")
        bench.forget_board_lines()  # the events of teach, learn and plan, already seen
        send("wipe")
        wiping = bench.board("ok wipe", 10)
        period_us = int(field(wiping, "period_s") * 1e6)
        bench.board("event state execute", 10)
        pushed = None

        def on_wrap(line):
            nonlocal pushed
            if pushed is None and field(line, "periods") >= 3:
                at_us = int(field(line, "time_us")) + period_us // 2
                bench.ask(f"push 0.05,0 1.0 {at_us}", "push scheduled")
                bench.wait_for("push started", 120)
                send("status")
                before = bench.board("ok status", 10)
                bench.wait_for("push released", 120)
                send("status")
                after = bench.board("ok status", 10)
                bench.wait_for("push done", 120)  # and a second to settle
                pushed = (before, after)

        done = follow_wipe(bench, on_wrap)
        rewiped = None
        if tool_m == 0:
            report = json.loads(bench.ask("report", "{"))
        else:
            # REWIPE from the board's own record of its tool path. The bench's coverage maps go
            # on from the first pass; its force figures start again as the re-wipe starts (the
            # tool rests on the table between the two: no wipe's). Nothing missed: the board
            # says so (`error rewipe empty_input`) and does nothing.
            send("rewipe")
            record = bench.wait_for(("board: ok rewipe", "board: error rewipe empty_input"), 10)
            replanned, rewiping = "rewipe_cells=0", "copies=0"
            if record.startswith("board: ok"):
                replanned = bench.board("event planned", 600)
                rewiping = bench.board("event rewipe", 30)
                report = json.loads(bench.ask("report continue", "{"))
                bench.board("event state execute", 10)
                bench.forget_board_lines()  # the re-wipe's plan's states, seen before its execute
                follow_wipe(bench, lambda line: None)
                both = json.loads(bench.ask("report", "{"))
            else:
                report = json.loads(bench.ask("report", "{"))
                record = f"swept_coverage={report['swept_coverage']} missed_samples=0"
                both = report
            rewiped = (record, replanned, rewiping, both)
        os.unlink(region_file.name)
        send("status")
        wiped = bench.board("ok status", 10)

        # Stop, then a bus dropout: the link holds, then faults (torque off); `reset` brings it
        # back to idle. Its ticks count toward the worst tick too.
        send("stop")
        bench.board("event state idle", 30)
        bench.ask(f"silence {DROPOUT_CYCLES}", "silence ")
        bench.board("event state fault", 60)
        bench.wait_for("silence done", 60)
        send("reset")
        bench.board("ok reset", 10)
        bench.board("event state idle", 60)
        final = link_up("after the reset")
        send("exit")
        bench.board("ok exit", 10)
        # arm_sim sums up once the board has closed the link (QEMU ended).
        summary = json.loads(bench.wait_for('{"bad_stuffing"', 90))
        status = session.wait(timeout=30)
        arm.stdin.close()

    # The push: phase advance over the second it lasted (the status replies come a few ticks
    # after the bench's events), against the period the wipe runs at.
    progress = lambda s: field(s, "periods") + field(s, "phase")  # noqa: E731
    advance = progress(pushed[1]) - progress(pushed[0])
    period = field(wiping, "period_s")
    pushed_s = (field(pushed[1], "time_us") - field(pushed[0], "time_us")) * 1e-6
    per_instruction = ns_per_instruction(ICOUNT)
    demo_period = demonstration_period(demo)
    figures = {
        "period_s": period, "nrms": field(learned, "nrms"), "copies": copies,
        "raster_coverage": field(planned, "coverage"),
        "swept_coverage": report["swept_coverage"], "hull_coverage": report["hull_coverage"],
        "missed_area_m2": report["missed_area_m2"], "tool_radius_m": report["tool_radius_m"],
        "force_mean_n": report["force_mean_n"],
        "force_rms_err_n": report["force_rms_err_n"],
        "force_mean_contact_n": report["force_mean_contact_n"],
        "force_rms_err_contact_n": report["force_rms_err_contact_n"],
        "contact_samples": report["contact_samples"], "periods": field(done, "periods"),
        "phase_advance_during_push": advance, "pushed_s": pushed_s,
        "unbraked_advance": pushed_s / period, "period_taught_s": field(learned, "period_s"),
        "demonstration_period_s": round(demo_period, 5),
        "tick_max_instructions": field(final, "tick_max_ns") / per_instruction,
        "tick_max_execute_instructions": field(final, "tick_max_execute_ns") / per_instruction,
        "tick_parts_instructions": [int(v) // per_instruction for v in
                                    final.split("tick_parts_ns=")[1].split()[0].split(",")],
        "tick_worst_parts_instructions": [
            int(v) // per_instruction
            for v in final.split("tick_worst_parts_ns=")[1].split()[0].split(",")],
        "tick_max_at_s": field(final, "tick_max_at_us") * 1e-6,
        "board_ticks": field(final, "ticks"), "overruns": field(final, "overruns"),
        "bus_missed": field(final, "missed"), "arm_cycles": summary["cycles"],
        "bus_crc_errors": summary["crc"], "bus_lost": summary["lost"],
        "joint_fault": summary["joint_fault"], "qemu_exit": status,
        "icount": ICOUNT, "wall_s": round(time.monotonic() - started, 1)}
    one_pass = 0.99 if tool_m > 0 else 0.70
    checks = []
    if rewiped is not None:
        record, replanned, rewiping, both = rewiped
        figures.update({
            "plan_tool_m": tool_m,
            "record_swept_coverage": field(record, "swept_coverage"),
            "record_missed_samples": field(record, "missed_samples"),
            "rewipe_cells": field(replanned, "rewipe_cells"),
            "rewipe_copies": field(rewiping, "copies"),
            "rewipe_swept_coverage": both["swept_coverage"],
            "rewipe_force_mean_contact_n": both["force_mean_contact_n"],
            "rewipe_force_rms_err_contact_n": both["force_rms_err_contact_n"]})
        checks += [
            (abs(figures["record_swept_coverage"] - figures["swept_coverage"]) <= 0.005,
             "the board's record of what it wiped within 0.005 of the bench's measure"),
            (figures["rewipe_swept_coverage"] >= 0.999, "swept coverage after one re-wipe >= 99.9 %"),
            (abs(figures["rewipe_force_mean_contact_n"] - FORCE_N) <= 0.02 * FORCE_N and
             figures["rewipe_force_rms_err_contact_n"] <= 0.05 * FORCE_N,
             "the re-wipe's mean force in contact within 2 %, its RMS error <= 5 %")]
    print(json.dumps(figures), flush=True)
    taught = figures["period_taught_s"]
    checks = [
        # (The hull of the tool point's path: a swept plan's paths keep off the table's edge.)
        (figures["hull_coverage"] >= 0.98 or tool_m > 0, "hull coverage >= 98 % (hull plans)"),
        (figures["swept_coverage"] >= one_pass,
         f"swept coverage (2 cm tool) >= {one_pass * 100:.0f} %" +
         (f" (planned for a {tool_m} m tool)" if tool_m > 0 else " (planned for the hull)")),
        (abs(figures["force_mean_n"] - FORCE_N) <= 0.02 * FORCE_N, "mean force within 2 %"),
        (abs(figures["force_mean_contact_n"] - FORCE_N) <= 0.02 * FORCE_N,
         "mean force in contact, transits included, within 2 %"),
        (figures["force_rms_err_contact_n"] <= 0.05 * FORCE_N,
         "RMS force error in contact, transits included, <= 5 %"),
        (abs(taught - demo_period) <= 0.02 * demo_period,
         f"learnt period {taught:.4f} s within 2 % of the demonstration's {demo_period:.4f} s"),
        (advance <= 0.01, f"the push halts the phase (advance {advance:.4f} <= 0.01 period)"),
        (figures["periods"] >= copies, "every copy wiped after the push (the stroke resumed)"),
        ("state=done" in wiped, "the wipe ended done"),
        (figures["tick_max_instructions"] <= tick_budget,
         f"worst tick {figures['tick_max_instructions']:.0f} <= {tick_budget} instructions"),
        (figures["overruns"] == 0, "no tick overran"),
        (figures["bus_lost"] == DROPOUT_CYCLES and field(wiped, "missed") <= 3,
         "no frame lost, at most 3 answers missed (but the dropout's)"),
        ("link=active" in final and "state=idle" in final, "the link is back after the reset"),
        (summary["joint_fault"] == 0 and summary["crc"] == 0, "the joints saw no fault"),
        (status == 0, "the firmware exits cleanly"),
    ] + checks
    failed = [what for ok, what in checks if not ok]
    for ok, what in checks:
        print(f"{'ok' if ok else 'FAILED'}: {what}", flush=True)
    return (1 if failed else 0), figures


def differences(first, other):
    """The figures in which two runs differ: forces by more than 1e-3 N, anything else at all
    (wall time aside)."""
    found = []
    for key, value in first.items():
        if key == "wall_s":
            continue
        theirs = other.get(key)
        close = (abs(value - theirs) <= 1e-3 if key.startswith("force_") and
                 isinstance(value, float) and isinstance(theirs, float) else value == theirs)
        if not close:
            found.append(f"{key} {value} against {theirs}")
    return found


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("arm_sim")
    parser.add_argument("image")
    parser.add_argument("preset")
    parser.add_argument("demo_csv")
    parser.add_argument("--region", help="the table: outline and keep_out, table-plane metres")
    parser.add_argument("--tick-budget", type=int, default=20000,
                        help="the worst tick allowed, instructions")
    parser.add_argument("--tool", type=float, default=0.0,
                        help="the board's `tool R` (metres) before the plan, then a `rewipe`")
    parser.add_argument("--runs", type=int, default=1,
                        help="run the script this many times: every run must give the same figures")
    args = parser.parse_args(argv[1:])
    region = DEFAULT_REGION
    if args.region:
        with open(args.region) as f:
            region = json.load(f)
    try:
        status, first = 0, None
        for k in range(1, max(args.runs, 1) + 1):
            print(f"--- run {k} of {args.runs}", flush=True)
            failed, figures = run(args.arm_sim, args.image, args.preset, args.demo_csv, region,
                                  args.tick_budget, args.tool)
            status |= failed
            if first is None:
                first = figures
                continue
            found = differences(first, figures)
            print(f"{'FAILED' if found else 'ok'}: run {k} gives run 1's figures" +
                  (": " + "; ".join(found) if found else ""), flush=True)
            status |= 1 if found else 0
        return status
    except Failure as failure:
        print(f"FAILED: {failure}", flush=True)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
