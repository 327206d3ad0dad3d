// The stroke library's record (firmware/stroke_library.hpp, docs/persistence.md "Library"):
// four full strokes fit and round-trip, edits keep the others byte for byte, and a payload that
// is not what the board writes is refused with its cause.
#include "stroke_library.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "hal/little_endian.hpp"
#include "sample_stroke.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::kLibraryPayloadMax;
using wiper::firmware::Primitive;
using wiper::firmware::StrokeDirectory;
using wiper::firmware::StrokeLibrary;
using wiper::firmware::StrokeName;
using namespace wiper::firmware::test;  // stroke(), same_stroke(), name()

// The documented sizes, by hand: a primitive of 25 + 25 kernels (12 bytes each) and 48 hull
// vertices (8 bytes) after its 16-byte header, behind a 16-byte name; four behind 4 bytes.
constexpr std::size_t kFullPrimitiveBytes = 16 + 50 * 12 + 48 * 8;
constexpr std::size_t kFullLibraryBytes = 4 + 4 * (16 + kFullPrimitiveBytes);

std::array<std::byte, kLibraryPayloadMax> g_buffer;
std::array<std::byte, kLibraryPayloadMax> g_copy;
Primitive g_back;

// The name of the stroke in use, "-" for none.
std::string_view in_use(const StrokeLibrary& library) {
  const wiper::firmware::StrokeSummary* used = library.directory().used();
  return used != nullptr ? used->name.view() : "-";
}

// The library `library` holds in a second buffer, opened there.
Status reopen(const StrokeLibrary& library, StrokeLibrary& copy) {
  std::memcpy(g_copy.data(), library.payload().data(), library.payload().size());
  return copy.open(library.payload().size());
}

}  // namespace

TEST_GROUP(StrokeLibrary){};

TEST(StrokeLibrary, NamesAreShortLowerCaseWordsThatStartWithALetter) {
  for (const char* good : {"a", "wide", "circle_2", "left-edge", "abcdefghijklmno"}) {
    const auto parsed = StrokeName::parse(good);
    CHECK_TEXT(parsed.ok(), good);
    CHECK_TEXT(parsed->view() == std::string_view(good), good);
  }
  for (const char* bad : {"", "25", "2nd", "_x", "-", "Wide", "a b", "abcdefghijklmnop", "é"}) {
    CHECK_TEXT(StrokeName::parse(bad).status() == Status::malformed_input, bad);
  }
  CHECK_TEXT(StrokeName::fallback().view() == "stroke", "stroke");
}

TEST(StrokeLibrary, FourFullStrokesFitTheDocumentedLayoutAndRoundTrip) {
  StrokeLibrary library(g_buffer);
  UNSIGNED_LONGS_EQUAL(4, library.payload().size());  // count 0, none in use, reserved
  const char* names[] = {"wide", "narrow", "circle", "edge-2"};
  for (int i = 0; i < 4; ++i) {
    CHECK_EQUAL(Status::ok, library.put(name(names[i]), stroke(i)));
  }
  UNSIGNED_LONGS_EQUAL(kFullLibraryBytes, library.payload().size());
  UNSIGNED_LONGS_EQUAL(kFullLibraryBytes, kLibraryPayloadMax);  // no room is left unused
  // The header and the first name, read as docs/persistence.md lays them out.
  wiper::hal::LittleEndianReader r(library.payload());
  UNSIGNED_LONGS_EQUAL(4, r.u8());
  UNSIGNED_LONGS_EQUAL(3, r.u8());  // the last one learnt is in use
  UNSIGNED_LONGS_EQUAL(0, r.u16());
  UNSIGNED_LONGS_EQUAL(4, r.u8());  // the name's length, its letters, zeros to 15
  CHECK(std::memcmp(library.payload().data() + 5, "wide\0\0\0\0\0\0\0\0\0\0\0", 15) == 0);
  wiper::hal::LittleEndianReader first(library.payload(), 4 + 16);  // its primitive, version 1's
  UNSIGNED_LONGS_EQUAL(25, first.u8());
  UNSIGNED_LONGS_EQUAL(25, first.u8());
  UNSIGNED_LONGS_EQUAL(48, first.u16());
  DOUBLES_EQUAL(1.0, first.f32(), 0.0);

  StrokeLibrary copy(g_copy);
  CHECK_EQUAL(Status::ok, reopen(library, copy));
  const StrokeDirectory& d = copy.directory();
  UNSIGNED_LONGS_EQUAL(4, d.strokes.size());
  UNSIGNED_LONGS_EQUAL(3, d.in_use);
  for (std::size_t i = 0; i < 4; ++i) {
    const int seed = static_cast<int>(i);
    CHECK_TEXT(d.strokes[i].name.view() == std::string_view(names[i]), names[i]);
    DOUBLES_EQUAL(1.0 + 0.25 * seed, d.strokes[i].period_s, 0.0);
    UNSIGNED_LONGS_EQUAL(25, d.strokes[i].kernels);
    UNSIGNED_LONGS_EQUAL(48, d.strokes[i].hull);
    CHECK_EQUAL(Status::ok, copy.stroke(i, g_back));
    CHECK(same_stroke(stroke(seed), g_back));
  }
  CHECK_EQUAL(Status::out_of_range, copy.stroke(4, g_back));
}

