#include "self_check.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string_view>

#include "hal/console_stream.hpp"

namespace wiper::firmware {
namespace {

// Statics whose values prove Reset_Handler's work: .data copied, .bss zeroed, constructors run.
volatile std::uint32_t g_data_word = 0x5EED1234u;
volatile std::uint32_t g_bss_word;
struct ConstructedAtStartup {
  ConstructedAtStartup() : marker(0xC0FFEEu) {}
  volatile std::uint32_t marker;
};
ConstructedAtStartup g_constructed;

bool report(hal::ConsoleStream& out, std::string_view name, bool passed) {
  out << "  " << name << (passed ? ": ok\n" : ": FAILED\n");
  return passed;
}

bool check_statics(hal::ConsoleStream& out) {
  return report(
      out, "static init (.data, .bss, constructors)",
      g_data_word == 0x5EED1234u && g_bss_word == 0u && g_constructed.marker == 0xC0FFEEu);
}

// Waits for `count` ticks, giving up after a bounded number of polls (a stopped timer must
// fail the check, not hang it).
bool check_ticks(hal::ConsoleStream& out, hal::TickSource& ticks) {
  constexpr std::uint32_t kTicksToSee = 10;
  constexpr std::uint32_t kPollLimit = 50'000'000;
  const std::uint32_t start = ticks.now();
  std::uint32_t polls = 0;
  while (hal::ticks_between(start, ticks.now()) < kTicksToSee && polls < kPollLimit) {
    ++polls;
  }
  const std::uint32_t seen = hal::ticks_between(start, ticks.now());
  out << "  control tick: " << ticks.rate_hz() << " Hz, " << seen << " ticks seen\n";
  return report(out, "control tick", ticks.rate_hz() == 1000 && seen >= kTicksToSee);
}

// A 3x3 system with a known exact solution, in float (the FPU on M4F/M7, software on M3).
bool check_linear_algebra(hal::ConsoleStream& out) {
  Eigen::Matrix3f a;
  a << 4.0f, -2.0f, 1.0f, -2.0f, 4.0f, -2.0f, 1.0f, -2.0f, 4.0f;
  const Eigen::Vector3f expected(1.0f, -2.0f, 3.0f);
  const Eigen::Vector3f b = a * expected;
  const Eigen::Vector3f solved = a.ldlt().solve(b);
  const float error = (solved - expected).cwiseAbs().maxCoeff();
  out << "  Eigen LDLT 3x3: max error " << hal::Decimal{static_cast<double>(error), 3} << '\n';
  return report(out, "linear algebra", std::isfinite(error) && error < 1e-5f);
}

// The serial port is the joint bus: it gets the line's idle fill, frame delimiters alone, which
// every receiver of the bus drops (docs/bus-protocol.md). A line of text there, as before, was
// a run of bytes the joints had to decode and refuse at every boot.
bool check_serial(hal::ConsoleStream& out, hal::ByteTransport& serial) {
  static constexpr std::array<std::byte, 8> kIdleFill{};
  std::size_t sent = 0;
  for (std::uint32_t attempt = 0; attempt < 1'000'000 && sent < kIdleFill.size(); ++attempt) {
    sent += serial.write(std::span(kIdleFill).subspan(sent));
  }
  return report(out, "serial port", sent == kIdleFill.size());
}

}  // namespace

bool run_self_check(hal::Console& console, hal::TickSource& ticks, hal::ByteTransport& serial) {
  hal::ConsoleStream out(console);
  out << "self-check:\n";
  bool passed = true;
  passed = check_statics(out) && passed;
  passed = check_ticks(out, ticks) && passed;
  passed = check_linear_algebra(out) && passed;
  passed = check_serial(out, serial) && passed;
  out << (passed ? "self-check passed\n" : "self-check FAILED\n");
  return passed;
}

}  // namespace wiper::firmware
