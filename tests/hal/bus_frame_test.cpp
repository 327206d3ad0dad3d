#include "hal/bus/frame.hpp"

#include <array>
#include <cstring>

#include "hal/bus/cobs.hpp"
#include "hal/bus/crc32c.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using namespace wiper::hal::bus;
using Bytes = std::array<std::byte, kMaxFrameBytes + 8>;

CommandFrame sample_command() {
  CommandFrame f;
  f.header = {MessageType::command, 0x0101, 0xDEADBEEF, 0xFFFFFFFE, 41, 123456789};
  f.mode = CommandMode::torque;
  f.enable_request = true;
  f.fault_reset = false;
  f.torque_mnm = {1, -2, 2147483647, -2147483647 - 1, 0, 176000, -176000};
  return f;
}

StateFrame sample_state() {
  StateFrame f;
  f.header = {MessageType::state, 0x0102, 0xDEADBEEF, 7, 0xFFFFFFFF, 4000000000u};
  f.drive_state = 5;
  f.fault_code = 0;
  f.status_flags = 0x0009;
  f.sample_counter = 0x01020304;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const auto k = static_cast<std::int32_t>(j);
    f.position_urad[j] = -2967000 + 1000 * k;
    f.velocity_urad_s[j] = 1963000 - 7 * k;
    f.torque_mnm[j] = -176000 + 3 * k;
    f.applied_torque_mnm[j] = 40000 - k;
    f.temperature_decidegc[j] = static_cast<std::int16_t>(-400 + 10 * k);
  }
  f.joint_valid_mask = 0x7F;
  return f;
}

Bytes g_bytes;

}  // namespace

TEST_GROUP(BusFrame){};

TEST(BusFrame, Crc32cMatchesItsCheckValue) {
  const char* text = "123456789";
  std::array<std::byte, 9> bytes{};
  std::memcpy(bytes.data(), text, 9);
  UNSIGNED_LONGS_EQUAL(0xE3069283u, wiper::hal::crc32c(bytes));
  UNSIGNED_LONGS_EQUAL(0u, wiper::hal::crc32c({}));
}

TEST(BusFrame, Crc32cChainsPieceByPiece) {
  const char* text = "123456789";
  std::array<std::byte, 9> bytes{};
  std::memcpy(bytes.data(), text, 9);
  const std::span<const std::byte> all(bytes);
  for (std::size_t cut = 0; cut <= 9; ++cut) {
    UNSIGNED_LONGS_EQUAL(0xE3069283u,
                         wiper::hal::crc32c(all.subspan(cut), wiper::hal::crc32c(all.first(cut))));
  }
}

TEST(BusFrame, EveryFieldSurvivesARoundTripAtItsDocumentedOffset) {
  const CommandFrame command = sample_command();
  UNSIGNED_LONGS_EQUAL(60, encode(command, g_bytes));
  // Offsets of docs/bus-protocol.md, little-endian, byte by byte.
  CHECK(g_bytes[0] == std::byte{0x4A} && g_bytes[1] == std::byte{0x54});
  CHECK(g_bytes[2] == std::byte{1} && g_bytes[3] == std::byte{1});
  CHECK(g_bytes[4] == std::byte{0x01} && g_bytes[5] == std::byte{0x01});
  CHECK(g_bytes[6] == std::byte{32} && g_bytes[7] == std::byte{0});
  CHECK(g_bytes[8] == std::byte{0xEF} && g_bytes[11] == std::byte{0xDE});
  CHECK(g_bytes[12] == std::byte{0xFE} && g_bytes[15] == std::byte{0xFF});
  CHECK(g_bytes[24] == std::byte{1} && g_bytes[25] == std::byte{1});
  CHECK(g_bytes[28] == std::byte{1} && g_bytes[32] == std::byte{0xFE});
  CommandFrame decoded;
  CHECK(decode(std::span<const std::byte>(g_bytes.data(), 60), decoded) == FrameError::none);
  CHECK(decoded == command);

  const StateFrame state = sample_state();
  UNSIGNED_LONGS_EQUAL(164, encode(state, g_bytes));
  CHECK(g_bytes[6] == std::byte{136});
  CHECK(g_bytes[24] == std::byte{5} && g_bytes[27] == std::byte{0} && g_bytes[26] == std::byte{9});
  CHECK(g_bytes[28] == std::byte{0x04} && g_bytes[31] == std::byte{0x01});
  CHECK(g_bytes[24 + 134] == std::byte{0x7F});
  StateFrame back;
  CHECK(decode(std::span<const std::byte>(g_bytes.data(), 164), back) == FrameError::none);
  CHECK(back == state);
}

