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
/// With ProgramUnit > 1 it also keeps the STM32H7's rules: programs start on a unit and each
/// unit is programmed once between erases (degenerate_input for a program off a unit, not_erased
/// for a unit programmed twice).
template <std::size_t Sectors, std::size_t SectorBytes, std::size_t ProgramUnit = 1>
class RamFlash final : public FlashStorage {
  static_assert(SectorBytes % ProgramUnit == 0, "sectors hold whole program units");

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
  std::size_t do_program_unit() const override { return ProgramUnit; }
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
    if (offset % ProgramUnit != 0) {
      return Status::degenerate_input;
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      if ((in[k] & ~bytes_[offset + k]) != std::byte{0}) {
        return Status::not_erased;  // would set a cleared bit
      }
    }
    for (std::size_t unit = offset / ProgramUnit; unit * ProgramUnit < offset + in.size(); ++unit) {
      if (programmed_[unit]) {
        return Status::not_erased;  // a unit is programmed once between erases
      }
    }
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (!step()) {
        return Status::timeout;
      }
      bytes_[offset + k] &= in[k];
      programmed_[(offset + k) / ProgramUnit] = ProgramUnit > 1;
    }
    return Status::ok;
  }
  Status do_erase(std::size_t offset) override {
    if (offset >= bytes_.size()) {
      return Status::out_of_range;
    }
    const std::size_t first = offset / SectorBytes * SectorBytes;
    const bool powered = step();
    for (std::size_t k = 0; k < SectorBytes; ++k) {
      // A cut mid-erase leaves neither the old bytes nor an erased sector.
      bytes_[first + k] = powered ? std::byte{0xFF} : std::byte{0x00};
    }
    for (std::size_t unit = first / ProgramUnit; unit < (first + SectorBytes) / ProgramUnit;
         ++unit) {
      programmed_[unit] = !powered && ProgramUnit > 1;
    }
    if (!powered) {
      return Status::timeout;
    }
    return Status::ok;
  }

  std::array<std::byte, Sectors * SectorBytes> bytes_{};
  std::array<bool, Sectors * SectorBytes / ProgramUnit> programmed_{};
  std::size_t steps_left_ = kNoCut;
  std::size_t steps_ = 0;
  bool powered_ = true;
};

}  // namespace wiper::hal::mock
