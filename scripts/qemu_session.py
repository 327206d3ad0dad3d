"""A firmware image running in QEMU with its two UARTs on pseudo-terminals.

UART0 is the joint-torque bus (board::serial()), UART1 the command port (board::command_port());
QEMU names the pty behind each (``char device redirected to /dev/pts/N (label bus)``).
Semihosting (the board's console and its exit status) comes out on QEMU's own output, which the
session forwards line by line. Standard library only, so tests can import it:

    from qemu_session import QemuSession
    with QemuSession("build/m4/firmware/wiper-firmware.elf", preset="m4") as session:
        bus, command = session.start()
        ...                      # open `command`, speak docs/commands.md
        status = session.wait(timeout=60)
"""
import os
import re
import shlex
import subprocess
import sys
import termios
import threading
import time
import tty

# Machine and CPU per preset, as in board/mps2-*/board.cmake (WIPER_QEMU_MACHINE, WIPER_QEMU_CPU).
PRESETS = {
    "m4": ("mps2-an386", "cortex-m4"),
    "m7": ("mps2-an500", "cortex-m7"),
    "m3": ("mps2-an385", "cortex-m3"),
}

_PTY_LINE = re.compile(r"char device redirected to (/dev/pts/\d+) \(label (\w+)\)")


class QemuError(RuntimeError):
    """QEMU did not start as asked (missing binary or image, no pty named in time)."""


def qemu_args(preset):
    """QEMU's arguments for a preset, the same as board/CMakeLists.txt's WIPER_QEMU_ARGS."""
    if preset not in PRESETS:
        raise QemuError(f"unknown preset '{preset}' (one of {', '.join(PRESETS)})")
    machine, cpu = PRESETS[preset]
    return ["-machine", machine, "-cpu", cpu, "-nographic", "-monitor", "none",
            "-semihosting-config", "enable=on,target=native"]


def open_raw(path):
    """Opens a pty end for reading and writing with no echo or line editing (else the tty
    would echo the firmware's output straight back into it)."""
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd, termios.TCSANOW)
    return fd


class QemuSession:
    """Starts QEMU on an image with UART0 and UART1 on ptys; start() hands back their paths.

    output: called with each line QEMU prints after the ptys are named (semihosting console,
    QEMU's own messages); default: written to stdout. extra_args: more QEMU arguments, e.g.
    ["-icount", "shift=0"].
    """

    def __init__(self, image, preset="m4", qemu="qemu-system-arm", extra_args=(), output=None):
        self.image = image
        self.preset = preset
        self.qemu = qemu
        self.extra_args = list(extra_args)
        self.output = output or (lambda line: (sys.stdout.write(line), sys.stdout.flush()))
        self.bus_pty = None
        self.command_pty = None
        self.process = None
        self._peers = []
        self._reader = None
        self.lines = []  # everything QEMU printed, for a test to inspect afterwards

    def command(self):
        return [self.qemu, *qemu_args(self.preset), *self.extra_args,
                "-chardev", "pty,id=bus", "-serial", "chardev:bus",
                "-chardev", "pty,id=cmd", "-serial", "chardev:cmd",
                "-kernel", self.image]

    def start(self, timeout=10.0):
        """Starts QEMU; returns (bus_pty, command_pty) once QEMU has named both."""
        if not os.path.exists(self.image):
            raise QemuError(f"no image {self.image}: build it first (cmake --build --preset "
                            f"{self.preset})")
        try:
            self.process = subprocess.Popen(self.command(), stdin=subprocess.DEVNULL,
                                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                            text=True, bufsize=1)
        except FileNotFoundError:
            raise QemuError(f"{self.qemu} not found: install qemu-system-arm "
                            "(scripts/bootstrap does)") from None
        ptys = {}
        timer = threading.Timer(timeout, self.process.kill)
        timer.start()
        try:
            for line in self.process.stdout:
                self.lines.append(line)
                found = _PTY_LINE.search(line)
                if found:
                    ptys[found.group(2)] = found.group(1)
                    if "bus" in ptys and "cmd" in ptys:
                        break
                else:
                    self.output(line)
        finally:
            timer.cancel()
        if "bus" not in ptys or "cmd" not in ptys:
            self.stop()
            raise QemuError("QEMU did not name its pseudo-terminals:\n" + "".join(self.lines))
        self.bus_pty, self.command_pty = ptys["bus"], ptys["cmd"]
        self._reader = threading.Thread(target=self._forward, daemon=True)
        self._reader.start()
        return self.bus_pty, self.command_pty

    def _forward(self):
        for line in self.process.stdout:
            self.lines.append(line)
            self.output(line)

    def start_peer(self, command):
        """Starts a host program against the ptys: `command` (a string, split like a shell
        would) has {bus} and {command} replaced by their paths. Stopped with the session."""
        argv = [part.format(bus=self.bus_pty, command=self.command_pty)
                for part in shlex.split(command)]
        try:
            peer = subprocess.Popen(argv, stdin=subprocess.DEVNULL)
        except FileNotFoundError:
            raise QemuError(f"bus peer {argv[0]} not found") from None
        self._peers.append(peer)
        return peer

    def wait(self, timeout=None):
        """QEMU's exit status (the image's, through semihosting); None if it is still running
        after `timeout` seconds."""
        try:
            status = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None
        if self._reader is not None:
            self._reader.join(timeout=5)
        return status

    def stop(self):
        """Ends QEMU (if still running) and every peer."""
        for peer in self._peers:
            if peer.poll() is None:
                peer.terminate()
                try:
                    peer.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    peer.kill()
        if self.process is not None and self.process.poll() is None:
            self.process.kill()
            self.process.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
        return False


def bridge_stdio(pty_path, stop):
    """Connects stdin/stdout to a pty until `stop` (a threading.Event) is set: what the firmware
    sends is printed, lines typed are sent."""
    fd = open_raw(pty_path)

    def receive():
        while not stop.is_set():
            try:
                data = os.read(fd, 4096)
            except OSError:
                return
            if data:
                sys.stdout.buffer.write(data)
                sys.stdout.flush()
            else:
                time.sleep(0.01)

    threading.Thread(target=receive, daemon=True).start()

    def send():
        for line in sys.stdin.buffer:
            if stop.is_set():
                break
            os.write(fd, line)

    threading.Thread(target=send, daemon=True).start()
    return fd
