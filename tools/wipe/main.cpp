// wipe: the host command line of wiper. Subcommands: demo, learn, plan, sim, oscillator, frame.
// Exit status: 0 done, 1 bad input, 2 usage.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "demo_command.hpp"
#include "frame_command.hpp"
#include "learn_command.hpp"
#include "oscillator_command.hpp"
#include "plan_command.hpp"
#include "sim_command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: wipe demo [--out DIR] [--demo DEMO.csv] [--zigzag DEMO.csv] [--table REGION.json]\n"
    "                 [--seed S] [--figures on|off]\n"
    "       wipe learn --demo DEMO.csv [--kernels N] [--out primitive.json]\n"
    "       wipe plan --region REGION.json --primitive primitive.json [--raster N] [--seed S]\n"
    "                 [--budget-ms T] [--start X,Y] [--out plan.json] [--tool-radius R]\n"
    "                 [--coverage C] [--iterations I] [--copies N] [--optimizer sa|ga]\n"
    "       wipe sim --primitive primitive.json --plan plan.json [--push T0,T1,DX,DY]\n"
    "                [--out log.csv] [--force N] [--table-origin X,Y,Z] [--resolution M]\n"
    "                [--braking-gain A]\n"
    "       wipe sim --teach DEMO.csv --out-primitive primitive.json [--kernels N]\n"
    "                [--table-origin X,Y,Z]\n"
    "       wipe oscillator --out DIR [--period S] [--stop T0,T1]\n"
    "       wipe frame decode < FRAME.bin\n"
    "       wipe frame encode --type cmd|state [--json FILE] > FRAME.bin\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h") {
    std::cerr << kUsage;
    return arguments.empty() ? 2 : 0;
  }
  const std::string command = arguments[0];
  const std::vector<std::string> rest(arguments.begin() + 1, arguments.end());
  try {
    if (command == "demo") {
      return wiper::tools::run_demo(rest);
    }
    if (command == "learn") {
      return wiper::tools::run_learn(rest);
    }
    if (command == "plan") {
      return wiper::tools::run_plan(rest);
    }
    if (command == "sim") {
      return wiper::tools::run_sim(rest);
    }
    if (command == "oscillator") {
      return wiper::tools::run_oscillator(rest);
    }
    if (command == "frame") {
      return wiper::tools::run_frame(rest);
    }
    throw wiper::tools::UsageError("unknown command '" + command + "'");
  } catch (const wiper::tools::UsageError& error) {
    std::cerr << "wipe " << command << ": " << error.what() << '\n' << kUsage;
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "wipe " << command << ": " << error.what() << '\n';
    return 1;
  }
}
