#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "algo/core/result.hpp"
#include "algo/core/static_vector.hpp"
#include "capacities.hpp"
#include "stored_data.hpp"

namespace wiper::firmware {

/// A learnt stroke's name on the board (`learn NAME`, `use NAME`): 1 to kMaxStrokeNameChars of
/// a–z, 0–9, `_` and `-`, starting with a letter, so that `learn 25` stays a kernel count.
class StrokeName {
 public:
  /// malformed_input for any other text.
  static Result<StrokeName> parse(std::string_view text);
  /// The name plain `learn` uses when no stroke is in use (and a version-1 record loads as).
  static StrokeName fallback();

  std::string_view view() const { return {chars_.data(), size_}; }
  bool operator==(const StrokeName& other) const { return view() == other.view(); }

 private:
  std::array<char, kMaxStrokeNameChars> chars_{};
  std::uint8_t size_ = 0;
};

/// What `list` shows of a stored stroke.
struct StrokeSummary {
  StrokeName name;
  float period_s = 0.0f;
  float nrms = 0.0f;
  std::uint8_t kernels = 0;  ///< per axis (x's; the learner fits both alike)
  std::uint16_t hull = 0;
};

/// The strokes a library holds and the one in use, as RAM keeps them: the primitives
/// themselves stay in the record (four would cost 4 kB of RAM the board does not have).
struct StrokeDirectory {
  static constexpr std::uint8_t kNoneInUse = 0xFF;

  StaticVector<StrokeSummary, kMaxStrokes> strokes;
  std::uint8_t in_use = kNoneInUse;

  std::optional<std::size_t> find(const StrokeName& name) const;
  /// The stroke in use, or none.
  const StrokeSummary* used() const { return in_use < strokes.size() ? &strokes[in_use] : nullptr; }
};

/// The library record (kind 1, version 2: docs/persistence.md): `u8` strokes, `u8` the one in
/// use (0xFF none), `u16` reserved; per stroke a `u8` name length and 15 name bytes (zero
/// padded), then the stroke's primitive payload as version 1 stored it.
inline constexpr std::uint16_t kLibraryRecordVersion = 2;
inline constexpr std::size_t kStrokeNameBytes = 1 + kMaxStrokeNameChars;
inline constexpr std::size_t kLibraryPayloadMax =
    4 + kMaxStrokes * (kStrokeNameBytes + kPrimitivePayloadMax);

/// The library's payload, kept and edited in place in a buffer of kLibraryPayloadMax bytes or
/// more (the records' buffer): each edit checks everything first and changes nothing on a
/// refusal, so the board never writes a library it could not read back.
class StrokeLibrary {
 public:
  /// An empty library in `buffer`; degenerate (every edit over_capacity) if it is too small.
  explicit StrokeLibrary(std::span<std::byte> buffer);

  /// Takes the buffer's first `bytes` as a payload, validated whole: corrupt_record for a
  /// length that disagrees with the counts, a bad name, padding or reserved field, or a name
  /// twice; over_capacity for more than kMaxStrokes or `bytes` beyond the buffer; out_of_range
  /// for a stroke in use that is not there; the primitives' decode errors. Empty on an error.
  Status open(std::size_t bytes);
  /// Empties the library (no record in flash).
  void clear();

  const StrokeDirectory& directory() const { return directory_; }
  std::span<const std::byte> payload() const { return buffer_.first(bytes_); }

  /// The primitive of stroke `index`: out_of_range beyond the strokes.
  Status stroke(std::size_t index, Primitive& out) const;
  /// Stores `primitive` as `name` (in place of one of that name, else added), in use from now:
  /// over_capacity for a name beyond kMaxStrokes; the primitive's encode and decode errors
  /// (a stroke the record could not load back is not stored).
  Status put(const StrokeName& name, const Primitive& primitive);
  /// Puts stroke `index` in use: out_of_range beyond the strokes.
  Status use(std::size_t index);
  /// Removes stroke `index` (none is in use if it was): out_of_range beyond the strokes.
  Status forget(std::size_t index);

 private:
  void write_header(std::size_t count, std::uint8_t in_use);

  std::span<std::byte> buffer_;
  std::size_t bytes_ = 0;
  StrokeDirectory directory_;
  std::array<std::size_t, kMaxStrokes + 1> offsets_{};  // each stroke's, then the end
};

}  // namespace wiper::firmware
