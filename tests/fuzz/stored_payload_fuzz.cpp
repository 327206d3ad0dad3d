// The primitive's, the stroke library's, the plan's, the wipe progress's and the settings' flash
// payloads (firmware/stored_data.hpp, stroke_library.hpp, wipe_progress.hpp, board_settings.hpp),
// and the progress retained in RAM, from arbitrary bytes,
// as a record of the right kind and CRC but a wrong or hostile body would bring them: decode
// refuses with a typed error and leaves its output untouched, and what it accepts is a
// primitive or plan the board can run (finite, within capacity) that encodes back: a plan to
// the same bytes, a primitive to its canonical form (kernels sorted, centres within their
// period), which is a fixed point.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "board_settings.hpp"
#include "fuzz_check.hpp"
#include "stored_data.hpp"
#include "stroke_library.hpp"
#include "wipe_progress.hpp"

namespace firmware = wiper::firmware;
using wiper::Status;

namespace {

bool finite(const wiper::Point2<float>& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

void primitive(std::span<const std::byte> bytes) {
  static firmware::Primitive decoded;
  decoded = {};
  decoded.period_s = 42.0f;
  const Status status = firmware::decode(bytes, decoded);
  if (status != Status::ok) {
    FUZZ_CHECK(decoded.period_s == 42.0f && decoded.hull.empty());
    return;
  }
  FUZZ_CHECK(std::isfinite(decoded.period_s) && decoded.period_s > 0.0f);
  FUZZ_CHECK(decoded.hull.size() <= firmware::kMaxHullVertices);
  for (const auto& p : decoded.hull) {
    FUZZ_CHECK(finite(p));
  }
  FUZZ_CHECK(std::isfinite(decoded.models[0].evaluate(0.37f)) &&
             std::isfinite(decoded.models[1].evaluate(0.37f)));
  // The board writes a model's kernels in their canonical form (sorted by centre phase, each
  // centre within its period), which a hostile body need not be in: what decode accepted
  // encodes to the same length, and that encoding is a fixed point (decodes and encodes back
  // to itself).
  static std::array<std::byte, firmware::kPrimitivePayloadMax> again{};
  const auto length = firmware::encode(decoded, again);
  FUZZ_CHECK(length.ok() && *length == bytes.size());
  static firmware::Primitive redecoded;
  FUZZ_CHECK(firmware::decode(std::span(again).first(*length), redecoded) == Status::ok);
  static std::array<std::byte, firmware::kPrimitivePayloadMax> once_more{};
  const auto relength = firmware::encode(redecoded, once_more);
  FUZZ_CHECK(relength.ok() && *relength == *length);
  FUZZ_CHECK(std::memcmp(once_more.data(), again.data(), *length) == 0);
}

// A library that opens holds at most four strokes, the one in use among them, each of which
// decodes, and its payload is the bytes as they came; one that does not is left empty.
void library(std::span<const std::byte> bytes) {
  static std::array<std::byte, firmware::kLibraryPayloadMax> buffer{};
  static firmware::StrokeLibrary opened(buffer);
  if (bytes.size() > buffer.size()) {
    return;
  }
  std::memcpy(buffer.data(), bytes.data(), bytes.size());
  if (opened.open(bytes.size()) != Status::ok) {
    FUZZ_CHECK(opened.directory().strokes.empty() && opened.directory().used() == nullptr);
    return;
  }
  const firmware::StrokeDirectory& d = opened.directory();
  FUZZ_CHECK(d.strokes.size() <= firmware::kMaxStrokes);
  FUZZ_CHECK(d.in_use == firmware::StrokeDirectory::kNoneInUse || d.used() != nullptr);
  static firmware::Primitive decoded;
  for (std::size_t i = 0; i < d.strokes.size(); ++i) {
    FUZZ_CHECK(opened.stroke(i, decoded) == Status::ok);
    FUZZ_CHECK(decoded.period_s == d.strokes[i].period_s);
  }
  FUZZ_CHECK(opened.payload().size() == bytes.size());
  FUZZ_CHECK(std::memcmp(opened.payload().data(), bytes.data(), bytes.size()) == 0);
}

void plan(std::span<const std::byte> bytes) {
  static firmware::Plan decoded;
  decoded = {};
  (void)decoded.via.push_back({7.0f, 7.0f});
  const Status status = firmware::decode(bytes, decoded);
  if (status != Status::ok) {
    FUZZ_CHECK(decoded.copies.empty() && decoded.via.size() == 1);
    return;
  }
  for (const auto& copy : decoded.copies) {
    FUZZ_CHECK(finite(copy.anchor) && std::isfinite(copy.rotation_rad) &&
               std::isfinite(copy.scale) && copy.scale > 0.0f);
    FUZZ_CHECK(copy.first_via + copy.via_count <= decoded.via.size());
  }
  for (const auto& p : decoded.via) {
    FUZZ_CHECK(finite(p));
  }
  static std::array<std::byte, firmware::kPlanPayloadMax> again{};
  const auto length = firmware::encode(decoded, again);
  FUZZ_CHECK(length.ok() && *length == bytes.size());
  FUZZ_CHECK(std::memcmp(again.data(), bytes.data(), bytes.size()) == 0);
}

// A progress is accepted only with a next copy within the plan's copies, which are within the
// board's, and it encodes back to the same bytes; retained RAM (magic, payload, CRC) reads as a
// progress only if written whole, and rewriting what it read gives back the same memory.
void progress(std::span<const std::byte> bytes) {
  const firmware::WipeProgress kept{7, 7, 7};
  firmware::WipeProgress decoded = kept;
  if (firmware::decode(bytes, decoded) != Status::ok) {
    FUZZ_CHECK(decoded == kept);
  } else {
    FUZZ_CHECK(decoded.next_copy <= decoded.copies && decoded.copies <= firmware::kMaxCopies);
    std::array<std::byte, firmware::kProgressPayloadBytes> again{};
    FUZZ_CHECK(firmware::encode(decoded, again).ok());
    FUZZ_CHECK(std::memcmp(again.data(), bytes.data(), again.size()) == 0);
  }
  std::array<std::byte, firmware::RetainedProgress::kBytes> memory{};
  std::memcpy(memory.data(), bytes.data(), std::min(bytes.size(), memory.size()));
  const std::array<std::byte, firmware::RetainedProgress::kBytes> before = memory;
  firmware::RetainedProgress retained(memory);
  firmware::WipeProgress read = kept;
  if (retained.read(read) != Status::ok) {
    FUZZ_CHECK(read == kept);
    return;
  }
  FUZZ_CHECK(read.next_copy <= read.copies && read.copies <= firmware::kMaxCopies);
  retained.write(read);
  FUZZ_CHECK(memory == before);
}

// Settings that decode are ones the board accepts from the bench, and encode to the same bytes.
void settings(std::span<const std::byte> bytes) {
  firmware::BoardSettings kept;
  kept.force_n = 7.0f;
  firmware::BoardSettings decoded = kept;
  if (firmware::decode(bytes, decoded) != Status::ok) {
    FUZZ_CHECK(decoded.force_n == kept.force_n && decoded.origin == kept.origin);
    return;
  }
  FUZZ_CHECK(decoded.validate() == Status::ok);
  FUZZ_CHECK(decoded.table().ok());
  std::array<std::byte, firmware::kSettingsPayloadBytes> again{};
  FUZZ_CHECK(firmware::encode(decoded, again).ok());
  FUZZ_CHECK(std::memcmp(again.data(), bytes.data(), again.size()) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > firmware::kLibraryPayloadMax + 16) {
    return 0;
  }
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  primitive(bytes);
  library(bytes);
  plan(bytes);
  progress(bytes);
  settings(bytes);
  return 0;
}
