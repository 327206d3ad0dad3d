// The board's records on a flash (firmware/records.hpp, docs/persistence.md): the stroke library
// survives a restart (a new Records on the same flash), a version-1 primitive record from the
// firmware before the library loads as the one stroke "stroke", a record of a later format is
// reported and never overwritten, and without storage the library lives in RAM.
#include "records.hpp"

#include <array>
#include <optional>
#include <string_view>

#include "hal/mock/ram_flash.hpp"
#include "hal/record_store.hpp"
#include "sample_stroke.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::Plan;
using wiper::firmware::Primitive;
using wiper::firmware::Records;
using namespace wiper::firmware::test;  // stroke(), same_stroke(), name()

// 256-byte sectors, 32-byte program units (the STM32H7's rule), as few as the layout needs: the
// library's slots 17 sectors each (4 068 bytes and the header), the plan's 11, the progress's
// and the settings' 1.
using Flash = wiper::hal::mock::RamFlash<2 * (17 + 11 + 1 + 1), 256, 32>;
Flash g_flash;
Primitive g_primitive;
Plan g_plan;
std::array<std::byte, wiper::firmware::kPrimitivePayloadMax> g_payload;

// The board after a restart: its records opened on the flash and loaded.
struct Restarted {
  Restarted() {
    CHECK_EQUAL(Status::ok, records.open(g_flash));
    loaded = records.load(g_primitive, g_plan);
  }
  std::string_view in_use() const {
    const auto* used = records.strokes().used();
    return used != nullptr ? used->name.view() : "-";
  }
  Records records;
  Records::Loaded loaded;
};

// In static storage, as on the board (a target test has no heap).
std::optional<Restarted> g_board;
std::optional<Records> g_unopened;

Restarted& restart() {
  g_board.reset();
  return g_board.emplace();
}

// Each test on the flash starts from it erased (a factory reset).
void erase_flash() {
  CHECK_EQUAL(Status::ok, restart().records.erase());
}

// What the firmware before the library wrote: a primitive record, kind 1 version 1, in slots of
// the primitive's own size at the flash's start.
void store_version1(const Primitive& p, std::uint16_t version = 1, std::size_t slot = 1280) {
  auto store = wiper::hal::RecordStore::create(g_flash, 0, slot, 1, version);
  CHECK_EQUAL(Status::ok, store.status());
  const auto n = wiper::firmware::encode(p, g_payload);
  CHECK_EQUAL(Status::ok, store->save(std::span(g_payload).first(*n)).status());
}

}  // namespace

TEST_GROUP(Records){};

TEST(Records, TheLibraryAndTheStrokeInUseSurviveARestart) {
  erase_flash();
  Restarted& first = restart();
  CHECK_EQUAL(Status::ok, first.loaded.library);
  CHECK(!first.loaded.primitive);
  UNSIGNED_LONGS_EQUAL(0, first.records.strokes().strokes.size());
  CHECK_EQUAL(Status::ok, first.records.put_stroke(name("wide"), stroke(0)));
  CHECK_EQUAL(Status::ok, first.records.put_stroke(name("small"), stroke(1, 9, 12)));
  CHECK_EQUAL(Status::ok, first.records.use_stroke(name("wide"), g_primitive));
  CHECK(same_stroke(stroke(0), g_primitive));
  CHECK_EQUAL(Status::no_record, first.records.use_stroke(name("tall"), g_primitive));
  CHECK_EQUAL(Status::no_record, first.records.forget_stroke(name("tall")));
  g_primitive = {};
  Restarted& board = restart();
  CHECK(board.loaded.primitive);
  UNSIGNED_LONGS_EQUAL(2, board.records.strokes().strokes.size());
  CHECK_TEXT(board.in_use() == "wide", "wide");
  CHECK(same_stroke(stroke(0), g_primitive));
  CHECK_EQUAL(Status::ok, board.records.forget_stroke(name("wide")));
  Restarted& after = restart();
  UNSIGNED_LONGS_EQUAL(1, after.records.strokes().strokes.size());
  CHECK_TEXT(after.in_use() == "-", "-");
  CHECK(!after.loaded.primitive);
}

TEST(Records, AVersion1PrimitiveLoadsAsTheStrokeInUseUntilTheLibraryIsSavedBesideIt) {
  erase_flash();
  store_version1(stroke(2, 7, 9));
  for (int boot = 0; boot < 2; ++boot) {  // loading writes nothing: the same again
    g_primitive = {};
    Restarted& board = restart();
    CHECK_EQUAL(Status::ok, board.loaded.library);
    CHECK(board.loaded.primitive);
    CHECK(same_stroke(stroke(2, 7, 9), g_primitive));
    UNSIGNED_LONGS_EQUAL(1, board.records.strokes().strokes.size());
    CHECK_TEXT(board.in_use() == "stroke", "stroke");
  }
  CHECK_EQUAL(Status::ok, restart().records.put_stroke(name("wide"), stroke(0)));
  Restarted& board = restart();
  UNSIGNED_LONGS_EQUAL(2, board.records.strokes().strokes.size());
  CHECK_TEXT(board.records.strokes().strokes[0].name.view() == "stroke", "stroke");
  CHECK_TEXT(board.in_use() == "wide", "wide");
  CHECK(same_stroke(stroke(0), g_primitive));
  // `erase` takes the old record with the library.
  CHECK_EQUAL(Status::ok, board.records.erase());
  Restarted& erased = restart();
  UNSIGNED_LONGS_EQUAL(0, erased.records.strokes().strokes.size());
  CHECK(!erased.loaded.primitive);
}

TEST(Records, ALibraryOfALaterFormatIsReportedAndNeverOverwritten) {
  erase_flash();
  store_version1(stroke(0), 3, 17 * 256);  // what a newer firmware's library would be
  Restarted& board = restart();
  CHECK_EQUAL(Status::incompatible_version, board.loaded.library);
  CHECK(!board.loaded.primitive);
  CHECK_EQUAL(Status::incompatible_version, board.records.put_stroke(name("wide"), stroke(1)));
  CHECK_EQUAL(Status::incompatible_version, restart().loaded.library);
}

TEST(Records, WithoutStorageTheLibraryLivesInRam) {
  Records* records = &g_unopened.emplace();
  CHECK(!records->available());
  CHECK_EQUAL(Status::ok, records->put_stroke(name("wide"), stroke(0)));
  CHECK_EQUAL(Status::ok, records->put_stroke(name("small"), stroke(1, 4, 5)));
  CHECK_EQUAL(Status::ok, records->use_stroke(name("wide"), g_primitive));
  CHECK(same_stroke(stroke(0), g_primitive));
  CHECK_EQUAL(Status::ok, records->forget_stroke(name("small")));
  UNSIGNED_LONGS_EQUAL(1, records->strokes().strokes.size());
  CHECK_EQUAL(Status::invalid_state, records->save(g_plan));
}
