#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algo/control/table_frame.hpp"
#include "force_figures.hpp"
#include "sim/bench_person.hpp"
#include "sim/simulated_arm.hpp"
#include "swept_coverage.hpp"

namespace wiper::tools {

/// The bench's script on arm_sim's stdin (docs/firmware.md, "Firmware in the loop"): lines that
/// have the person at the bench (sim::BenchPerson) guide the tool through a recorded
/// demonstration or push it aside, and lines that measure what the tool did on the table.
class BenchScript {
 public:
  BenchScript(const TableFrame<double>& table, double dt_s) : table_(table), person_(table, dt_s) {}

  /// One control line: `demo PATH`, `push DX,DY SECONDS [AT_US]`, `measure REGION_JSON BAND_M
  /// FORCE_N [TOOL_RADIUS_M]` (the tool's contact disc, 0.02 m if not given), `stroke-end
  /// TIME_US [BEGIN_US]`, `timer AT_US` (says "timer reached" at the first step the board stamps
  /// AT_US or later: a moment on the board's time for the bench to act at), `report [continue]`
  /// (`continue`: the coverage maps go on, so the next report's coverage is over a wipe and its
  /// re-wipe, and the force figures start again: the next report's are the re-wipe's own; else the
  /// measure ends). A push with AT_US starts with the first step the board stamps AT_US or later
  /// (bus microseconds: a moment on the board's and the arm's time, not the bench's), and says
  /// "push started" then. Returns the reply line (a JSON object for report). The swept coverage is
  /// the tool's contact disc along its path wherever it pressed with a fifth of FORCE_N or more. A
  /// stroke is the contact between BEGIN_US (default: the previous stroke's end) and TIME_US on the
  /// board's bus clock; only strokes count toward the hull coverage and the stroke force
  /// (force_mean_n, force_rms_err_n), so the transits between copies and the rest after the last
  /// one are left out; the contact force (force_*_contact_n) takes every sample in contact up to
  /// the last stroke's end, transits included. Throws InputError for a line it cannot use.
  std::string command(const std::string& line, const sim::SimulatedArm& arm);

  /// The person's force on the tool for the step about to be taken at arm time `time_s`.
  Eigen::Vector3d force(double time_s, const sim::SimulatedArm& arm);

  /// After a step: what the tool did, stamped with the board's bus time of the command.
  void observe(const sim::SimulatedArm& arm, std::uint32_t command_time_us);

  /// Lines to print when a scripted action ended ("demo done", "push released", "push done").
  std::vector<std::string> take_events();

 private:
  struct Sample {
    Eigen::Vector2d p;
    double contact_n;
    bool judged;  ///< false while pushed or settling: the force is judged on the quiet table
    std::uint32_t time_us;
  };

  void flush_stroke(std::uint32_t begin_us, std::uint32_t end_us);

  struct PendingPush {
    Eigen::Vector2d offset_m;
    double seconds;
    std::uint32_t at_us;
  };

  TableFrame<double> table_;
  sim::BenchPerson person_;
  double now_s_ = 0.0;
  std::optional<PendingPush> pending_push_;
  std::optional<std::uint32_t> timer_at_us_;  // `timer AT_US`: "timer reached" is due then
  bool timer_reached_ = false;
  bool push_started_ = false;  // a scheduled push began: "push started" is due
  // Measuring.
  std::optional<SweptCoverage> swept_;  // the tool's disc along its path, pressing
  std::optional<SweptCoverage> hull_;   // the strokes' hulls (the paper's model)
  double tool_radius_m_ = 0.0;
  double force_target_n_ = 0.0;
  ForceFigures stroke_force_;   ///< the board's strokes (the paper's measure)
  ForceFigures contact_force_;  ///< every sample in contact up to the last stroke's end
  std::vector<Sample> stroke_;
  long strokes_ = 0;
};

}  // namespace wiper::tools
