#!/usr/bin/env python3
"""Firmware in the loop: the board's image in QEMU, its joint-torque bus on the emulator's
simulation bus (two host FIFOs opened by semihosting: board::simulation_bus, arm_sim --fifo;
QEMU 7.2 feeds the emulated UART one byte per main-loop turn, about 30 bus cycles/s, so the
UART path has its own slower test, bus.uart_against_simulated_joints) to the host's simulated
LWR4 (arm_sim --plant lwr4), its UART1 (the command port) on a pty, driven here over
docs/commands.md: teach from a recorded demonstration, learn, plan a table, wipe with a push in
the middle. Checks swept coverage >= 99 %, the mean normal force within 10 % of the target, that
the push halts the phase and the stroke resumes, and no bus fault.

Pacing is lock-step on the bus: the arm takes one 1 ms step per command frame, so the arm's time
is the board's tick count however fast QEMU runs; the bench's script (the demonstration, the
push) runs on the arm's time.

    sil_test.py ARM_SIM IMAGE PRESET DEMO_CSV

Coverage and force are judged on the board's strokes only: each `event wrap` gives the
period's begin and end on the bus clock (the transits to a copy are before the begin).

Measured (2026-12-18, five runs, 8-12 s of wall time each): learnt period 1.2118 s, 6-7
copies on the 0.4 m x 0.2 m table, wipe at the speed-limited 2.73 s, swept coverage 1.000,
mean force 9.88-10.00 N (RMS error 1.1-1.9 N), phase advance 0.000 over the 1 s push (0.37
unbraked), no bus errors. The copies differ between runs because the teach window does: the
`teach` command and the demonstration's start, and the demonstration's end and `learn`, are a
wall-clock moment apart while the board keeps ticking.

WIPER_SIL_TRACE=PATH keeps arm_sim's per-cycle trace (arm_sim --trace).
"""
import json
import os
import select
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
from qemu_session import QemuSession, open_raw  # noqa: E402

FORCE_N = 10.0  # the firmware's default normal force
# A 0.4 m × 0.2 m table, centred on the table frame's origin (table-plane metres): within the
# LWR4's reach with the tool down (the board refuses a 0.5 m × 0.3 m one: its corners stretch
# the arm).
TABLE = [(-0.2, -0.1), (0.2, -0.1), (0.2, 0.1), (-0.2, 0.1)]


class Failure(Exception):
    pass


class SimulationSession(QemuSession):
    """QemuSession whose semihosting carries `argument` as the image's command line."""

    def __init__(self, image, preset, argument, output):
        # -icount shift=0: the board's clock counts instructions, so its longest tick
        # (status tick_max_ns) is the tick's cost in instructions.
        super().__init__(image, preset=preset, output=output, extra_args=["-icount", os.environ.get("WIPER_SIL_ICOUNT", "shift=0,sleep=off")])
        self.argument = argument

    def command(self):
        argv = super().command()
        at = argv.index("-semihosting-config") + 1
        argv[at] += ",arg=firmware,arg=" + self.argument.replace(",", ",,")
        return argv


class Lines:
    """Lines from a file descriptor. wait_for takes the first line with a prefix and leaves the
    others queued for later waits (an event is never lost while a reply is awaited)."""

    def __init__(self, fd, name, log):
        self.fd, self.name, self.log, self.buffer, self.queue = fd, name, log, b"", []

    def wait_for(self, prefix, timeout):
        deadline = time.monotonic() + timeout
        while True:
            for i, text in enumerate(self.queue):
                if text.startswith(prefix):
                    del self.queue[i]
                    return text
                if text.startswith("error") or text.startswith("event error"):
                    raise Failure(f"{self.name} answered '{text}' while waiting for '{prefix}'")
            left = deadline - time.monotonic()
            if left <= 0:
                raise Failure(f"no '{prefix}' from {self.name} in {timeout:.0f} s")
            ready, _, _ = select.select([self.fd], [], [], min(left, 1.0))
            if ready:
                data = os.read(self.fd, 4096)
                if not data:
                    raise Failure(f"{self.name} closed while waiting for '{prefix}'")
                self.buffer += data
                while b"\n" in self.buffer:
                    line, self.buffer = self.buffer.split(b"\n", 1)
                    text = line.decode(errors="replace").strip()
                    if text:
                        self.log(f"{self.name}: {text}")
                        self.queue.append(text)


def field(line, key):
    for word in line.split():
        if word.startswith(key + "="):
            return float(word.split("=", 1)[1].split(",")[0])
    raise Failure(f"no {key}= in '{line}'")


