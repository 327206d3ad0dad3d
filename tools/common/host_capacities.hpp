#pragma once

#include <cstddef>

namespace wiper::tools {

// The host tools' capacities, in one place (the board's are firmware/capacities.hpp): the
// `wipe` subcommands size their static algorithm objects from these and quote them in their
// error messages. The host has memory to spare: these are far above any real table or stroke.

/// Kernels per axis of a learnt stroke.
inline constexpr std::size_t kMaxKernels = 64;
/// Resampled points of a demonstration (17 min at the learner's 250 Hz).
inline constexpr std::size_t kMaxLearnGrid = 1u << 18;
/// Vertices of a learnt footprint before simplification, and as planned.
inline constexpr std::size_t kMaxLearntHullVertices = 1u << 14;
inline constexpr std::size_t kMaxPlannedHullVertices = 64;
/// Copies of the stroke in one plan, and the plan's transition waypoints.
inline constexpr std::size_t kMaxCopies = 256;
inline constexpr std::size_t kMaxVia = 4096;
/// The planner's raster cells, outline vertices, keep-outs, footprint vertices, sprite rows,
/// sprites and the ordering's open set.
inline constexpr std::size_t kMaxCells = 1u << 17;
inline constexpr std::size_t kMaxOutlineVertices = 256;
inline constexpr std::size_t kMaxKeepOuts = 16;
inline constexpr std::size_t kMaxFootprintVertices = 128;
inline constexpr std::size_t kMaxSpriteRows = 128;
inline constexpr std::size_t kMaxSprites = 256;
inline constexpr std::size_t kMaxOpenSet = 1u << 15;

}  // namespace wiper::tools
