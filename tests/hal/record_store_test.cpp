#include "hal/record_store.hpp"

#include <array>

#include "hal/bus/crc32c.hpp"
#include "hal/mock/ram_flash.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using wiper::Status;
using wiper::hal::RecordStore;
using wiper::hal::StoredRecord;
using Flash = wiper::hal::mock::RamFlash<6, 256>;  // two 512-byte slots and room beside
constexpr std::size_t kSlotBytes = 512;
constexpr std::uint16_t kKind = 7;
constexpr std::uint16_t kVersion = 3;
constexpr std::size_t kCapacity = kSlotBytes - RecordStore::kHeaderBytes;
using Payload = std::array<std::byte, kCapacity>;

// A payload whose bytes depend on a tag and their position: records are told apart by content.
Payload pattern(std::uint32_t tag) {
  Payload p{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = static_cast<std::byte>((tag * 131u + i * 7u + (i >> 8)) & 0xFFu);
  }
  return p;
}

RecordStore store_on(Flash& flash) {
  return RecordStore::create(flash, 0, kSlotBytes, kKind, kVersion).value();
}

// What load() says, and whether the bytes equal the first `size` bytes of `expected`.
bool loads(const RecordStore& store, const Payload& expected, std::size_t size) {
  Payload out{};
  const wiper::Result<StoredRecord> got = store.load(out);
  if (!got.ok() || got->payload_bytes != size) {
    return false;
  }
  for (std::size_t i = 0; i < size; ++i) {
    if (out[i] != expected[i]) {
      return false;
    }
  }
  return true;
}

Status load_status(const RecordStore& store) {
  Payload out{};
  return store.load(out).status();
}

// Erases the whole flash (with the power on): a fresh part.
void wipe(Flash& flash) {
  flash.restore();
  for (std::size_t at = 0; at < flash.size_bytes(); at += flash.sector_bytes()) {
    CHECK_EQUAL(Status::ok, flash.erase_sector(at));
  }
}

// The records saved before a campaign's save: `saves` of them, of `size` bytes each.
struct History {
  std::size_t saves;
  std::size_t size;  ///< payload bytes of every save
};

}  // namespace

TEST_GROUP(RecordStore){};

TEST(RecordStore, RefusesARegionOffSectorsOrOffTheFlash) {
  static Flash flash;
  CHECK_EQUAL(Status::out_of_range, RecordStore::create(flash, 100, 256, kKind, 1).status());
  CHECK_EQUAL(Status::out_of_range, RecordStore::create(flash, 0, 300, kKind, 1).status());
  CHECK_EQUAL(Status::out_of_range, RecordStore::create(flash, 1024, 512, kKind, 1).status());
  CHECK_EQUAL(Status::out_of_range, RecordStore::create(flash, 1792, 256, kKind, 1).status());
  CHECK_EQUAL(Status::out_of_range, RecordStore::create(flash, 0, 0, kKind, 1).status());
  static wiper::hal::mock::RamFlash<4, 16> tiny;
  CHECK_EQUAL(Status::degenerate_input, RecordStore::create(tiny, 0, 16, kKind, 1).status());
  CHECK_EQUAL(Status::ok, RecordStore::create(tiny, 0, 32, kKind, 1).status());
}

TEST(RecordStore, RoundTripsAndAlternatesSlots) {
  static Flash flash;
  RecordStore store = store_on(flash);
  CHECK_EQUAL(Status::no_record, load_status(store));
  for (std::uint32_t k = 1; k <= 5; ++k) {
    const Payload p = pattern(k);
    const std::size_t size = 40 * k;
    const wiper::Result<StoredRecord> saved = store.save(std::span(p).first(size));
    CHECK_EQUAL(Status::ok, saved.status());
    UNSIGNED_LONGS_EQUAL(k, saved->sequence);
    UNSIGNED_LONGS_EQUAL((k - 1) % 2, saved->slot);
    CHECK(loads(store, p, size));
  }
  // The full capacity fits; a byte more does not, and nothing changes then.
  const Payload full = pattern(9);
  CHECK_EQUAL(Status::ok, store.save(full).status());
  std::array<std::byte, kCapacity + 1> too_big{};
  const std::size_t steps = flash.steps();
  CHECK_EQUAL(Status::over_capacity, store.save(too_big).status());
  CHECK_EQUAL(Status::empty_input, store.save({}).status());
  UNSIGNED_LONGS_EQUAL(steps, flash.steps());
  CHECK(loads(store, full, kCapacity));
  // A buffer too small for the record: over_capacity, and it is left alone.
  std::array<std::byte, 10> small{};
  small.fill(std::byte{0x5A});
  CHECK_EQUAL(Status::over_capacity, store.load(small).status());
  CHECK(small[0] == std::byte{0x5A});
  CHECK_EQUAL(Status::ok, store.erase());
  CHECK_EQUAL(Status::no_record, load_status(store));
}

