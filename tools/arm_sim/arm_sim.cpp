// arm_sim: the arm's side of the joint-torque bus on a terminal device — the simulated joints
// (hal/mock) answering a board whose UART is on the other end of a pseudo-terminal (firmware in
// QEMU). Lock-step: one joint cycle per command frame received, so the pacing is the board's.
// Ends after --cycles cycles or when no command came for --idle-timeout-ms; prints one JSON
// line. Exit status: 0 served, 1 could not open the device or a bad bench line, 2 usage.
//
//   arm_sim --tty /dev/pts/N [--plant joints|lwr4] [--cycles N] [--idle-timeout-ms T]
//           [--trace CSV]
//   arm_sim --fifo TO_ARM,FROM_ARM [--bench-clock board|wall] ...   (the simulation link of
//   firmware
//           whose semihosting arguments hold bus=TO_ARM,FROM_ARM: docs/firmware.md)
//
// --plant joints (default): seven independent joints. --plant lwr4: the rigid-body KUKA LWR4
// over the firmware's default table (the one cell, algo/control/lwr4_cell.hpp), the tool
// hovering 5 cm over the table's origin; a scripted person at the bench takes lines on stdin
// (BenchScript: demo, push, timer, measure, stroke-end, report; `joint-fault`: a drive's fault
// the arm reports until the board resets it; `stall-arm N`: its sensors freeze for N cycles, its
// answers go on, stale; and `silence N`: N commands answered by
// nothing, a bus dropout, the arm standing still meanwhile; `silence done modes=…` then lists
// the mode of each command it swallowed) and answers on stdout, one line
// each; the end of stdin ends the session. On the simulation link (--fifo) the board's command
// port comes through arm_sim too: `say TEXT` types TEXT and a newline to it, and each line the
// board writes is printed as `board: LINE`. --bench-clock board (with --fifo; default wall) runs
// the bench on the board's time:
// after a cycle in which arm_sim printed anything it prints `@ CYCLE` and holds the answer
// (so the board's time stands still) while it takes stdin's lines, until `go`; a script that
// acts only on what it read is then the same on every run. --trace (lwr4) writes one row per cycle:
// t_s (arm time), bus_time_us (the board's stamp on the command), x_m, y_m, height_m (the tool in
// the table frame), contact_n (the table's normal force on the tool), hand_n (the person's force's
// size). --chaos-to-arm / --chaos-to-board LIST (or the bench line `chaos to-arm|to-board LIST`,
// `off` to stop): seeded chaos (--chaos-seed, default 1) on the board's commands as they arrive
// and on the arm's answers as they leave, LIST as `drop=4,duplicate=5,flip=4` (bus_chaos.hpp);
// the summary counts what it did.

#include <poll.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "algo/control/lwr4_cell.hpp"
#include "bench_script.hpp"
#include "bus_chaos.hpp"
#include "command_line.hpp"
#include "hal/bus/cobs_frame_transport.hpp"
#include "hal/mock/simulated_joints.hpp"
#include "output_file.hpp"
#include "pty_transport.hpp"
#include "sim/bench_loop.hpp"
#include "sim/lwr4_arm.hpp"
#include "simulation_link_end.hpp"

namespace {

using wiper::sim::SimulatedArm;
constexpr double kDt = 0.001;

// Lines from stdin (the bench's script): without waiting, or waiting for the next (wait).
class StdinLines {
 public:
  bool next(std::string& line, bool wait = false) {
    pollfd in{STDIN_FILENO, POLLIN, 0};
    while (!closed_ && (!wait || pending_.find('\n') == std::string::npos) &&
           ::poll(&in, 1, wait ? -1 : 0) > 0 && (in.revents & (POLLIN | POLLHUP)) != 0) {
      char buffer[256];
      const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      pending_.append(buffer, static_cast<std::size_t>(n));
    }
    const std::size_t end = pending_.find('\n');
    if (end == std::string::npos) {
      return false;
    }
    line = pending_.substr(0, end);
    pending_.erase(0, end + 1);
    return true;
  }
  bool closed() const { return closed_; }

