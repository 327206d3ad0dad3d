#!/usr/bin/env python3
"""Runs tests/bus/bus_uart_probe in QEMU with its UART on a pseudo-terminal and the host's
arm_sim (the simulated joints) on the other end; passes when the probe exits 0.

  bus_uart_test.py ARM_SIM IMAGE QEMU [QEMU ARGUMENTS...]
"""
import os
import re
import subprocess
import sys


def main():
    arm_sim, image = sys.argv[1:3]
    qemu = sys.argv[3:]
    if not os.path.exists(arm_sim):
        print(f"{arm_sim} is missing: build the host preset first (scripts/test does)")
        return 1
    board = subprocess.Popen(
        [*qemu, "-chardev", "pty,id=bus", "-serial", "chardev:bus", "-kernel", image],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    path = None
    lines = []
    for line in board.stdout:
        lines.append(line)
        found = re.search(r"redirected to (/dev/pts/\d+)", line)
        if found:
            path = found.group(1)
            break
    if path is None:
        board.kill()
        print("".join(lines) + "QEMU did not name its pseudo-terminal")
        return 1
    arm = subprocess.Popen([arm_sim, "--tty", path, "--idle-timeout-ms", "20000"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        rest, _ = board.communicate(timeout=240)
    except subprocess.TimeoutExpired:
        board.kill()
        arm.kill()
        print("".join(lines) + "timed out")
        return 1
    arm.terminate()
    arm_out, _ = arm.communicate(timeout=30)
    print("".join(lines) + rest + (("arm_sim: " + arm_out) if arm_out else ""))
    return board.returncode


if __name__ == "__main__":
    sys.exit(main())
