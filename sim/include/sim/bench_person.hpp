#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "algo/control/table_frame.hpp"
#include "algo/core/result.hpp"
#include "sim/guiding_hand.hpp"
#include "sim/simulated_arm.hpp"

namespace wiper::sim {

/// A recorded demonstration as a person replays it: its time stamps and its path in the plane
/// it was recorded in.
struct Demonstration {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> path_m;

  /// From recorded samples (seconds, metres). too_few_samples for fewer than 2, degenerate_input
  /// for columns of different lengths, non_finite_input for NaN/Inf, non_increasing_time.
  static Result<Demonstration> create(std::span<const double> t, std::span<const double> x,
                                      std::span<const double> y);

  /// The middle of the path's bounding box.
  Eigen::Vector2d centre() const;
  double duration_s() const { return t_s.back() - t_s.front(); }
  /// The path `since_start_s` after the first sample (linear between samples; the ends before
  /// and after).
  Eigen::Vector2d at(double since_start_s) const;
};

/// The person at the bench, the same for `wipe sim` and for arm_sim's firmware in the loop:
/// they guide the tool through a demonstration (teaching) and push it aside (a disturbance).
/// Times are the arm's: one step per bus cycle, so a script plays the same however fast the
/// board runs.
class BenchPerson {
 public:
  static constexpr double kApproachS = 1.0;     ///< from where the tool is to the path's start
  static constexpr double kHandHeightM = 0.02;  ///< the hand guides this far over the table
  /// After a push, the arm returns to the table meanwhile: its force is not judged.
  static constexpr double kSettleAfterPushS = 1.0;

  BenchPerson(const TableFrame<double>& table, double dt_s) : table_(table), dt_s_(dt_s) {}

  /// Guides the tool from `tool` (where it is at `now_s`) to the demonstration's start in
  /// kApproachS, then along it, its centre on the plane's origin. Returns the whole duration.
  double guide(const Demonstration& demonstration, double now_s, const Eigen::Vector3d& tool);
  /// Pushes the tool in the table plane by `offset_m` from `tool` until `until_s`.
  void push(const Eigen::Vector2d& offset_m, double until_s, const Eigen::Vector3d& tool);

  /// The hand's force (N, base frame) on the tool for the step about to be taken at `time_s`.
  Eigen::Vector3d force(double time_s, const SimulatedArm& arm);

  bool guiding() const { return guide_.has_value(); }
  /// Pushing, or settling after a push: the table force is not the arm's own then.
  bool disturbing() const { return push_.has_value(); }

  /// What ended since the last call.
  struct Events {
    bool demo_done = false;
    bool push_released = false;
    bool push_done = false;
  };
  Events take_events();

 private:
  struct Guide {
    Demonstration demonstration;
    double start_s = 0.0;
    Eigen::Vector3d from = Eigen::Vector3d::Zero();
  };
  struct Push {
    double end_s = 0.0;
    Eigen::Vector3d to = Eigen::Vector3d::Zero();
    bool released = false;
  };

  Eigen::Vector3d hand_at(double time_s) const;

  TableFrame<double> table_;
  double dt_s_;
  std::optional<Guide> guide_;
  std::optional<Push> push_;
  Events events_;
};

}  // namespace wiper::sim
