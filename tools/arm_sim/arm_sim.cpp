// arm_sim: the arm's side of the joint-torque bus on a terminal device — the simulated joints
// (hal/mock) answering a board whose UART is on the other end of a pseudo-terminal (firmware in
// QEMU). Lock-step: one joint cycle per command frame received, so the pacing is the board's.
// Ends after --cycles cycles or when no command came for --idle-timeout-ms; prints one JSON
// line. Exit status: 0 served, 1 could not open the device, 2 usage.
//
//   arm_sim --tty /dev/pts/N [--cycles N] [--idle-timeout-ms T]

#include <chrono>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/mock/simulated_joints.hpp"
#include "pty_transport.hpp"

int main(int argc, char** argv) {
  using wiper::tools::CommandLine;
  try {
    const CommandLine options(std::vector<std::string>(argv + 1, argv + argc),
                              {"tty", "cycles", "idle-timeout-ms"});
    const std::string tty = options.required_text("tty");
    const long cycles = options.integer("cycles", 1000000000L, 1, 1000000000L);
    const long idle_ms = options.integer("idle-timeout-ms", 5000, 1, 3600000);
    wiper::board::PtyTransport line(tty);
    if (!line.ok()) {
      throw wiper::tools::InputError("cannot open '" + tty + "'");
    }
    wiper::hal::bus::CobsFrameTransport frames(line, 100000);
    wiper::hal::mock::IndependentJoints plant;
    wiper::hal::mock::SimulatedJoints joints(frames, plant, {});
    long served = 0;
    auto last = std::chrono::steady_clock::now();
    while (served < cycles) {
      if (joints.step_when_commanded()) {
        ++served;
        last = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - last > std::chrono::milliseconds(idle_ms)) {
        break;
      }
    }
    const auto& c = joints.counters();
    const nlohmann::json summary = {{"cycles", served},
                                    {"commands_accepted", c.accepted},
                                    {"crc", c.crc},
                                    {"length", c.length},
                                    {"duplicate_or_old", c.duplicate_or_old},
                                    {"lost", c.lost},
                                    {"session", c.session},
                                    {"bad_stuffing", frames.counters().bad_stuffing},
                                    {"position_rad_0", joints.position_rad()[0]}};
    std::cout << summary.dump() << '\n';
    return 0;
  } catch (const wiper::tools::UsageError& error) {
    std::cerr << "arm_sim: " << error.what()
              << "\nusage: arm_sim --tty /dev/pts/N [--cycles N] [--idle-timeout-ms T]\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "arm_sim: " << error.what() << '\n';
    return 1;
  }
}
