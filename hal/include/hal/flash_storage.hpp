#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/status.hpp"

namespace wiper::hal {

/// Non-volatile storage with NOR-flash rules: erased bytes read 0xFF, programming can only
/// clear bits, erasing works on whole sectors. Persistence (the learnt primitive, the plan)
/// builds versioned, CRC-checked A/B records on it (the firmware issue).
class FlashStorage {
 public:
  std::size_t size_bytes() const { return do_size(); }
  std::size_t sector_bytes() const { return do_sector(); }
  /// The smallest unit a program writes (1 on NOR; 32 bytes on the STM32H7, whose ECC flash
  /// words are programmed once and whole). Programs start on a unit; a unit is programmed once
  /// between erases; a program's last partial unit is padded with 0xFF.
  std::size_t program_unit_bytes() const { return do_program_unit(); }
  /// out_of_range beyond the end; no_record where the part cannot return the bytes (an ECC
  /// word torn by a power cut on the STM32H7): a record there is treated as absent.
  Status read(std::size_t offset, std::span<std::byte> out) const { return do_read(offset, out); }
  /// out_of_range beyond the end; not_erased if a byte would need a cleared bit set (not
  /// erased first) or a program unit was programmed since its erase; degenerate_input for an
  /// offset off the program unit (parts with units); timeout if the write did not complete (power
  /// lost: the bytes up to the cut are programmed).
  Status program(std::size_t offset, std::span<const std::byte> bytes) {
    return do_program(offset, bytes);
  }
  /// Erases the sector holding `offset`; out_of_range beyond the end.
  Status erase_sector(std::size_t offset) { return do_erase(offset); }

 protected:
  FlashStorage() = default;
  ~FlashStorage() = default;
  FlashStorage(const FlashStorage&) = delete;
  FlashStorage& operator=(const FlashStorage&) = delete;

 private:
  virtual std::size_t do_size() const = 0;
  virtual std::size_t do_sector() const = 0;
  virtual std::size_t do_program_unit() const { return 1; }
  virtual Status do_read(std::size_t offset, std::span<std::byte> out) const = 0;
  virtual Status do_program(std::size_t offset, std::span<const std::byte> bytes) = 0;
  virtual Status do_erase(std::size_t offset) = 0;
};

}  // namespace wiper::hal
