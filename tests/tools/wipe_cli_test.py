#!/usr/bin/env python3
"""The `wipe` command line as a whole: `wipe --help` names every subcommand, `wipe SUBCOMMAND
--help` lists every option the subcommand takes (the contracts below), and every usage mistake
is one line on stderr with exit status 2.

  wipe_cli_test.py WIPE_BINARY
"""
import subprocess
import sys
import unittest

WIPE = None
OPTIONS = {
    "demo": ["--out", "--demo", "--zigzag", "--table", "--seed", "--figures"],
    "learn": ["--demo", "--kernels", "--out"],
    "plan": ["--region", "--primitive", "--raster", "--seed", "--budget-ms", "--start", "--out",
             "--tool-radius", "--coverage", "--iterations", "--copies", "--optimizer"],
    "sim": ["--primitive", "--plan", "--push", "--out", "--force", "--table-origin",
            "--resolution", "--braking-gain", "--teach", "--out-primitive", "--kernels"],
    "oscillator": ["--out", "--period", "--stop"],
    "frame": ["decode", "encode", "--type", "--json"],
}


def run(*args):
    return subprocess.run([WIPE, *args], capture_output=True, text=True, timeout=60)


class CommandLine(unittest.TestCase):
    def test_help_names_every_subcommand_and_option(self):
        everything = run("--help")
        self.assertEqual(everything.returncode, 0)
        for subcommand, options in OPTIONS.items():
            self.assertIn(f"wipe {subcommand}", everything.stdout)
            one = run(subcommand, "--help")
            self.assertEqual(one.returncode, 0, subcommand)
            for option in options:
                self.assertIn(option, one.stdout, f"wipe {subcommand} --help lacks {option}")

    def test_usage_mistakes_are_one_line_and_exit_2(self):
        for args in ([], ["polish"], ["plan", "--bogus", "1"], ["learn"], ["demo", "--seed"],
                     ["oscillator", "--out", ".", "--period", "0"]):
            result = run(*args)
            self.assertEqual(result.returncode, 2, args)
            self.assertEqual(len(result.stderr.strip().splitlines()), 1, (args, result.stderr))
            self.assertEqual(result.stdout, "", args)


if __name__ == "__main__":
    WIPE = sys.argv.pop(1)
    unittest.main()
