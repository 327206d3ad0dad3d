#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "algo/control/table_frame.hpp"
#include "hal/mock/guiding_hand.hpp"
#include "hal/mock/simulated_arm.hpp"
#include "swept_coverage.hpp"

namespace wiper::tools {

/// The person at the bench, scripted from arm_sim's stdin (docs/firmware.md, "Firmware in the
/// loop"): they guide the tool through a recorded demonstration, push it aside, and the bench
/// measures what the tool did on the table. Times are the arm's (one step per bus cycle), so a
/// script plays the same however fast the board runs.
class BenchPerson {
 public:
  BenchPerson(const TableFrame<double>& table, double dt_s) : table_(table), dt_s_(dt_s) {}

  /// One control line: `demo PATH`, `push DX,DY SECONDS`, `measure REGION_JSON BAND_M FORCE_N`,
  /// `stroke-end TIME_US [BEGIN_US]`, `report`. Returns the reply line (a JSON object for
  /// report). A stroke is the contact between BEGIN_US (default: the previous stroke's end) and
  /// TIME_US on the board's bus clock; only strokes count toward coverage and force, so the
  /// transits between copies and the rest after the last one are left out.
  /// Throws InputError for a line it cannot use.
  std::string command(const std::string& line, const hal::mock::SimulatedArm& arm);

  /// The hand's force on the tool for the step about to be taken at arm time `time_s`.
  Eigen::Vector3d force(double time_s, const hal::mock::SimulatedArm& arm);

  /// After a step: what the tool did, stamped with the board's bus time of the command.
  void observe(const hal::mock::SimulatedArm& arm, std::uint32_t command_time_us);

  /// Lines to print when a scripted action ends ("demo done", "push released", "push done").
  std::vector<std::string> take_events();

 private:
  struct Demo {
    std::vector<double> t;
    std::vector<Eigen::Vector2d> p;  ///< centred on the plane's origin
    double start_s = -1.0;
    Eigen::Vector3d from = Eigen::Vector3d::Zero();
  };
  struct Push {
    double start_s = -1.0;
    double end_s = -1.0;
    Eigen::Vector3d to = Eigen::Vector3d::Zero();
    bool released = false;
  };
  struct Sample {
    Eigen::Vector2d p;
    double contact_n;
    bool judged;  ///< false while pushed or settling: the force is judged on the quiet table
    std::uint32_t time_us;
  };

  Eigen::Vector2d demo_at(double since_start_s) const;
  Eigen::Vector3d hand_at(double time_s) const;
  void flush_stroke(std::uint32_t begin_us, std::uint32_t end_us);

  TableFrame<double> table_;
  double dt_s_;
  double now_s_ = 0.0;
  std::optional<Demo> demo_;
  std::optional<Push> push_;
  std::vector<std::string> events_;
  // Measuring.
  std::optional<SweptCoverage> swept_;
  double force_target_n_ = 0.0;
  double force_sum_ = 0.0;
  double force_error_sq_ = 0.0;
  long force_samples_ = 0;
  std::vector<Sample> stroke_;
  long strokes_ = 0;
};

}  // namespace wiper::tools
