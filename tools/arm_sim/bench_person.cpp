#include "bench_person.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_line.hpp"
#include "csv_table.hpp"
#include "json_input.hpp"

namespace wiper::tools {
namespace {

constexpr double kApproachS = 1.0;     // from where the tool is to the demonstration's start
constexpr double kHandHeightM = 0.02;  // the hand guides 2 cm over the table
// A firm push: the person's hand against the arm's stiffness.
const hal::mock::GuidingHand kPusher{20000.0, 400.0, 600.0};
const hal::mock::GuidingHand kGuide{4000.0, 100.0, 0.0};
// After a push, the bench does not judge the force for this long (the arm returns to the table).
constexpr double kSettleAfterPushS = 1.0;

}  // namespace

std::string BenchPerson::command(const std::string& line, const hal::mock::SimulatedArm& arm) {
  std::istringstream in(line);
  std::string verb;
  in >> verb;
  if (verb == "demo") {
    std::string path;
    in >> path;
    const CsvTable csv(path);
    const std::vector<double>& t = csv.column("t");
    const std::vector<double>& x = csv.column("x");
    const std::vector<double>& y = csv.column("y");
    if (t.size() < 2) {
      throw InputError("'" + path + "': fewer than 2 samples");
    }
    Demo demo;
    Eigen::Vector2d low(x[0], y[0]);
    Eigen::Vector2d high = low;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!std::isfinite(t[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i]) ||
          (i > 0 && !(t[i] > t[i - 1]))) {
        throw InputError("'" + path + "': non-finite values or time not increasing");
      }
      low = low.cwiseMin(Eigen::Vector2d(x[i], y[i]));
      high = high.cwiseMax(Eigen::Vector2d(x[i], y[i]));
    }
    const Eigen::Vector2d centre = 0.5 * (low + high);
    for (std::size_t i = 0; i < t.size(); ++i) {
      demo.t.push_back(t[i] - t[0]);
      demo.p.push_back(Eigen::Vector2d(x[i], y[i]) - centre);
    }
    demo.start_s = now_s_;
    demo.from = arm.tool_position();
    const double duration = kApproachS + demo.t.back();
    demo_ = demo;
    char reply[96];
    std::snprintf(reply, sizeof reply, "demo started duration_s=%.3f", duration);
    return reply;
  }
  if (verb == "push") {
    std::string offset;
    double seconds = 0.0;
    in >> offset >> seconds;
    double dx = 0.0;
    double dy = 0.0;
    if (std::sscanf(offset.c_str(), "%lf,%lf", &dx, &dy) != 2 || !std::isfinite(dx) ||
        !std::isfinite(dy) || !(seconds > 0.0)) {
      throw InputError("push needs DX,DY SECONDS");
    }
    Push push;
    push.start_s = now_s_;
    push.end_s = now_s_ + seconds;
    push.to = arm.tool_position() + table_.u() * dx + table_.v() * dy;
    push_ = push;
    return "push started";
  }
  if (verb == "measure") {
    std::string region_path;
    double band = 0.0;
    in >> region_path >> band >> force_target_n_;
    if (!(band > 0.0) || !(force_target_n_ >= 0.0)) {
      throw InputError("measure needs REGION_JSON BAND_M FORCE_N");
    }
    swept_.emplace(read_json(region_path), band, 0.002);
    force_sum_ = 0.0;
    force_error_sq_ = 0.0;
    force_samples_ = 0;
    stroke_.clear();
    strokes_ = 0;
    return "measuring";
  }
  if (verb == "stroke-end") {
    std::int64_t end = -1;
    std::int64_t begin = -1;
    in >> end;
    if (!(in >> begin)) {
      begin = -1;
    }
    if (end < 0 || end > 0xFFFFFFFFLL || begin > 0xFFFFFFFFLL) {
      throw InputError("stroke-end needs TIME_US [BEGIN_US], bus microseconds");
    }
    // Without a begin, the stroke is all the contact since the previous stroke's end.
    flush_stroke(begin < 0 ? static_cast<std::uint32_t>(end) - 0x7FFFFFFFu
                           : static_cast<std::uint32_t>(begin),
                 static_cast<std::uint32_t>(end));
    return "stroke " + std::to_string(strokes_);
  }
  if (verb == "report") {
    if (!swept_) {
      throw InputError("report before measure");
    }
    stroke_.clear();  // contact after the last stroke the board reported: not a stroke
    const double n = static_cast<double>(std::max<long>(force_samples_, 1));
    const nlohmann::json report = {
        {"swept_coverage", swept_->coverage()}, {"strokes", strokes_},
        {"force_mean_n", force_sum_ / n},       {"force_rms_err_n", std::sqrt(force_error_sq_ / n)},
        {"force_samples", force_samples_},      {"wipeable_samples", swept_->wipeable_samples()}};
    swept_.reset();
    return report.dump();
  }
  throw InputError("unknown bench line '" + line + "'");
}

