#include "sim/bench_person.hpp"

#include <algorithm>
#include <cmath>

namespace wiper::sim {
namespace {

// A firm push: the person's hand against the arm's stiffness.
const GuidingHand kPusher{20000.0, 400.0, 600.0};
const GuidingHand kGuide{4000.0, 100.0, 0.0};

}  // namespace

Result<Demonstration> Demonstration::create(std::span<const double> t, std::span<const double> x,
                                            std::span<const double> y) {
  if (t.size() != x.size() || t.size() != y.size()) {
    return Status::degenerate_input;
  }
  if (t.size() < 2) {
    return Status::too_few_samples;
  }
  Demonstration demonstration;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i])) {
      return Status::non_finite_input;
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      return Status::non_increasing_time;
    }
    demonstration.t_s.push_back(t[i]);
    demonstration.path_m.emplace_back(x[i], y[i]);
  }
  return demonstration;
}

Eigen::Vector2d Demonstration::centre() const {
  Eigen::Vector2d low = path_m.front();
  Eigen::Vector2d high = low;
  for (const Eigen::Vector2d& p : path_m) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  return 0.5 * (low + high);
}

Eigen::Vector2d Demonstration::at(double since_start_s) const {
  const double time = t_s.front() + since_start_s;
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), time);
  const std::size_t i = std::min<std::size_t>(
      t_s.size() - 1, static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - t_s.begin())));
  const double a = std::clamp((time - t_s[i - 1]) / (t_s[i] - t_s[i - 1]), 0.0, 1.0);
  return path_m[i - 1] + a * (path_m[i] - path_m[i - 1]);
}

double BenchPerson::guide(const Demonstration& demonstration, double now_s,
                          const Eigen::Vector3d& tool) {
  guide_ = Guide{demonstration, now_s, tool};
  return kApproachS + demonstration.duration_s();
}

void BenchPerson::push(const Eigen::Vector2d& offset_m, double until_s,
                       const Eigen::Vector3d& tool) {
  push_ = Push{until_s, tool + table_.u() * offset_m.x() + table_.v() * offset_m.y(), false};
}

Eigen::Vector3d BenchPerson::hand_at(double time_s) const {
  const double since = time_s - guide_->start_s;
  const Eigen::Vector2d p =
      guide_->demonstration.at(std::max(0.0, since - kApproachS)) - guide_->demonstration.centre();
  const Eigen::Vector3d on_path = table_.to_world(p.x(), p.y(), kHandHeightM);
  const double blend = std::clamp(since / kApproachS, 0.0, 1.0);
  return (1.0 - blend) * guide_->from + blend * on_path;
}

Eigen::Vector3d BenchPerson::force(double time_s, const SimulatedArm& arm) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (guide_) {
    if (time_s - guide_->start_s > kApproachS + guide_->demonstration.duration_s()) {
      guide_.reset();
      events_.demo_done = true;
    } else {
      const Eigen::Vector3d target = hand_at(time_s);
      const Eigen::Vector3d velocity = (hand_at(time_s + dt_s_) - target) / dt_s_;
      f += kGuide.force(target, velocity, arm.tool_position(), arm.tool_velocity());
    }
  }
  if (push_) {
    if (time_s >= push_->end_s) {
      if (!push_->released) {
        push_->released = true;
        events_.push_released = true;
      }
      if (time_s >= push_->end_s + kSettleAfterPushS) {
        push_.reset();
        events_.push_done = true;
      }
    } else {
      f += kPusher.force_in_plane(push_->to, arm.tool_position(), arm.tool_velocity(),
                                  table_.normal());
    }
  }
  return f;
}

BenchPerson::Events BenchPerson::take_events() {
  const Events events = events_;
  events_ = {};
  return events;
}

}  // namespace wiper::sim
