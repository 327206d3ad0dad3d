#!/usr/bin/env python3
"""The firmware's self-check on the serial port, seen from outside: QEMU's UART0 (the joint bus)
goes to a file, which must begin with the self-check's idle fill (eight frame delimiters alone,
docs/bus-protocol.md) and hold nothing but COBS frames after it (the application's commands to
the arm): never text the joints would have to decode.

    uart_idle_fill_test.py QEMU_COMMAND... -- IMAGE COMMANDS_FILE
"""
import os
import subprocess
import sys
import tempfile


def cobs_decodes(run):
    """True if `run` (the non-zero bytes between two delimiters) is valid COBS: each code byte
    k is followed by k - 1 data bytes, all within the run."""
    at = 0
    while at < len(run):
        if at + run[at] > len(run):
            return False  # a block cut short by the delimiter
        at += run[at]
    return True


def main(argv):
    split = argv.index("--")
    qemu, (image, commands) = argv[1:split], argv[split + 1:]
    with tempfile.TemporaryDirectory() as scratch:
        uart = os.path.join(scratch, "uart0.bin")
        with open(commands, "rb") as stdin:
            run = subprocess.run([*qemu, "-serial", f"file:{uart}", "-serial", "stdio",
                                  "-kernel", image], stdin=stdin, capture_output=True,
                                 timeout=120)
        with open(uart, "rb") as f:
            sent = f.read()
    output = (run.stdout + run.stderr).decode(errors="replace")
    failures = []
    if run.returncode != 0:
        failures.append(f"the firmware exited {run.returncode}")
    if "serial port" not in output or "self-check passed" not in output:
        failures.append("no passed self-check in the console output")
    if not sent.startswith(bytes(8)):
        failures.append(f"the bus began with {sent[:64]!r}, not eight delimiters")
    runs = [run for run in sent.split(b"\0") if run]
    bad = [run for run in runs if not cobs_decodes(run)]
    if bad:
        failures.append(f"{len(bad)} of the bus's {len(runs)} runs are not COBS: {bad[0][:64]!r}")
    for failure in failures:
        print("FAIL:", failure)
    if failures:
        print(output[-2000:])
        return 1
    print(f"the bus got eight delimiters, then {len(runs)} COBS frames; the self-check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
