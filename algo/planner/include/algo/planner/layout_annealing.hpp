#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/core/xorshift.hpp"
#include "algo/planner/coverage_layout.hpp"
#include "algo/planner/lattice_start.hpp"

namespace wiper {

/// What a long layout search reports while it runs.
struct SearchProgress {
  std::uint64_t iteration;
  std::uint64_t budget;
  std::size_t copies;
  double coverage;
  std::int64_t error;
};

/// Called every `progress_interval` iterations: a progress bar on the host, a watchdog kick on
/// the board. Returning false stops the search (a time budget); the best layout so far stands.
using SearchProgressCallback = bool (*)(void* context, const SearchProgress& progress);

/// No bound on the moves: the search ends when its own work is done or the callback stops it.
inline constexpr std::uint64_t kUnboundedIterations = ~std::uint64_t{0};

/// Where the N search starts: the densest covering lattice laid over the region (issue 17),
/// or copies at gaps up to the area bound (the first planner's start, kept for comparison).
enum class LayoutStart : std::uint8_t { lattice, gaps };

/// Budget and goal of a layout search. The search ends on its target: N found (the first count
/// of copies reaching the coverage target), then a polish of `polish_moves_per_copy` per copy;
/// its stages scale with the copies and with the footprint's size in cells (a finer raster
/// needs more moves to settle). `iterations` bounds the moves from above, and the progress
/// callback returning false (a time budget) stops the search wherever it is. Without a stop by
/// time the search is reproducible: the same seed gives the same layout on every platform.
struct LayoutSearchOptions {
  std::uint64_t iterations = kUnboundedIterations;  ///< an upper bound on the moves
  double coverage_target = 0.995;  ///< N is the first count of copies reaching this
  /// The most spill, Σ_outside p / inside cells: the tool off the table's edge (wiping air,
  /// or losing contact). N found and polished, a layout spilling more gets up to a quarter more
  /// copies and one, one a stage, until a stage ends within this and the coverage target
  /// (then that count is polished); if none does, the polished N stands and the spill is
  /// reported. Not with fixed_copies (no N search).
  double spill_limit = 0.05;
  std::size_t fixed_copies = 0;  ///< > 0: anneal exactly this many copies, no N search
  /// Start of the linear cooling, in ERR units; 0 picks d₁·√(cells of the largest footprint):
  /// a translation by a few cells changes ERR by about that much.
  float initial_temperature = 0.0f;
  /// One annealing stage of the N search: this many moves per copy, for a footprint of
  /// kReferenceFootprintCells whole cells (√-scaled for others).
  std::uint32_t moves_per_copy = 400;
  /// The polish once N is found (and the whole search with fixed_copies), scaled the same way.
  std::uint32_t polish_moves_per_copy = 5000;
  /// The N search gives up growing after this many stages that cover fewer than a sixteenth of
  /// a footprint's cells more (the target is then out of reach: the capacity, or cells no copy
  /// can cover whole clear of keep-outs and the arm's reach): it polishes what it has.
  std::uint32_t stalled_stages = 8;
  LayoutStart start = LayoutStart::lattice;
  std::uint32_t seed = 1;
  std::uint64_t progress_interval = 4096;
  SearchProgressCallback progress = nullptr;
  void* progress_context = nullptr;
};

/// The footprint size (whole cells) the moves per copy are given for: the paper's 100-cell
/// raster on a 1.2 m table under a 0.25 × 0.15 m stroke.
inline constexpr std::int64_t kReferenceFootprintCells = 150;

struct LayoutSearchReport {
  std::uint64_t iterations = 0;
  std::uint64_t accepted = 0;
  std::uint64_t keep_out_rejections = 0;  ///< moves refused because they touched a keep-out
  std::uint32_t stages = 0;
  bool reached_target = false;
  std::uint32_t spill_copies = 0;  ///< copies added beyond N for the spill limit
  bool stopped = false;            ///< the progress callback ended the search early
};

/// out_of_range / non_finite_input for options no search can use.
inline Status validate(const LayoutSearchOptions& options) {
  if (!is_finite(options.coverage_target) || !is_finite(options.initial_temperature) ||
      !is_finite(options.spill_limit)) {
    return Status::non_finite_input;
  }
  if (!(options.coverage_target > 0.0) || options.coverage_target > 1.0 ||
      options.iterations == 0 || options.initial_temperature < 0.0f || options.spill_limit < 0.0 ||
      options.moves_per_copy == 0 || options.polish_moves_per_copy == 0 ||
      options.stalled_stages == 0 || options.progress_interval == 0) {
    return Status::out_of_range;
  }
  return Status::ok;
}

/// Which of two layouts is the better plan: one reaching the coverage target beats one that
/// does not; among those that do, fewer copies, then less ERR; among those that do not, more
/// covered cells, then less ERR.
struct LayoutScore {
  bool reached = false;
  std::size_t copies = 0;
  std::int64_t uncovered = 0;
  std::int64_t error = 0;

