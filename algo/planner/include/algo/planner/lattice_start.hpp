#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/static_vector.hpp"
#include "algo/planner/coverage_layout.hpp"

namespace wiper {

/// A covering lattice of one sprite on the cell grid: copies at i·(dx, 0) + j·(ox, dy) cells.
struct CellLattice {
  std::uint16_t sprite = 0;
  int dx = 0;
  int ox = 0;
  int dy = 0;
  std::int64_t cells_per_copy() const {
    return static_cast<std::int64_t>(dx) * static_cast<std::int64_t>(dy);
  }
};

/// Whether the sprite's whole cells, repeated on the lattice, cover every cell of the plane:
/// every class of Z² modulo the lattice (dx·dy of them) must hold a cell of the sprite.
/// `classes` is scratch of at least dx·dy bits.
template <typename Sprites>
bool lattice_covers(const Sprites& sprites, std::uint16_t id, int dx, int ox, int dy,
                    std::span<std::uint32_t> classes) {
  const std::size_t count = static_cast<std::size_t>(dx) * static_cast<std::size_t>(dy);
  if (dx < 1 || dy < 1 || count > 32 * classes.size()) {
    return false;
  }
  for (std::size_t i = 0; i < (count + 31) / 32; ++i) {
    classes[i] = 0;
  }
  const auto& sprite = sprites.sprite(id);
  std::size_t hit = 0;
  for (std::uint16_t k = 0; k < sprite.rows; ++k) {
    const int row = sprite.first_row + k;
    // The lattice row band this row lies in, and its position within the band.
    const int band = row >= 0 ? row / dy : -((-row + dy - 1) / dy);
    const int in_band = row - band * dy;
    for (const CellSpan& inner : sprites.spans(id, k)) {
      for (int column = inner.first; column < inner.end; ++column) {
        int c = (column - band * ox) % dx;
        c = c < 0 ? c + dx : c;
        const std::size_t at = static_cast<std::size_t>(in_band) * static_cast<std::size_t>(dx) +
                               static_cast<std::size_t>(c);
        const std::uint32_t bit = 1u << (at % 32);
        hit += (classes[at / 32] & bit) == 0 ? 1u : 0u;
        classes[at / 32] |= bit;
      }
    }
  }
  return hit == count;
}

/// The densest covering lattice (the most cells per copy) of any sprite, rows along the grid's
/// x axis: the row spacing dy over half to all of the sprite's rows, dx likewise over its
/// widest row, the shift ox ∈ {0, ⌊dx/2⌋, ⌈dx/2⌉} (rectangular or staggered: for a rounded
/// footprint the staggered lattice is the hexagonal covering's). A lattice needs dx·dy ≤
/// 32 · classes.size() (bits); none found: dx = 0.
template <typename Sprites>
CellLattice densest_lattice(const Sprites& sprites, std::span<std::uint32_t> classes) {
  CellLattice best;
  for (std::size_t index = 0; index < sprites.size(); ++index) {
    const auto id = static_cast<std::uint16_t>(index);
    const auto& sprite = sprites.sprite(id);
    int widest = 0;
    for (std::uint16_t k = 0; k < sprite.rows; ++k) {
      const std::span<const CellSpan> spans = sprites.spans(id, k);
      if (!spans.empty()) {  // the extent of the row's wiped cells
        const int width = spans.back().end - spans.front().first;
        widest = width > widest ? width : widest;
      }
    }
    for (int dy = sprite.rows; dy >= 1 && 2 * dy >= sprite.rows; --dy) {
      for (int dx = widest; dx >= 1 && 2 * dx >= widest; --dx) {
        if (static_cast<std::int64_t>(dx) * dy <= best.cells_per_copy()) {
          break;  // narrower only gets sparser
        }
        const int shifts[3] = {0, dx / 2, (dx + 1) / 2};
        bool found = false;
        for (const int ox : shifts) {
          if (lattice_covers(sprites, id, dx, ox, dy, classes)) {
            best = {id, dx, ox, dy};
            found = true;
            break;
          }
        }
        if (found) {
          break;
        }
      }
    }
  }
  return best;
}

/// The constructive start (issue 17): copies of the densest covering lattice laid over the
/// region, its rows along the grid or along one of the outline's longest edges (the sprite
/// turning with them), at several phases; copies that cover no inside cell not already
/// covered, or that would touch a keep-out, are left out. The candidate with the fewest copies
/// (then the least ERR) stays in the layout; N is taken from it and the annealer refines it
/// (gaps next to keep-outs are its to fill). MaxClasses bounds dx·dy of the lattice. The
/// best candidate is kept in the caller's storage (the annealer's, unused until it starts).
template <typename Layout, std::size_t MaxCopies, std::size_t MaxClasses>
class LatticeStart {
 public:
  static constexpr int kPhases = 4;      ///< per lattice vector: 16 phases per direction
  static constexpr int kDirections = 4;  ///< the grid's x axis and the 3 longest edges

