#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/result.hpp"
#include "stored_data.hpp"

namespace wiper::firmware {

/// How far a wipe of one plan got (docs/reliability.md, "Resume"): the first copy not
/// completed, of how many, and which plan — a fingerprint of its copies and waypoints, so a
/// progress is never applied to another plan.
struct WipeProgress {
  std::uint32_t plan_fingerprint = 0;
  std::uint16_t next_copy = 0;
  std::uint16_t copies = 0;

  bool complete() const { return next_copy >= copies; }
  bool operator==(const WipeProgress&) const = default;
};

/// CRC-32C over every field of every copy and waypoint, in a fixed byte order: equal plans
/// (a plan and the same plan loaded from flash) have equal fingerprints.
std::uint32_t fingerprint(const Plan& plan);

/// The flash record of a progress (docs/persistence.md, "Payloads"): 8 bytes.
inline constexpr std::uint16_t kProgressRecordKind = 3;
inline constexpr std::uint16_t kProgressRecordVersion = 1;
inline constexpr std::size_t kProgressPayloadBytes = 8;

/// over_capacity if `out` is shorter than kProgressPayloadBytes.
Result<std::size_t> encode(const WipeProgress& progress, std::span<std::byte> out);
/// corrupt_record for another length; out_of_range for a next copy past the copies or more
/// copies than the board holds; `out` untouched then.
Status decode(std::span<const std::byte> payload, WipeProgress& out);

/// A progress kept in RAM that survives a warm reset (board::retained_memory(): the watchdog,
/// a system reset) but not a power cut: the payload framed by a magic word and its CRC-32C, so
/// memory that never held one (power-on contents, another image's data) reads as none. Written
/// at every copy completed, where flash would wear out (a flash record is kept on stop and
/// fault only).
class RetainedProgress {
 public:
  static constexpr std::size_t kBytes = 4 + kProgressPayloadBytes + 4;
  static constexpr std::uint32_t kMagic = 0x47525057u;  // "WPRG" little-endian

  /// `memory` shorter than kBytes (a board without retained RAM): nothing is kept.
  explicit RetainedProgress(std::span<std::byte> memory) : memory_(memory) {}
  bool available() const { return memory_.size() >= kBytes; }

  void write(const WipeProgress& progress);
  /// no_record if the memory holds no valid progress (or there is none); the decoder's errors.
  Status read(WipeProgress& out) const;

 private:
  std::span<std::byte> memory_;
};

}  // namespace wiper::firmware
