#include "demo_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_line.hpp"
#include "output_file.hpp"
#include "swept_coverage.hpp"

extern char** environ;

namespace wiper::tools {
namespace {

namespace fs = std::filesystem;

// A figure a step did not print (a double: a float default would round every figure read).
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// Where the shipped demonstration, table and figure script are (the source tree: wipe is a
// tool run from a clone).
const fs::path kSource = WIPER_SOURCE_DIR;

// On a terminal the steps' progress (theirs and ours) shows; otherwise only errors, one line.
const bool kTerminal = ::isatty(STDERR_FILENO) != 0;

// Runs `program arguments…` with stdout captured. Off a terminal stderr is captured too (its
// last line goes into the one error line); on one it passes through (the step's progress).
// Returns the exit status and the last lines of stdout and stderr.
struct StepResult {
  int status;
  std::string last_line;
  std::string last_error;
};

std::string last_line_of(std::string text) {
  while (!text.empty() && text.back() == '\n') {
    text.pop_back();
  }
  const std::size_t start = text.rfind('\n');
  return start == std::string::npos ? text : text.substr(start + 1);
}

StepResult run_step(const std::string& program, const std::vector<std::string>& arguments) {
  int out[2];
  if (::pipe(out) != 0) {
    throw InputError("cannot create a pipe");
  }
  // stderr into a file: read after the step (a second pipe could fill while stdout is read).
  std::FILE* errors = kTerminal ? nullptr : std::tmpfile();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  if (errors != nullptr) {
    posix_spawn_file_actions_adddup2(&actions, ::fileno(errors), STDERR_FILENO);
  }
  std::vector<char*> argv;
  std::vector<std::string> storage{program};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  for (std::string& s : storage) {
    argv.push_back(s.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (spawned != 0) {
    ::close(out[0]);
    if (errors != nullptr) {
      std::fclose(errors);
    }
    throw InputError("cannot run '" + program + "'");
  }
  std::string text;
  char buffer[4096];
  ssize_t n = 0;
  while ((n = ::read(out[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR)) {
    if (n > 0) {
      text.append(buffer, static_cast<std::size_t>(n));
    }
  }
  ::close(out[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  const int status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128;
  std::string error_text;
  if (errors != nullptr) {
    std::rewind(errors);
    while (std::fgets(buffer, sizeof buffer, errors) != nullptr) {
      error_text += buffer;
    }
    std::fclose(errors);
  }
  return {status, last_line_of(text), last_line_of(error_text)};
}

nlohmann::json step_json(const std::string& what, const std::string& program,
                         const std::vector<std::string>& arguments) {
  const StepResult result = run_step(program, arguments);
  if (result.status != 0) {
    throw InputError(what + " failed" +
                     (result.last_error.empty() ? " (exit " + std::to_string(result.status) + ")"
                                                : ": " + result.last_error));
  }
  try {
    return nlohmann::json::parse(result.last_line);
  } catch (const nlohmann::json::exception&) {
    throw InputError(what + " printed no summary");
  }
}

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

}  // namespace

int run_demo(const std::vector<std::string>& arguments) {
  const CommandLine options(arguments, {"out", "demo", "zigzag", "table", "seed", "figures"});
  const fs::path out = options.text("out").value_or("wipe-demo");
  const fs::path demo =
      options.text("demo").value_or((kSource / "tools/wipe/data/demo_stroke.csv").string());
  const fs::path zigzag =
      options.text("zigzag").value_or((kSource / "tools/wipe/data/zigzag_stroke.csv").string());
  const fs::path table =
      options.text("table").value_or((kSource / "tools/wipe/data/demo_table.json").string());
  const long seed = options.integer("seed", 1, 0, 4294967295L);
  const std::string figures = options.text("figures").value_or("on");
  if (figures != "on" && figures != "off") {
    throw UsageError("--figures must be on or off, got '" + figures + "'");
  }
  for (const fs::path& input : {demo, zigzag, table}) {
    if (!fs::is_regular_file(input)) {
      throw InputError("'" + input.string() + "' is not a readable file");
    }
  }
  if (fs::exists(out) &&
      !(fs::is_directory(out) && (fs::is_empty(out) || fs::exists(out / "summary.json")))) {
    throw InputError("'" + out.string() + "' exists and is not an earlier demo's output");
  }

  // Everything is made in a scratch directory beside DIR and moved into place at the end:
  // a failed step leaves no partial output.
  const fs::path scratch = out.string() + ".partial";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  try {
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const std::string primitive = (scratch / "primitive.json").string();
    const std::string plan = (scratch / "plan.json").string();
    const std::string log = (scratch / "wipe_push.csv").string();
    // TEACH on the simulated arm: a person guides it through the demonstration; the
    // board records it and learns the stroke.
    auto progress = [](const std::string& line) {
      if (kTerminal) {
        std::cerr << "wipe demo: " << line << "\n";
      }
    };
    progress("teach and learn on the simulated arm (" + demo.string() + ")");
    const nlohmann::json learned = step_json(
        "teaching", self, {"sim", "--teach", demo.string(), "--out-primitive", primitive});
    // Planned for the tool the wipe is judged with (its disc swept along the stroke).
    const std::string tool_radius = fixed(SweptCoverage::kDefaultToolRadiusM, 3);
    progress("plan the table (" + table.string() + ")");
    const nlohmann::json planned =
        step_json("planning", self,
                  {"plan", "--region", table.string(), "--primitive", primitive, "--seed",
                   std::to_string(seed), "--out", plan, "--tool-radius", tool_radius});
    // Without a push first (the paper's Fig. 5): its duration puts the push in the middle.
    progress("wipe it (the paper's Fig. 5)");
    const nlohmann::json unpushed =
        step_json("wiping", self,
                  {"sim", "--primitive", primitive, "--plan", plan, "--out",
                   (scratch / "wipe_round.csv").string(), "--out-map",
                   (scratch / "wiped_round.json").string()});
    // The push: 5 cm aside for a second, in the middle of the wipe.
    const double middle = std::fmax(0.0, 0.5 * unpushed.value("duration_s", 2.0) - 0.5);
    const std::string push = fixed(middle, 3) + "," + fixed(middle + 1.0, 3) + ",0.05,0";
    progress("wipe it again with a push at " + fixed(middle, 1) + " s (Fig. 7)");
    const nlohmann::json wiped =
        step_json("wiping with the push", self,
                  {"sim", "--primitive", primitive, "--plan", plan, "--push", push, "--out", log});
    // A zigzag stroke through the same pipeline (the paper's Fig. 6).
    progress("teach, plan and wipe the zigzag stroke (" + zigzag.string() + ")");
    const std::string zigzag_primitive = (scratch / "zigzag_primitive.json").string();
    const std::string zigzag_plan = (scratch / "zigzag_plan.json").string();
    const nlohmann::json zigzag_learned =
        step_json("teaching the zigzag", self,
                  {"sim", "--teach", zigzag.string(), "--out-primitive", zigzag_primitive});
    const nlohmann::json zigzag_planned =
        step_json("planning the zigzag", self,
                  {"plan", "--region", table.string(), "--primitive", zigzag_primitive, "--seed",
                   std::to_string(seed), "--out", zigzag_plan, "--tool-radius", tool_radius});
    const nlohmann::json zigzag_wiped =
        step_json("wiping the zigzag", self,
                  {"sim", "--primitive", zigzag_primitive, "--plan", zigzag_plan, "--out",
                   (scratch / "wipe_zigzag.csv").string(), "--out-map",
                   (scratch / "wiped_zigzag.json").string()});

    progress("the oscillators (the paper's Figs. 1 and 2)");
    const nlohmann::json oscillators =
        step_json("the oscillators", self, {"oscillator", "--out", scratch.string()});

    const nlohmann::json summary = {
        {"period_s", learned.value("period_s", kMissing)},
        {"nrms", learned.value("nrms", kMissing)},
        {"copies", planned.value("copies", 0)},
        {"coverage", planned.value("coverage", kMissing)},
        {"overlap", planned.value("overlap", kMissing)},
        {"spill", planned.value("spill", kMissing)},
        {"path_length_m", planned.value("path_length_m", kMissing)},
        {"swept_coverage", wiped.value("swept_coverage", kMissing)},
        {"hull_coverage", wiped.value("hull_coverage", kMissing)},
        {"tool_radius_m", wiped.value("tool_radius_m", kMissing)},
        {"force_mean_n", wiped.value("force_mean_n", kMissing)},
        {"force_rms_err_n", wiped.value("force_rms_err_n", kMissing)},
        {"phase_advance_during_push", wiped.value("phase_advance_during_push", kMissing)},
        {"push", push},
        {"zigzag",
         {{"period_s", zigzag_learned.value("period_s", kMissing)},
          {"nrms", zigzag_learned.value("nrms", kMissing)},
          {"copies", zigzag_planned.value("copies", 0)},
          {"coverage", zigzag_planned.value("coverage", kMissing)},
          {"swept_coverage", zigzag_wiped.value("swept_coverage", kMissing)},
          {"hull_coverage", zigzag_wiped.value("hull_coverage", kMissing)},
          {"force_mean_n", zigzag_wiped.value("force_mean_n", kMissing)}}},
        {"stop_phase_advance_ijspeert",
         oscillators.value("phase_advance_in_stop_ijspeert", kMissing)},
        {"stop_phase_advance_sawtooth",
         oscillators.value("phase_advance_in_stop_sawtooth", kMissing)},
        {"demo", demo.string()},
        {"table", table.string()},
        {"seed", seed}};
    write_atomically((scratch / "summary.json").string(), summary.dump(1));
    if (figures == "on") {
      progress("figures");
      // Debian's python3, where apt-get puts matplotlib (a python3 earlier on PATH may not
      // have it).
      const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const StepResult drawn =
          run_step(python, {(kSource / "scripts/figures").string(), scratch.string()});
      if (drawn.status != 0) {
        throw InputError("the figures failed" +
                         (drawn.last_error.empty() ? " (exit " + std::to_string(drawn.status) + ")"
                                                   : ": " + drawn.last_error));
      }
    }
    fs::remove_all(out);
    fs::rename(scratch, out);
    std::cout << "period " << fixed(summary["period_s"], 3) << " s, nRMS "
              << fixed(summary["nrms"], 4) << "\n"
              << "plan: " << summary["copies"] << " copies, coverage "
              << fixed(summary["coverage"], 3) << ", overlap " << fixed(summary["overlap"], 3)
              << ", spill " << fixed(summary["spill"], 3) << ", path "
              << fixed(summary["path_length_m"], 2) << " m\n"
              << "wipe: swept coverage " << fixed(summary["swept_coverage"], 3) << " (a "
              << fixed(100.0 * summary["tool_radius_m"].get<double>(), 0)
              << " cm tool; the strokes' hulls " << fixed(summary["hull_coverage"], 3)
              << "), force " << fixed(summary["force_mean_n"], 2) << " N (RMS error "
              << fixed(summary["force_rms_err_n"], 2) << " N), phase advance during the 1 s push "
              << fixed(summary["phase_advance_during_push"], 3) << " periods\n"
              << "zigzag: period " << fixed(summary["zigzag"]["period_s"], 3) << " s, "
              << summary["zigzag"]["copies"] << " copies, swept coverage "
              << fixed(summary["zigzag"]["swept_coverage"], 3) << " (hulls "
              << fixed(summary["zigzag"]["hull_coverage"], 3) << "), force "
              << fixed(summary["zigzag"]["force_mean_n"], 2) << " N\n"
              << "oscillators: a full stop signal halts the phase oscillator (advance "
              << fixed(summary["stop_phase_advance_sawtooth"], 3) << "), Ijspeert's moves on "
              << fixed(summary["stop_phase_advance_ijspeert"], 3) << " of a turn\n"
              << "written: " << out.string() << "/ (summary.json, primitive.json, plan.json, "
              << "wipe_push.csv, wipe_round.csv, wiped_round.json, the zigzag's, limit_cycle.csv, "
              << "braking.csv" << (figures == "on" ? ", *.png" : "") << ")\n";
    return 0;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(scratch, ignored);
    throw;
  }
}

}  // namespace wiper::tools
