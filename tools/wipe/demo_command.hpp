#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe demo [--out DIR] [--demo DEMO.csv] [--zigzag DEMO.csv] [--table REGION.json] [--seed S]
/// [--figures on|off]`: the whole pipeline on the shipped demonstrations and table
/// (tools/wipe/data/): teach on the simulated arm and learn (`wipe sim --teach`), plan (`wipe
/// plan`), wipe with a 1 s push in the middle (`wipe sim --push`) and without; the same for a
/// zigzag stroke; the oscillators (`wipe oscillator`). Prints a summary and writes the steps'
/// outputs, summary.json and the figures (scripts/figures) into DIR, which appears only when
/// every step succeeded.
/// Throws UsageError or InputError.
int run_demo(const std::vector<std::string>& arguments);

}  // namespace wiper::tools
