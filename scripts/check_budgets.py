#!/usr/bin/env python3
"""Checks a target image against board/budgets.json, or the stack frames of the product code.

  check_budgets.py image --budgets F --board B --elf IMAGE.elf [--size S] [--nm N]
  check_budgets.py stack --budgets F --objects DIR [DIR ...]

Prints what it measured; exits 1 when a budget is exceeded or a forbidden symbol is linked.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

FLASH_SECTIONS = {".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".preinit_array",
                  ".init_array", ".fini_array", ".data"}
# .bss_axi: statics the stm32h743 spills from its DTCM into AXI SRAM (board/stm32h743/memory.ld).
RAM_SECTIONS = {".stack", ".data", ".bss", ".bss_axi"}
# Symbols that must never be linked into a target image: the heap, exceptions, newlib stdio
# and newlib's assert (which pulls stdio and the heap).
FORBIDDEN_SYMBOLS = {"malloc", "_malloc_r", "free", "_free_r", "_sbrk", "_sbrk_r", "_Znwj",
                     "_Znaj", "__cxa_throw", "__cxa_allocate_exception", "printf", "_printf_r",
                     "_vfprintf_r", "_svfprintf_r", "fiprintf", "__assert_func"}


def load_budgets(path, board):
    budgets = json.loads(pathlib.Path(path).read_text())
    images = dict(budgets["images"])
    images.update(budgets.get("boards", {}).get(board, {}).get("images", {}))
    return images, budgets["stack"]


def section_sizes(size_tool, elf):
    output = subprocess.run([size_tool, "-A", "-d", elf], check=True, capture_output=True,
                            text=True).stdout
    sizes = {}
    for line in output.splitlines():
        fields = line.split()
        if len(fields) >= 3 and fields[0].startswith(".") and fields[1].isdigit():
            sizes[fields[0]] = int(fields[1])
    return sizes


def check_image(args):
    images, _ = load_budgets(args.budgets, args.board)
    name = pathlib.Path(args.elf).name.removesuffix(".elf")
    budget = images.get(name, images["*"])
    sizes = section_sizes(args.size, args.elf)
    flash = sum(size for section, size in sizes.items() if section in FLASH_SECTIONS)
    ram = sum(size for section, size in sizes.items() if section in RAM_SECTIONS)
    failures = []
    for label, used, limit in (("flash", flash, budget["flash_bytes"]),
                               ("ram", ram, budget["ram_bytes"])):
        verdict = "ok" if used <= limit else "OVER BUDGET"
        print(f"{name} on {args.board}: {label} {used} of {limit} bytes "
              f"({100.0 * used / limit:.1f}%) {verdict}")
        if used > limit:
            failures.append(label)
    print("  sections: " + ", ".join(f"{s} {sizes[s]}" for s in sorted(sizes)
                                       if s in FLASH_SECTIONS | RAM_SECTIONS))

    symbols = subprocess.run([args.nm, "--defined-only", args.elf], check=True,
                             capture_output=True, text=True).stdout
    linked = {line.split()[-1] for line in symbols.splitlines() if line.strip()}
    forbidden = sorted(linked & FORBIDDEN_SYMBOLS)
    if forbidden:
        print("  forbidden symbols linked: " + ", ".join(forbidden))
        failures.append("symbols")
    return 1 if failures else 0


# gcc -fstack-usage: "file:line:column:signature<TAB>bytes<TAB>static|dynamic|bounded"
SU_LINE = re.compile(r"^(?P<where>[^:]+:\d+):\d+:(?P<function>.*)\t(?P<bytes>\d+)\t(?P<kind>\S+)$")


def shorten(text, width=110):
    return text if len(text) <= width else text[:width - 3] + "..."


def check_stack(args):
    _, stack_budget = load_budgets(args.budgets, "")
    limit = stack_budget["max_frame_bytes"]
    frames = []
    for directory in args.objects:
        for su in pathlib.Path(directory).rglob("*.su"):
            for line in su.read_text().splitlines():
                match = SU_LINE.match(line)
                if match:
                    frames.append((int(match["bytes"]), match["kind"], match["function"],
                                   match["where"]))
    if not frames:
        print("no .su files found: was the code built with -fstack-usage?")
        return 1
    frames.sort(reverse=True)
    print(f"{len(frames)} functions; largest stack frames (budget {limit} bytes per frame):")
    for size, kind, function, where in frames[:10]:
        print(f"  {size:6d} {kind:8s} {shorten(function)}  ({where})")
    over = [f for f in frames if f[0] > limit]
    dynamic = [f for f in frames if f[1] == "dynamic"]
    for size, kind, function, where in over:
        print(f"OVER BUDGET: {function} uses {size} bytes ({where})")
    for size, kind, function, where in dynamic:
        print(f"DYNAMIC FRAME: {function} ({where}) has an unbounded stack frame")
    if not over and not dynamic:
        print("stack frames within budget")
    return 1 if over or dynamic else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="mode", required=True)
    image = sub.add_parser("image")
    image.add_argument("--budgets", required=True)
    image.add_argument("--board", required=True)
    image.add_argument("--elf", required=True)
    image.add_argument("--size", default="arm-none-eabi-size")
    image.add_argument("--nm", default="arm-none-eabi-nm")
    stack = sub.add_parser("stack")
    stack.add_argument("--budgets", required=True)
    stack.add_argument("--objects", nargs="+", required=True)
    args = parser.parse_args()
    return check_image(args) if args.mode == "image" else check_stack(args)


if __name__ == "__main__":
    sys.exit(main())