  bool better_than(const LayoutScore& other) const {
    if (reached != other.reached) {
      return reached;
    }
    if (reached) {
      return copies != other.copies ? copies < other.copies : error < other.error;
    }
    return uncovered != other.uncovered ? uncovered < other.uncovered : error < other.error;
  }
};

template <typename Layout>
LayoutScore score_of(const Layout& layout, double target) {
  const CoverageCounts sums = layout.counts();
  return {layout.required_coverage() >= target, layout.size(),
          sums.uncovered - sums.uncovered_next_to_keep_out, layout.error()};
}

/// The most spill counts (Σ_outside p, off-grid included) a layout may have under `limit`
/// (the limit times the inside cells, a product exactly on a whole count included).
template <typename Layout>
std::int64_t allowed_spill(const Layout& layout, double limit) {
  const double allowed = std::floor(limit * static_cast<double>(layout.counts().inside) + 1e-6);
  return allowed < 9.0e18 ? static_cast<std::int64_t>(allowed)
                          : std::numeric_limits<std::int64_t>::max();
}

/// A gap no copy can serve (a table's corner a rounded swept path cannot reach from the table)
/// does not end add_copies_at_gaps(): another is tried, up to kGapTries, the last with every
/// sprite, kCellsPerSprite of its wiped cells on the gap (a narrow strip between a keep-out and
/// the edge admits few).
inline constexpr int kGapTries = 8;
inline constexpr int kCellsPerSprite = 4;

/// A gap for add_copies_at_gaps(): the first uncovered required cell from a random start
/// (scan order wraps around), else the first uncovered inside cell; false if none.
template <typename Layout>
bool find_gap(const Layout& layout, Xorshift32& random, int& column, int& row) {
  const auto& grid = layout.region().grid();
  const auto& map = layout.map();
  const std::size_t cells = grid.cells();
  const std::size_t start = random.below(static_cast<std::uint32_t>(cells));
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < cells; ++k) {
      const std::size_t i = (start + k) % cells;
      const int c = static_cast<int>(i % static_cast<std::size_t>(grid.columns));
      const int r = static_cast<int>(i / static_cast<std::size_t>(grid.columns));
      if (layout.region().cell(c, r) == CellClass::inside && map.count(c, r) == 0 &&
          (pass == 1 || !map.beside_keep_out(c, r))) {
        column = c;
        row = r;
        return true;
      }
    }
  }
  return false;
}

