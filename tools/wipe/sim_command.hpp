#pragma once

#include <string>
#include <vector>

namespace wiper::tools {

/// `wipe sim --primitive primitive.json --plan plan.json [--push T0,T1,DX,DY] [--out log.csv]`:
/// executes the plan closed loop on the simulated arm through the bus and prints one JSON
/// line. `wipe sim --teach DEMO.csv --out-primitive primitive.json`: a person guides the arm
/// through the demonstration in TEACH mode; the board records at 1 kHz and learns it. Throws
/// UsageError or InputError; no file is written on error.
int run_sim(const std::vector<std::string>& arguments);

}  // namespace wiper::tools