def run(arm_sim, image, preset, demo):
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
        bus, command = session.start()
        arm = subprocess.Popen([arm_sim, "--fifo", f"{to_arm},{from_arm}", "--plant", "lwr4",
                                "--idle-timeout-ms", "600000"] + trace,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0)
        session._peers.append(arm)
        board = Lines(open_raw(command), "board", log)
        bench = Lines(arm.stdout.fileno(), "arm", log)

        def send(text):
            log(f"> {text}")
            os.write(board.fd, (text + "\n").encode())

        def script(text):
            log(f"bench> {text}")
            arm.stdin.write((text + "\n").encode())
            arm.stdin.flush()

        board.wait_for("event ready", 30)
        for _ in range(200):  # the link comes up once arm_sim answers
            send("status")
            status = board.wait_for("ok status", 10)
            if "link=active" in status:
                break
            time.sleep(0.2)
        else:
            raise Failure("the bus link did not come up")

        # TEACH: the hand replays the recorded demonstration.
        send("teach")
        board.wait_for("event state teach", 10)
        script(f"demo {demo}")
        bench.wait_for("demo started", 10)
        bench.wait_for("demo done", 300)
        send("learn")
        learned = board.wait_for("event learned", 300)
        board.wait_for("event state idle", 30)

        # PLAN the table.
        send("table " + " ".join(f"{x},{y}" for x, y in TABLE))
        board.wait_for("ok table", 10)
        send("plan 1 100000")
        planned = board.wait_for("event planned", 600)
        board.wait_for("event state idle", 30)
        copies = int(field(planned, "copies"))
        cell_m = field(planned, "cell_m")

        # EXECUTE, measured by the bench; a push 5 cm aside for a second after three periods.
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as region:
            json.dump({"outline": [list(p) for p in TABLE]}, region)
        script(f"measure {region.name} {cell_m} {FORCE_N}")
        bench.wait_for("measuring", 10)
        board.queue.clear()  # the events of teach, learn and plan, already seen
        send("wipe")
        wiping = board.wait_for("ok wipe", 10)
        board.wait_for("event state execute", 10)
        pushed = None
        done = None
        while done is None:
            line = board.wait_for("event", 900)
            if line.startswith("event wrap"):
                script(f"stroke-end {int(field(line, 'time_us'))} {int(field(line, 'begin_us'))}")
                if pushed is None and field(line, "periods") >= 3:
                    send("status")
                    before = board.wait_for("ok status", 10)
                    script("push 0.05,0 1.0")
                    bench.wait_for("push started", 10)
                    bench.wait_for("push released", 120)
                    send("status")
                    after = board.wait_for("ok status", 10)
                    bench.wait_for("push done", 120)  # and a second to settle
                    pushed = (before, after)
            elif line.startswith("event state done"):
                done = line
            elif line.startswith("event state"):
                raise Failure(f"the wipe ended in '{line}'")
        script("report")
        report = json.loads(bench.wait_for("{", 60))
        os.unlink(region.name)
        send("status")
        final = board.wait_for("ok status", 10)
        send("exit")
        board.wait_for("ok exit", 10)
        status = session.wait(timeout=30)
        arm.stdin.close()
        summary = json.loads(bench.wait_for('{"bad_stuffing"', 90))

    # The push: phase advance over the second it lasted (the status replies come a few ticks
    # after the bench's events), against the period the wipe runs at.
    progress = lambda s: field(s, "periods") + field(s, "phase")  # noqa: E731
    advance = progress(pushed[1]) - progress(pushed[0])
    period = field(wiping, "period_s")
    pushed_s = (field(pushed[1], "time_us") - field(pushed[0], "time_us")) * 1e-6
    figures = {
        "period_s": period, "nrms": field(learned, "nrms"), "copies": copies,
        "raster_coverage": field(planned, "coverage"),
        "swept_coverage": report["swept_coverage"], "force_mean_n": report["force_mean_n"],
        "force_rms_err_n": report["force_rms_err_n"], "periods": field(done, "periods"),
        "phase_advance_during_push": advance, "pushed_s": pushed_s,
        "unbraked_advance": pushed_s / period, "period_taught_s": field(learned, "period_s"),
        "tick_max_instructions": field(final, "tick_max_ns"),
        "tick_max_execute_instructions": field(final, "tick_max_execute_ns"),
        "board_ticks": field(final, "ticks"), "overruns": field(final, "overruns"),
        "bus_missed": field(final, "missed"), "arm_cycles": summary["cycles"],
        "bus_crc_errors": summary["crc"], "bus_lost": summary["lost"],
        "joint_fault": summary["joint_fault"], "qemu_exit": status,
        "wall_s": round(time.monotonic() - started, 1)}
    print(json.dumps(figures), flush=True)
    checks = [
        (figures["swept_coverage"] >= 0.99, "swept coverage >= 99 %"),
        (abs(figures["force_mean_n"] - FORCE_N) <= 0.1 * FORCE_N, "mean force within 10 %"),
        (advance < 0.25 * figures["unbraked_advance"], "the push halts the phase"),
        (figures["periods"] >= copies, "every copy wiped after the push (the stroke resumed)"),
        ("link=active" in final and "state=done" in final, "no bus fault, wipe done"),
        (summary["joint_fault"] == 0 and summary["crc"] == 0, "the joints saw no fault"),
        (status == 0, "the firmware exits cleanly"),
    ]
    failed = [what for ok, what in checks if not ok]
    for what in failed:
        print(f"FAILED: {what}", flush=True)
    return 1 if failed else 0


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        return run(*argv[1:])
    except Failure as failure:
        print(f"FAILED: {failure}", flush=True)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