/// The anchor cell that puts sprite `id` on the gap: a random one of its wiped cells on it
/// (`on_a_wiped_cell`), else its centre; a sprite row without wiped cells leaves it centred.
template <typename Sprites>
void aim_at_gap(const Sprites& sprites, std::uint16_t id, int gap_column, int gap_row,
                bool on_a_wiped_cell, Xorshift32& random, int& column, int& row) {
  const auto& sprite = sprites.sprite(id);
  column = gap_column - sprite.centre_column;
  row = gap_row - sprite.centre_row;
  if (!on_a_wiped_cell) {
    return;
  }
  const auto k = static_cast<std::uint16_t>(random.below(sprite.rows));
  const std::span<const CellSpan> spans = sprites.spans(id, k);
  int wiped = 0;
  for (const CellSpan& span : spans) {
    wiped += span.end - span.first;
  }
  if (wiped == 0) {
    return;
  }
  int at = static_cast<int>(random.below(static_cast<std::uint32_t>(wiped)));
  for (const CellSpan& span : spans) {  // the at-th wiped cell of the row
    if (at < span.end - span.first) {
      column = gap_column - (span.first + at);
      break;
    }
    at -= span.end - span.first;
  }
  row = gap_row - (sprite.first_row + k);
}

/// Places copies at gaps: each at an uncovered required cell (any uncovered inside cell when
/// none is left), the best of a few random sprites laid over it — centred on it, or with a
/// random one of its covered cells on it, so that a copy may hang over the table's edge to
/// reach a strip between a keep-out and the edge. Best = most required cells newly covered,
/// then least ERR. Shared by the annealer and the genetic optimiser.
template <typename Layout>
Status add_copies_at_gaps(Layout& layout, std::size_t count, Xorshift32& random) {
  const auto& grid = layout.region().grid();
  const auto& sprites = layout.sprites();
  auto required_uncovered = [&layout] {
    const CoverageCounts& sums = layout.counts();
    return sums.uncovered - sums.uncovered_next_to_keep_out;
  };
  for (std::size_t added = 0; added < count; ++added) {
    bool placed = false;
    CopyPlacement best{};
    for (int gap_try = 0; gap_try < kGapTries && !placed; ++gap_try) {
      int gap_column = -1;
      int gap_row = -1;
      const bool gap = find_gap(layout, random, gap_column, gap_row);
      std::int64_t best_gain = 0;
      std::int64_t best_error = 0;
      const std::int64_t before = required_uncovered();
      const int every_sprite =
          gap_try == kGapTries - 1 && gap ? kCellsPerSprite * static_cast<int>(sprites.size()) : 0;
      for (int attempt = 0; attempt < 96 + every_sprite && !(placed && attempt >= 24); ++attempt) {
        const bool systematic = attempt >= 96;
        const auto id = systematic ? static_cast<std::uint16_t>((attempt - 96) / kCellsPerSprite)
                                   : static_cast<std::uint16_t>(
                                         random.below(static_cast<std::uint32_t>(sprites.size())));
        int c = 0;
        int r = 0;
        if (gap && (attempt < 64 || systematic)) {
          aim_at_gap(sprites, id, gap_column, gap_row, attempt % 2 == 1 || systematic, random, c,
                     r);
        } else {  // no gap, or only keep-out contacts around it: anywhere on the grid
          c = static_cast<int>(random.below(static_cast<std::uint32_t>(grid.columns)));
          r = static_cast<int>(random.below(static_cast<std::uint32_t>(grid.rows)));
        }
        const CopyPlacement candidate{static_cast<std::int16_t>(c), static_cast<std::int16_t>(r),
                                      id};
        if (layout.add(candidate) != Status::ok) {
          continue;
        }
        const std::int64_t gain = before - required_uncovered();
        const std::int64_t error = layout.error();
        WIPER_TRY(layout.remove(layout.size() - 1));
        if (!placed || gain > best_gain || (gain == best_gain && error < best_error)) {
          placed = true;
          best = candidate;
          best_gain = gain;
          best_error = error;
        }
      }
    }
    if (!placed) {
      return Status::keep_out_contact;  // nowhere to put a copy clear of the keep-outs
    }
    WIPER_TRY(layout.add(best));
  }
  return Status::ok;
}

