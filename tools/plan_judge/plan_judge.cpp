// plan_judge: judges a plan.json on the real geometry, independently of the planner (own
// geometry in double, no raster): the region is sampled on a fine grid of points and every
// point is tested against the placed hulls (for a plan with a swept footprint: against the
// tool's disc along each copy's placed path). Prints one JSON line:
//   true_coverage    share of the wipeable area (outline minus keep-outs) under >= 1 hull
//   true_overlap     Σ over wipeable points of max(covers − 1, 0) / wipeable points
//   true_spill       Σ over points off the table of covers / wipeable points
//   keep_out_copies  copies whose hull touches a keep-out (exact polygon test)
//   keep_out_transitions  transitions (via polyline, from where the last stroke ended to where
//                    the next is entered, and to the plan's end) that touch a keep-out, or come
//                    closer than --clearance
//   entries_off_hull copies whose entry point (where the stroke begins and ends) lies outside
//                    their own hull by more than 2 mm: the stroke's path is inside its
//                    footprint
// usage: plan_judge --plan plan.json [--resolution M] [--clearance M]
// Exit status: 0 judged, 1 bad input, 2 usage.

#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "json_input.hpp"

namespace {

struct Vec {
  double x, y;
};
using Polygon = std::vector<Vec>;

Polygon polygon_of(const nlohmann::json& value) {
  Polygon polygon;
  for (const auto& p : value) {
    polygon.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  }
  return polygon;
}

constexpr double kEntryToleranceM = 0.002;

bool inside(const Polygon& polygon, Vec p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec a = polygon[i];
    const Vec b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      in = !in;
    }
  }
  return in;
}

