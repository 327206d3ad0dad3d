#include "boot_count.hpp"

#include <array>

#include "unit_test.hpp"

TEST_GROUP(BootCount){};

TEST(BootCount, CountsWarmResetsFromOneAndStartsAgainOnMemoryItDidNotWrite) {
  std::array<std::byte, wiper::firmware::kBootCountBytes> memory{};  // power-on zeros
  CHECK_EQUAL(1u, wiper::firmware::count_boot(memory));
  CHECK_EQUAL(2u, wiper::firmware::count_boot(memory));
  CHECK_EQUAL(3u, wiper::firmware::count_boot(memory));
  memory[5] ^= std::byte{0x10};  // a bit of the count lost: not trusted, a power-on
  CHECK_EQUAL(1u, wiper::firmware::count_boot(memory));
  CHECK_EQUAL(2u, wiper::firmware::count_boot(memory));
  memory.fill(std::byte{0xFF});
  CHECK_EQUAL(1u, wiper::firmware::count_boot(memory));
  // No retained RAM: every boot is the first.
  CHECK_EQUAL(1u, wiper::firmware::count_boot(std::span<std::byte>(memory).first(11)));
  CHECK_EQUAL(1u, wiper::firmware::count_boot(std::span<std::byte>(memory).first(11)));
}
