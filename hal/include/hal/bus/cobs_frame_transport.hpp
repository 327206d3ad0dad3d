#pragma once

#include <array>
#include <cstdint>

#include "hal/bus/cobs.hpp"
#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"
#include "hal/byte_transport.hpp"

namespace wiper::hal::bus {

/// Frames over a byte stream (the UART): each frame COBS-encoded and ended by a 0x00, so the
/// receiver finds the next frame after any damage by waiting for the next zero.
class CobsFrameTransport final : public FrameTransport {
 public:
  static constexpr std::size_t kEncodedBytes = cobs_max_encoded_size(kMaxFrameBytes) + 1;

  struct Counters {
    std::uint32_t frames_sent = 0;
    std::uint32_t frames_received = 0;
    std::uint32_t send_overflow = 0;  ///< the stream took only part of a frame
    std::uint32_t bad_stuffing = 0;   ///< a delimited run that is not valid COBS
    std::uint32_t overrun = 0;        ///< a run longer than any frame, dropped to the next 0x00
  };

  /// `write_spins`: how many more times to offer the rest of a frame to a stream that took
  /// only part of it (a UART without a transmit queue takes what its FIFO holds); 0 = never.
  explicit CobsFrameTransport(ByteTransport& stream, std::uint32_t write_spins = 0)
      : stream_(stream), write_spins_(write_spins) {}

  const Counters& counters() const { return counters_; }

 private:
  bool do_send(std::span<const std::byte> frame) override;
  std::size_t do_receive(std::span<std::byte> buffer) override;
  // The frame a delimited run decodes to, into `buffer`; 0 (counted) if it is not one.
  std::size_t decoded(std::span<const std::byte> run, std::span<std::byte> buffer);

  ByteTransport& stream_;
  std::uint32_t write_spins_ = 0;
  std::array<std::byte, kEncodedBytes> out_{};
  std::array<std::byte, kEncodedBytes> in_{};  // a run that came over several reads, encoded
  std::size_t run_ = 0;                        // its bytes so far
  // Bytes read from the stream in one call and not yet looked at: reads go by the chunk, not
  // by the byte (a call through the transport's layers per byte cost the tick ~100
  // instructions a byte); what follows a frame's delimiter waits here for the next receive.
  std::array<std::byte, kEncodedBytes> chunk_{};
  std::size_t chunk_next_ = 0;
  std::size_t chunk_filled_ = 0;
  bool discarding_ = false;  // after an overrun, until the next delimiter
  Counters counters_{};
};

}  // namespace wiper::hal::bus