/// A random neighbour of `copy`: a translation by up to `reach` cells, or a rotation or scale
/// step about the footprint's centre (so the copy turns in place, not about its anchor).
template <typename Sprites>
CopyPlacement neighbour_of(const CopyPlacement& copy, const Sprites& sprites, int reach,
                           Xorshift32& random) {
  CopyPlacement next = copy;
  const std::uint32_t kind = random.below(10);
  if (kind < 6) {
    const auto span = static_cast<std::uint32_t>(2 * reach + 1);
    int dx = static_cast<int>(random.below(span)) - reach;
    const int dy = static_cast<int>(random.below(span)) - reach;
    if (dx == 0 && dy == 0) {
      dx = random.below(2) == 0 ? -1 : 1;
    }
    next.column = static_cast<std::int16_t>(copy.column + dx);
    next.row = static_cast<std::int16_t>(copy.row + dy);
    return next;
  }
  int rotation = sprites.rotation_of(copy.sprite);
  int scale = sprites.scale_of(copy.sprite);
  const int step = random.below(2) == 0 ? -1 : 1;
  if (kind < 8) {
    rotation = (rotation + step + sprites.rotations()) % sprites.rotations();
  } else if (sprites.scales() > 1) {
    scale = scale + step < 0 || scale + step >= sprites.scales() ? scale - step : scale + step;
  }
  next.sprite = sprites.id(rotation, scale);
  const auto& from = sprites.sprite(copy.sprite);
  const auto& to = sprites.sprite(next.sprite);
  next.column = static_cast<std::int16_t>(copy.column + from.centre_column - to.centre_column);
  next.row = static_cast<std::int16_t>(copy.row + from.centre_row - to.centre_row);
  return next;
}

