#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/control/execution_plan.hpp"
#include "algo/core/result.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/primitives/kernel_model.hpp"
#include "capacities.hpp"

namespace wiper::firmware {

using Model = KernelModel<float, kMaxKernels>;

/// What LEARN produces: the stroke f(φ) per axis (Eq. (6)), its period and its footprint.
struct Primitive {
  std::array<Model, 2> models;
  float period_s = 0.0f;
  float nrms = 0.0f;  ///< the fit's normalised RMS error, worse axis
  StaticVector<Point2<float>, kMaxHullVertices> hull;  ///< convex, counter-clockwise

  /// The stroke's phase-0 point: copies are placed (Eq. (7)) and joined by it.
  Point2<float> anchor() const { return {models[0].evaluate(0.0f), models[1].evaluate(0.0f)}; }
};

/// What PLAN produces: the copies in execution order with their transition waypoints.
struct Plan {
  StaticVector<ExecutionCopy<float>, kMaxCopies> copies;
  StaticVector<Point2<float>, kMaxVia> via;
};

/// Flash record payloads (docs/persistence.md, "Payloads"): little-endian, IEEE-754 floats,
/// decoded field by field and validated as any outside data. The format versions go in the
/// record header; a change of layout is another version.
inline constexpr std::uint16_t kPrimitiveRecordKind = 1;
inline constexpr std::uint16_t kPrimitiveRecordVersion = 1;
inline constexpr std::uint16_t kPlanRecordKind = 2;
inline constexpr std::uint16_t kPlanRecordVersion = 1;

inline constexpr std::size_t kPrimitivePayloadMax =
    16 + 2 * kMaxKernels * 12 + kMaxHullVertices * 8;
inline constexpr std::size_t kPlanPayloadMax = 4 + kMaxCopies * 20 + kMaxVia * 8;

/// The payload's length; over_capacity if `out` is too small (the max constants above fit).
Result<std::size_t> encode(const Primitive& primitive, std::span<std::byte> out);
/// What encode() writes for `primitive`, in bytes.
std::size_t encoded_bytes(const Primitive& primitive);
/// The length of the primitive payload that `bytes` begin with, as its counts give it (the
/// stroke library lists primitives back to back): corrupt_record if `bytes` are shorter than
/// its header.
Result<std::size_t> stored_primitive_bytes(std::span<const std::byte> bytes);
/// The board plans every copy from its anchor, forward, and version 1 of the record has no
/// field for another entry: out_of_range for a copy entered elsewhere (nothing is written).
Result<std::size_t> encode(const Plan& plan, std::span<std::byte> out);

/// corrupt_record for a length that disagrees with the counts, over_capacity for counts
/// beyond the board's, non_finite_input / out_of_range for values a primitive or a plan cannot
/// hold, the kernel model's errors; `out` is untouched then.
Status decode(std::span<const std::byte> payload, Primitive& out);
Status decode(std::span<const std::byte> payload, Plan& out);

}  // namespace wiper::firmware
