#!/usr/bin/env python3
"""Tests of `wipe frame`: encode → decode round trips, the default frame, one error line naming
the failed check (exit 1) for every kind of bad frame, exit 2 for usage mistakes.

  wipe_frame_test.py WIPE_BINARY
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

WIPE = None


def run(args, data=b""):
    return subprocess.run([WIPE, "frame", *args], input=data, capture_output=True, timeout=60)


def crc32c(data):
    crc = 0xFFFFFFFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ 0x82F63B78 if crc & 1 else crc >> 1
    return crc ^ 0xFFFFFFFF


class FrameTool(unittest.TestCase):
    def encode(self, kind, fields=None):
        with tempfile.TemporaryDirectory() as directory:
            args = ["encode", "--type", kind]
            if fields is not None:
                path = os.path.join(directory, "fields.json")
                with open(path, "w") as file:
                    json.dump(fields, file)
                args += ["--json", path]
            result = run(args)
        return result

    def test_default_command_is_torque_off_and_zero(self):
        result = self.encode("cmd")
        self.assertEqual(result.returncode, 0, result.stderr)
        frame = result.stdout
        self.assertEqual(len(frame), 60)
        self.assertEqual(frame[:4], b"JT\x01\x01")
        self.assertEqual(struct.unpack_from("<I", frame, 56)[0], crc32c(frame[:56]))
        decoded = json.loads(run(["decode"], frame).stdout)
        self.assertEqual(decoded["mode"], "torque_off")
        self.assertEqual(decoded["torque_mnm"], [0] * 7)

    def test_decode_output_encodes_back_to_the_same_bytes(self):
        fields = {"type": "state", "data_id": 258, "session_id": 4023233417,
                  "sequence": 4294967295, "ack_sequence": 17, "time_us": 99, "drive_state": 5,
                  "fault_code": 2, "status_flags": 9, "sample_counter": 123456,
                  "position_urad": [-2967000, 1, 2, 3, 4, 5, 2967000],
                  "velocity_urad_s": [7] * 7, "torque_mnm": [-2147483648, 0, 0, 0, 0, 0, 2147483647],
                  "applied_torque_mnm": [1] * 7, "temperature_decidegc": [-400, 0, 0, 0, 0, 0, 850],
                  "joint_valid_mask": 127}
        first = self.encode("state", fields)
        self.assertEqual(first.returncode, 0, first.stderr)
        self.assertEqual(len(first.stdout), 164)
        decoded = json.loads(run(["decode"], first.stdout).stdout)
        self.assertEqual(decoded, fields)
        again = self.encode("state", decoded)
        self.assertEqual(again.stdout, first.stdout)
        command = {"mode": "torque", "enable_request": True, "torque_mnm": [1000, -1000, 0, 0, 0, 0, 5]}
        frame = self.encode("cmd", command).stdout
        decoded = json.loads(run(["decode"], frame).stdout)
        self.assertEqual(decoded["mode"], "torque")
        self.assertEqual(decoded["torque_mnm"], command["torque_mnm"])
        self.assertTrue(decoded["enable_request"])

    def test_each_bad_frame_names_its_check(self):
        good = self.encode("cmd", {"sequence": 3}).stdout

        def fixed(frame):
            return frame[:-4] + struct.pack("<I", crc32c(frame[:-4]))

        cases = {
            "length": [good[:-1], good + b"\0", b"", fixed(good[:6] + b"\x21" + good[7:])],
            "magic": [fixed(b"KT" + good[2:])],
            "version": [fixed(good[:2] + b"\x02" + good[3:])],
            "crc": [good[:20] + bytes([good[20] ^ 1]) + good[21:]],
            "type": [fixed(good[:3] + b"\x02" + good[4:]), fixed(good[:3] + b"\x07" + good[4:])],
            "reserved": [fixed(good[:26] + b"\x01" + good[27:])],
            "value": [fixed(good[:24] + b"\x09" + good[25:])],
        }
        for check, frames in cases.items():
            for frame in frames:
                result = run(["decode"], frame)
                self.assertEqual(result.returncode, 1, check)
                lines = result.stderr.decode().strip().splitlines()
                self.assertEqual(len(lines), 1)
                self.assertIn(f"rejected by the {check} check", lines[0])

    def test_bad_fields_and_usage(self):
        for fields in ({"torque_mnm": [1, 2, 3]}, {"mode": "fly"}, {"sequence": -1},
                       {"sequence": 2 ** 32}, {"torqe_mnm": [0] * 7}, {"type": "state"},
                       {"enable_request": 1}):
            result = self.encode("cmd", fields)
            self.assertEqual(result.returncode, 1, fields)
            self.assertEqual(len(result.stderr.decode().strip().splitlines()), 1)
            self.assertEqual(result.stdout, b"")
        self.assertEqual(run(["encode", "--type", "heartbeat"]).returncode, 2)
        self.assertEqual(run(["encode"]).returncode, 2)
        self.assertEqual(run(["transmit"]).returncode, 2)
        self.assertEqual(run([]).returncode, 2)


if __name__ == "__main__":
    WIPE = sys.argv[1]
    unittest.main(argv=sys.argv[:1], verbosity=2)
