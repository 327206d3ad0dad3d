#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "algo/core/point2.hpp"
#include "algo/core/status.hpp"
#include "capacities.hpp"
#include "hal/byte_transport.hpp"
#include "hal/console.hpp"

namespace wiper::firmware {

/// One command line of the bench protocol (docs/commands.md): a verb and up to kMaxArguments
/// space-separated arguments, viewed in the reader's buffer (valid until its next line).
struct ConsoleCommand {
  static constexpr std::size_t kMaxArguments = firmware::kMaxArguments;
  std::string_view verb;
  std::array<std::string_view, kMaxArguments> arguments{};
  std::size_t count = 0;

  std::span<const std::string_view> args() const { return {arguments.data(), count}; }
};

/// Collects bytes from the command port into lines ('\n' ends one, '\r' is dropped) and splits
/// them. A line longer than the buffer is discarded whole and reported as over_capacity; more
/// arguments than kMaxArguments likewise.
class CommandReader {
 public:
  static constexpr std::size_t kMaxLineBytes = firmware::kMaxLineBytes;

  explicit CommandReader(hal::ByteTransport& port) : port_(port) {}

  /// ok and `out` filled when a whole non-empty line has arrived; empty_input when none has
  /// (yet); over_capacity for a line that was too long or had too many arguments.
  Status poll(ConsoleCommand& out);
  /// Bytes already taken from the port and not yet used (a poll() may finish a line from them).
  bool has_pending() const { return consumed_ < pending_; }

 private:
  hal::ByteTransport& port_;
  std::array<std::byte, 64> chunk_{};
  std::size_t pending_ = 0;
  std::size_t consumed_ = 0;
  std::array<char, kMaxLineBytes> line_{};
  std::size_t length_ = 0;
  bool overflowed_ = false;
};

/// Argument parsers: out_of_range / non_finite_input / malformed_input (not a number) and
/// `out` untouched on a bad argument.
Status parse_number(std::string_view text, float& out);
Status parse_unsigned(std::string_view text, std::uint32_t& out);
/// "x,y" in metres.
Status parse_point(std::string_view text, Point2<float>& out);
/// "x,y,z": a point or a direction in the arm's base frame.
Status parse_vector3(std::string_view text, Eigen::Vector3f& out);

/// Replies and events to the command port as text (hal::ConsoleStream formats onto it). A
/// port that cannot take a byte now drops it: the control loop never waits on the bench.
class PortConsole final : public hal::Console {
 public:
  explicit PortConsole(hal::ByteTransport& port) : port_(port) {}
  std::uint32_t dropped_bytes() const { return dropped_; }

 private:
  void do_write(const char* text, std::size_t length) override;
  void do_flush() override {}
  hal::ByteTransport& port_;
  std::uint32_t dropped_ = 0;
};

}  // namespace wiper::firmware