 private:
  std::string pending_;
  bool closed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  using wiper::tools::CommandLine;
  // The board may end (QEMU exits) while an answer is on its way: the write then fails, and the
  // session still ends with its summary instead of dying by SIGPIPE.
  (void)std::signal(SIGPIPE, SIG_IGN);
  try {
    const CommandLine options(std::vector<std::string>(argv + 1, argv + argc),
                              {"tty", "fifo", "plant", "cycles", "idle-timeout-ms", "trace",
                               "bench-clock", "chaos-seed", "chaos-to-arm", "chaos-to-board"});
    const std::string tty = options.text("tty").value_or("");
    const std::string fifo = options.text("fifo").value_or("");
    if (tty.empty() == fifo.empty()) {
      throw wiper::tools::UsageError("give one of --tty PATH and --fifo TO_ARM,FROM_ARM");
    }
    const std::string plant_name = options.text("plant").value_or("joints");
    if (plant_name != "joints" && plant_name != "lwr4") {
      throw wiper::tools::UsageError("--plant must be joints or lwr4, got '" + plant_name + "'");
    }
    const long cycles = options.integer("cycles", 1000000000L, 1, 1000000000L);
    const long idle_ms = options.integer("idle-timeout-ms", 5000, 1, 3600000);
    std::optional<wiper::board::PtyTransport> pty;
    std::optional<wiper::tools::SimulationLinkEnd> link;
    wiper::hal::ByteTransport* line = nullptr;
    if (!tty.empty()) {
      pty.emplace(tty);
      if (!pty->ok()) {
        throw wiper::tools::InputError("cannot open '" + tty + "'");
      }
      line = &*pty;
    } else {
      const std::size_t comma = fifo.find(',');
      if (comma == std::string::npos) {
        throw wiper::tools::UsageError("--fifo needs TO_ARM,FROM_ARM");
      }
      link.emplace(fifo.substr(0, comma), fifo.substr(comma + 1));
      if (!link->ok()) {
        throw wiper::tools::InputError("cannot open the FIFOs '" + fifo + "'");
      }
      line = &link->bus();
    }
    wiper::hal::bus::CobsFrameTransport frames(*line, 100000);
    const bool arm_plant = plant_name == "lwr4";
    wiper::hal::mock::IndependentJoints independent;
    std::unique_ptr<SimulatedArm> arm;
    std::unique_ptr<wiper::tools::BenchScript> person;
    if (arm_plant) {
      const wiper::Result<SimulatedArm> lwr4 =
          wiper::sim::simulated_lwr4(wiper::Lwr4Cell<double>::default_table());
      if (!lwr4.ok()) {
        throw wiper::tools::InputError(std::string("the simulated LWR4: ") +
                                       wiper::to_string(lwr4.status()));
      }
      arm = std::make_unique<SimulatedArm>(*lwr4);
      person = std::make_unique<wiper::tools::BenchScript>(wiper::Lwr4Cell<double>::default_table(),
                                                           kDt);
    }
    wiper::hal::mock::JointPlant& plant =
        arm ? static_cast<wiper::hal::mock::JointPlant&>(*arm) : independent;
    // Seeded chaos both ways (off unless asked, here or by the bench's `chaos` line): on the
    // board's commands as they arrive, and on the arm's answers as they leave.
    const auto chaos_seed =
        static_cast<std::uint32_t>(options.integer("chaos-seed", 1, 1, 4294967295L));
    wiper::tools::InboundChaos to_arm(
        frames,
        wiper::tools::parse_chaos(options.text("chaos-to-arm").value_or("off"), chaos_seed));
    wiper::hal::mock::ChaosTransport to_board(
        to_arm,
        wiper::tools::parse_chaos(options.text("chaos-to-board").value_or("off"), chaos_seed + 1));
    wiper::hal::mock::SimulatedJoints joints(to_board, plant,
                                             arm_plant
                                                 ? wiper::sim::BenchLoop::arm_joints()
                                                 : wiper::hal::mock::SimulatedJoints::Parameters{});
    const std::string trace_path = options.text("trace").value_or("");
    if (!trace_path.empty() && !arm_plant) {
      throw wiper::tools::UsageError("--trace needs --plant lwr4");
    }
    std::optional<std::string> trace;  // written when the session ends, whole or not at all
    if (!trace_path.empty()) {
      trace.emplace("t_s,bus_time_us,x_m,y_m,height_m,contact_n,hand_n\n");
    }
    const wiper::TableFrame<double> table = wiper::Lwr4Cell<double>::default_table();
    Eigen::Vector3d hand = Eigen::Vector3d::Zero();
    const std::string bench_clock = options.text("bench-clock").value_or("wall");
    if (bench_clock != "wall" && bench_clock != "board") {
      throw wiper::tools::UsageError("--bench-clock must be board or wall, got '" + bench_clock +
                                     "'");
    }
    const bool on_board_time = bench_clock == "board";
    if (on_board_time && !link) {
      throw wiper::tools::UsageError("--bench-clock board needs --fifo");
    }
    StdinLines script;
    long served = 0;
    long silent = 0;           // `silence N`: cycles still to answer with nothing (a bus dropout)
    std::string silent_modes;  // the mode of each command the silence swallowed, one letter each
    bool said = false;         // this cycle printed a board line or a bench event
    const auto print = [&](const std::string& text) {
      std::cout << text << std::endl;
      said = true;
    };
    // One bench line (replies are printed, not counted as said); false for `go`.
    const auto take = [&](const std::string& request) {
      if (request == "go") {
        return false;
      }
      if (request.rfind("say ", 0) == 0) {
        if (!link) {
          throw wiper::tools::InputError("say needs the simulation link (--fifo)");
        }
        link->type(request.substr(4) + "\n");
      } else if (request.rfind("silence ", 0) == 0) {
        char* end = nullptr;
        silent = std::strtol(request.c_str() + 8, &end, 10);
        if (end == request.c_str() + 8 || *end != '\0' || silent < 1 || silent > 100000) {
          throw wiper::tools::InputError("silence needs 1 to 100000 cycles");
        }
        silent_modes.clear();
        std::cout << "silence " << silent << std::endl;
      } else if (request.rfind("chaos ", 0) == 0) {
        // `chaos to-arm|to-board LIST` (or `off`): from this cycle on, seeded as at the start.
        std::istringstream words(request.substr(6));
        std::string way;
        std::string list;
        words >> way >> list;
        if (way == "to-arm") {
          to_arm.set_options(wiper::tools::parse_chaos(list, chaos_seed));
        } else if (way == "to-board") {
          to_board.set_options(wiper::tools::parse_chaos(list, chaos_seed + 1));
        } else {
          throw wiper::tools::InputError("chaos needs to-arm or to-board, then a list or off");
        }
        std::cout << "chaos " << way << " " << list << std::endl;
      } else if (request.rfind("stall-arm ", 0) == 0) {
        // A stalled arm: its sensors freeze for N cycles while it goes on answering.
        char* end = nullptr;
        const long stalled = std::strtol(request.c_str() + 10, &end, 10);
        if (end == request.c_str() + 10 || *end != '\0' || stalled < 1 || stalled > 100000) {
          throw wiper::tools::InputError("stall-arm needs 1 to 100000 cycles");
        }
        joints.stall(static_cast<std::uint32_t>(stalled));
        std::cout << "stall-arm " << stalled << std::endl;
      } else if (request == "joint-fault") {
        // A drive's own fault: the arm brakes and reports it until the board's reset.
        joints.inject_fault(wiper::hal::mock::JointFault::drive);
        std::cout << "joint fault drive" << std::endl;
      } else if (person) {
        std::cout << person->command(request, *arm) << std::endl;
      } else {
        throw wiper::tools::InputError("bench line '" + request + "' needs --plant lwr4");
      }
      return true;
    };
    // One cycle of the arm when the board commanded one; a command the chaos lost on its way in
    // still makes a cycle: the arm steps on its last command (its own watchdog counts the miss)
    // and answers, as on the wire.
    const auto arm_cycle = [&] {
      const bool commanded = joints.step_when_commanded();
      const bool arrived = to_arm.take_arrived();
      if (!commanded && arrived) {
        joints.step();
      }
      return commanded || arrived;
    };
    std::string console;  // the board's command port output, not yet a whole line
    auto last = std::chrono::steady_clock::now();
    while (served < cycles) {
      said = false;
      if (link) {
        const wiper::tools::SimulationLinkEnd::Wait wait =
            link->next_cycle(console, std::chrono::milliseconds(idle_ms));
        for (std::size_t end = console.find('\n'); end != std::string::npos;
             end = console.find('\n')) {
          std::string board_line = console.substr(0, end);
          console.erase(0, end + 1);
          if (!board_line.empty() && board_line.back() == '\r') {
            board_line.pop_back();
          }
          print("board: " + board_line);
        }
        if (wait != wiper::tools::SimulationLinkEnd::Wait::cycle) {
          break;  // the board closed the link (QEMU ended) or went silent
        }
      }
      if (!on_board_time && person) {  // on the wall clock stdin is the person's script
        std::string request;
        while (script.next(request)) {
          (void)take(request);
        }
        if (script.closed()) {
          break;  // the bench's script ended: so does the session
        }
      }
      if (person) {
        hand = person->force(static_cast<double>(served) * kDt, *arm);
        arm->set_external_force(hand);
      }
      if (silent > 0) {
        // The bus drops out: each command is taken and answered by a lone delimiter, so the
        // board's read returns and finds no state (a missed answer); the arm stands still.
        std::array<std::byte, wiper::hal::bus::kMaxFrameBytes> command{};
        bool commanded = false;
        for (std::size_t n; (n = frames.receive(command)) > 0;) {
          commanded = true;
          // What the board commanded while it heard nothing: T torque (with any joint's torque
          // non-zero: t if all are zero), H hold_damp, B brake, O torque off, ? undecodable.
          wiper::hal::bus::CommandFrame frame;
          if (wiper::hal::bus::decode(std::span(command).first(n), frame) !=
              wiper::hal::bus::FrameError::none) {
            silent_modes += '?';
            continue;
          }
          bool torque = false;
          for (const std::int32_t t : frame.torque_mnm) {
            torque = torque || t != 0;
          }
          static constexpr char kModes[] = {'O', 'T', 'H', 'B'};
          const auto mode = static_cast<std::size_t>(frame.mode);
          silent_modes += mode < 4 ? kModes[mode] : '?';
          if (frame.mode != wiper::hal::bus::CommandMode::torque && torque) {
            silent_modes.back() = '!';  // torque in a frame whose mode commands none
          } else if (frame.mode == wiper::hal::bus::CommandMode::torque && !torque) {
            silent_modes.back() = 't';
          }
        }
        if (commanded) {
          const std::byte delimiter{0};
          (void)line->write(std::span<const std::byte>(&delimiter, 1));
          last = std::chrono::steady_clock::now();
          if (--silent == 0) {
            print("silence done modes=" + silent_modes);
          }
        }
      } else if (arm_cycle()) {
        ++served;
        last = std::chrono::steady_clock::now();
        if (trace) {
          const Eigen::Vector3d p = table.to_plane(arm->tool_position());
          char row[160];
          std::snprintf(row, sizeof row, "%.3f,%u,%.6f,%.6f,%.6f,%.4f,%.4f\n",
                        static_cast<double>(served - 1) * kDt,
                        static_cast<unsigned>(joints.command_time_us()), p.x(), p.y(), p.z(),
                        arm->contact_normal_force(), hand.norm());
          trace->append(row);
        }
        if (person) {
          person->observe(*arm, joints.command_time_us());
          for (const std::string& event : person->take_events()) {
            print(event);
          }
        }
      } else if (!link &&
                 std::chrono::steady_clock::now() - last > std::chrono::milliseconds(idle_ms)) {
        break;
      }
      if (link) {
        if (on_board_time && said) {
          // The board waits for this answer: its time stands still while the bench reads what
          // was printed and answers it.
          std::cout << "@ " << served << std::endl;
          std::string request;
          while (script.next(request, true) && take(request)) {
          }
          if (script.closed()) {
            break;
          }
        }
        link->answer();
      }
    }
    const auto& c = joints.counters();
    // Every command frame the arm took is accepted or refused for one counted cause.
    const std::uint32_t refused = c.length + c.magic + c.version + c.crc + c.type + c.reserved +
                                  c.value + c.data_id + c.session + c.duplicate_or_old + c.stale +
                                  c.out_of_range + c.position_jump;
    const nlohmann::json summary = {
        {"cycles", served},
        {"commands_accepted", c.accepted},
        {"commands_refused", refused},
        {"crc", c.crc},
        {"length", c.length},
        {"duplicate_or_old", c.duplicate_or_old},
        {"lost", c.lost},
        {"session", c.session},
        {"bad_stuffing", frames.counters().bad_stuffing},
        {"position_rad_0", joints.position_rad()[0]},
        {"joint_fault", static_cast<int>(joints.fault())},
        {"chaos_to_arm", wiper::tools::chaos_counters_json(to_arm.counters())},
        {"chaos_to_board", wiper::tools::chaos_counters_json(to_board.counters())}};
    if (trace) {
      trace->pop_back();  // write_atomically ends the text with the newline
      wiper::tools::write_atomically(trace_path, *trace);
    }
    std::cout << summary.dump() << std::endl;
    return 0;
  } catch (const wiper::tools::UsageError& error) {
    std::cerr << "arm_sim: " << error.what()
              << "\nusage: arm_sim (--tty /dev/pts/N | --fifo TO_ARM,FROM_ARM) "
                 "[--plant joints|lwr4] [--cycles N] [--idle-timeout-ms T] [--trace CSV]\n"
                 "       [--chaos-seed S] [--chaos-to-arm LIST] [--chaos-to-board LIST]\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "arm_sim: " << error.what() << '\n';
    return 1;
  }
}
