#include "wipe_progress.hpp"

#include <array>

#include "hal/bus/crc32c.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Point2;
using wiper::Status;
using wiper::firmware::Plan;
using wiper::firmware::RetainedProgress;
using wiper::firmware::WipeProgress;

void fill(Plan& plan, std::uint16_t copies) {
  plan.copies.clear();
  plan.via.clear();
  for (std::uint16_t i = 0; i < copies; ++i) {
    wiper::ExecutionCopy<float> copy;
    copy.anchor = Point2<float>(0.1f * i, 0.02f);
    copy.scale = 1.0f;
    WIPER_ASSERT(plan.copies.push_back(copy) == Status::ok);
  }
}

}  // namespace

TEST_GROUP(WipeProgress){};

TEST(WipeProgress, TheRecordRoundTripsAndBadFieldsAreRefusedWithTheTargetKept) {
  const WipeProgress progress{0xC0FFEE11u, 3, 7};
  std::array<std::byte, wiper::firmware::kProgressPayloadBytes> bytes{};
  const wiper::Result<std::size_t> written = encode(progress, bytes);
  CHECK_EQUAL(Status::ok, written.status());
  CHECK_EQUAL(8u, *written);
  // Little-endian, field by field (docs/persistence.md).
  CHECK_EQUAL(0x11, static_cast<int>(bytes[0]));
  CHECK_EQUAL(0xC0, static_cast<int>(bytes[3]));
  CHECK_EQUAL(3, static_cast<int>(bytes[4]));
  CHECK_EQUAL(7, static_cast<int>(bytes[6]));
  WipeProgress out;
  CHECK_EQUAL(Status::ok, decode(bytes, out));
  CHECK(out == progress);
  CHECK_EQUAL(Status::over_capacity, encode(progress, std::span(bytes).first(7)).status());

  const WipeProgress kept{1, 1, 2};
  out = kept;
  CHECK_EQUAL(Status::corrupt_record, decode(std::span(bytes).first(7), out));
  bytes[4] = std::byte{8};  // next copy 8 of 7
  CHECK_EQUAL(Status::out_of_range, decode(bytes, out));
  bytes[4] = std::byte{0};
  bytes[6] = std::byte{49};  // more copies than the board holds
  CHECK_EQUAL(Status::out_of_range, decode(bytes, out));
  CHECK(out == kept);
}

TEST(WipeProgress, RetainedMemoryReadsOnlyWhatWasWrittenWhole) {
  std::array<std::byte, RetainedProgress::kBytes> memory{};  // power-on zeros
  RetainedProgress retained(memory);
  WipeProgress out{9, 9, 9};
  CHECK_EQUAL(Status::no_record, retained.read(out));
  memory.fill(std::byte{0xFF});
  CHECK_EQUAL(Status::no_record, retained.read(out));
  const WipeProgress progress{0x12345678u, 4, 10};
  retained.write(progress);
  CHECK_EQUAL(Status::ok, retained.read(out));
  CHECK(out == progress);
  // Every single bit flipped reads as no progress (the CRC-32C or the magic), never another.
  for (std::size_t bit = 0; bit < memory.size() * 8; ++bit) {
    memory[bit / 8] ^= std::byte{static_cast<unsigned char>(1u << (bit % 8))};
    WipeProgress flipped{9, 9, 9};
    CHECK_EQUAL(Status::no_record, retained.read(flipped));
    CHECK(flipped == (WipeProgress{9, 9, 9}));
    memory[bit / 8] ^= std::byte{static_cast<unsigned char>(1u << (bit % 8))};
  }
  // A board without retained RAM keeps nothing.
  RetainedProgress none{std::span<std::byte>(memory).first(RetainedProgress::kBytes - 1)};
  CHECK(!none.available());
  none.write(progress);
  CHECK_EQUAL(Status::no_record, none.read(out));
}

TEST(WipeProgress, TheFingerprintTellsPlansApartAndIsTheCrcOfTheFields) {
  static Plan plan;
  static Plan other;
  fill(plan, 3);
  fill(other, 3);
  CHECK_EQUAL(fingerprint(plan), fingerprint(other));
  other.copies[1].rotation_rad = 1e-6f;
  CHECK(fingerprint(plan) != fingerprint(other));
  fill(other, 3);
  other.copies[2].reversed = true;
  CHECK(fingerprint(plan) != fingerprint(other));
  fill(other, 4);
  CHECK(fingerprint(plan) != fingerprint(other));
  // The reference: CRC-32C of one copy's 25 bytes, written out by hand.
  fill(plan, 1);
  plan.copies[0].anchor = Point2<float>(1.0f, 0.0f);  // 0x3F800000
  plan.copies[0].scale = 2.0f;                        // 0x40000000
  std::array<std::byte, 25> bytes{};
  bytes[2] = std::byte{0x80};
  bytes[3] = std::byte{0x3F};
  bytes[15] = std::byte{0x40};
  CHECK_EQUAL(wiper::hal::crc32c(bytes), fingerprint(plan));
}
