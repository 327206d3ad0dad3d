#include "target_test.hpp"

#include "board/board.hpp"

namespace wiper::test {
namespace {

struct RunState {
  TestCase* first = nullptr;
  TestCase* last = nullptr;
  hal::Console* console = nullptr;
  hal::ConsoleStream* out = nullptr;
  const TestCase* current = nullptr;
  bool current_failed = false;
  std::uint32_t checks = 0;
};

RunState& state() {
  static RunState run_state;  // constant-initialised: safe to use from static constructors
  return run_state;
}

}  // namespace

Registration::Registration(TestCase& test) {
  RunState& s = state();
  if (s.last == nullptr) {
    s.first = &test;
  } else {
    s.last->next = &test;
  }
  s.last = &test;
}

void count_check() {
  ++state().checks;
}

bool current_test_failed() {
  return state().current_failed;
}

hal::ConsoleStream& begin_failure(const char* file, int line) {
  RunState& s = state();
  s.current_failed = true;
  *s.out << "FAIL " << s.current->group << '.' << s.current->name << "\n    " << file << ':' << line
         << ": ";
  return *s.out;
}

void end_failure() {
  state().console->write("\n");
}

bool doubles_equal(double expected, double actual, double tolerance) {
  // Same rules as CppUTest's doubles_equal: NaN never matches; equal infinities do.
  if (std::isnan(expected) || std::isnan(actual) || std::isnan(tolerance)) {
    return false;
  }
  if (std::isinf(expected) && std::isinf(actual)) {
    return (expected > 0) == (actual > 0);
  }
  return std::fabs(expected - actual) <= tolerance;
}

bool strings_equal(const char* expected, const char* actual) {
  if (expected == nullptr || actual == nullptr) {
    return expected == actual;
  }
  return std::string_view(expected) == std::string_view(actual);
}

int run_all_tests(hal::Console& console) {
  RunState& s = state();
  hal::ConsoleStream out(console);
  s.console = &console;
  s.out = &out;
  std::uint32_t passed = 0;
  std::uint32_t failed = 0;
  for (TestCase* test = s.first; test != nullptr; test = test->next) {
    s.current = test;
    s.current_failed = false;
    test->run();
    if (s.current_failed) {
      ++failed;
    } else {
      ++passed;
      out << "ok   " << test->group << '.' << test->name << '\n';
    }
  }
  const board::StackUsage stack = board::stack_usage();
  out << (passed + failed) << " tests, " << s.checks << " checks on " << board::info().name
      << ", stack high-water " << stack.used_bytes << " of " << stack.size_bytes << " bytes\n";
  out << passed << " passed, " << failed << " failed\n";
  console.flush();
  return failed > 99 ? 99 : static_cast<int>(failed);
}

}  // namespace wiper::test
