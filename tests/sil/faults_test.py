#!/usr/bin/env python3
"""Faults end to end on the firmware in the loop (issue 19): the board's image in QEMU against
the simulated LWR4 (arm_sim, as tests/sil/sil_test.py runs them), a wipe interrupted three ways
and continued each time with `resume`:

1. `stop` after the first copy: the board holds; `resume` starts at copy 1;
2. a bus dropout half a period into copy 2 (`silence 40`: HOLD after 3 missed answers, FAULT after 20, the
   bus's rules), then `reset`: `resume` starts at the copy the dropout cut off;
3. a joint fault the arm reports (arm_sim's `joint-fault`: a drive's fault, the arm brakes)
   half a period into copy 3: the link faults, one `reset` clears the board and the arm;
4. QEMU's system reset (the monitor's `system_reset`, as the watchdog would) half a period into
   copy 4: the board boots again, its records load intact (`event ready primitive=1
   plan=<copies>`), the progress comes from retained RAM (`progress=ram`), the bus session is a
   new one so the arm takes the board back, and `resume` starts at the copy being wiped.

5. the whole plan again under arm_sim's seeded chaos both ways (--chaos-seed 1: drops,
   duplicates, reorders, delays, bit flips, truncations; about 2 % of the answers lost), with
   `resume` whenever the link holds;
6. a stalled arm (arm_sim's `stall-arm 10`: frozen sensors, stale answers).

Checks: every copy of the plan is wiped exactly once over the five starts, in order (each
copy's `event wrap`); the progress figures the board reports (`next_copy`, `progress_writes`: one
flash write per stop or fault, none per copy); the link active again after the fault and after
the reset; the dropout's commands as the arm saw them (HOLD at exactly 3 missed answers, FAULT
at exactly 20, torque off from then on); under chaos every copy once, every command through the
chaos accepted or refused with a cause and the damaged ones refused; a clean exit.

    faults_test.py ARM_SIM IMAGE PRESET DEMO_CSV
"""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from sil_test import Bench, Failure, SimulationSession, field  # noqa: E402

# A table of a few copies of the shipped stroke (the search's run time under QEMU).
TABLE = [(-0.2, -0.1), (0.2, -0.1), (0.2, 0.1), (-0.2, 0.1)]
DROPOUT_CYCLES = 40
# Seeded chaos (arm_sim's --chaos-seed 1; per mille of frames): about 2 % of the cycles lose
# their answer, in ones and twos, few enough that the answer rate stays above the link's 95 %.
CHAOS_TO_ARM = "drop=4,duplicate=5,flip=4,truncate=2"
CHAOS_TO_BOARD = "drop=4,duplicate=5,reorder=3,delay=2,flip=4,truncate=2"


class MonitoredSession(SimulationSession):
    """SimulationSession with QEMU's human monitor on a unix socket, for `system_reset`."""

    def __init__(self, image, preset, argument, output, monitor_path):
        super().__init__(image, preset, argument, output)
        self.monitor_path = monitor_path

    def command(self):
        argv = super().command()
        at = argv.index("-monitor") + 1
        argv[at] = f"unix:{self.monitor_path},server=on,wait=off"
        return argv

    def system_reset(self):
        """Asks the monitor for a system reset; returns its socket, to close once the board is
        back. The monitor answers only once the board runs again: while the bench holds the
        board's time the vCPU waits in a semihosting read, and the monitor with it."""
        monitor = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        monitor.connect(self.monitor_path)
        monitor.sendall(b"system_reset\n")
        return monitor