/// Simulated annealing of the layout (§III-B) with linear cooling, over x, y, θ, s of every
/// copy and over N: N starts at the area bound and grows by copies placed in the gaps until
/// the coverage target is reached; then copies are removed while the target still holds (the
/// first N reaching it, not the least ERR), and the rest of the budget polishes that layout.
/// No stage anneals from scratch: each continues from the running layout.
template <typename Layout, std::size_t MaxCopies, std::size_t MaxLatticeClasses = 1024>
class LayoutAnnealer {
 public:
  /// Searches from `layout` (empty, or a start to continue from) and leaves the best layout
  /// found in it. Errors: those of validate(); keep_out_contact if no copy fits anywhere.
  Status run(Layout& layout, const LayoutSearchOptions& options, LayoutSearchReport& report) {
    WIPER_TRY(validate(options));
    options_ = options;
    report = LayoutSearchReport{};
    random_ = Xorshift32::from_seed(options.seed);
    const auto& sprites = layout.sprites();
    reach_ = 1;
    while (reach_ * reach_ * 4 < sprites.largest_inner_cells()) {
      ++reach_;  // about half the footprint's width, in cells
    }
    if (options.fixed_copies > MaxCopies) {
      return Status::over_capacity;
    }
    if (options_.initial_temperature == 0.0f) {
      options_.initial_temperature = static_cast<float>(layout.map().weights().uncovered_inside) *
                                     sqrt(static_cast<float>(sprites.largest_inner_cells()));
    }
    if (options.fixed_copies > 0 && layout.size() != options.fixed_copies) {
      WIPER_TRY(layout.replace({}));
    }
    if (layout.size() == 0 && options.fixed_copies == 0 && options.start == LayoutStart::lattice) {
      WIPER_TRY(lattice_.lay(layout, best_));  // empty when no lattice fits: then from gaps
    }
    if (layout.size() == 0) {
      const std::int64_t inside = layout.counts().inside;
      const std::int64_t largest =
          sprites.largest_inner_cells() > 0 ? sprites.largest_inner_cells() : 1;
      const auto area_bound = static_cast<std::size_t>(inside / largest);
      const std::size_t first_count =
          options.fixed_copies > 0 ? options.fixed_copies : (area_bound < 1 ? 1 : area_bound);
      WIPER_TRY(
          add_copies_at_gaps(layout, first_count < MaxCopies ? first_count : MaxCopies, random_));
    }
    best_.clear();
    best_score_ = LayoutScore{};
    have_best_ = false;
    consider(layout);

    enum class Phase {
      growing,
      shrinking,
      spilling,  // N found, spilling more than the limit: a copy more a stage
      polishing
    } phase = options.fixed_copies > 0 ? Phase::polishing : Phase::growing;
    const std::int64_t spill_allowed = allowed_spill(layout, options.spill_limit);
    const ErrorWeights weights = layout.map().weights();
    std::size_t first_n = 0;
    bool spill_tried = false;
    bool polished = false;
    constexpr std::int64_t kNoCap = std::numeric_limits<std::int64_t>::max();
    spill_cap_ = kNoCap;
    // N found: polish it, its spill kept under the limit if it is already.
    auto after_n_found = [&] {
      phase = Phase::polishing;
      spill_cap_ = layout.counts().outside_covers <= spill_allowed ? spill_allowed : kNoCap;
    };
    // Polished and still over the limit: a copy more a stage, spill weighing as much as a cell
    // left unwiped (the coverage stays locked at the target), until a stage ends within it.
    auto try_spill_copies = [&]() -> Status {
      spill_tried = true;
      first_n = layout.size();
      phase = Phase::spilling;
      ErrorWeights spilling = weights;
      spilling.outside = std::max(weights.outside, weights.uncovered_inside);
      return layout.set_weights(spilling);
    };
    // Nothing more within reach, or no room for a copy: the polished N stands.
    auto give_up_spill = [&]() -> Status {
      WIPER_TRY(layout.set_weights(weights));
      WIPER_TRY(layout.replace(best_.span()));
      polished = true;
      return Status::ok;
    };
    // One copy more for the spill; a copy that fits nowhere ends the spill stages.
    auto add_spill_copy = [&]() -> Status {
      const Status added = add_copies_at_gaps(layout, 1, random_);
      return added == Status::keep_out_contact ? give_up_spill() : added;
    };

    // Stages scale with the footprint's cells: a finer raster has more positions to settle.
    const float cells_scale =
        sqrt(static_cast<float>(sprites.largest_inner_cells() > kReferenceFootprintCells
                                    ? sprites.largest_inner_cells()
                                    : kReferenceFootprintCells) /
             static_cast<float>(kReferenceFootprintCells));
    auto moves_for = [&](std::uint32_t per_copy) {
      const std::uint64_t copies = layout.size() > 0 ? layout.size() : 1;
      return static_cast<std::uint64_t>(static_cast<float>(per_copy) * cells_scale) * copies;
    };
    const float initial = options_.initial_temperature;
    float start_temperature = initial;
    std::uint32_t stalled = 0;
    std::int64_t least_uncovered = best_score_.uncovered;
    while (!polished && report.iterations < options.iterations && !report.stopped) {
      const std::uint64_t left = options.iterations - report.iterations;
      const std::uint64_t wanted = moves_for(
          phase == Phase::polishing ? options.polish_moves_per_copy : options.moves_per_copy);
      const std::uint64_t stage = wanted < left ? wanted : left;
      const std::uint64_t to_come =
          phase == Phase::polishing ? 0 : moves_for(options.polish_moves_per_copy);
      planned_end_ = report.iterations + stage + to_come;
      spill_reached_ = false;
      // A spill stage runs hotter than the polish: the copies along an edge must trade places
      // to let one more in (initial / 8 left 6 of 9 plans of the elliptic stroke over the
      // limit, initial / 4 none).
      const float temperature = phase == Phase::spilling ? initial / 4.0f : start_temperature;
      anneal(layout, stage, temperature,
             (phase == Phase::polishing && options.fixed_copies == 0) || phase == Phase::spilling,
             phase == Phase::spilling ? spill_allowed : -1, report);
      ++report.stages;
      // Reached at any point of the stage: the best layout then has this many copies.
      const bool reached = best_score_.reached && best_score_.copies == layout.size();
      if (phase == Phase::polishing) {
        polished = true;
        if (!spill_tried && options.fixed_copies == 0 && best_score_.reached && !report.stopped &&
            report.iterations < options.iterations && spill_allowed < kNoCap &&
            layout.size() < MaxCopies) {
          WIPER_TRY(layout.replace(best_.span()));  // the polished N (kept for a fallback)
          if (layout.counts().outside_covers > spill_allowed) {
            polished = false;
            WIPER_TRY(try_spill_copies());
            WIPER_TRY(add_spill_copy());
          }
        }
      } else if (phase == Phase::spilling) {
        if (spill_reached_) {  // both kept, with this many copies: polish from here
          WIPER_TRY(layout.set_weights(weights));
          report.spill_copies = static_cast<std::uint32_t>(layout.size() - first_n);
          best_.clear();
          have_best_ = false;
          consider(layout);
          spill_cap_ = spill_allowed;
          phase = Phase::polishing;
        } else if (layout.size() - first_n < first_n / 4 + 1 &&
                   layout.size() < MaxCopies) {  // a quarter more and one
          WIPER_TRY(add_spill_copy());
        } else {  // not within reach
          WIPER_TRY(give_up_spill());
        }
      } else if (phase == Phase::growing) {
        // Progress: a sixteenth of a footprint's cells newly covered since the last progress
        // (copies that close less than that are not worth their overlap).
        const std::int64_t worth = sprites.largest_inner_cells() / 16 + 1;
        stalled = best_score_.uncovered <= least_uncovered - worth ? 0 : stalled + 1;
        least_uncovered = stalled == 0 ? best_score_.uncovered : least_uncovered;
        if (reached) {
          phase = Phase::shrinking;
          WIPER_TRY(layout.replace(best_.span()));
          if (layout.size() <= 1) {
            after_n_found();
          } else {
            WIPER_TRY(remove_weakest(layout));
          }
        } else if (layout.size() < MaxCopies && stalled < options.stalled_stages) {
          WIPER_TRY(add_copies_at_gaps(layout, copies_needed(layout), random_));
        } else {  // out of copies, or no stage covers more: polish the best there is
          phase = Phase::polishing;
          WIPER_TRY(layout.replace(best_.span()));
        }
        start_temperature = initial / 8.0f;
      } else {
        WIPER_TRY(layout.replace(best_.span()));  // the fewest copies that reached the target
        if (reached && layout.size() > 1) {
          WIPER_TRY(remove_weakest(layout));
        } else {
          after_n_found();
          start_temperature = initial / 8.0f;
        }
      }
    }
    report.reached_target = best_score_.reached;
    WIPER_TRY(layout.set_weights(weights));  // a stop (budget, time) in a spill stage
    return layout.replace(best_.span());
  }

