// Proves the host test runner's two guards fire: CppUTest's leak detector, and Eigen's
// run-time no-malloc check routed to a test failure. Both tests must fail (see CMakeLists).

#include <Eigen/Dense>

#include "unit_test.hpp"

TEST_GROUP(HostGuards){};

TEST(HostGuards, LeakIsReported) {
  int* leaked = new int(42);
  CHECK(*leaked == 42);
}

TEST(HostGuards, EigenHeapAllocationFailsTheTest) {
  Eigen::MatrixXd dynamic(4, 4);  // a dynamic-size matrix allocates
  dynamic.setIdentity();
  CHECK(dynamic.trace() == 4.0);
}
