// Entry point of every host unit-test executable (CppUTest, leak detection on).
//
// `--except SUBSTRING` (repeatable) runs every test whose name contains none of the substrings.
// CppUTest's own `-xn` cannot: its name filters are alternatives, so `-xn A -xn B` runs a test
// named A (it does not contain B). Here the tests kept are passed on as strict names instead.

#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/TestRegistry.h>
#include <CppUTest/Utest.h>

#include <string>
#include <vector>

namespace {

bool contains_any(const std::string& name, const std::vector<std::string>& substrings) {
  for (const std::string& substring : substrings) {
    if (name.find(substring) != std::string::npos)
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  // algo/ and hal/ must never allocate through Eigen: with EIGEN_RUNTIME_NO_MALLOC, any
  // allocation now trips eigen_assert, which fails the running test (host_assert.cpp).
  Eigen::internal::set_is_malloc_allowed(false);

  std::vector<std::string> excepted;
  std::vector<std::string> arguments;
  for (int i = 0; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--except" && i + 1 < argc) {
      excepted.emplace_back(argv[++i]);
    } else {
      arguments.push_back(argument);
    }
  }
  if (excepted.empty())
    return CommandLineTestRunner::RunAllTests(argc, argv);

  std::size_t kept = 0;
  for (UtestShell* test = TestRegistry::getCurrentRegistry()->getFirstTest(); test != nullptr;
       test = test->getNext()) {
    const std::string name = test->getName().asCharString();
    if (!contains_any(name, excepted)) {
      arguments.emplace_back("-sn");
      arguments.push_back(name);
      ++kept;
    }
  }
  if (kept == 0) {
    return 0;  // every test is excepted: nothing left to run
  }
  std::vector<const char*> pointers;
  for (const std::string& argument : arguments)
    pointers.push_back(argument.c_str());
  return CommandLineTestRunner::RunAllTests(static_cast<int>(pointers.size()), pointers.data());
}