  /// ok with the best candidate in `layout` (empty if none fits MaxCopies or no lattice
  /// exists: then the caller starts otherwise); `best` is scratch. Errors are the layout's.
  Status lay(Layout& layout, StaticVector<CopyPlacement, MaxCopies>& best) {
    const auto& sprites = layout.sprites();
    const CellLattice lattice = densest_lattice(sprites, std::span<std::uint32_t>(classes_));
    lattice_ = lattice;
    WIPER_TRY(layout.replace({}));
    if (lattice.dx == 0) {
      return Status::ok;
    }
    std::array<int, kDirections> directions{};
    const int count = directions_of(layout, directions);
    best.clear();
    bool have_best = false;
    std::int64_t besterror = 0;
    for (int d = 0; d < count; ++d) {
      for (int a = 0; a < kPhases; ++a) {
        for (int b = 0; b < kPhases; ++b) {
          const Status laid =
              lay_one(layout, lattice, directions[static_cast<std::size_t>(d)],
                      static_cast<float>(a) / kPhases, static_cast<float>(b) / kPhases);
          if (laid == Status::over_capacity) {
            continue;  // more copies than the capacity: not a start
          }
          WIPER_TRY(laid);
          const bool better = !have_best || layout.size() < best.size() ||
                              (layout.size() == best.size() && layout.error() < besterror);
          if (better) {
            have_best = true;
            besterror = layout.error();
            (void)best.assign(layout.copies());  // same capacity: cannot fail
          }
        }
      }
    }
    return layout.replace(best.span());
  }

  const CellLattice& lattice() const { return lattice_; }

 private:
  // Rotation indices the rows run along: 0 (the grid's x axis), then the outline's longest
  // edges, each to the sprites' nearest rotation, without repeats.
  int directions_of(const Layout& layout, std::array<int, kDirections>& out) const {
    const auto& sprites = layout.sprites();
    const auto& outline = layout.region().outline();
    int count = 0;
    out[static_cast<std::size_t>(count++)] = 0;
    std::array<std::size_t, kDirections> used{};  // edges taken so far (from 1)
    for (int pick = 1; pick < kDirections; ++pick) {
      float longest = 0.0f;
      std::size_t chosen = outline.size();
      for (std::size_t i = 0; i < outline.size(); ++i) {
        bool taken = false;
        for (int t = 1; t < pick; ++t) {
          taken = taken || used[static_cast<std::size_t>(t)] == i;
        }
        const float length = static_cast<float>((outline.vertex(i + 1) - outline.vertex(i)).norm());
        if (!taken && length > longest) {
          longest = length;
          chosen = i;
        }
      }
      if (chosen == outline.size()) {
        break;
      }
      used[static_cast<std::size_t>(pick)] = chosen;
      // The rotation whose direction is nearest the edge's.
      const auto edge = outline.vertex(chosen + 1) - outline.vertex(chosen);
      int nearest = 0;
      float closest = -2.0f;
      for (int k = 0; k < sprites.rotations(); ++k) {
        const auto& sprite = sprites.sprite(sprites.id(k, 0));
        const float along = static_cast<float>(sprite.cosine) * static_cast<float>(edge.x()) +
                            static_cast<float>(sprite.sine) * static_cast<float>(edge.y());
        if (along > closest) {
          closest = along;
          nearest = k;
        }
      }
      bool repeated = false;
      for (int k = 0; k < count; ++k) {
        repeated = repeated || out[static_cast<std::size_t>(k)] == nearest;
      }
      if (!repeated) {
        out[static_cast<std::size_t>(count++)] = nearest;
      }
    }
    return count;
  }

