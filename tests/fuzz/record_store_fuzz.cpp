// The A/B record store (docs/persistence.md) over flash holding arbitrary bytes (what a board
// may find after a crash, a torn write or another image's data): load never writes past its
// buffer, returns a payload only if it is a valid record's, and a save afterwards always takes
// and loads back — whatever the flash held, the store recovers. The flash's program unit
// (1 byte as NOR, 32 as the STM32H7's ECC words) comes from the first input byte.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_check.hpp"
#include "hal/mock/ram_flash.hpp"
#include "hal/record_store.hpp"

using wiper::Status;

namespace {

constexpr std::size_t kSectorBytes = 256;
constexpr std::size_t kSectors = 4;  // two slots of two sectors

template <std::size_t Unit>
void run(std::span<const std::byte> contents, std::uint16_t kind, std::uint16_t version) {
  wiper::hal::mock::RamFlash<kSectors, kSectorBytes, Unit> flash;
  // Erased flash programmed with the input: any bit pattern (a program only clears bits).
  for (std::size_t at = 0; at < contents.size(); at += Unit) {
    std::array<std::byte, Unit> unit{};
    unit.fill(std::byte{0xFF});
    const std::size_t n = std::min(Unit, contents.size() - at);
    std::memcpy(unit.data(), contents.data() + at, n);
    FUZZ_CHECK(flash.program(at, unit) == Status::ok);
  }
  auto store = wiper::hal::RecordStore::create(flash, 0, 2 * kSectorBytes, kind, version);
  FUZZ_CHECK(store.ok());
  // Loads into a buffer with a guard band past its end: the store writes only the payload.
  std::array<std::byte, 2 * kSectorBytes + 16> buffer{};
  buffer.fill(std::byte{0xA5});
  const std::size_t room = store->capacity_bytes();
  const auto loaded = store->load(std::span(buffer).first(room));
  for (std::size_t k = room; k < buffer.size(); ++k) {
    FUZZ_CHECK(buffer[k] == std::byte{0xA5});
  }
  if (loaded.ok()) {
    FUZZ_CHECK(loaded->payload_bytes > 0 && loaded->payload_bytes <= room && loaded->slot < 2);
  } else {
    FUZZ_CHECK(loaded.status() == Status::no_record ||
               loaded.status() == Status::incompatible_version ||
               loaded.status() == Status::over_capacity);
  }
  // A save over whatever was there takes, loads back, and is the newest.
  const std::array<std::byte, 5> payload{std::byte{1}, std::byte{2}, std::byte{3}, std::byte{4},
                                         std::byte{5}};
  const auto saved = store->save(payload);
  FUZZ_CHECK(saved.ok());
  std::array<std::byte, 2 * kSectorBytes> back{};
  const auto again = store->load(back);
  FUZZ_CHECK(again.ok() && again->payload_bytes == payload.size() &&
             again->sequence == saved->sequence);
  FUZZ_CHECK(std::memcmp(back.data(), payload.data(), payload.size()) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 1 + kSectors * kSectorBytes) {
    return 0;
  }
  const std::span<const std::byte> contents(reinterpret_cast<const std::byte*>(data) + 1, size - 1);
  // Kind 1 version 1 (the primitive's), so that intact-looking headers can match.
  if (data[0] & 1) {
    run<32>(contents, 1, 1);
  } else {
    run<1>(contents, 1, 1);
  }
  return 0;
}
