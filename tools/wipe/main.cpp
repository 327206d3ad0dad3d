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

struct Subcommand {
  const char* name;
  const char* usage;  ///< every option it takes
  const char* what;
};

constexpr Subcommand kSubcommands[] = {
    {"demo",
     "wipe demo [--out DIR] [--demo DEMO.csv] [--zigzag DEMO.csv] [--table REGION.json]\n"
     "          [--seed S] [--figures on|off]\n",
     "the whole pipeline on the shipped demonstrations and table, a summary and the figures"},
    {"learn", "wipe learn --demo DEMO.csv [--kernels N] [--out primitive.json]\n",
     "a demonstration's period and stroke, fitted with Gauss kernels"},
    {"plan",
     "wipe plan --region REGION.json --primitive primitive.json [--raster N|auto] [--seed S]\n"
     "          [--budget-ms T] [--start X,Y] [--end X,Y] [--entries any|anchor]\n"
     "          [--out plan.json] [--tool-radius R]\n"
     "          [--coverage C] [--spill-limit S] [--iterations I] [--copies N]\n"
     "          [--optimizer sa|ga] [--scale-range LO,HI] [--weights D1,D2,D3]\n"
     "          [--start-layout lattice|gaps] [--footprint hull|swept]\n"
     "          [--tracking-margin M] [--keep-out-clearance C] [--wiped MAP.json]\n"
     "          [--arm lwr4 [--table-origin X,Y,Z] [--table-normal NX,NY,NZ]]\n",
     "copies of the stroke covering a table, ordered into a path"},
    {"sim",
     "wipe sim --primitive primitive.json --plan plan.json [--push T0,T1,DX,DY]\n"
     "         [--out log.csv] [--force N] [--table-origin X,Y,Z] [--table-normal NX,NY,NZ] "
     "[--resolution M]\n"
     "         [--braking-gain A] [--tool-radius R] [--out-map MAP.json]\n"
     "         [--rewipe [--rewipe-footprint hull|swept]]\n"
     "wipe sim --teach DEMO.csv --out-primitive primitive.json [--kernels N]\n"
     "         [--table-origin X,Y,Z] [--table-normal NX,NY,NZ]\n",
     "a plan wiped on the simulated LWR4, or a demonstration taught to it"},
    {"oscillator", "wipe oscillator --out DIR [--period S] [--stop T0,T1]\n",
     "the paper's two oscillators: limit cycle and full stop (Figs. 1 and 2)"},
    {"frame",
     "wipe frame decode < FRAME.bin\n"
     "wipe frame encode --type cmd|state [--json FILE] > FRAME.bin\n",
     "the joint-torque bus's frames, decoded and encoded"},
};

const Subcommand* find(const std::string& name) {
  for (const Subcommand& s : kSubcommands) {
    if (name == s.name) {
      return &s;
    }
  }
  return nullptr;
}

void print_help(std::ostream& out) {
  out << "wipe: the host tools of wiper (README.md). Subcommands:\n";
  for (const Subcommand& s : kSubcommands) {
    out << "\n  " << s.name << ": " << s.what << "\n" << s.usage;
  }
  out << "\n`wipe SUBCOMMAND --help` shows one. Exit status: 0 done, 1 bad input, 2 usage.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  if (!arguments.empty() && (arguments[0] == "--help" || arguments[0] == "-h")) {
    print_help(std::cout);
    return 0;
  }
  if (arguments.empty()) {
    std::cerr
        << "wipe: give a subcommand (demo, learn, plan, sim, oscillator, frame; wipe --help)\n";
    return 2;
  }
  const std::string command = arguments[0];
  const std::vector<std::string> rest(arguments.begin() + 1, arguments.end());
  const Subcommand* subcommand = find(command);
  if (subcommand == nullptr) {
    std::cerr << "wipe: unknown subcommand '" << command << "' (wipe --help lists them)\n";
    return 2;
  }
  for (const std::string& argument : rest) {
    if (argument == "--help" || argument == "-h") {
      std::cout << subcommand->what << ":\n" << subcommand->usage;
      return 0;
    }
  }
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
    return wiper::tools::run_frame(rest);
  } catch (const wiper::tools::UsageError& error) {
    std::cerr << "wipe " << command << ": " << error.what() << " (wipe " << command
              << " --help lists the options)\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "wipe " << command << ": " << error.what() << '\n';
    return 1;
  }
}
