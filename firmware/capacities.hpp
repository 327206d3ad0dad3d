#pragma once

#include <cstddef>

namespace wiper::firmware {

// The board's capacities, in one place: every static buffer of the application is sized from
// these, and the console's error messages quote them (docs/commands.md). Raising one costs RAM
// (docs/firmware.md, "Memory"; board/budgets.json).

/// Kernels per axis of a learnt stroke (the paper's N).
inline constexpr std::size_t kMaxKernels = 25;
/// Vertices of the stroke's simplified footprint.
inline constexpr std::size_t kMaxHullVertices = 48;
/// Learnt strokes the board keeps by name (`learn NAME`, `use NAME`): one flash record holds
/// them all (the STM32H743's bank 2 has no sector for another store), 4.1 kB at full capacity.
inline constexpr std::size_t kMaxStrokes = 4;
/// Characters of a stroke's name.
inline constexpr std::size_t kMaxStrokeNameChars = 15;
/// Wiped spans a raster row of a swept footprint, on average over a sprite's rows (a ring has
/// two; a footprint of more spans than rows × this is refused over_capacity: plan it with
/// `tool 0`, its hull).
inline constexpr std::size_t kMaxSpansPerRow = 2;
/// The tool's largest contact radius (`tool R`), metres.
inline constexpr float kMaxToolRadiusM = 0.1f;
/// Copies of the stroke in one plan.
inline constexpr std::size_t kMaxCopies = 48;
/// Transition waypoints of a whole plan.
inline constexpr std::size_t kMaxVia = 192;
/// Vertices of the table's outline and of each keep-out.
inline constexpr std::size_t kMaxOutlineVertices = 16;
inline constexpr std::size_t kMaxKeepOutVertices = 16;
/// Keep-outs on one table.
inline constexpr std::size_t kMaxKeepOuts = 2;
/// Raster cells the planner may use (a 1.2 m × 0.8 m table at 3.3 cm).
inline constexpr std::size_t kMaxCells = 1000;
/// The teach recording: the newest this many seconds, at this rate (1 kHz averaged).
inline constexpr std::size_t kRecorderSeconds = 12;
inline constexpr std::size_t kRecorderRateHz = 100;
/// The learner's resampled points (12.8 s at its 50 Hz grid).
inline constexpr std::size_t kMaxLearnGrid = 640;
/// A command line's bytes and arguments (a 64-vertex outline, with room).
inline constexpr std::size_t kMaxLineBytes = 1024;
inline constexpr std::size_t kMaxArguments = 66;

}  // namespace wiper::firmware
