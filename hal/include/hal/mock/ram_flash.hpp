#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "hal/flash_storage.hpp"

namespace wiper::hal::mock {

/// FlashStorage in RAM for tests, with NOR rules and power cuts: cut_after(n) lets the next n
/// byte programs (or sector erases, each counting as one step) happen and loses power before
/// the one after, which then half-happens — a program leaves its first bytes, an erase leaves
/// its sector garbage (0x00) — and every later write fails with timeout until restore().
template <std::size_t Sectors, std::size_t SectorBytes>
class RamFlash final : public FlashStorage {
 public:
  RamFlash() { bytes_.fill(std::byte{0xFF}); }

  void cut_after(std::size_t steps) { steps_left_ = steps; }
  void restore() {
    steps_left_ = kNoCut;
    powered_ = true;
  }
  bool powered() const { return powered_; }
  std::size_t steps() const { return steps_; }  ///< write steps taken so far

 private:
  static constexpr std::size_t kNoCut = std::numeric_limits<std::size_t>::max();

  bool step() {
    if (!powered_) {
      return false;
    }
    if (steps_left_ != kNoCut) {
      if (steps_left_ == 0) {
        powered_ = false;
        return false;
      }
      --steps_left_;
    }
    ++steps_;
    return true;
  }

  std::size_t do_size() const override { return Sectors * SectorBytes; }
  std::size_t do_sector() const override { return SectorBytes; }
  Status do_read(std::size_t offset, std::span<std::byte> out) const override {
    if (offset > bytes_.size() || out.size() > bytes_.size() - offset) {
      return Status::out_of_range;
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = bytes_[offset + k];
    }
    return Status::ok;
  }
  Status do_program(std::size_t offset, std::span<const std::byte> in) override {
    if (offset > bytes_.size() || in.size() > bytes_.size() - offset) {
      return Status::out_of_range;
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      if ((in[k] & ~bytes_[offset + k]) != std::byte{0}) {
        return Status::degenerate_input;  // would set a cleared bit: not erased
      }
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (!step()) {
        return Status::timeout;
      }
      bytes_[offset + k] &= in[k];
    }
    return Status::ok;
  }
  Status do_erase(std::size_t offset) override {
    if (offset >= bytes_.size()) {
      return Status::out_of_range;
    }
    const std::size_t first = offset / SectorBytes * SectorBytes;
    if (!step()) {
      for (std::size_t k = 0; k < SectorBytes; ++k) {
        bytes_[first + k] = std::byte{0x00};  // a cut mid-erase leaves neither old nor erased
      }
      return Status::timeout;
    }
    for (std::size_t k = 0; k < SectorBytes; ++k) {
      bytes_[first + k] = std::byte{0xFF};
    }
    return Status::ok;
  }

  std::array<std::byte, Sectors * SectorBytes> bytes_{};
  std::size_t steps_left_ = kNoCut;
  std::size_t steps_ = 0;
  bool powered_ = true;
};

}  // namespace wiper::hal::mock
