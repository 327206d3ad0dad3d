// The byte ring between an interrupt and thread code (board/cortex-m/byte_ring.hpp): bytes
// come out in the order they went in, across the storage's end, and a full ring takes only
// what fits (the producer learns how much).
#include "byte_ring.hpp"

#include <array>
#include <cstddef>

#include "unit_test.hpp"

TEST_GROUP(ByteRing){};

TEST(ByteRing, BytesComeOutInOrderAcrossTheEndAndAFullRingTakesWhatFits) {
  std::array<std::byte, 16> storage{};
  wiper::board::ByteRing ring(storage);
  CHECK(ring.valid());
  CHECK(ring.empty());
  std::uint8_t next_in = 0;
  std::uint8_t next_out = 0;
  for (std::size_t round = 0; round < 40; ++round) {
    // Pushes of 1..7 bytes, pops of 1..5: the ring's fill wanders and wraps many times.
    std::array<std::byte, 7> in{};
    const std::size_t push = 1 + round % 7;
    for (std::size_t k = 0; k < push; ++k) {
      in[k] = static_cast<std::byte>(next_in + k);
    }
    const std::size_t taken = ring.push(std::span<const std::byte>(in.data(), push));
    next_in = static_cast<std::uint8_t>(next_in + taken);
    std::array<std::byte, 5> out{};
    const std::size_t popped = ring.pop(std::span<std::byte>(out.data(), 1 + round % 5));
    for (std::size_t k = 0; k < popped; ++k) {
      UNSIGNED_LONGS_EQUAL(next_out++, static_cast<unsigned>(out[k]));
    }
  }
  // Fill it: 16 bytes fit, no more.
  std::array<std::byte, 32> many{};
  const std::size_t held = static_cast<std::uint8_t>(next_in - next_out);
  UNSIGNED_LONGS_EQUAL(16 - held, ring.push(many));
  UNSIGNED_LONGS_EQUAL(0, ring.push(many));
  std::array<std::byte, 32> drained{};
  UNSIGNED_LONGS_EQUAL(16, ring.pop(drained));
  CHECK(ring.empty());
  std::array<std::byte, 12> odd{};
  CHECK_FALSE(wiper::board::ByteRing(odd).valid());  // not a power of two
}