double cross(Vec a, Vec b, Vec c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double point_segment_distance(Vec p, Vec a, Vec b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

bool segments_cross(Vec a, Vec b, Vec c, Vec d) {
  const double d1 = cross(c, d, a);
  const double d2 = cross(c, d, b);
  const double d3 = cross(a, b, c);
  const double d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return point_segment_distance(a, c, d) == 0.0 || point_segment_distance(b, c, d) == 0.0 ||
         point_segment_distance(c, a, b) == 0.0 || point_segment_distance(d, a, b) == 0.0;
}

// Whether p is inside the polygon or within `tolerance` of its boundary.
bool inside_or_near(const Polygon& polygon, Vec p, double tolerance) {
  if (inside(polygon, p)) {
    return true;
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (point_segment_distance(p, polygon[i], polygon[(i + 1) % polygon.size()]) <= tolerance) {
      return true;
    }
  }
  return false;
}

// Distance from segment ab to the polygon (0 when they touch or ab is inside).
double segment_polygon_distance(Vec a, Vec b, const Polygon& polygon) {
  if (inside(polygon, a) || inside(polygon, b)) {
    return 0.0;
  }
  double nearest = INFINITY;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec c = polygon[i];
    const Vec d = polygon[(i + 1) % polygon.size()];
    if (segments_cross(a, b, c, d)) {
      return 0.0;
    }
    nearest = std::min({nearest, point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                        point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
  }
  return nearest;
}

bool polygons_touch(const Polygon& p, const Polygon& q) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (segment_polygon_distance(p[i], p[(i + 1) % p.size()], q) == 0.0) {
      return true;
    }
  }
  return inside(p, q[0]) || inside(q, p[0]);
}

struct Bounds {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  void add(Vec p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using wiper::tools::CommandLine;
  try {
    const CommandLine options(std::vector<std::string>(argv + 1, argv + argc),
                              {"plan", "resolution", "clearance"});
    const nlohmann::json plan = wiper::tools::read_json(options.required_text("plan"));
    const double step = options.number("resolution", 0.001, 1e-5, 1.0);
    const double clearance = options.number("clearance", 0.0, 0.0, 10.0);
    const nlohmann::json& region = plan.at("region");
    if (!region.contains("outline")) {
      throw wiper::tools::InputError("plan_judge needs a polygon region (outline)");
    }
    const Polygon outline = polygon_of(region.at("outline"));
    std::vector<Polygon> keep_outs;
    if (region.contains("keep_out")) {
      for (const auto& k : region.at("keep_out")) {
        keep_outs.push_back(polygon_of(k));
      }
    }
    // A swept footprint (wipe plan --footprint swept): each copy wipes the points within the
    // tool's radius of its stroke's path (the plan's swept_path placed by the copy's H), not its
    // hull; the hull stays the outline the entry is judged against.
    const bool swept = plan.contains("footprint_model") && plan["footprint_model"].is_string() &&
                       plan["footprint_model"].get<std::string>() == "swept";
    const double tool_radius = plan.value("tool_radius_m", 0.0);
    const Polygon stroke_path = swept ? polygon_of(plan.at("swept_path")) : Polygon{};
    if (swept && (stroke_path.empty() || !(tool_radius > 0.0))) {
      throw wiper::tools::InputError("a swept plan needs swept_path and tool_radius_m > 0");
    }
    std::vector<Polygon> paths;  // placed, closed
    std::vector<Polygon> hulls;
    std::vector<Bounds> boxes;
    Bounds all;
    for (const Vec p : outline) {
      all.add(p);
    }
    int copies_touching = 0;
    int transitions_touching = 0;
    int entries_off_hull = 0;
    // A transition from `from` through `via` to `to` that touches a keep-out or comes closer
    // than the clearance.
    auto transition_blocked = [&](const Vec& from, const nlohmann::json& via, const Vec& to) {
      std::vector<Vec> line{from};
      for (const auto& v : via) {
        line.push_back({v.at(0).get<double>(), v.at(1).get<double>()});
      }
      line.push_back(to);
      bool blocked = false;
      for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        for (const Polygon& k : keep_outs) {
          const double d = segment_polygon_distance(line[i], line[i + 1], k);
          blocked = blocked || d == 0.0 || d < clearance;
        }
      }
      return blocked;
    };
    Vec previous{0, 0};
    bool has_previous = !plan.at("start").is_null();
    if (has_previous) {
      previous = {plan["start"][0].get<double>(), plan["start"][1].get<double>()};
    }
    for (const auto& placement : plan.at("placements")) {
      hulls.push_back(polygon_of(placement.at("hull")));
      Bounds box;
      for (const Vec p : hulls.back()) {
        box.add(p);
        all.add(p);
      }
      bool touching = false;
      if (swept) {
        const auto& h = placement.at("h");
        Polygon placed;
        for (const Vec q : stroke_path) {
          placed.push_back(
              {h[0][0].get<double>() * q.x + h[0][1].get<double>() * q.y + h[0][2].get<double>(),
               h[1][0].get<double>() * q.x + h[1][1].get<double>() * q.y + h[1][2].get<double>()});
        }
        box = Bounds{};
        for (const Vec p : placed) {
          box.add({p.x - tool_radius, p.y - tool_radius});
          box.add({p.x + tool_radius, p.y + tool_radius});
          all.add({p.x - tool_radius, p.y - tool_radius});
          all.add({p.x + tool_radius, p.y + tool_radius});
        }
        for (const Polygon& k : keep_outs) {  // the tool's disc along the path meets it
          for (std::size_t i = 0; i < placed.size(); ++i) {
            const double d =
                segment_polygon_distance(placed[i], placed[(i + 1) % placed.size()], k);
            touching = touching || d < tool_radius;
          }
          touching = touching || inside(k, placed[0]);
        }
        paths.push_back(placed);
      } else {
        for (const Polygon& k : keep_outs) {
          touching = touching || polygons_touch(hulls.back(), k);
        }
      }
      boxes.push_back(box);
      copies_touching += touching ? 1 : 0;
      // Where the stroke is entered: its anchor in plans before entries.
      const Vec entry =
          placement.contains("entry")
              ? Vec{placement["entry"].at(0).get<double>(), placement["entry"].at(1).get<double>()}
              : Vec{placement.at("x").get<double>(), placement.at("y").get<double>()};
      // The hull is the learnt one simplified to an inscribed polygon: the path may pass a
      // little outside it.
      entries_off_hull += inside_or_near(hulls.back(), entry, kEntryToleranceM) ? 0 : 1;
      if (has_previous) {
        transitions_touching += transition_blocked(previous, placement.at("via"), entry) ? 1 : 0;
      }
      previous = entry;
      has_previous = true;
    }
    if (plan.contains("end") && !plan["end"].is_null()) {
      const Vec end{plan["end"].at(0).get<double>(), plan["end"].at(1).get<double>()};
      transitions_touching +=
          transition_blocked(previous, plan.value("end_via", nlohmann::json::array()), end) ? 1 : 0;
    }
    long wipeable = 0;
    long covered = 0;
    long extra = 0;
    long spill = 0;
    const auto columns = static_cast<long>(std::ceil((all.x1 - all.x0) / step));
    const auto rows = static_cast<long>(std::ceil((all.y1 - all.y0) / step));
    // The swept copies' covers, point by point: each segment's capsule marks the points within
    // the radius, a point counted once per copy.
    std::vector<int> swept_covers;
    if (swept) {
      swept_covers.assign(static_cast<std::size_t>(columns * rows), 0);
      std::vector<int> stamp(swept_covers.size(), -1);
      for (std::size_t c = 0; c < paths.size(); ++c) {
        const Polygon& path = paths[c];
        for (std::size_t i = 0; i < path.size(); ++i) {
          const Vec a = path[i];
          const Vec b = path[(i + 1) % path.size()];
          const long x0 = std::max(
              0L, static_cast<long>((std::min(a.x, b.x) - tool_radius - all.x0) / step) - 1);
          const long x1 =
              std::min(columns - 1,
                       static_cast<long>((std::max(a.x, b.x) + tool_radius - all.x0) / step) + 1);
          const long y0 = std::max(
              0L, static_cast<long>((std::min(a.y, b.y) - tool_radius - all.y0) / step) - 1);
          const long y1 = std::min(
              rows - 1, static_cast<long>((std::max(a.y, b.y) + tool_radius - all.y0) / step) + 1);
          for (long r = y0; r <= y1; ++r) {
            for (long q = x0; q <= x1; ++q) {
              const auto at = static_cast<std::size_t>(r * columns + q);
              const Vec p{all.x0 + (static_cast<double>(q) + 0.5) * step,
                          all.y0 + (static_cast<double>(r) + 0.5) * step};
              if (stamp[at] != static_cast<int>(c) &&
                  point_segment_distance(p, a, b) <= tool_radius) {
                stamp[at] = static_cast<int>(c);
                ++swept_covers[at];
              }
            }
          }
        }
      }
    }
    for (long r = 0; r < rows; ++r) {
      for (long q = 0; q < columns; ++q) {
        const double x = all.x0 + (static_cast<double>(q) + 0.5) * step;
        const double y = all.y0 + (static_cast<double>(r) + 0.5) * step;
        const Vec p{x, y};
        const bool on_table = inside(outline, p);
        bool on_keep_out = false;
        for (const Polygon& k : keep_outs) {
          on_keep_out = on_keep_out || inside(k, p);
        }
        long covers = 0;
        if (swept) {
          covers = swept_covers[static_cast<std::size_t>(r * columns + q)];
        }
        for (std::size_t h = 0; h < hulls.size() && !swept; ++h) {
          const Bounds& b = boxes[h];
          if (x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1 && inside(hulls[h], p)) {
            ++covers;
          }
        }
        if (on_table && !on_keep_out) {
          ++wipeable;
          covered += covers > 0 ? 1 : 0;
          extra += covers > 1 ? covers - 1 : 0;
        } else if (!on_table) {
          spill += covers;
        }
      }
    }
    const double n = wipeable > 0 ? static_cast<double>(wipeable) : 1.0;
    const nlohmann::json verdict = {{"true_coverage", static_cast<double>(covered) / n},
                                    {"true_overlap", static_cast<double>(extra) / n},
                                    {"true_spill", static_cast<double>(spill) / n},
                                    {"keep_out_copies", copies_touching},
                                    {"keep_out_transitions", transitions_touching},
                                    {"entries_off_hull", entries_off_hull},
                                    {"copies", hulls.size()},
                                    {"resolution_m", step}};
    std::cout << verdict.dump() << '\n';
    return 0;
  } catch (const wiper::tools::UsageError& error) {
    std::cerr << "plan_judge: " << error.what()
              << "\nusage: plan_judge --plan plan.json [--resolution M] [--clearance M]\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "plan_judge: " << error.what() << '\n';
    return 1;
  }
}
