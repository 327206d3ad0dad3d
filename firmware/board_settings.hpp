#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/control/table_frame.hpp"
#include "algo/core/result.hpp"

namespace wiper::firmware {

/// What the bench configures on the board (docs/commands.md, "Configuration"), kept in flash as
/// its own record and loaded at boot: the wiped surface's frame in the arm's base frame, the
/// normal force, the speed and the tool. The defaults are the cell's horizontal table
/// (Lwr4Cell::default_table), 10 N, 0.8 of the speed limit and the tool point.
struct BoardSettings {
  static constexpr float kForceMinN = 2.0f;
  static constexpr float kForceMaxN = 30.0f;
  static constexpr float kSpeedMin = 0.1f;
  static constexpr float kSpeedMax = 1.0f;
  /// The plane's x axis may be this far from perpendicular to the normal (sin 1°): it is made
  /// exactly perpendicular, no more.
  static constexpr float kAxisTolerance = 0.0175f;

  Eigen::Vector3f origin{0.58f, 0.0f, 0.25f};  ///< the surface's origin, base frame, metres
  Eigen::Vector3f normal{0.0f, 0.0f, 1.0f};    ///< away from the surface (any length)
  Eigen::Vector3f x_axis{0.0f, -1.0f, 0.0f};   ///< the plane's x axis (any length)
  float force_n = 10.0f;                       ///< the normal force set-point in EXECUTE
  float speed = 0.8f;   ///< the strokes' set-point speed, of the filter's limit (§III-C)
  float tool_m = 0.0f;  ///< the tool's contact radius

  /// The frame as the law takes it: non_finite_input, degenerate_input (a zero normal or x
  /// axis, or an x axis more than 1° off the plane).
  Result<TableFrame<float>> table() const;
  /// Every value: the frame's errors, out_of_range for a force, speed or tool beyond its range.
  Status validate() const;
  /// The same surface frame as `other` (origin, normal and x axis as given).
  bool same_frame(const BoardSettings& other) const {
    return origin == other.origin && normal == other.normal && x_axis == other.x_axis;
  }
};

/// The record (kind 4, version 1; docs/persistence.md): nine f32 of the frame (origin, normal,
/// x axis), then force, speed, tool. 48 bytes.
inline constexpr std::uint16_t kSettingsRecordKind = 4;
inline constexpr std::uint16_t kSettingsRecordVersion = 1;
inline constexpr std::size_t kSettingsPayloadBytes = 48;

/// over_capacity if `out` is shorter than kSettingsPayloadBytes.
Result<std::size_t> encode(const BoardSettings& settings, std::span<std::byte> out);
/// corrupt_record for another length; validate()'s errors; `out` untouched on an error.
Status decode(std::span<const std::byte> payload, BoardSettings& out);

}  // namespace wiper::firmware
