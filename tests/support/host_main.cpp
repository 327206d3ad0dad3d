// Entry point of every host unit-test executable (CppUTest, leak detection on).

#include <CppUTest/CommandLineTestRunner.h>

int main(int argc, char** argv) {
  // algo/ and hal/ must never allocate through Eigen: with EIGEN_RUNTIME_NO_MALLOC, any
  // allocation now trips eigen_assert, which fails the running test (host_assert.cpp).
  Eigen::internal::set_is_malloc_allowed(false);
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
