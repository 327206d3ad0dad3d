#!/usr/bin/env python3
"""Writes the `wipe demo` inputs (run from this folder; the outputs are committed):

- demo_stroke.csv: a person's roundish wiping stroke as a tracker would give it, t,x,y at
  100 Hz for 8 s: an ellipse about 22 x 12 cm at about 1.3 s a turn, each turn a little larger
  or smaller and slower or faster than the last, drifting 1 cm, with 0.5 mm of noise.
- zigzag_stroke.csv: a zigzag stroke the same way: back and forth 20 cm across while going
  6 cm up and back down, four strokes a period of about 1.6 s (the paper's Fig. 6).
- demo_table.json: a 0.5 m x 0.25 m table with a cup (a 9 cm circle) on it.

Seeded: the same files every time.
"""
import json
import math
import random

rng = random.Random(20261218)
rows = ["t,x,y"]
phase = 0.0
amplitude, speed = 1.0, 1.0
for k in range(801):
    t = k * 0.01
    if k % 130 == 0:  # about once a turn the hand changes a little
        amplitude = 1.0 + rng.uniform(-0.06, 0.06)
        speed = 1.0 + rng.uniform(-0.05, 0.05)
    phase += 2.0 * math.pi * 0.01 * speed / 1.3
    x = 0.11 * amplitude * math.cos(phase) + 0.01 * t / 8.0 + rng.gauss(0.0, 0.0005)
    y = 0.06 * amplitude * math.sin(phase) + rng.gauss(0.0, 0.0005)
    rows.append(f"{t:.3f},{x:.5f},{y:.5f}")
with open("demo_stroke.csv", "w") as file:
    file.write("\n".join(rows) + "\n")

rows = ["t,x,y"]
phase = 0.0
for k in range(1001):
    t = k * 0.01
    if k % 160 == 0:
        amplitude = 1.0 + rng.uniform(-0.05, 0.05)
        speed = 1.0 + rng.uniform(-0.04, 0.04)
    phase += 0.01 * speed / 1.6
    turn = phase % 1.0
    # x: a triangle wave of four strokes per period, smoothed at the turns; y: up then down.
    x = 0.1 * amplitude * (2.0 / math.pi) * math.asin(math.sin(2.0 * math.pi * 2.0 * turn))
    y = 0.03 * amplitude * (1.0 - math.cos(2.0 * math.pi * turn))
    rows.append(f"{t:.3f},{x + rng.gauss(0.0, 0.0005):.5f},{y + rng.gauss(0.0, 0.0005):.5f}")
with open("zigzag_stroke.csv", "w") as file:
    file.write("\n".join(rows) + "\n")

cup = [[round(0.33 + 0.045 * math.cos(2 * math.pi * i / 12), 4),
        round(0.12 + 0.045 * math.sin(2 * math.pi * i / 12), 4)] for i in range(12)]
table = {"outline": [[0.0, 0.0], [0.5, 0.0], [0.5, 0.25], [0.0, 0.25]], "keep_out": [cup]}
with open("demo_table.json", "w") as file:
    json.dump(table, file, indent=1)
    file.write("\n")