def run(arm_sim, image, preset, demo):
    log = lambda text: print(text, flush=True)  # noqa: E731
    directory = tempfile.mkdtemp(prefix="wiper-faults-")
    to_arm, from_arm = os.path.join(directory, "to_arm"), os.path.join(directory, "from_arm")
    os.mkfifo(to_arm)
    os.mkfifo(from_arm)
    monitor = os.path.join(directory, "monitor")
    checks = []

    def check(ok, what):
        checks.append((ok, what))
        log(f"{'ok' if ok else 'FAILED'}: {what}")

    with MonitoredSession(image, preset, f"bus={to_arm},{from_arm}",
                          lambda line: log("qemu: " + line.rstrip()), monitor) as session:
        session.start()
        arm = subprocess.Popen([arm_sim, "--fifo", f"{to_arm},{from_arm}", "--plant", "lwr4",
                                "--bench-clock", "board", "--idle-timeout-ms", "600000"],
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0)
        session._peers.append(arm)
        bench = Bench(arm, log)
        send = bench.say
        ready = bench.board("event ready", 30)
        check("progress=none" in ready, f"a first boot has no progress ('{ready}')")

        def link_up(when):
            for _ in range(2000):
                send("status")
                status = bench.board("ok status", 10)
                if "link=active" in status:
                    return status
            raise Failure(f"the bus link did not come up {when}")

        link_up("at start")
        send("teach")
        bench.board("event state teach", 10)
        bench.ask(f"demo {demo}", "demo started")
        bench.wait_for("demo done", 300)
        send("learn")
        bench.board("event learned", 300)
        bench.board("event state idle", 30)
        send("table " + " ".join(f"{x},{y}" for x, y in TABLE))
        bench.board("ok table", 10)
        send("plan 1 20000")
        planned = bench.board("event planned", 600)
        bench.board("event state idle", 30)
        copies = int(field(planned, "copies"))
        if copies < 6:
            raise Failure(f"the plan needs 6 copies or more for this test, has {copies}")
        wrapped = []  # the copy of each `event wrap`, over every start of the plan

        def next_wrap():
            while True:
                line = bench.board("event", 900)
                if line.startswith("event wrap"):
                    wrapped.append(int(field(line, "copy")))
                    return line
                if line.startswith("event state done"):
                    raise Failure("the wipe ended before the fault it was to get")

        def half_a_period_after_the_next_wrap():
            """Waits, on the board's time, until half a period into the copy after the next
            wrap (mid-stroke)."""
            at_us = int(field(next_wrap(), "time_us")) + period_us // 2
            bench.ask(f"timer {at_us}", "timer set")
            bench.wait_for("timer reached", 120)

        def status_of(key):
            send("status")
            return int(field(bench.board("ok status", 10), key))

        bench.forget_board_lines()
        # 1. A stop after the first copy.
        send("wipe")
        period_us = int(field(bench.board("ok wipe", 10), "period_s") * 1e6)
        bench.board("event state execute", 10)
        next_wrap()
        send("stop")
        bench.board("event state idle", 30)
        check(status_of("next_copy") == 1, "after a stop in copy 1, next_copy=1")
        check(status_of("progress_writes") == 1, "the stop wrote the progress to flash once")

        # 2. A bus dropout mid-stroke, the fault, its reset.
        send("resume")
        resumed = bench.board("ok resume", 10)
        check(field(resumed, "from_copy") == 1, f"resume from copy 1 ('{resumed}')")
        bench.board("event state execute", 10)
        half_a_period_after_the_next_wrap()
        bench.ask(f"silence {DROPOUT_CYCLES}", "silence ")
        bench.board("event state fault", 60)
        modes = bench.wait_for("silence done", 60).split("modes=")[1]
        # The commands the dropout swallowed, one letter each (T torque, H hold_damp, O torque
        # off): the first is the one the last answer replied to, so the board has missed k
        # answers when it sends command k. HOLD at exactly 3, FAULT at exactly 20, and no torque
        # from then on.
        expected = "T" * 3 + "H" * 17 + "O" * (DROPOUT_CYCLES - 20)
        check(modes == expected, f"HOLD at 3 missed answers, FAULT at 20, no torque after ({modes})")
        send("reset")
        bench.board("ok reset", 10)
        bench.board("event state idle", 60)
        after_fault = link_up("after the fault's reset")
        check(field(after_fault, "next_copy") == 2,
              "after a fault in copy 2, next_copy=2 (copies 0 and 1 done)")
        check(status_of("progress_writes") == 2, "the fault wrote the progress once more")

        # 3. A joint fault the arm reports half a period into copy 3, then `reset`.
        send("resume")
        resumed = bench.board("ok resume", 10)
        check(field(resumed, "from_copy") == 2, f"resume from copy 2 after the fault ('{resumed}')")
        bench.board("event state execute", 10)
        half_a_period_after_the_next_wrap()
        bench.ask("joint-fault", "joint fault")
        bench.board("event state fault", 10)
        send("status")
        check("link=fault" in bench.board("ok status", 10), "the arm's fault faults the link")
        send("reset")
        bench.board("ok reset", 10)
        bench.board("event state idle", 60)
        after_joint_fault = link_up("after the joint fault's reset")
        check(field(after_joint_fault, "next_copy") == 3, "after a joint fault in copy 3, next_copy=3")

        # 4. QEMU's system reset half a period into a stroke.
        send("resume")
        resumed = bench.board("ok resume", 10)
        check(field(resumed, "from_copy") == 3, f"resume from copy 3 after the joint fault ('{resumed}')")
        bench.board("event state execute", 10)
        cut_copy = 4
        half_a_period_after_the_next_wrap()
        monitor = session.system_reset()
        log("bench> system_reset (QEMU monitor)")
        ready = bench.board("event ready", 60)
        monitor.close()
        check(f"primitive=1 plan={copies} next_copy={cut_copy} progress=ram" in ready,
              f"after the reset the records load and the progress is retained ('{ready}')")
        link_up("after the system reset")
        send("resume")
        resumed = bench.board("ok resume", 10)
        check(field(resumed, "from_copy") == cut_copy,
              f"resume from copy {cut_copy} after the reset ('{resumed}')")
        bench.board("event state execute", 10)
        while True:
            line = bench.board("event", 900)
            if line.startswith("event wrap"):
                wrapped.append(int(field(line, "copy")))
            elif line.startswith("event state done"):
                break
            elif line.startswith("event state") and "execute" not in line:
                raise Failure(f"the resumed wipe ended in '{line}'")
        check(wrapped == list(range(copies)),
              f"every copy wiped once, in order, over the five starts ({wrapped})")
        check(status_of("next_copy") == copies, "done: next_copy is the plan's copies")
        check(status_of("progress_writes") == 0,
              "no flash write since the reset: the wipe ran to its end")

        # 5. The whole plan again under seeded chaos both ways; whenever the link holds (three
        # answers missed in a row, or the answer rate below 95 % in a window), `resume`.
        for way, spec in (("to-arm", CHAOS_TO_ARM), ("to-board", CHAOS_TO_BOARD)):
            bench.ask(f"chaos {way} {spec}", f"chaos {way}")
        bench.tolerated = (bench.BOARD + "event error invalid_state",
                           bench.BOARD + "error resume invalid_state")
        send("wipe")
        bench.board("ok wipe", 10)
        chaotic, holds = [], 0
        while True:
            line = bench.board("event", 900)
            if line.startswith("event wrap"):
                chaotic.append(int(field(line, "copy")))
            elif line.startswith("event state done"):
                break
            elif line.startswith("event state idle"):
                holds += 1
                if holds > 20:
                    raise Failure("the chaos held the wipe more than 20 times")
                link_up(f"after hold {holds} under chaos")
                send("resume")
            elif line.startswith("event state fault"):
                raise Failure("the chaos faulted the link")
        for way in ("to-arm", "to-board"):
            bench.ask(f"chaos {way} off", f"chaos {way}")
        bench.tolerated = ()
        under_chaos = link_up("after the chaos")
        log(f"under chaos: {holds} holds, {int(field(under_chaos, 'missed'))} answers missed")
        check(chaotic == list(range(copies)),
              f"under chaos every copy wiped once, in order, over {holds + 1} starts ({chaotic})")

        # 6. A stalled arm: its sensors freeze for 10 cycles while it answers; the board counts
        # the stale states as missed, holds after 3, and takes the link back after the stall
        # (a whole window of answers), no fault.
        bench.ask("stall-arm 10", "stall-arm")
        bench.ask(f"timer {int(field(under_chaos, 'time_us')) + 50000}", "timer set")
        bench.wait_for("timer reached", 60)  # 50 ms on: the stall is over, the link recovering
        send("status")
        during = bench.board("ok status", 10)
        stalled = link_up("after the stalled arm")
        check("link=hold" in during, f"the stalled arm holds the link ('{during[:60]}')")
        check(field(stalled, "missed") - field(under_chaos, "missed") >= 10 and
              "state=done" in stalled,
              "a stalled arm's stale answers count as missed; the link comes back, no fault")
        send("exit")
        bench.board("ok exit", 10)
        summary = json.loads(bench.wait_for('{"bad_stuffing"', 90))
        status = session.wait(timeout=30)
        arm.stdin.close()
    # Every command the chaos let through reached the arm and was accepted or refused with a
    # cause (a frame or two may still be on its way at the exit); the damaged ones were refused
    # (a CRC, a length: a torque is never taken from a damaged frame).
    to_arm = summary["chaos_to_arm"]
    taken = summary["commands_accepted"] + summary["commands_refused"]
    check(0 <= to_arm["sent"] - taken <= 2,
          f"every command through the chaos accepted or refused ({taken} of {to_arm['sent']})")
    damaged = to_arm["flipped"] + to_arm["truncated"]
    check(damaged > 0 and summary["crc"] + summary["length"] > 0.9 * damaged,
          f"the damaged commands refused ({summary['crc']} CRC, {summary['length']} length, "
          f"{damaged} damaged, some of them also dropped)")
    check(summary["joint_fault"] == 0, "the arm ends without a fault")
    check(status == 0, "the firmware exits cleanly")
    return 1 if any(not ok for ok, _ in checks) else 0


def main(argv):
    if len(argv) != 5:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    started = time.monotonic()
    try:
        status = run(*argv[1:])
    except Failure as failure:
        print(f"FAILED: {failure}", flush=True)
        status = 1
    print(f"faults_test: {time.monotonic() - started:.0f} s", flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