TEST(StrokeLibrary, AFifthNameIsRefusedAndNothingChanges) {
  StrokeLibrary library(g_buffer);
  for (const char* n : {"a", "b", "c", "d"}) {
    CHECK_EQUAL(Status::ok, library.put(name(n), stroke(1, 3, 4)));
  }
  const std::size_t bytes = library.payload().size();
  std::memcpy(g_copy.data(), g_buffer.data(), bytes);
  CHECK_EQUAL(Status::over_capacity, library.put(name("e"), stroke(2, 3, 4)));
  UNSIGNED_LONGS_EQUAL(bytes, library.payload().size());
  CHECK(std::memcmp(g_copy.data(), g_buffer.data(), bytes) == 0);
  UNSIGNED_LONGS_EQUAL(4, library.directory().strokes.size());
  UNSIGNED_LONGS_EQUAL(3, library.directory().in_use);
  // A name it holds is replaced in place, even when full.
  CHECK_EQUAL(Status::ok, library.put(name("b"), stroke(2, 3, 4)));
  UNSIGNED_LONGS_EQUAL(1, library.directory().in_use);
  // A stroke the record could not load back (a period beyond 60 s) is not stored.
  Primitive slow = stroke(0, 3, 4);
  slow.period_s = 61.0f;
  std::memcpy(g_copy.data(), g_buffer.data(), bytes);
  CHECK_EQUAL(Status::out_of_range, library.put(name("a"), slow));
  CHECK(std::memcmp(g_copy.data(), g_buffer.data(), bytes) == 0);
  // A buffer that cannot hold one full stroke refuses it.
  std::array<std::byte, 600> small{};
  StrokeLibrary cramped(small);
  CHECK_EQUAL(Status::over_capacity, cramped.put(name("a"), stroke(0)));
  UNSIGNED_LONGS_EQUAL(0, cramped.directory().strokes.size());
}