TEST(RecordStore, KindsAndVersionsAreKeptApart) {
  static Flash flash;
  RecordStore primitive = store_on(flash);
  const Payload p = pattern(1);
  CHECK_EQUAL(Status::ok, primitive.save(std::span(p).first(100)).status());
  const RecordStore plan = RecordStore::create(flash, 0, kSlotBytes, kKind + 1, kVersion).value();
  CHECK_EQUAL(Status::no_record, load_status(plan));
  const RecordStore newer = RecordStore::create(flash, 0, kSlotBytes, kKind, kVersion + 1).value();
  CHECK_EQUAL(Status::incompatible_version, load_status(newer));
  // A second store further on does not see the first one's records.
  const RecordStore beside =
      RecordStore::create(flash, 2 * kSlotBytes, 256, kKind, kVersion).value();
  CHECK_EQUAL(Status::no_record, load_status(beside));
}

TEST(RecordStore, ADamagedNewestRecordFallsBackToTheOlderOne) {
  static Flash flash;
  RecordStore store = store_on(flash);
  const Payload a = pattern(1);
  const Payload b = pattern(2);
  CHECK_EQUAL(Status::ok, store.save(std::span(a).first(200)).status());
  CHECK_EQUAL(Status::ok, store.save(std::span(b).first(200)).status());  // slot B
  // Clearing bits is always possible on NOR: a payload byte of B decays to 0.
  std::size_t at = kSlotBytes + RecordStore::kHeaderBytes;
  while (b[at - kSlotBytes - RecordStore::kHeaderBytes] == std::byte{0}) {
    ++at;
  }
  const std::array<std::byte, 1> zero{};
  CHECK_EQUAL(Status::ok, flash.program(at, zero));
  CHECK(loads(store, a, 200));
}

// The documented header, built here independently of the store: a record at sequence 2³² − 1
// loads, and the next save (sequence 0) is taken as the later one.
TEST(RecordStore, FollowsTheDocumentedLayoutAcrossTheSequenceWrap) {
  static Flash flash;
  const Payload p = pattern(4);
  constexpr std::size_t kSize = 33;
  std::array<std::byte, 24> header{};
  const std::uint32_t fields[] = {0x43455257u, kKind | std::uint32_t{kVersion} << 16, 0xFFFFFFFFu,
                                  kSize, wiper::hal::crc32c(std::span(p).first(kSize))};
  for (std::size_t f = 0; f < 5; ++f) {
    for (std::size_t b = 0; b < 4; ++b) {
      header[4 * f + b] = static_cast<std::byte>(fields[f] >> (8 * b));
    }
  }
  const std::uint32_t header_crc = wiper::hal::crc32c(std::span(header).first(20));
  for (std::size_t b = 0; b < 4; ++b) {
    header[20 + b] = static_cast<std::byte>(header_crc >> (8 * b));
  }
  CHECK_EQUAL(Status::ok, flash.program(kSlotBytes + 24, std::span(p).first(kSize)));
  CHECK_EQUAL(Status::ok, flash.program(kSlotBytes, header));
  RecordStore store = store_on(flash);
  CHECK(loads(store, p, kSize));
  const Payload q = pattern(5);
  const wiper::Result<StoredRecord> saved = store.save(std::span(q).first(50));
  UNSIGNED_LONGS_EQUAL(0, saved->sequence);
  UNSIGNED_LONGS_EQUAL(0, saved->slot);
  CHECK(loads(store, q, 50));
}

