#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/geometry/convex_hull.hpp"

namespace wiper {

/// An axis-aligned box [min_x, max_x] × [min_y, max_y].
template <typename Scalar>
struct Box {
  Scalar min_x, min_y, max_x, max_y;
};

/// A simple polygon (a table outline, a keep-out), counter-clockwise, at most MaxVertices
/// vertices. Validated on creation: it is simple, has area and finite coordinates.
template <typename Scalar, std::size_t MaxVertices>
class Polygon {
 public:
  using Point = Point2<Scalar>;

  /// too_few_vertices (< 3), over_capacity (> MaxVertices), non_finite_input, zero_area (no
  /// enclosed area, e.g. collinear), self_intersecting (two edges cross or touch, other than
  /// neighbours at their shared vertex). A clockwise input is stored reversed.
  static Result<Polygon> create(std::span<const Point> vertices) {
    if (vertices.size() < 3) {
      return Status::too_few_vertices;
    }
    if (vertices.size() > MaxVertices) {
      return Status::over_capacity;
    }
    for (const Point& p : vertices) {
      if (!is_finite(p.x()) || !is_finite(p.y())) {
        return Status::non_finite_input;
      }
    }
    Polygon polygon;
    WIPER_TRY(polygon.vertices_.assign(vertices));
    const Scalar area = polygon.signed_area();
    const Box<Scalar> box = polygon.bounds();
    const Scalar extent = std::max(box.max_x - box.min_x, box.max_y - box.min_y);
    const bool no_area = !(abs(area) > Scalar(1e-12) * extent * extent);
    if (no_area && polygon.all_collinear()) {
      return Status::zero_area;  // a line or a point: "self-intersecting" would mislead
    }
    if (polygon.has_crossing_edges()) {
      return Status::self_intersecting;  // checked before area: a bow tie's area cancels out
    }
    if (no_area) {
      return Status::zero_area;
    }
    if (area < Scalar(0)) {
      std::reverse(polygon.vertices_.begin(), polygon.vertices_.end());
    }
    return polygon;
  }

  /// An empty polygon (no vertices), a placeholder to assign a created one to.
  Polygon() = default;

  std::span<const Point> vertices() const { return vertices_.span(); }
  std::size_t size() const { return vertices_.size(); }
  const Point& vertex(std::size_t i) const { return vertices_[i % vertices_.size()]; }

  /// Shoelace formula: positive counter-clockwise (always, once created).
  Scalar signed_area() const {
    Scalar twice = Scalar(0);
    for (std::size_t i = 0; i < size(); ++i) {
      const Point& a = vertex(i);
      const Point& b = vertex(i + 1);
      twice = twice + (a.x() * b.y() - b.x() * a.y());
    }
    return twice / Scalar(2);
  }

  Box<Scalar> bounds() const {
    Box<Scalar> box{vertices_[0].x(), vertices_[0].y(), vertices_[0].x(), vertices_[0].y()};
    for (const Point& p : vertices_) {
      box.min_x = std::min(box.min_x, p.x());
      box.min_y = std::min(box.min_y, p.y());
      box.max_x = std::max(box.max_x, p.x());
      box.max_y = std::max(box.max_y, p.y());
    }
    return box;
  }

  /// Even-odd rule; points exactly on the boundary may go either way.
  bool contains(const Point& p) const { return contains_point(vertices(), p); }

  /// True if the polygon and the closed box share any point (conservative at exact contact).
  bool touches(const Box<Scalar>& box) const {
    const Box<Scalar> own = bounds();
    if (own.max_x < box.min_x || own.min_x > box.max_x || own.max_y < box.min_y ||
        own.min_y > box.max_y) {
      return false;
    }
    for (const Point& p : vertices_) {  // a vertex in the box
      if (p.x() >= box.min_x && p.x() <= box.max_x && p.y() >= box.min_y && p.y() <= box.max_y) {
        return true;
      }
    }
    const Point corners[4] = {Point(box.min_x, box.min_y), Point(box.max_x, box.min_y),
                              Point(box.max_x, box.max_y), Point(box.min_x, box.max_y)};
    if (contains(corners[0])) {  // the box inside the polygon
      return true;
    }
    for (std::size_t i = 0; i < size(); ++i) {  // an edge crossing a side of the box
      for (int k = 0; k < 4; ++k) {
        if (segments_touch(vertex(i), vertex(i + 1), corners[k], corners[(k + 1) % 4])) {
          return true;
        }
      }
    }
    return false;
  }

