#include "swept_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "algo/geometry/convex_hull.hpp"
#include "command_line.hpp"
#include "json_input.hpp"

namespace wiper::tools {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;
constexpr std::size_t kHullPoints = 1u << 15;
using Hull = ConvexHull<double, kHullPoints>;

Polygon polygon_of(const nlohmann::json& value, const std::string& what) {
  Polygon polygon;
  for (const Point2<float>& p : points_from_json(value, what)) {
    polygon.push_back(p.cast<double>());
  }
  return polygon;
}

bool inside(const Polygon& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length = ab.squaredNorm();
  const double t = length > 0.0 ? std::clamp((p - a).dot(ab) / length, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double boundary_distance(const Polygon& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    best = std::min(best, segment_distance(p, polygon[j], polygon[i]));
  }
  return best;
}

}  // namespace

SweptCoverage::SweptCoverage(const nlohmann::json& region, double keep_out_band_m,
                             double resolution_m)
    : resolution_m_(resolution_m) {
  std::vector<Eigen::Vector2d> samples;
  if (region.contains("mask")) {
    // A mask: its own cells are the samples; the band is measured to forbidden cell centres.
    const nlohmann::json& mask = region["mask"];
    const double cell = mask.at("cell_m").get<double>();
    const Eigen::Vector2d origin =
        mask.contains("origin") ? polygon_of(nlohmann::json::array({mask["origin"]}), "origin")[0]
                                : Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> forbidden;
    std::vector<Eigen::Vector2d> wipe;
    long r = 0;
    for (const nlohmann::json& row : mask.at("rows")) {
      const std::string text = row.get<std::string>();
      for (std::size_t c = 0; c < text.size(); ++c) {
        const Eigen::Vector2d centre =
            origin +
            cell * Eigen::Vector2d(static_cast<double>(c) + 0.5, static_cast<double>(r) + 0.5);
        if (text[c] == '2') {
          forbidden.push_back(centre);
        } else if (text[c] == '1') {
          wipe.push_back(centre);
        }
      }
      ++r;
    }
    for (const Eigen::Vector2d& p : wipe) {
      bool near = false;
      for (const Eigen::Vector2d& f : forbidden) {
        near = near || (p - f).norm() <= keep_out_band_m + cell;
      }
      if (!near) {
        samples.push_back(p);
      }
    }
    resolution_m_ = cell;
  } else {
    const Polygon outline = polygon_of(region.at("outline"), "outline");
    if (region.contains("keep_out")) {
      for (const nlohmann::json& k : region["keep_out"]) {
        keep_outs_.push_back(polygon_of(k, "keep_out"));
      }
    }
    Eigen::Vector2d low = outline[0];
    Eigen::Vector2d high = outline[0];
    for (const Eigen::Vector2d& p : outline) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    for (double y = low.y() + 0.5 * resolution_m; y < high.y(); y += resolution_m) {
      for (double x = low.x() + 0.5 * resolution_m; x < high.x(); x += resolution_m) {
        const Eigen::Vector2d p(x, y);
        if (!inside(outline, p)) {
          continue;
        }
        bool clear = true;
        for (const Polygon& k : keep_outs_) {
          clear = clear && !inside(k, p) && boundary_distance(k, p) > keep_out_band_m;
        }
        if (clear) {
          samples.push_back(p);
        }
      }
    }
  }
  if (samples.empty()) {
    throw InputError("the plan's region has no wipeable area");
  }
  low_ = samples[0];
  Eigen::Vector2d high = samples[0];
  for (const Eigen::Vector2d& p : samples) {
    low_ = low_.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  low_ -= Eigen::Vector2d::Constant(0.5 * resolution_m_);
  columns_ = static_cast<long>(std::ceil((high.x() - low_.x()) / resolution_m_)) + 1;
  rows_ = static_cast<long>(std::ceil((high.y() - low_.y()) / resolution_m_)) + 1;
  index_.assign(static_cast<std::size_t>(columns_ * rows_), -1);
  for (const Eigen::Vector2d& p : samples) {
    const long c = static_cast<long>((p.x() - low_.x()) / resolution_m_);
    const long r = static_cast<long>((p.y() - low_.y()) / resolution_m_);
    index_[static_cast<std::size_t>(r * columns_ + c)] = static_cast<long>(wipeable_.size());
    wipeable_.push_back(p);
  }
  covered_.assign(wipeable_.size(), 0);
}

void SweptCoverage::add_stroke(const std::vector<Eigen::Vector2d>& points, double grow_m) {
  if (points.empty()) {
    return;
  }
  const auto builder = std::make_unique<Hull>();
  const auto hull = std::make_unique<Hull::Vertices>();
  const std::size_t step = points.size() / kHullPoints + 1;
  std::vector<Point2<double>> taken;
  for (std::size_t i = 0; i < points.size(); i += step) {
    taken.push_back(points[i]);
  }
  if (builder->compute(taken, *hull) == Status::ok) {
    mark(Polygon(hull->begin(), hull->end()), grow_m);
    return;
  }
  for (const Eigen::Vector2d& p : taken) {  // degenerate: the discs along the points
    mark(Polygon{p}, grow_m);
  }
}

void SweptCoverage::mark(const Polygon& hull, double grow_m) {
  Eigen::Vector2d low = hull[0];
  Eigen::Vector2d high = hull[0];
  for (const Eigen::Vector2d& p : hull) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double margin = grow_m + resolution_m_;
  const long c0 = std::max(0L, static_cast<long>((low.x() - margin - low_.x()) / resolution_m_));
  const long c1 =
      std::min(columns_ - 1, static_cast<long>((high.x() + margin - low_.x()) / resolution_m_));
  const long r0 = std::max(0L, static_cast<long>((low.y() - margin - low_.y()) / resolution_m_));
  const long r1 =
      std::min(rows_ - 1, static_cast<long>((high.y() + margin - low_.y()) / resolution_m_));
  for (long r = r0; r <= r1; ++r) {
    for (long c = c0; c <= c1; ++c) {
      const long i = index_[static_cast<std::size_t>(r * columns_ + c)];
      if (i < 0 || covered_[static_cast<std::size_t>(i)] != 0) {
        continue;
      }
      const Eigen::Vector2d& p = wipeable_[static_cast<std::size_t>(i)];
      const bool in = hull.size() >= 3 && inside(hull, p);
      const double distance = hull.size() == 1 ? (p - hull[0]).norm() : boundary_distance(hull, p);
      if (in || distance <= grow_m) {
        covered_[static_cast<std::size_t>(i)] = 1;
      }
    }
  }
}

void SweptCoverage::sweep(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double radius_m) {
  const Eigen::Vector2d low = from.cwiseMin(to) - Eigen::Vector2d::Constant(radius_m);
  const Eigen::Vector2d high = from.cwiseMax(to) + Eigen::Vector2d::Constant(radius_m);
  // Sample centres lie at low_ + (index + 0.5) · resolution.
  const long c0 =
      std::max(0L, static_cast<long>(std::ceil((low.x() - low_.x()) / resolution_m_ - 0.5)));
  const long c1 = std::min(
      columns_ - 1, static_cast<long>(std::floor((high.x() - low_.x()) / resolution_m_ - 0.5)));
  const long r0 =
      std::max(0L, static_cast<long>(std::ceil((low.y() - low_.y()) / resolution_m_ - 0.5)));
  const long r1 = std::min(
      rows_ - 1, static_cast<long>(std::floor((high.y() - low_.y()) / resolution_m_ - 0.5)));
  for (long r = r0; r <= r1; ++r) {
    for (long c = c0; c <= c1; ++c) {
      const long i = index_[static_cast<std::size_t>(r * columns_ + c)];
      if (i >= 0 && covered_[static_cast<std::size_t>(i)] == 0 &&
          segment_distance(wipeable_[static_cast<std::size_t>(i)], from, to) <= radius_m) {
        covered_[static_cast<std::size_t>(i)] = 1;
      }
    }
  }
}

void SweptCoverage::press(const Eigen::Vector2d& at, double normal_force_n, double set_point_n,
                          double radius_m) {
  if (normal_force_n > 0.0 && normal_force_n >= kPressingShare * set_point_n) {
    sweep(pressed_.value_or(at), at, radius_m);
    pressed_ = at;
    for (const Polygon& k : keep_outs_) {
      const double distance =
          (inside(k, at) ? -boundary_distance(k, at) : boundary_distance(k, at)) - radius_m;
      keep_out_closest_m_ = std::min(keep_out_closest_m_.value_or(INFINITY), distance);
    }
  } else {
    pressed_.reset();
  }
}

double SweptCoverage::missed_area_m2() const {
  std::size_t covered = 0;
  for (const unsigned char c : covered_) {
    covered += c;
  }
  return static_cast<double>(covered_.size() - covered) * resolution_m_ * resolution_m_;
}

nlohmann::json SweptCoverage::map() const {
  nlohmann::json rows = nlohmann::json::array();
  for (long r = 0; r < rows_; ++r) {
    std::string row(static_cast<std::size_t>(columns_), '0');
    for (long c = 0; c < columns_; ++c) {
      const long i = index_[static_cast<std::size_t>(r * columns_ + c)];
      if (i >= 0) {
        row[static_cast<std::size_t>(c)] = covered_[static_cast<std::size_t>(i)] != 0 ? '1' : '2';
      }
    }
    rows.push_back(row);
  }
  return {{"cell_m", resolution_m_}, {"origin", {low_.x(), low_.y()}}, {"rows", rows}};
}

double SweptCoverage::coverage() const {
  std::size_t covered = 0;
  for (const unsigned char c : covered_) {
    covered += c;
  }
  return static_cast<double>(covered) / static_cast<double>(covered_.size());
}

}  // namespace wiper::tools
