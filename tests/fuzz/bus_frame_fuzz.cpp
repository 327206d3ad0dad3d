// The joint-torque bus frames (docs/bus-protocol.md) from arbitrary bytes: decode never reads
// past the input or writes on a refusal, and a frame it accepts encodes back to the same bytes.
// Most random inputs stop at the CRC, so each input is also tried with its trailer made right,
// which takes the fuzzer into the type, reserved-field and value checks.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_check.hpp"
#include "hal/bus/crc32c.hpp"
#include "hal/bus/frame.hpp"
#include "hal/little_endian.hpp"

namespace bus = wiper::hal::bus;

namespace {

template <typename Frame>
void decode_and_round_trip(std::span<const std::byte> bytes) {
  Frame untouched{};
  untouched.header.sequence = 0xA5A5A5A5u;
  Frame frame = untouched;
  const bus::FrameError error = bus::decode(bytes, frame);
  if (error != bus::FrameError::none) {
    FUZZ_CHECK(frame == untouched);  // nothing written on a refusal
    FUZZ_CHECK(bus::to_string(error) != nullptr);
    return;
  }
  std::array<std::byte, bus::kMaxFrameBytes> again{};
  const std::size_t length = bus::encode(frame, again);
  FUZZ_CHECK(length == bytes.size());
  FUZZ_CHECK(std::memcmp(again.data(), bytes.data(), length) == 0);
}

void try_both(std::span<const std::byte> bytes) {
  decode_and_round_trip<bus::CommandFrame>(bytes);
  decode_and_round_trip<bus::StateFrame>(bytes);
  bus::MessageType type{};
  (void)bus::peek_type(bytes, type);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try_both(bytes);
  if (size >= bus::kCrcBytes && size <= bus::kMaxFrameBytes) {
    std::array<std::byte, bus::kMaxFrameBytes> fixed{};
    std::memcpy(fixed.data(), data, size);
    const std::size_t body = size - bus::kCrcBytes;
    wiper::hal::LittleEndianWriter trailer(std::span<std::byte>(fixed).subspan(body));
    trailer.u32(wiper::hal::crc32c(std::span<const std::byte>(fixed.data(), body)));
    try_both(std::span<const std::byte>(fixed.data(), size));
  }
  return 0;
}