TEST(BusFrame, AFrameBuiltByHandFromTheSpecificationDecodes) {
  // Byte by byte from docs/bus-protocol.md, independent of the encoder and of the host's byte
  // order: a command, mode hold_damp, fault_reset, τ₀ = −2 mN·m, τ₆ = 0x01020304 mN·m.
  std::array<std::byte, kCommandFrameBytes> f{};
  const unsigned char head[] = {0x4A, 0x54, 1, 1, 0x34, 0x12, 32,   0,    0x78, 0x56, 0x34,
                                0x12, 0x05, 0, 0, 0,    0x04, 0,    0,    0,    0xE8, 0x03,
                                0,    0,    2, 2, 0,    0,    0xFE, 0xFF, 0xFF, 0xFF};
  for (std::size_t k = 0; k < sizeof head; ++k) {
    f[k] = std::byte{head[k]};
  }
  f[52] = std::byte{0x04};
  f[53] = std::byte{0x03};
  f[54] = std::byte{0x02};
  f[55] = std::byte{0x01};
  const std::uint32_t crc = wiper::hal::crc32c(std::span<const std::byte>(f.data(), 56));
  for (int k = 0; k < 4; ++k) {
    f[56 + static_cast<std::size_t>(k)] = std::byte{static_cast<unsigned char>(crc >> (8 * k))};
  }
  CommandFrame c;
  CHECK(decode(f, c) == FrameError::none);
  UNSIGNED_LONGS_EQUAL(0x1234, c.header.data_id);
  UNSIGNED_LONGS_EQUAL(0x12345678u, c.header.session_id);
  UNSIGNED_LONGS_EQUAL(5, c.header.sequence);
  UNSIGNED_LONGS_EQUAL(4, c.header.ack_sequence);
  UNSIGNED_LONGS_EQUAL(1000, c.header.time_us);
  CHECK(c.mode == CommandMode::hold_damp);
  CHECK(c.fault_reset && !c.enable_request);
  LONGS_EQUAL(-2, c.torque_mnm[0]);
  LONGS_EQUAL(0x01020304, c.torque_mnm[6]);
  // The same fields written big-endian are another frame: its CRC no longer matches.
  std::swap(f[4], f[5]);
  CHECK(decode(f, c) == FrameError::crc);
}

TEST(BusFrame, EverySingleBitFlipAndASampleOfDoubleFlipsAreRejected) {
  for (int type = 0; type < 2; ++type) {
    const std::size_t n =
        type == 0 ? encode(sample_command(), g_bytes) : encode(sample_state(), g_bytes);
    const std::span<const std::byte> frame(g_bytes.data(), n);
    for (std::size_t byte = 0; byte < n; ++byte) {
      for (int bit = 0; bit < 8; ++bit) {
        g_bytes[byte] ^= std::byte{static_cast<unsigned char>(1u << bit)};
        CommandFrame c;
        StateFrame s;
        const FrameError error = type == 0 ? decode(frame, c) : decode(frame, s);
        CHECK(error != FrameError::none);
        g_bytes[byte] ^= std::byte{static_cast<unsigned char>(1u << bit)};
      }
    }
    wiper::test::Xorshift32 random{77u + static_cast<std::uint32_t>(type)};
    for (int trial = 0; trial < 2000; ++trial) {
      const std::size_t a = random.below(static_cast<std::uint32_t>(8 * n));
      std::size_t b = random.below(static_cast<std::uint32_t>(8 * n));
      b = b == a ? (a + 1) % (8 * n) : b;
      for (const std::size_t flip : {a, b}) {
        g_bytes[flip / 8] ^= std::byte{static_cast<unsigned char>(1u << (flip % 8))};
      }
      CommandFrame c;
      StateFrame s;
      CHECK((type == 0 ? decode(frame, c) : decode(frame, s)) != FrameError::none);
      for (const std::size_t flip : {a, b}) {
        g_bytes[flip / 8] ^= std::byte{static_cast<unsigned char>(1u << (flip % 8))};
      }
    }
  }
}

