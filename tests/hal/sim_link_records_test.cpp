// The simulation link's records (hal/sim_link_records.hpp): whatever way a FIFO cuts the
// stream, the records come out whole and in order; a stream of another link is refused.
#include "hal/sim_link_records.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>

#include "unit_test.hpp"

namespace {

using wiper::hal::SimChannel;
using wiper::hal::SimRecord;
using wiper::hal::SimRecordReader;

// Three records (a command line, an empty bus record, a bus frame) as the arm writes them.
constexpr std::size_t kStreamBytes = 3 + 5 + 3 + 0 + 3 + 200;

std::array<std::byte, kStreamBytes> stream() {
  std::array<std::byte, kStreamBytes> bytes{};
  std::size_t at = 0;
  const auto record = [&](SimChannel channel, std::size_t length, std::uint8_t fill) {
    wiper::hal::put_sim_record_header(
        channel, length,
        std::span<std::byte, wiper::hal::kSimRecordHeaderBytes>(bytes.data() + at, 3));
    at += 3;
    for (std::size_t k = 0; k < length; ++k) {
      bytes[at++] = static_cast<std::byte>(fill + k);
    }
  };
  record(SimChannel::commands, 5, 0x61);
  record(SimChannel::bus, 0, 0);
  record(SimChannel::bus, 200, 0x10);
  return bytes;
}

}  // namespace

TEST_GROUP(SimLinkRecords){};

TEST(SimLinkRecords, RecordsComeOutWholeWhereverTheStreamIsCut) {
  const std::array<std::byte, kStreamBytes> bytes = stream();
  for (std::size_t piece = 1; piece <= kStreamBytes; ++piece) {
    SimRecordReader<256> reader;
    std::size_t fed = 0;
    std::size_t seen = 0;
    std::size_t payload_bytes = 0;
    while (fed < bytes.size()) {
      const std::span<std::byte> space = reader.space();
      const std::size_t n = std::min({piece, space.size(), bytes.size() - fed});
      std::memcpy(space.data(), bytes.data() + fed, n);
      reader.filled(n);
      fed += n;
      SimRecord record;
      while (reader.next(record)) {
        const std::size_t expected_length = seen == 0 ? 5 : seen == 1 ? 0 : 200;
        CHECK(record.channel == (seen == 0 ? SimChannel::commands : SimChannel::bus));
        UNSIGNED_LONGS_EQUAL(expected_length, record.payload.size());
        if (!record.payload.empty()) {
          const auto first = static_cast<unsigned>(record.payload[0]);
          UNSIGNED_LONGS_EQUAL(seen == 0 ? 0x61u : 0x10u, first);
          UNSIGNED_LONGS_EQUAL((first + record.payload.size() - 1) & 0xFFu,
                               static_cast<unsigned>(record.payload.back()));
        }
        payload_bytes += record.payload.size();
        ++seen;
      }
    }
    UNSIGNED_LONGS_EQUAL(3, seen);
    UNSIGNED_LONGS_EQUAL(205, payload_bytes);
    CHECK_FALSE(reader.broken());
  }
}

TEST(SimLinkRecords, AnotherLinksStreamBreaksTheReaderForGood) {
  SimRecordReader<64> reader;
  // A record of an unknown channel, then a valid one: nothing comes out, not even the latter.
  const std::array<std::byte, 7> bytes{std::byte{0x5A}, std::byte{1}, std::byte{0}, std::byte{7},
                                       std::byte{0x42}, std::byte{0}, std::byte{0}};
  std::memcpy(reader.space().data(), bytes.data(), bytes.size());
  reader.filled(bytes.size());
  SimRecord record;
  CHECK_FALSE(reader.next(record));
  CHECK(reader.broken());
  // A length no record of this reader can have is the same.
  SimRecordReader<64> small;
  const std::array<std::byte, 3> too_long{std::byte{0x42}, std::byte{62}, std::byte{0}};
  std::memcpy(small.space().data(), too_long.data(), too_long.size());
  small.filled(too_long.size());
  CHECK_FALSE(small.next(record));
  CHECK(small.broken());
}