  /// Whether the polygon and the closed polygon `other` (any simple polygon, e.g. a placed
  /// footprint) share a point: an edge of one touches an edge of the other, or one lies inside
  /// the other.
  bool touches_polygon(std::span<const Point> other) const {
    if (other.empty()) {
      return false;
    }
    if (!boxes_meet(bounds(), bounds_of(other), Scalar(0))) {
      return false;
    }
    if (contains(other[0]) || contains_point(other, vertex(0))) {
      return true;
    }
    for (std::size_t i = 0; i < size(); ++i) {
      for (std::size_t k = 0; k < other.size(); ++k) {
        if (segments_touch(vertex(i), vertex(i + 1), other[k], other[(k + 1) % other.size()])) {
          return true;
        }
      }
    }
    return false;
  }

  /// Whether the closed polygon `other` comes closer than `distance` to this one (or touches
  /// it, or either holds the other). Two polygons that do not touch are nearest at a vertex of
  /// one and an edge of the other, so vertex-to-edge distances decide.
  bool within(std::span<const Point> other, Scalar distance) const {
    if (other.empty()) {
      return false;
    }
    const Box<Scalar> mine = bounds();
    if (!boxes_meet(mine, bounds_of(other), distance)) {
      return false;
    }
    if (contains(other[0]) || contains_point(other, vertex(0))) {
      return true;
    }
    return edges_within(other, distance, mine);
  }

  /// Whether the closed polyline `path` (a stroke's path, not an area: the polygon may lie
  /// inside its loop) comes closer than `distance` to this polygon, or enters it.
  bool path_within(std::span<const Point> path, Scalar distance) const {
    if (path.empty()) {
      return false;
    }
    const Box<Scalar> mine = bounds();
    if (!boxes_meet(mine, bounds_of(path), distance)) {
      return false;
    }
    return contains(path[0]) || edges_within(path, distance, mine);
  }

 private:
  // Whether an edge of the closed `other` crosses an edge of this polygon or comes closer than
  // `distance` to one.
  bool edges_within(std::span<const Point> other, Scalar distance, const Box<Scalar>& mine) const {
    // Edge pairs whose boxes are farther apart than `distance` can neither cross nor come
    // closer (a planned copy beside a keep-out meets a few of its edges, not all).
    const Scalar limit = distance * distance;
    for (std::size_t k = 0; k < other.size(); ++k) {
      const Point& a = other[k];
      const Point& b = other[(k + 1) % other.size()];
      const Box<Scalar> edge = segment_box(a, b);
      if (!boxes_meet(edge, mine, distance)) {
        continue;
      }
      for (std::size_t i = 0; i < size(); ++i) {
        const Point& c = vertex(i);
        const Point& d = vertex(i + 1);
        if (!boxes_meet(segment_box(c, d), edge, distance)) {
          continue;
        }
        if (segments_touch(c, d, a, b) || squared_distance_to_point(c, a, b) < limit ||
            squared_distance_to_point(a, c, d) < limit) {
          return true;
        }
      }
    }
    return false;
  }

 public:
  /// Squared distance from the closed segment ab to the polygon (its area included): 0 when they
  /// touch. A transition keeps clear of a keep-out by a tool radius r iff this is >= r².
  Scalar squared_distance_to_segment(const Point& a, const Point& b) const {
    if (contains(a) || contains(b)) {
      return Scalar(0);
    }
    Scalar nearest = squared_distance_to_point(a, vertex(0), vertex(1));
    for (std::size_t i = 0; i < size(); ++i) {
      const Point& c = vertex(i);
      const Point& d = vertex(i + 1);
      if (segments_touch(a, b, c, d)) {
        return Scalar(0);
      }
      nearest =
          std::min({nearest, squared_distance_to_point(a, c, d), squared_distance_to_point(b, c, d),
                    squared_distance_to_point(c, a, b), squared_distance_to_point(d, a, b)});
    }
    return nearest;
  }

