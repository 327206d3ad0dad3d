// Entry point of every on-target test image.

#include "board/board.hpp"
#include "target_test.hpp"

int main() {
  wiper::board::init();
  return wiper::test::run_all_tests(wiper::board::console());
}
