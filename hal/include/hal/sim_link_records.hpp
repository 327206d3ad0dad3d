#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "hal/little_endian.hpp"

namespace wiper::hal {

/// What a record of the emulator's simulation link carries (docs/firmware.md, "The simulation
/// link"): the joint-torque bus's bytes, or the command port's.
enum class SimChannel : std::uint8_t {
  bus = 0x42,       ///< 'B': to the arm a command's bytes, back its answer (one per command)
  commands = 0x43,  ///< 'C': to the arm the command port's output, back the bench's input
};

/// A record's header: the channel, then the payload's length as a little-endian u16.
inline constexpr std::size_t kSimRecordHeaderBytes = 3;

/// Writes the header of a record of `length` payload bytes (at most 65 535) at `out`.
inline void put_sim_record_header(SimChannel channel, std::size_t length,
                                  std::span<std::byte, kSimRecordHeaderBytes> out) {
  LittleEndianWriter header(out);
  header.u8(static_cast<std::uint8_t>(channel));
  header.u16(static_cast<std::uint16_t>(length));
}

/// One record as SimRecordReader gives it: the payload stays valid until the next space().
struct SimRecord {
  SimChannel channel = SimChannel::bus;
  std::span<const std::byte> payload;
};

/// Records out of a stream that may cut them anywhere (a FIFO read returns what has arrived):
/// read into space(), say how much with filled(), then take each whole record with next().
/// A record that could never fit (longer than Capacity less the header) or of another channel
/// means the two ends do not speak the same link: broken() latches and next() gives nothing.
template <std::size_t Capacity>
class SimRecordReader {
  static_assert(Capacity > kSimRecordHeaderBytes);

 public:
  /// Where the next read goes: the bytes of a record cut short are moved to the front first.
  std::span<std::byte> space() {
    if (next_ > 0) {
      std::memmove(buffer_.data(), buffer_.data() + next_, filled_ - next_);
      filled_ -= next_;
      next_ = 0;
    }
    return std::span<std::byte>(buffer_.data() + filled_, Capacity - filled_);
  }
  void filled(std::size_t count) {
    filled_ += count < Capacity - filled_ ? count : Capacity - filled_;
  }

  /// The next whole record; false when the rest is a record cut short (or the link broke).
  bool next(SimRecord& out) {
    if (broken_ || filled_ - next_ < kSimRecordHeaderBytes) {
      return false;
    }
    const std::byte* const at = buffer_.data() + next_;
    const auto channel = static_cast<std::uint8_t>(at[0]);
    const std::size_t length = static_cast<std::size_t>(at[1]) | static_cast<std::size_t>(at[2])
                                                                     << 8;
    if ((channel != static_cast<std::uint8_t>(SimChannel::bus) &&
         channel != static_cast<std::uint8_t>(SimChannel::commands)) ||
        length > Capacity - kSimRecordHeaderBytes) {
      broken_ = true;
      return false;
    }
    if (filled_ - next_ < kSimRecordHeaderBytes + length) {
      return false;
    }
    out.channel = static_cast<SimChannel>(channel);
    out.payload = std::span<const std::byte>(at + kSimRecordHeaderBytes, length);
    next_ += kSimRecordHeaderBytes + length;
    return true;
  }

  bool broken() const { return broken_; }

 private:
  std::array<std::byte, Capacity> buffer_{};
  std::size_t filled_ = 0;
  std::size_t next_ = 0;
  bool broken_ = false;
};

}  // namespace wiper::hal
