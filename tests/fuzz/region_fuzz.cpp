// A table's outline and keep-outs (the board's `table` and `keepout`, `wipe plan --region`)
// from arbitrary bytes, rastered as the board plans them: a polygon is accepted exactly when an
// exact-integer reference finds it simple with area (vertices on a 1/64 m lattice, where float
// arithmetic is exact too), and on an accepted table every cell's class agrees with a reference
// point-in-polygon test of its centre (by centre, no keep-outs), or at least with where the
// polygons reach (whole cells, keep-outs).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "algo/planner/region.hpp"
#include "fuzz_check.hpp"

using wiper::CellClass;
using wiper::Status;
using Point = wiper::Point2<float>;
using Region = wiper::Region<float, 16, 2, 1000>;  // the board's (firmware/table_planner.hpp)

namespace {

struct Lattice {
  std::int64_t x;
  std::int64_t y;
};

std::int64_t cross(const Lattice& o, const Lattice& a, const Lattice& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool on_segment(const Lattice& p, const Lattice& a, const Lattice& b) {
  return cross(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

bool segments_meet(const Lattice& a, const Lattice& b, const Lattice& c, const Lattice& d) {
  const std::int64_t d1 = cross(c, d, a), d2 = cross(c, d, b);
  const std::int64_t d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return on_segment(a, c, d) || on_segment(b, c, d) || on_segment(c, a, b) || on_segment(d, a, b);
}

// The reference verdict for a lattice polygon: Polygon::create's rules, computed exactly.
Status reference(const std::vector<Lattice>& v) {
  const std::size_t n = v.size();
  if (n < 3) {
    return Status::too_few_vertices;
  }
  if (n > 16) {
    return Status::over_capacity;
  }
  bool collinear = true;
  for (std::size_t i = 2; i < n && collinear; ++i) {
    collinear = cross(v[0], v[1], v[i]) == 0 && (v[0].x != v[1].x || v[0].y != v[1].y);
  }
  if (v[0].x == v[1].x && v[0].y == v[1].y) {  // a line through the first distinct pair
    collinear = true;
    for (std::size_t i = 1; i < n && collinear; ++i) {
      for (std::size_t j = i + 1; j < n && collinear; ++j) {
        collinear = cross(v[0], v[i], v[j]) == 0;
      }
    }
  }
  std::int64_t twice_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    twice_area += v[i].x * v[(i + 1) % n].y - v[(i + 1) % n].x * v[i].y;
  }
  if (twice_area == 0 && collinear) {
    return Status::zero_area;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Lattice& a = v[i];
      const Lattice& b = v[(i + 1) % n];
      const Lattice& c = v[j];
      const Lattice& d = v[(j + 1) % n];
      const bool next = j == i + 1;
      const bool wrap = i == 0 && j == n - 1;
      if (!next && !wrap) {
        if (segments_meet(a, b, c, d)) {
          return Status::self_intersecting;
        }
        continue;
      }
      // Neighbours share one vertex; they may meet nowhere else (no fold back, no zero edge).
      const Lattice& shared = next ? b : a;
      const Lattice& p = next ? a : b;  // the first edge's other end
      const Lattice& q = next ? d : c;  // the second's
      const bool zero =
          (p.x == shared.x && p.y == shared.y) || (q.x == shared.x && q.y == shared.y);
      const bool folds =
          cross(shared, p, q) == 0 &&
          (p.x - shared.x) * (q.x - shared.x) + (p.y - shared.y) * (q.y - shared.y) > 0;
      if (zero || folds) {
        return Status::self_intersecting;
      }
    }
  }
  return twice_area == 0 ? Status::zero_area : Status::ok;
}

// The reference's plane: doubles.
struct Vec {
  double x;
  double y;
};

bool contains(const std::vector<Vec>& polygon, const Vec& p) {  // even-odd
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec& a = polygon[i];
    const Vec& b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

double distance_to_boundary(const std::vector<Vec>& polygon, const Vec& p) {
  double best = 1e30;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec& a = polygon[i];
    const Vec& b = polygon[(i + 1) % polygon.size()];
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double length2 = dx * dx + dy * dy;
    double t = length2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / length2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy)));
  }
  return best;
}

std::vector<Vec> plane(const std::vector<Lattice>& v) {
  std::vector<Vec> out;
  for (const Lattice& p : v) {
    out.push_back({static_cast<double>(p.x) / 64.0, static_cast<double>(p.y) / 64.0});
  }
  return out;
}