TEST(StrokeLibrary, ReplacingUsingAndForgettingKeepTheOtherStrokes) {
  StrokeLibrary library(g_buffer);
  CHECK_EQUAL(Status::ok, library.put(name("wide"), stroke(0)));
  CHECK_EQUAL(Status::ok, library.put(name("small"), stroke(1, 5, 6)));
  CHECK_EQUAL(Status::ok, library.put(name("last"), stroke(2, 7, 8)));
  // `wide` learnt again, smaller: the strokes after it move up, in order.
  CHECK_EQUAL(Status::ok, library.put(name("wide"), stroke(3, 4, 5)));
  UNSIGNED_LONGS_EQUAL(
      4 + 3 * 16 + (16 + 8 * 12 + 5 * 8) + (16 + 10 * 12 + 6 * 8) + (16 + 14 * 12 + 8 * 8),
      library.payload().size());
  UNSIGNED_LONGS_EQUAL(0, library.directory().in_use);
  CHECK_EQUAL(Status::ok, library.stroke(2, g_back));
  CHECK(same_stroke(stroke(2, 7, 8), g_back));
  CHECK_EQUAL(Status::ok, library.use(2));
  UNSIGNED_LONGS_EQUAL(2, library.directory().in_use);
  // Forgetting one before the one in use keeps that in use; forgetting it leaves none.
  CHECK_EQUAL(Status::ok, library.forget(0));
  UNSIGNED_LONGS_EQUAL(2, library.directory().strokes.size());
  UNSIGNED_LONGS_EQUAL(1, library.directory().in_use);
  CHECK_TEXT(in_use(library) == "last", "last");
  CHECK_EQUAL(Status::ok, library.forget(1));
  CHECK_TEXT(in_use(library) == "-", "-");
  CHECK_EQUAL(Status::ok, library.stroke(0, g_back));
  CHECK(same_stroke(stroke(1, 5, 6), g_back));
  CHECK_EQUAL(Status::out_of_range, library.use(1));
  CHECK_EQUAL(Status::out_of_range, library.forget(1));
  CHECK_EQUAL(Status::ok, library.forget(0));
  UNSIGNED_LONGS_EQUAL(4, library.payload().size());
}

TEST(StrokeLibrary, APayloadThatIsNotTheBoardsIsRefusedWithItsCause) {
  StrokeLibrary library(g_buffer);
  CHECK_EQUAL(Status::ok, library.put(name("wide"), stroke(0, 3, 4)));
  CHECK_EQUAL(Status::ok, library.put(name("tall"), stroke(1, 3, 4)));
  const std::size_t n = library.payload().size();
  const std::size_t second = 4 + 16 + (16 + 6 * 12 + 4 * 8);  // where "tall" begins
  UNSIGNED_LONGS_EQUAL(second + 16 + 16 + 6 * 12 + 4 * 8, n);
  // (A library made on a buffer starts empty there: the bytes to open go in after it.)
  auto refused = [&](std::size_t at, std::uint8_t value, std::size_t bytes, Status expected) {
    StrokeLibrary copy(g_copy);
    std::memcpy(g_copy.data(), g_buffer.data(), n);
    g_copy[at] = std::byte{value};
    CHECK_EQUAL(expected, copy.open(bytes));
    UNSIGNED_LONGS_EQUAL(0, copy.directory().strokes.size());  // left empty
    CHECK(copy.directory().used() == nullptr);
  };
  refused(0, 5, n, Status::over_capacity);                       // five strokes
  refused(0, 3, n, Status::corrupt_record);                      // three, two there
  refused(1, 2, n, Status::out_of_range);                        // the third in use
  refused(2, 1, n, Status::corrupt_record);                      // reserved
  refused(4, 0, n, Status::corrupt_record);                      // an empty name
  refused(4, 16, n, Status::corrupt_record);                     // a name too long
  refused(5, 'W', n, Status::corrupt_record);                    // not a name's letter
  refused(12, 'x', n, Status::corrupt_record);                   // padding
  refused(1, 1, n - 1, Status::corrupt_record);                  // cut short
  refused(1, 1, 3, Status::corrupt_record);                      // not even a header
  refused(1, 1, n + 1, Status::corrupt_record);                  // a byte after the last stroke
  refused(1, 1, kLibraryPayloadMax + 1, Status::over_capacity);  // beyond the buffer
  refused(4 + 16 + 4 + 3, 0xFF, n, Status::non_finite_input);    // the first's period: -inf
  // A name twice: `use` could not tell them apart.
  StrokeLibrary twice(g_copy);
  std::memcpy(g_copy.data(), g_buffer.data(), n);
  std::memcpy(g_copy.data() + second + 1, "wide", 4);
  CHECK_EQUAL(Status::corrupt_record, twice.open(n));
  // The payload as it was opens, and gives the same directory.
  StrokeLibrary copy(g_copy);
  CHECK_EQUAL(Status::ok, reopen(library, copy));
  CHECK_TEXT(copy.directory().strokes[1].name.view() == "tall", "tall");
  UNSIGNED_LONGS_EQUAL(1, copy.directory().in_use);
}