// The power-cut campaign: for histories of 0, 1 and 2 earlier saves and payloads of 1 byte to
// the full capacity, a save is cut before each of its write steps in turn (every sector erase,
// every programmed byte). Every load afterwards must give the previous record exactly (or
// no_record when there was none); only the uncut save gives the new one. Then, with the power
// back, a save must succeed and load.
TEST(RecordStore, APowerCutAtAnyWriteStepLeavesTheOldOrTheNewRecord) {
  static Flash flash;
  const History histories[] = {{0, 1}, {1, 1}, {1, 177}, {2, 177}, {2, kCapacity}};
  std::size_t cuts = 0;
  for (const History& history : histories) {
    const Payload fresh = pattern(100);
    // How many write steps the save takes, measured on an uncut run.
    std::size_t steps_of_save = 0;
    for (std::size_t cut = 0;; ++cut) {
      wipe(flash);
      RecordStore store = store_on(flash);
      for (std::uint32_t k = 1; k <= history.saves; ++k) {
        const Payload old = pattern(k);
        CHECK_EQUAL(Status::ok, store.save(std::span(old).first(history.size)).status());
      }
      const std::size_t before = flash.steps();
      flash.cut_after(cut);
      const Status status = store.save(std::span(fresh).first(history.size)).status();
      flash.restore();
      const bool completed = status == Status::ok;
      if (completed) {
        steps_of_save = flash.steps() - before;
        UNSIGNED_LONGS_EQUAL(cut, steps_of_save);  // every earlier cut failed
        CHECK(loads(store, fresh, history.size));
        break;
      }
      ++cuts;
      CHECK_EQUAL(Status::timeout, status);
      if (history.saves == 0) {
        CHECK_EQUAL(Status::no_record, load_status(store));
      } else {
        CHECK(loads(store, pattern(static_cast<std::uint32_t>(history.saves)), history.size));
      }
      // Power back: the next save works over whatever the cut left.
      const Payload after = pattern(200);
      CHECK_EQUAL(Status::ok, store.save(std::span(after).first(history.size)).status());
      CHECK(loads(store, after, history.size));
    }
    // Two sectors erased, the payload and the header programmed byte by byte.
    UNSIGNED_LONGS_EQUAL(2 + history.size + RecordStore::kHeaderBytes, steps_of_save);
  }
  UNSIGNED_LONGS_EQUAL(2 * 5 + 1 + 1 + 177 + 177 + kCapacity + 5 * RecordStore::kHeaderBytes, cuts);
}

// Random sequences of saves of random sizes, each cut at a random step or not, repeated cuts
// on the same slot included: load always gives the last save that returned ok.
TEST(RecordStore, RandomCutsNeverLoseTheLastCommittedRecord) {
  static Flash flash;
  wipe(flash);
  RecordStore store = store_on(flash);
  auto random = wiper::test::Xorshift32::from_seed(20261217u);
  bool committed = false;
  Payload last{};
  std::size_t last_size = 0;
  for (std::uint32_t round = 0; round < 400; ++round) {
    const std::size_t size = 1 + random.below(kCapacity);
    const Payload p = pattern(1000 + round);
    const bool cut = random.below(3) != 0;
    if (cut) {
      flash.cut_after(random.below(static_cast<std::uint32_t>(size + 30)));
    }
    const Status status = store.save(std::span(p).first(size)).status();
    flash.restore();
    if (status == Status::ok) {
      committed = true;
      last = p;
      last_size = size;
    } else {
      CHECK_EQUAL(Status::timeout, status);
    }
    if (committed) {
      CHECK(loads(store, last, last_size));
    } else {
      CHECK_EQUAL(Status::no_record, load_status(store));
    }
  }
  CHECK(committed);
}

// STM32H7-like flash: 32-byte words, each programmed once. The header gets a word of its own
// (sharing one with the payload would program it twice), and the cut campaign still holds.
TEST(RecordStore, OnThirtyTwoByteFlashWordsTheHeaderHasAWordOfItsOwn) {
  using WordFlash = wiper::hal::mock::RamFlash<4, 256, 32>;
  static WordFlash flash;
  RecordStore store = RecordStore::create(flash, 0, kSlotBytes, kKind, kVersion).value();
  UNSIGNED_LONGS_EQUAL(32, store.payload_offset());
  UNSIGNED_LONGS_EQUAL(kSlotBytes - 32, store.capacity_bytes());
  const Payload old = pattern(1);
  const Payload fresh = pattern(2);
  constexpr std::size_t kSize = 100;
  for (std::size_t cut = 0;; ++cut) {
    CHECK_EQUAL(Status::ok, store.erase());
    CHECK_EQUAL(Status::ok, store.save(std::span(old).first(kSize)).status());
    flash.cut_after(cut);
    const Status status = store.save(std::span(fresh).first(kSize)).status();
    flash.restore();
    if (status == Status::ok) {
      UNSIGNED_LONGS_EQUAL(2 + kSize + RecordStore::kHeaderBytes, cut);
      CHECK(loads(store, fresh, kSize));
      break;
    }
    CHECK_EQUAL(Status::timeout, status);
    CHECK(loads(store, old, kSize));
  }
  // A program off a word boundary, or a second one into a programmed word, is refused.
  const std::array<std::byte, 4> bytes{};
  CHECK_EQUAL(Status::degenerate_input, flash.program(1000, bytes));
  CHECK_EQUAL(Status::not_erased, flash.program(store.payload_offset(), bytes));
}
