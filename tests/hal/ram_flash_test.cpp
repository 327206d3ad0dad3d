#include "hal/mock/ram_flash.hpp"

#include <array>

#include "unit_test.hpp"

namespace {

using Flash = wiper::hal::mock::RamFlash<4, 256>;

}  // namespace

TEST_GROUP(RamFlash){};

TEST(RamFlash, FollowsNorRules) {
  static Flash flash;
  UNSIGNED_LONGS_EQUAL(1024, flash.size_bytes());
  std::array<std::byte, 4> word{std::byte{0x12}, std::byte{0x34}, std::byte{0xFF}, std::byte{0x00}};
  std::array<std::byte, 4> back{};
  CHECK_EQUAL(wiper::Status::ok, flash.read(300, back));
  CHECK(back[0] == std::byte{0xFF});  // erased
  CHECK_EQUAL(wiper::Status::ok, flash.program(300, word));
  CHECK_EQUAL(wiper::Status::ok, flash.read(300, back));
  CHECK(back == word);
  // Setting a cleared bit needs an erase first.
  const std::array<std::byte, 1> ones{std::byte{0xFF}};
  CHECK_EQUAL(wiper::Status::not_erased, flash.program(303, ones));
  CHECK_EQUAL(wiper::Status::ok, flash.erase_sector(300));
  CHECK_EQUAL(wiper::Status::ok, flash.read(300, back));
  CHECK(back[0] == std::byte{0xFF} && back[3] == std::byte{0xFF});
  CHECK_EQUAL(wiper::Status::out_of_range, flash.read(1022, back));
  CHECK_EQUAL(wiper::Status::out_of_range, flash.erase_sector(1024));
}

TEST(RamFlash, APowerCutLeavesTheWriteHalfDoneAndRefusesTheRest) {
  static Flash flash;
  const std::array<std::byte, 8> data{std::byte{1}, std::byte{2}, std::byte{3}, std::byte{4},
                                      std::byte{5}, std::byte{6}, std::byte{7}, std::byte{8}};
  flash.cut_after(3);
  CHECK_EQUAL(wiper::Status::timeout, flash.program(0, data));
  CHECK(!flash.powered());
  std::array<std::byte, 8> back{};
  CHECK_EQUAL(wiper::Status::ok, flash.read(0, back));
  CHECK(back[2] == std::byte{3} && back[3] == std::byte{0xFF});
  CHECK_EQUAL(wiper::Status::timeout, flash.erase_sector(512));
  flash.restore();
  flash.cut_after(0);
  CHECK_EQUAL(wiper::Status::timeout, flash.erase_sector(0));  // cut mid-erase: garbage
  flash.restore();
  CHECK_EQUAL(wiper::Status::ok, flash.read(0, back));
  CHECK(back[0] == std::byte{0x00} && back[7] == std::byte{0x00});
}
