#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/flash_storage.hpp"

namespace wiper::board::stm32h743 {

/// Flash bank 2 (1 MiB at 0x08100000, eight 128 KiB sectors) as the application's storage;
/// the code runs from bank 1, which stays readable while bank 2 programs or erases. Offsets are
/// from the bank's start. Programs go in 32-byte flash words, each written once between erases
/// with its ECC: a program must start on a word, covers whole words (the last padded with 0xFF)
/// and only erased words (degenerate_input off a word, not_erased for a word not erased). A word
/// whose bytes to program are all 0xFF is left erased. A word torn by a power cut may fail its ECC:
/// reading it gives no_record (the bus error is caught), never a fault.
class FlashBank2 final : public hal::FlashStorage {
 public:
  /// Makes the storage usable: `core_hz` times the waits (DWT cycle counter, which the board has
  /// started), and `while_waiting` runs in every wait (the board kicks its watchdog there: an
  /// erase takes about a second). Before start() every call returns invalid_state.
  void start(std::uint32_t core_hz, void (*while_waiting)());

  /// Programs the flash word at `offset` over whatever it holds, without program()'s erased
  /// check: the bench self-test's way to make a word its ECC cannot vouch for (a word programmed
  /// twice, as a power cut leaves one half programmed). Never for records. Statuses as program().
  Status program_over(std::size_t offset, std::span<const std::uint32_t, 8> words);

 private:
  std::size_t do_size() const override;
  std::size_t do_sector() const override;
  std::size_t do_program_unit() const override;
  Status do_read(std::size_t offset, std::span<std::byte> out) const override;
  Status do_program(std::size_t offset, std::span<const std::byte> bytes) override;
  Status do_erase(std::size_t offset) override;

  Status wait_until_idle(std::uint32_t timeout_ms) const;
  Status program_word(std::uintptr_t address, std::span<const std::uint32_t, 8> words);

  std::uint32_t cycles_per_ms_ = 0;
  void (*while_waiting_)() = nullptr;
};

}  // namespace wiper::board::stm32h743
