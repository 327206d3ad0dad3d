#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"
#include "hal/mock/chaos_transport.hpp"
#include "hal/mock/frame_pipe.hpp"

namespace wiper::tools {

/// arm_sim's chaos on the frames it receives (the board's commands): each frame from `inner`
/// goes through a seeded hal::mock::ChaosTransport (drop, burst loss, duplicate, reorder,
/// delay, bit flips, truncation) before the arm takes it; what the arm sends passes through.
/// The chaos on what the arm sends is a ChaosTransport around this one.
class InboundChaos final : public hal::bus::FrameTransport {
 public:
  InboundChaos(hal::bus::FrameTransport& inner, const hal::mock::ChaosOptions& options)
      : inner_(inner), chaos_(pipe_.first(), options) {}

  void set_options(const hal::mock::ChaosOptions& options) { chaos_.set_options(options); }
  const hal::mock::ChaosCounters& counters() const { return chaos_.counters(); }
  /// Whether a frame came in from the board since the last call (whatever the chaos did to it).
  bool take_arrived() {
    const bool arrived = arrived_;
    arrived_ = false;
    return arrived;
  }

 private:
  bool do_send(std::span<const std::byte> frame) override { return inner_.send(frame); }
  std::size_t do_receive(std::span<std::byte> buffer) override {
    std::array<std::byte, hal::bus::kMaxFrameBytes> frame{};
    for (std::size_t n; (n = inner_.receive(frame)) > 0;) {
      arrived_ = true;
      (void)chaos_.send(std::span<const std::byte>(frame.data(), n));
    }
    return pipe_.second().receive(buffer);
  }

  hal::bus::FrameTransport& inner_;
  hal::mock::FramePipe<16> pipe_;
  hal::mock::ChaosTransport chaos_;
  bool arrived_ = false;
};

/// Chaos options from text: `off`, or comma-separated `NAME=VALUE` with NAME one of drop,
/// burst, duplicate, reorder, delay, flip, truncate (per mille of frames, 0–1000) and
/// burst_length, delay_frames, flip_bits (1–100). Throws InputError naming what it cannot use.
hal::mock::ChaosOptions parse_chaos(const std::string& text, std::uint32_t seed);

/// The counters as a JSON object, for arm_sim's summary.
nlohmann::json chaos_counters_json(const hal::mock::ChaosCounters& counters);

}  // namespace wiper::tools