  /// Squared distance from point p to the closed segment ab.
  static Scalar squared_distance_to_point(const Point& p, const Point& a, const Point& b) {
    const Point ab = b - a;
    const Scalar length2 = ab.squaredNorm();
    Scalar t = length2 > Scalar(0) ? (p - a).dot(ab) / length2 : Scalar(0);
    t = std::clamp(t, Scalar(0), Scalar(1));
    return (a + ab * t - p).squaredNorm();
  }

  /// The bounding box of a non-empty point list.
  static Box<Scalar> bounds_of(std::span<const Point> points) {
    Box<Scalar> box{points[0].x(), points[0].y(), points[0].x(), points[0].y()};
    for (const Point& p : points) {
      box = {std::min(box.min_x, p.x()), std::min(box.min_y, p.y()), std::max(box.max_x, p.x()),
             std::max(box.max_y, p.y())};
    }
    return box;
  }

  static Box<Scalar> segment_box(const Point& a, const Point& b) {
    return {std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
            std::max(a.y(), b.y())};
  }

  /// Whether two boxes come within `gap` of each other.
  static bool boxes_meet(const Box<Scalar>& a, const Box<Scalar>& b, Scalar gap) {
    return a.max_x >= b.min_x - gap && a.min_x <= b.max_x + gap && a.max_y >= b.min_y - gap &&
           a.min_y <= b.max_y + gap;
  }

  /// Even-odd containment of p in the polygon with `vertices` (any simple polygon).
  static bool contains_point(std::span<const Point> vertices, const Point& p) {
    bool inside = false;
    for (std::size_t i = 0, j = vertices.size() - 1; i < vertices.size(); j = i++) {
      const Point& a = vertices[i];
      const Point& b = vertices[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        inside = !inside;
      }
    }
    return inside;
  }

  /// Whether closed segments ab and cd share a point.
  static bool segments_touch(const Point& a, const Point& b, const Point& c, const Point& d) {
    const Scalar d1 = cross(c, d, a);
    const Scalar d2 = cross(c, d, b);
    const Scalar d3 = cross(a, b, c);
    const Scalar d4 = cross(a, b, d);
    if (((d1 > Scalar(0) && d2 < Scalar(0)) || (d1 < Scalar(0) && d2 > Scalar(0))) &&
        ((d3 > Scalar(0) && d4 < Scalar(0)) || (d3 < Scalar(0) && d4 > Scalar(0)))) {
      return true;
    }
    return (d1 == Scalar(0) && on_segment(c, d, a)) || (d2 == Scalar(0) && on_segment(c, d, b)) ||
           (d3 == Scalar(0) && on_segment(a, b, c)) || (d4 == Scalar(0) && on_segment(a, b, d));
  }

 private:
  static Scalar cross(const Point& a, const Point& b, const Point& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  }

  static bool on_segment(const Point& a, const Point& b, const Point& p) {
    return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
           p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
  }

  // On one line (or one point): the line through the first vertex and the first other one
  // (a repeated first vertex gives no direction, found by the fuzzer: tests/fuzz/region_fuzz).
  bool all_collinear() const {
    std::size_t other = 1;
    while (other < size() && vertices_[other] == vertices_[0]) {
      ++other;
    }
    for (std::size_t i = other + 1; i < size(); ++i) {
      if (cross(vertices_[0], vertices_[other], vertices_[i]) != Scalar(0)) {
        return false;
      }
    }
    return true;
  }

  // O(n²): every pair of edges that are not neighbours must not touch; neighbours must not
  // fold back onto each other (a zero-angle spike).
  bool has_crossing_edges() const {
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
        if (neighbours) {
          // Shared vertex s; the other ends must not lie on the other edge.
          const std::size_t shared = j == i + 1 ? j : i;
          const Point& s = vertex(shared);
          const Point& before = vertex(shared + n - 1);
          const Point& after = vertex(shared + 1);
          if (cross(before, s, after) == Scalar(0) && (after - s).dot(before - s) > Scalar(0)) {
            return true;  // the two edges overlap: a spike folding back
          }
          continue;
        }
        if (segments_touch(vertex(i), vertex(i + 1), vertex(j), vertex(j + 1))) {
          return true;
        }
      }
    }
    return false;
  }

  StaticVector<Point, MaxVertices> vertices_;
};

}  // namespace wiper
