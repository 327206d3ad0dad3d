#pragma once

#include <cstddef>
#include <cstdint>

#include "algo/planner/layout_annealing.hpp"

namespace wiper {

/// A genetic layout optimiser (the paper's future work, §V), on the same error, layout and
/// budget as the annealer, for comparison (docs/planner.md): a steady-state population of
/// layouts of N copies; two parents by binary tournament; a spatial crossover (the child takes
/// one parent's copies on one side of a random cut, the other's on the other side, and is
/// repaired to N copies by dropping at random or adding at gaps); a mutation moves each copy
/// with probability 2/N by the annealer's neighbour moves; the child replaces the worst
/// individual if it is better. One iteration = one child evaluated from scratch (a reset map
/// and N additions), so an iteration costs far more than an annealing move.
template <typename Layout, std::size_t MaxCopies, std::size_t Population = 16>
class LayoutGenetic {
  static_assert(Population >= 4, "a tournament needs a population");

 public:
  /// Optimises a layout of options.fixed_copies copies (required: the GA has no N search) and
  /// leaves the best in `layout`. Errors: those of validate(); out_of_range without
  /// fixed_copies, over_capacity beyond MaxCopies; keep_out_contact if no copy fits.
  Status run(Layout& layout, const LayoutSearchOptions& options, LayoutSearchReport& report) {
    WIPER_TRY(validate(options));
    if (options.fixed_copies == 0) {
      return Status::out_of_range;
    }
    if (options.fixed_copies > MaxCopies) {
      return Status::over_capacity;
    }
    report = LayoutSearchReport{};
    random_ = Xorshift32::from_seed(options.seed);
    const std::size_t n = options.fixed_copies;
    for (std::size_t k = 0; k < Population; ++k) {
      WIPER_TRY(layout.replace({}));
      WIPER_TRY(add_copies_at_gaps(layout, n, random_));
      WIPER_TRY(members_[k].assign(layout.copies()));
      scores_[k] = score_of(layout, options.coverage_target);
    }
    // A child costs about what 256 annealing moves cost: without a bound, as many children as
    // the annealer's polish would make moves.
    const std::uint64_t children =
        options.iterations != kUnboundedIterations
            ? options.iterations
            : static_cast<std::uint64_t>(options.polish_moves_per_copy) * n / 256 + 1;
    while (report.iterations < children) {
      const std::size_t a = tournament();
      const std::size_t b = tournament();
      WIPER_TRY(crossover(layout, members_[a], members_[b], n));
      mutate(layout, n);
      const LayoutScore score = score_of(layout, options.coverage_target);
      const std::size_t worst = worst_member();
      if (score.better_than(scores_[worst])) {
        WIPER_TRY(members_[worst].assign(layout.copies()));
        scores_[worst] = score;
        ++report.accepted;
      }
      ++report.iterations;
      // Report as often in time as the annealer.
      const std::uint64_t interval =
          options.progress_interval > 256 ? options.progress_interval / 256 : 1;
      if (report.iterations % interval == 0 && options.progress != nullptr) {
        const std::size_t best = best_member();
        const SearchProgress progress{report.iterations, children, n, 1.0, scores_[best].error};
        if (!options.progress(options.progress_context, progress)) {
          report.stopped = true;
          break;
        }
      }
    }
    const std::size_t best = best_member();
    report.reached_target = scores_[best].reached;
    report.stages = 1;
    return layout.replace(members_[best].span());
  }

 private:
  using Members = StaticVector<CopyPlacement, MaxCopies>;

  std::size_t tournament() {
    const std::size_t a = random_.below(Population);
    const std::size_t b = random_.below(Population);
    return scores_[a].better_than(scores_[b]) ? a : b;
  }
  std::size_t worst_member() const {
    std::size_t worst = 0;
    for (std::size_t k = 1; k < Population; ++k) {
      worst = scores_[worst].better_than(scores_[k]) ? k : worst;
    }
    return worst;
  }
  std::size_t best_member() const {
    std::size_t best = 0;
    for (std::size_t k = 1; k < Population; ++k) {
      best = scores_[k].better_than(scores_[best]) ? k : best;
    }
    return best;
  }

  // The child in `layout`: copies of `first` on one side of a random cut through the grid,
  // of `second` on the other, repaired to n copies.
  Status crossover(Layout& layout, const Members& first, const Members& second, std::size_t n) {
    const auto& grid = layout.region().grid();
    const bool vertical = random_.below(2) == 0;
    const int cut = static_cast<int>(
        random_.below(static_cast<std::uint32_t>(vertical ? grid.columns : grid.rows)));
    WIPER_TRY(layout.replace({}));
    auto side = [&](const CopyPlacement& copy) {
      const auto& sprite = layout.sprites().sprite(copy.sprite);
      return (vertical ? copy.column + sprite.centre_column : copy.row + sprite.centre_row) < cut;
    };
    for (const CopyPlacement& copy : first) {
      if (side(copy) && layout.size() < n) {
        (void)layout.add(copy);  // valid in its parent: only capacity can refuse it
      }
    }
    for (const CopyPlacement& copy : second) {
      if (!side(copy) && layout.size() < n) {
        (void)layout.add(copy);
      }
    }
    return layout.size() < n ? add_copies_at_gaps(layout, n - layout.size(), random_) : Status::ok;
  }

  void mutate(Layout& layout, std::size_t n) {
    const int reach = 1 + static_cast<int>(random_.below(4));
    for (std::size_t i = 0; i < layout.size(); ++i) {
      if (random_.below(static_cast<std::uint32_t>(n)) < 2) {
        const CopyPlacement to = neighbour_of(layout.copies()[i], layout.sprites(), reach, random_);
        (void)layout.move(i, to);  // refused moves (keep-outs) leave the copy where it was
      }
    }
  }

  Xorshift32 random_{1u};
  std::array<Members, Population> members_{};
  std::array<LayoutScore, Population> scores_{};
};

}  // namespace wiper