 private:
  // Copies to add for the uncovered rest: one per three footprints of uncovered cells (gaps are
  // slivers, a copy closes only part of one; too many would overshoot N), at least one.
  std::size_t copies_needed(const Layout& layout) const {
    const std::int64_t uncovered = layout.counts().uncovered;
    const std::int64_t per_copy = 3 * layout.sprites().largest_inner_cells();
    const std::int64_t wanted = per_copy > 0 ? uncovered / per_copy : 1;
    const std::size_t room = MaxCopies - layout.size();
    const auto count = static_cast<std::size_t>(wanted < 1 ? 1 : wanted);
    return count < room ? count : room;
  }

  Status remove_weakest(Layout& layout) {
    if (layout.size() <= 1) {
      return Status::ok;
    }
    std::size_t weakest = 0;
    std::int64_t least = 0;
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const std::int64_t delta = layout.removal_delta(i);
      if (i == 0 || delta < least) {
        least = delta;
        weakest = i;
      }
    }
    return layout.remove(weakest);
  }

  void consider(const Layout& layout) {
    const LayoutScore score = score_of(layout, options_.coverage_target);
    if (!have_best_ || score.better_than(best_score_)) {
      have_best_ = true;
      best_score_ = score;
      (void)best_.assign(layout.copies());  // same capacity: cannot fail
    }
  }

  // keep_target: no move may leave the coverage target (nor take the spill past spill_cap_).
  // stop_at_spill >= 0: the stage ends on the first layout spilling no more than that.
  void anneal(Layout& layout, std::uint64_t moves, float start_temperature, bool keep_target,
              std::int64_t stop_at_spill, LayoutSearchReport& report) {
    const auto& sprites = layout.sprites();
    const CoverageCounts sums = layout.counts();
    const std::int64_t inside = sums.inside - sums.next_to_keep_out;
    // The most uncovered required cells that still meet the target.
    std::int64_t allowed_uncovered = 0;
    while (allowed_uncovered < inside &&
           1.0 - static_cast<double>(allowed_uncovered + 1) / static_cast<double>(inside) >=
               options_.coverage_target) {
      ++allowed_uncovered;
    }
    const auto copies = static_cast<std::uint32_t>(layout.size());
    if (copies == 0) {
      report.iterations += moves;
      return;
    }
    for (std::uint64_t k = 0; k < moves; ++k) {
      // Linear cooling from start_temperature to 0 over the stage.
      const float cooled = 1.0f - static_cast<float>(k) / static_cast<float>(moves);
      const float temperature = start_temperature * cooled;
      const int reach = 1 + static_cast<int>(static_cast<float>(reach_ - 1) * cooled);
      const std::uint32_t i = random_.below(copies);
      const CopyPlacement to = neighbour_of(layout.copies()[i], sprites, reach, random_);
      MoveDelta delta;
      const Status tested = layout.move_delta(i, to, delta);
      if (tested == Status::ok) {
        // Polishing keeps the coverage target (or, short of it, what is covered): it trades
        // overlap and spill, never coverage.
        const CoverageCounts& now = layout.counts();
        const bool allowed =
            !keep_target || delta.uncovered <= 0 ||
            now.uncovered - now.uncovered_next_to_keep_out + delta.uncovered <= allowed_uncovered;
        const bool accept =
            allowed && (delta.error <= 0 ||
                        (temperature > 0.0f &&
                         random_.unit_float() < exp_nonpositive(-static_cast<float>(delta.error) /
                                                                temperature)));  // Metropolis
        if (accept) {
          const CopyPlacement from = layout.copies()[i];
          (void)layout.move(i, to);  // tested above: cannot fail
          if (keep_target && layout.counts().outside_covers > spill_cap_) {
            (void)layout.move(i, from);  // where it was: clear of every keep-out
          } else {
            ++report.accepted;
            consider(layout);
            spill_reached_ = stop_at_spill >= 0 && layout.counts().outside_covers <= stop_at_spill;
          }
        }
      } else if (tested == Status::keep_out_contact) {
        ++report.keep_out_rejections;
      }
      ++report.iterations;
      if (report.iterations % options_.progress_interval == 0 && options_.progress != nullptr) {
        const std::uint64_t budget =
            planned_end_ < options_.iterations ? planned_end_ : options_.iterations;
        const SearchProgress progress{report.iterations, budget, layout.size(),
                                      layout.required_coverage(), layout.error()};
        if (!options_.progress(options_.progress_context, progress)) {
          report.stopped = true;
          return;
        }
      }
      if (spill_reached_) {
        return;
      }
    }
  }

  LayoutSearchOptions options_{};
  Xorshift32 random_{1u};
  int reach_ = 1;
  std::uint64_t planned_end_ = 0;  ///< where the search expects to end (for progress)
  std::int64_t spill_cap_ = 0;     ///< the polish keeps the spill at or under this
  bool spill_reached_ = false;     ///< the last stage ended within the spill limit
  LatticeStart<Layout, MaxCopies, MaxLatticeClasses> lattice_;
  StaticVector<CopyPlacement, MaxCopies> best_;
  LayoutScore best_score_{};
  bool have_best_ = false;
};

}  // namespace wiper