// Reads one polygon: a vertex count, then int8 pairs on the 1/64 m lattice.
struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at = 0;
  bool more() const { return at < size; }
  std::uint8_t byte() { return at < size ? data[at++] : 0; }
  std::vector<Lattice> polygon() {
    const std::size_t n = byte() % 20;
    std::vector<Lattice> out;
    for (std::size_t k = 0; k < n; ++k) {
      const auto x = static_cast<std::int8_t>(byte());
      const auto y = static_cast<std::int8_t>(byte());
      out.push_back({x, y});
    }
    return out;
  }
};

std::vector<Point> metres(const std::vector<Lattice>& v) {
  std::vector<Point> out;
  for (const Lattice& p : v) {
    out.emplace_back(static_cast<float>(p.x) / 64.0f, static_cast<float>(p.y) / 64.0f);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) {
    return 0;
  }
  Reader in{data, size};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 4 + in.byte() % 60;
  const std::uint8_t flags = in.byte();
  const bool with_keep_outs = (flags & 1) != 0;
  options.cover_with_keep_outs =
      (flags & 2) != 0 ? wiper::CellCover::centre : wiper::CellCover::whole;
  options.margin_m = static_cast<float>((flags >> 2) & 3) * 0.05f;
  const std::vector<Lattice> outline = in.polygon();
  std::vector<std::vector<Lattice>> keep_outs;
  while (with_keep_outs && in.more() && keep_outs.size() < 3) {
    keep_outs.push_back(in.polygon());
  }
  const std::vector<Point> table = metres(outline);
  std::vector<std::vector<Point>> holes;
  std::vector<std::span<const Point>> hole_spans;
  for (const auto& k : keep_outs) {
    holes.push_back(metres(k));
  }
  for (const auto& h : holes) {
    hole_spans.emplace_back(h);
  }

  static Region region;
  const Status status = Region::from_polygons(table, hole_spans, options, region);
  // Each polygon's verdict is the reference's (the outline's first, then each keep-out's).
  const Status outline_verdict = reference(outline);
  if (outline_verdict != Status::ok) {
    FUZZ_CHECK(status == outline_verdict);
    return 0;
  }
  if (keep_outs.size() > 2) {
    FUZZ_CHECK(status == Status::over_capacity);
    return 0;
  }
  // Keep-outs in order, each checked whole before the next: its verdict, or outside_region
  // for one that does not touch the table (tested with the region's own overlap test).
  for (const auto& k : keep_outs) {
    const Status verdict = reference(k);
    if (verdict != Status::ok) {
      FUZZ_CHECK(status == verdict || status == Status::outside_region);
      return 0;
    }
  }
  if (status != Status::ok) {
    FUZZ_CHECK(status == Status::over_capacity || status == Status::outside_region);
    return 0;
  }
  const auto& grid = region.grid();
  FUZZ_CHECK(grid.cells() <= 1000 && grid.cell_m > 0.0f);
  const std::vector<Vec> shape = plane(outline);
  std::vector<std::vector<Vec>> hole_shapes;
  for (const auto& k : keep_outs) {
    hole_shapes.push_back(plane(k));
  }
  const double half_diagonal = 0.7072 * static_cast<double>(grid.cell_m);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.columns; ++c) {
      const auto box = grid.cell_box(c, r);
      const Vec centre{(static_cast<double>(box.min_x) + static_cast<double>(box.max_x)) / 2,
                       (static_cast<double>(box.min_y) + static_cast<double>(box.max_y)) / 2};
      const CellClass kind = region.cell(c, r);
      const bool in_table = contains(shape, centre);
      const double to_edge = distance_to_boundary(shape, centre);
      if (hole_shapes.empty() && to_edge > 1e-5) {  // by centre: exactly the reference's
        FUZZ_CHECK((kind == CellClass::inside) == in_table);
      }
      if (kind == CellClass::inside) {  // the table reaches the cell
        FUZZ_CHECK(in_table || to_edge <= half_diagonal + 1e-5);
      }
      // A cell whose centre a keep-out holds (off its edge) is never to be wiped.
      bool deep_in_keep_out = false;
      for (const auto& h : hole_shapes) {
        deep_in_keep_out =
            deep_in_keep_out || (contains(h, centre) && distance_to_boundary(h, centre) > 1e-5);
      }
      if (deep_in_keep_out) {
        FUZZ_CHECK(kind != CellClass::inside);
      }
    }
  }
  return 0;
}
