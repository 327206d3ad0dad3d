#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "algo/core/xorshift.hpp"
#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"

namespace wiper::hal::mock {

/// What the chaos decorator does to the frames it sends, each a chance in a thousand per frame
/// (seeded: the same seed, the same faults).
struct ChaosOptions {
  std::uint32_t seed = 1;
  std::uint16_t drop_per_mille = 0;   ///< lose the frame
  std::uint16_t burst_per_mille = 0;  ///< lose this and the next burst_length − 1 frames
  std::uint16_t burst_length = 5;
  std::uint16_t duplicate_per_mille = 0;  ///< send it twice
  std::uint16_t reorder_per_mille = 0;    ///< send it after the next frame
  std::uint16_t delay_per_mille = 0;      ///< send it delay_frames frames later
  std::uint16_t delay_frames = 3;
  std::uint16_t flip_per_mille = 0;  ///< flip 1 … flip_bits random bits
  std::uint16_t flip_bits = 1;
  std::uint16_t truncate_per_mille = 0;  ///< cut 1 … 8 bytes off its end
  std::uint16_t replay_per_mille = 0;    ///< also send the frame kept by keep_for_replay()
};

struct ChaosCounters {
  std::uint32_t sent = 0;
  std::uint32_t dropped = 0;
  std::uint32_t duplicated = 0;
  std::uint32_t reordered = 0;
  std::uint32_t delayed = 0;
  std::uint32_t flipped = 0;
  std::uint32_t truncated = 0;
  std::uint32_t replayed = 0;
};

/// A bus::FrameTransport decorator that damages what it sends (drop, burst loss, duplicate,
/// reorder, delay, bit flips, truncation, replay of an old frame — from an earlier session if
/// one was kept then) and passes what it receives through unchanged.
class ChaosTransport final : public bus::FrameTransport {
 public:
  ChaosTransport(bus::FrameTransport& inner, const ChaosOptions& options)
      : inner_(inner), options_(options), random_(Xorshift32::from_seed(options.seed)) {}

  /// Keeps a copy of `frame` to replay later (e.g. a frame of the current session, replayed
  /// after a reconnect as a stale-session attack).
  void keep_for_replay(std::span<const std::byte> frame) {
    replay_size_ = frame.size() <= bus::kMaxFrameBytes ? frame.size() : 0;
    std::memcpy(replay_.data(), frame.data(), replay_size_);
  }

  /// Changes what happens to the frames from now on (a cable cut mid-run: drop 1000 ‰).
  void set_options(const ChaosOptions& options) { options_ = options; }

  const ChaosCounters& counters() const { return counters_; }

 private:
  static constexpr std::size_t kHeld = 8;

  bool chance(std::uint16_t per_mille) { return per_mille > 0 && random_.below(1000) < per_mille; }

  bool do_send(std::span<const std::byte> frame) override {
    if (frame.size() > bus::kMaxFrameBytes) {
      return false;
    }
    std::array<std::byte, bus::kMaxFrameBytes> copy{};
    std::memcpy(copy.data(), frame.data(), frame.size());
    std::size_t size = frame.size();
    bool lost = false;
    if (burst_left_ > 0) {
      --burst_left_;
      lost = true;
    } else if (chance(options_.burst_per_mille)) {
      burst_left_ = options_.burst_length > 0 ? options_.burst_length - 1 : 0;
      lost = true;
    } else if (chance(options_.drop_per_mille)) {
      lost = true;
    }
    if (chance(options_.flip_per_mille) && size > 0) {
      const std::uint32_t flips =
          1 + random_.below(options_.flip_bits > 0 ? options_.flip_bits : 1);
      for (std::uint32_t k = 0; k < flips; ++k) {
        const std::uint32_t bit = random_.below(static_cast<std::uint32_t>(8 * size));
        copy[bit / 8] ^= std::byte{static_cast<unsigned char>(1u << (bit % 8))};
      }
      ++counters_.flipped;
    }
    if (chance(options_.truncate_per_mille) && size > 8) {
      size -= 1 + random_.below(8);
      ++counters_.truncated;
    }
    std::uint16_t hold = 0;
    if (chance(options_.reorder_per_mille)) {
      hold = 1;
      ++counters_.reordered;
    } else if (chance(options_.delay_per_mille)) {
      hold = options_.delay_frames;
      ++counters_.delayed;
    }
    const bool duplicate = chance(options_.duplicate_per_mille);
    const bool replay = replay_size_ > 0 && chance(options_.replay_per_mille);
    // Frames held back before this one move one send closer; those due go out after it.
    if (lost) {
      ++counters_.dropped;
    } else if (hold > 0 && hold_(copy, size, hold)) {
      // held: goes out later
    } else {
      forward(copy.data(), size);
      if (duplicate) {
        forward(copy.data(), size);
        ++counters_.duplicated;
      }
    }
    release_due();
    if (replay) {
      forward(replay_.data(), replay_size_);
      ++counters_.replayed;
    }
    return true;
  }

  std::size_t do_receive(std::span<std::byte> buffer) override { return inner_.receive(buffer); }

  void forward(const std::byte* data, std::size_t size) {
    if (inner_.send(std::span<const std::byte>(data, size))) {
      ++counters_.sent;
    }
  }

  bool hold_(const std::array<std::byte, bus::kMaxFrameBytes>& frame, std::size_t size,
             std::uint16_t sends) {
    for (Held& h : held_) {
      if (h.remaining == 0) {
        h.frame = frame;
        h.size = size;
        h.remaining = static_cast<std::uint16_t>(sends + 1);  // counted down right after
        return true;
      }
    }
    return false;  // no room: sent now
  }

  void release_due() {
    for (Held& h : held_) {
      if (h.remaining > 0 && --h.remaining == 0) {
        forward(h.frame.data(), h.size);
      }
    }
  }

  struct Held {
    std::array<std::byte, bus::kMaxFrameBytes> frame{};
    std::size_t size = 0;
    std::uint16_t remaining = 0;
  };

  bus::FrameTransport& inner_;
  ChaosOptions options_;
  Xorshift32 random_;
  std::uint16_t burst_left_ = 0;
  std::array<Held, kHeld> held_{};
  std::array<std::byte, bus::kMaxFrameBytes> replay_{};
  std::size_t replay_size_ = 0;
  ChaosCounters counters_{};
};

}  // namespace wiper::hal::mock