  // The lattice turned by rotation index `direction`, shifted by (pa, pb) of its vectors, over
  // the grid: over_capacity when it needs more than MaxCopies copies.
  Status lay_one(Layout& layout, const CellLattice& lattice, int direction, float pa, float pb) {
    const auto& sprites = layout.sprites();
    const auto& grid = layout.region().grid();
    WIPER_TRY(layout.replace({}));
    const auto& turn = sprites.sprite(sprites.id(direction, 0));
    const float c = static_cast<float>(turn.cosine);
    const float s = static_cast<float>(turn.sine);
    const int rotation = (sprites.rotation_of(lattice.sprite) + direction) % sprites.rotations();
    const std::uint16_t id = sprites.id(rotation, sprites.scale_of(lattice.sprite));
    // Lattice vectors in cells: u = R·(dx, 0), v = R·(ox, dy).
    const float ux = c * static_cast<float>(lattice.dx);
    const float uy = s * static_cast<float>(lattice.dx);
    const float vx = c * static_cast<float>(lattice.ox) - s * static_cast<float>(lattice.dy);
    const float vy = s * static_cast<float>(lattice.ox) + c * static_cast<float>(lattice.dy);
    const float det = ux * vy - uy * vx;
    // The range of (i, j) whose copies can reach the grid (plus the sprites' reach).
    const float reach = static_cast<float>(sprites.reach_cells());
    float i_low = 1e30f;
    float i_high = -1e30f;
    float j_low = 1e30f;
    float j_high = -1e30f;
    const float xs[2] = {-reach, static_cast<float>(grid.columns) + reach};
    const float ys[2] = {-reach, static_cast<float>(grid.rows) + reach};
    for (const float x : xs) {
      for (const float y : ys) {
        const float i = (x * vy - y * vx) / det;
        const float j = (ux * y - uy * x) / det;
        i_low = i < i_low ? i : i_low;
        i_high = i > i_high ? i : i_high;
        j_low = j < j_low ? j : j_low;
        j_high = j > j_high ? j : j_high;
      }
    }
    for (int j = static_cast<int>(std::floor(j_low)) - 1; j <= static_cast<int>(j_high) + 1; ++j) {
      for (int i = static_cast<int>(std::floor(i_low)) - 1; i <= static_cast<int>(i_high) + 1;
           ++i) {
        const float fi = static_cast<float>(i) + pa;
        const float fj = static_cast<float>(j) + pb;
        const float x = fi * ux + fj * vx;
        const float y = fi * uy + fj * vy;
        // floor(· + ½), not lround: the same shift rounds the same way on both sides of 0, so
        // along the grid's axis the lattice stays exact.
        const CopyPlacement copy{static_cast<std::int16_t>(std::floor(x + 0.5f)),
                                 static_cast<std::int16_t>(std::floor(y + 0.5f)), id};
        if (!layout.in_range(copy)) {
          continue;
        }
        const std::int64_t uncovered = layout.counts().uncovered;
        const Status added = layout.add(copy);
        if (added == Status::keep_out_contact) {
          continue;
        }
        WIPER_TRY(added);
        if (layout.counts().uncovered == uncovered) {
          WIPER_TRY(layout.remove(layout.size() - 1));  // covers nothing new
        }
      }
    }
    return Status::ok;
  }

  std::array<std::uint32_t, (MaxClasses + 31) / 32> classes_{};  // one bit a class
  CellLattice lattice_{};
};

}  // namespace wiper
