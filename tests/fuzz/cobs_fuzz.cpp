// COBS (the UART transport's framing) on arbitrary bytes: decoding never overruns its output
// and gives 0 bytes on a refusal; what it accepts re-encodes to bytes that decode to the same
// (the encoding the decoder takes is not unique: a last block of 254 bytes may or may not be
// followed by the empty block the encoder writes, as in the usual COBS decoders; the frame's
// CRC covers what is decoded); any input encodes to bytes without a zero that decode back to
// it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_check.hpp"
#include "hal/bus/cobs.hpp"

using wiper::Status;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kMax = 4096;
  if (size > kMax) {
    return 0;
  }
  const std::span<const std::byte> input(reinterpret_cast<const std::byte*>(data), size);
  // Decode as it comes, into outputs from none to ample.
  std::array<std::byte, kMax> decoded{};
  for (const std::size_t room : {std::size_t{0}, size / 2, kMax}) {
    std::size_t length = 12345;
    const Status status = wiper::hal::cobs_decode(input, std::span(decoded).first(room), length);
    if (status != Status::ok) {
      FUZZ_CHECK(length == 0);
      continue;
    }
    FUZZ_CHECK(length <= room);
    if (size == 0) {  // nothing between two delimiters: an empty frame, no bytes to re-encode
      FUZZ_CHECK(length == 0);
      continue;
    }
    std::array<std::byte, wiper::hal::cobs_max_encoded_size(kMax)> encoded{};
    const std::size_t again = wiper::hal::cobs_encode(std::span(decoded).first(length), encoded);
    FUZZ_CHECK(again > 0 && again <= size + 1);
    std::array<std::byte, kMax> redecoded{};
    std::size_t relength = 0;
    FUZZ_CHECK(wiper::hal::cobs_decode(std::span(encoded).first(again), redecoded, relength) ==
               Status::ok);
    FUZZ_CHECK(relength == length && std::memcmp(redecoded.data(), decoded.data(), length) == 0);
  }
  // Encode it, then decode it back.
  std::array<std::byte, wiper::hal::cobs_max_encoded_size(kMax)> encoded{};
  const std::size_t length = wiper::hal::cobs_encode(input, encoded);
  FUZZ_CHECK(length > 0 && length <= wiper::hal::cobs_max_encoded_size(size));
  for (std::size_t k = 0; k < length; ++k) {
    FUZZ_CHECK(encoded[k] != std::byte{0});
  }
  std::size_t back = 0;
  FUZZ_CHECK(wiper::hal::cobs_decode(std::span(encoded).first(length), decoded, back) ==
             Status::ok);
  FUZZ_CHECK(back == size && std::memcmp(decoded.data(), data, size) == 0);
  return 0;
}
