#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/flash_storage.hpp"

namespace wiper::board {

/// NOR flash emulated on memory (the MPS2's SSRAM in QEMU, which has no flash controller):
/// erase fills a sector with 0xFF, programming can only clear bits (a byte that would need a
/// cleared bit set is refused, as the hardware would not store it). Contents outlive a reset,
/// not a QEMU restart; memory QEMU leaves zeroed reads as no valid record.
class EmulatedFlash final : public hal::FlashStorage {
 public:
  EmulatedFlash(std::span<std::byte> memory, std::size_t sector_bytes)
      : memory_(memory), sector_bytes_(sector_bytes) {}

 private:
  std::size_t do_size() const override { return memory_.size(); }
  std::size_t do_sector() const override { return sector_bytes_; }
  Status do_read(std::size_t offset, std::span<std::byte> out) const override {
    if (offset > memory_.size() || out.size() > memory_.size() - offset) {
      return Status::out_of_range;
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = memory_[offset + k];
    }
    return Status::ok;
  }
  Status do_program(std::size_t offset, std::span<const std::byte> in) override {
    if (offset > memory_.size() || in.size() > memory_.size() - offset) {
      return Status::out_of_range;
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      if ((in[k] & ~memory_[offset + k]) != std::byte{0}) {
        return Status::not_erased;
      }
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      memory_[offset + k] &= in[k];
    }
    return Status::ok;
  }
  Status do_erase(std::size_t offset) override {
    if (offset >= memory_.size()) {
      return Status::out_of_range;
    }
    const std::size_t first = offset / sector_bytes_ * sector_bytes_;
    for (std::size_t k = 0; k < sector_bytes_; ++k) {
      memory_[first + k] = std::byte{0xFF};
    }
    return Status::ok;
  }

  std::span<std::byte> memory_;
  std::size_t sector_bytes_;
};

}  // namespace wiper::board