TEST(BusFrame, EachCheckNamesItsCauseInOrder) {
  CommandFrame c;
  const std::size_t n = encode(sample_command(), g_bytes);
  // Truncated and extended by 1..8 bytes: length.
  for (std::size_t k = 1; k <= 8; ++k) {
    CHECK(decode(std::span<const std::byte>(g_bytes.data(), n - k), c) == FrameError::length);
    CHECK(decode(std::span<const std::byte>(g_bytes.data(), n + k), c) == FrameError::length);
  }
  // Fix the CRC after a change, so the check after it is reached.
  auto recrc = [&](std::size_t size) {
    const std::uint32_t crc =
        wiper::hal::crc32c(std::span<const std::byte>(g_bytes.data(), size - 4));
    for (int k = 0; k < 4; ++k) {
      g_bytes[size - 4 + static_cast<std::size_t>(k)] =
          std::byte{static_cast<unsigned char>(crc >> (8 * k))};
    }
  };
  const std::span<const std::byte> frame(g_bytes.data(), n);
  g_bytes[6] = std::byte{33};  // payload_len disagrees
  CHECK(decode(frame, c) == FrameError::length);
  g_bytes[6] = std::byte{32};
  g_bytes[0] = std::byte{0x4B};
  CHECK(decode(frame, c) == FrameError::magic);
  g_bytes[0] = std::byte{0x4A};
  g_bytes[2] = std::byte{2};
  CHECK(decode(frame, c) == FrameError::version);
  g_bytes[2] = std::byte{1};
  g_bytes[20] ^= std::byte{1};
  CHECK(decode(frame, c) == FrameError::crc);
  g_bytes[20] ^= std::byte{1};
  g_bytes[3] = std::byte{9};
  recrc(n);
  CHECK(decode(frame, c) == FrameError::type);
  g_bytes[3] = std::byte{2};  // a command's length claiming to be a state
  recrc(n);
  CHECK(decode(frame, c) == FrameError::type);
  g_bytes[3] = std::byte{1};
  g_bytes[26] = std::byte{1};  // reserved
  recrc(n);
  CHECK(decode(frame, c) == FrameError::reserved);
  g_bytes[26] = std::byte{0};
  g_bytes[25] = std::byte{4};  // an undefined flag bit
  recrc(n);
  CHECK(decode(frame, c) == FrameError::reserved);
  g_bytes[25] = std::byte{1};
  g_bytes[24] = std::byte{4};  // an unknown mode
  recrc(n);
  CHECK(decode(frame, c) == FrameError::value);
  g_bytes[24] = std::byte{1};
  recrc(n);
  CHECK(decode(frame, c) == FrameError::none);
  // A state decoded as a command: type.
  const std::size_t s = encode(sample_state(), g_bytes);
  CHECK(decode(std::span<const std::byte>(g_bytes.data(), s), c) == FrameError::type);
  UNSIGNED_LONGS_EQUAL(0, encode(sample_state(), std::span<std::byte>(g_bytes.data(), 100)));
}

TEST(BusFrame, CobsRemovesEveryZeroAndRestoresTheFrame) {
  std::array<std::byte, 600> input{};
  std::array<std::byte, wiper::hal::cobs_max_encoded_size(600)> encoded{};
  std::array<std::byte, 600> decoded{};
  wiper::test::Xorshift32 random{5u};
  for (const std::size_t size :
       {std::size_t{0}, std::size_t{1}, std::size_t{60}, std::size_t{164}, std::size_t{253},
        std::size_t{254}, std::size_t{255}, std::size_t{600}}) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      for (std::size_t k = 0; k < size; ++k) {
        const std::uint32_t r = random.next_bits();
        input[k] = pattern == 0 ? std::byte{0}
                                : (pattern == 1 ? std::byte{0x11}
                                                : std::byte{static_cast<unsigned char>(r)});
      }
      const std::size_t n =
          wiper::hal::cobs_encode(std::span<const std::byte>(input.data(), size), encoded);
      CHECK(n > 0 && n <= wiper::hal::cobs_max_encoded_size(size));
      for (std::size_t k = 0; k < n; ++k) {
        CHECK(encoded[k] != std::byte{0});
      }
      std::size_t out = 0;
      CHECK_EQUAL(
          wiper::Status::ok,
          wiper::hal::cobs_decode(std::span<const std::byte>(encoded.data(), n), decoded, out));
      UNSIGNED_LONGS_EQUAL(size, out);
      CHECK(std::memcmp(input.data(), decoded.data(), size) == 0);
    }
  }
  const std::array<std::byte, 3> broken{std::byte{5}, std::byte{1}, std::byte{2}};
  std::size_t out = 9;
  CHECK_EQUAL(wiper::Status::bad_encoding, wiper::hal::cobs_decode(broken, decoded, out));
  UNSIGNED_LONGS_EQUAL(0, out);
}
