#include "bench_script.hpp"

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

constexpr double kResolutionM = 0.002;

}  // namespace

std::string BenchScript::command(const std::string& line, const sim::SimulatedArm& arm) {
  std::istringstream in(line);
  std::string verb;
  in >> verb;
  if (verb == "demo") {
    std::string path;
    in >> path;
    const CsvTable csv(path);
    const Result<sim::Demonstration> demonstration =
        sim::Demonstration::create(csv.column("t"), csv.column("x"), csv.column("y"));
    if (!demonstration.ok()) {
      throw InputError("'" + path + "': not a demonstration (" +
                       std::string(to_string(demonstration.status())) + ")");
    }
    const double duration = person_.guide(*demonstration, now_s_, arm.tool_position());
    char reply[96];
    std::snprintf(reply, sizeof reply, "demo started duration_s=%.3f", duration);
    return reply;
  }
  if (verb == "timer") {
    std::int64_t at_us = -1;
    if (!(in >> at_us) || at_us < 0 || at_us > 0xFFFFFFFFLL) {
      throw InputError("timer needs AT_US, bus microseconds, 0 to 2^32 - 1");
    }
    timer_at_us_ = static_cast<std::uint32_t>(at_us);
    return "timer set at_us=" + std::to_string(at_us);
  }
  if (verb == "push") {
    std::string offset;
    double seconds = 0.0;
    in >> offset >> seconds;
    double dx = 0.0;
    double dy = 0.0;
    if (std::sscanf(offset.c_str(), "%lf,%lf", &dx, &dy) != 2 || !std::isfinite(dx) ||
        !std::isfinite(dy) || !(seconds > 0.0) || !(seconds < 3600.0)) {
      throw InputError("push needs DX,DY SECONDS [AT_US]");
    }
    std::int64_t at_us = -1;
    if (in >> at_us) {
      if (at_us < 0 || at_us > 0xFFFFFFFFLL) {
        throw InputError("push: AT_US must be bus microseconds, 0 to 2^32 - 1");
      }
      pending_push_ =
          PendingPush{Eigen::Vector2d(dx, dy), seconds, static_cast<std::uint32_t>(at_us)};
      return "push scheduled at_us=" + std::to_string(at_us);
    }
    person_.push(Eigen::Vector2d(dx, dy), now_s_ + seconds, arm.tool_position());
    return "push started";
  }
  if (verb == "measure") {
    std::string region_path;
    double band = 0.0;
    double tool_radius = SweptCoverage::kDefaultToolRadiusM;
    in >> region_path >> band >> force_target_n_;
    if (!in.eof()) {
      in >> tool_radius;
    }
    if (!in || !(band > 0.0) || !(force_target_n_ >= 0.0) || !(tool_radius >= 0.0) ||
        !(tool_radius <= 0.5)) {
      throw InputError("measure needs REGION_JSON BAND_M FORCE_N [TOOL_RADIUS_M (0 to 0.5)]");
    }
    const nlohmann::json region = read_json(region_path);
    swept_.emplace(region, band, kResolutionM);
    hull_.emplace(region, band, kResolutionM);
    tool_radius_m_ = tool_radius;
    stroke_force_ = {};
    contact_force_ = {};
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
    std::string then;
    in >> then;
    if (!then.empty() && then != "continue") {
      throw InputError("report takes nothing or 'continue', got '" + then + "'");
    }
    if (!swept_) {
      throw InputError("report before measure");
    }
    stroke_.clear();  // contact after the last stroke the board reported: not a stroke
    const nlohmann::json report = {{"swept_coverage", swept_->coverage()},
                                   {"hull_coverage", hull_->coverage()},
                                   {"missed_area_m2", swept_->missed_area_m2()},
                                   {"tool_radius_m", tool_radius_m_},
                                   {"strokes", strokes_},
                                   {"force_mean_n", stroke_force_.mean()},
                                   {"force_rms_err_n", stroke_force_.rms_error()},
                                   {"force_samples", stroke_force_.samples},
                                   {"force_mean_contact_n", contact_force_.mean()},
                                   {"force_rms_err_contact_n", contact_force_.rms_error()},
                                   {"contact_samples", contact_force_.samples},
                                   {"wipeable_samples", swept_->wipeable_samples()}};
    if (then.empty()) {
      swept_.reset();
      hull_.reset();
    } else {  // `continue`: the maps go on (a re-wipe adds to them), the next wipe's forces its own
      stroke_force_ = {};
      contact_force_ = {};
      strokes_ = 0;
    }
    return report.dump();
  }
  throw InputError("unknown bench line '" + line + "'");
}

Eigen::Vector3d BenchScript::force(double time_s, const sim::SimulatedArm& arm) {
  now_s_ = time_s;
  return person_.force(time_s, arm);
}

void BenchScript::observe(const sim::SimulatedArm& arm, std::uint32_t command_time_us) {
  // Serial order on the 32-bit bus clock: the push is due at its stamp or after.
  if (timer_at_us_ && static_cast<std::int32_t>(command_time_us - *timer_at_us_) >= 0) {
    timer_at_us_.reset();
    timer_reached_ = true;
  }
  if (pending_push_ && static_cast<std::int32_t>(command_time_us - pending_push_->at_us) >= 0) {
    person_.push(pending_push_->offset_m, now_s_ + pending_push_->seconds, arm.tool_position());
    pending_push_.reset();
    push_started_ = true;
  }
  if (!swept_) {
    return;
  }
  const double contact = arm.contact_normal_force();
  const Eigen::Vector3d plane = table_.to_plane(arm.tool_position());
  swept_->press(plane.head<2>(), contact, force_target_n_, tool_radius_m_);
  if (contact <= 0.0) {
    return;
  }
  stroke_.push_back({plane.head<2>(), contact, !person_.disturbing(), command_time_us});
}

void BenchScript::flush_stroke(std::uint32_t begin_us, std::uint32_t end_us) {
  std::vector<Eigen::Vector2d> points;
  std::size_t kept = 0;
  for (const Sample& s : stroke_) {
    // Serial order on the 32-bit bus clock: at or before the stroke's end.
    if (static_cast<std::int32_t>(s.time_us - end_us) <= 0) {
      if (s.judged) {
        contact_force_.add(s.contact_n, force_target_n_);  // transits included
      }
      if (static_cast<std::int32_t>(s.time_us - begin_us) < 0) {
        continue;  // before the stroke began: the transit to it
      }
      points.push_back(s.p);
      if (s.judged) {
        stroke_force_.add(s.contact_n, force_target_n_);
      }
    } else {
      stroke_[kept++] = s;
    }
  }
  stroke_.resize(kept);
  if (!points.empty()) {
    hull_->add_stroke(points, 0.0);
    ++strokes_;
  }
}

std::vector<std::string> BenchScript::take_events() {
  const sim::BenchPerson::Events events = person_.take_events();
  std::vector<std::string> lines;
  if (timer_reached_) {
    lines.emplace_back("timer reached");
    timer_reached_ = false;
  }
  if (push_started_) {
    lines.emplace_back("push started");
    push_started_ = false;
  }
  if (events.demo_done) {
    lines.emplace_back("demo done");
  }
  if (events.push_released) {
    lines.emplace_back("push released");
  }
  if (events.push_done) {
    lines.emplace_back("push done");
  }
  return lines;
}

}  // namespace wiper::tools