Eigen::Vector2d BenchPerson::demo_at(double since_start_s) const {
  const std::vector<double>& t = demo_->t;
  const auto it = std::upper_bound(t.begin(), t.end(), since_start_s);
  const std::size_t i =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - t.begin()), 1, t.size() - 1);
  const double a = std::clamp((since_start_s - t[i - 1]) / (t[i] - t[i - 1]), 0.0, 1.0);
  return demo_->p[i - 1] + a * (demo_->p[i] - demo_->p[i - 1]);
}

Eigen::Vector3d BenchPerson::hand_at(double time_s) const {
  const double since = time_s - demo_->start_s;
  const Eigen::Vector2d p = demo_at(std::max(0.0, since - kApproachS));
  const Eigen::Vector3d on_path = table_.to_world(p.x(), p.y(), kHandHeightM);
  const double blend = std::clamp(since / kApproachS, 0.0, 1.0);
  return (1.0 - blend) * demo_->from + blend * on_path;
}

Eigen::Vector3d BenchPerson::force(double time_s, const hal::mock::SimulatedArm& arm) {
  now_s_ = time_s;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (demo_) {
    if (time_s - demo_->start_s > kApproachS + demo_->t.back()) {
      demo_.reset();
      events_.push_back("demo done");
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
        events_.push_back("push released");
      }
      if (time_s >= push_->end_s + kSettleAfterPushS) {
        push_.reset();
        events_.push_back("push done");
      }
    } else {
      f += kPusher.force_in_plane(push_->to, arm.tool_position(), arm.tool_velocity(),
                                  table_.normal());
    }
  }
  return f;
}

void BenchPerson::observe(const hal::mock::SimulatedArm& arm, std::uint32_t command_time_us) {
  if (!swept_) {
    return;
  }
  const double contact = arm.contact_normal_force();
  if (contact <= 0.0) {
    return;
  }
  const Eigen::Vector3d plane = table_.to_plane(arm.tool_position());
  stroke_.push_back({plane.head<2>(), contact, !push_.has_value(), command_time_us});
}

void BenchPerson::flush_stroke(std::uint32_t begin_us, std::uint32_t end_us) {
  std::vector<Eigen::Vector2d> points;
  std::size_t kept = 0;
  for (const Sample& s : stroke_) {
    // Serial order on the 32-bit bus clock: at or before the stroke's end.
    if (static_cast<std::int32_t>(s.time_us - end_us) <= 0) {
      if (static_cast<std::int32_t>(s.time_us - begin_us) < 0) {
        continue;  // before the stroke began: the transit to it
      }
      points.push_back(s.p);
      if (s.judged) {
        force_sum_ += s.contact_n;
        force_error_sq_ += (s.contact_n - force_target_n_) * (s.contact_n - force_target_n_);
        ++force_samples_;
      }
    } else {
      stroke_[kept++] = s;
    }
  }
  stroke_.resize(kept);
  if (!points.empty()) {
    swept_->add_stroke(points, 0.0);
    ++strokes_;
  }
}

std::vector<std::string> BenchPerson::take_events() {
  std::vector<std::string> out;
  out.swap(events_);
  return out;
}

}  // namespace wiper::tools
