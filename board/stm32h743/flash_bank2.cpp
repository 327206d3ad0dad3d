#include "flash_bank2.hpp"

#include <array>
#include <cstring>

#include "cortex_m_registers.hpp"
#include "stm32h743_registers.hpp"

namespace wiper::board::stm32h743 {
namespace {

// Datasheet maxima are about 0.1 ms per flash word and 4 s per 128 KiB sector; these allow for
// them with room, and stay below the 32-bit cycle counter's wrap (8.9 s at 480 MHz).
constexpr std::uint32_t kProgramTimeoutMs = 10;
constexpr std::uint32_t kEraseTimeoutMs = 5000;
// A read masks every interrupt (FAULTMASK) while it copies: keep each stretch short.
constexpr std::size_t kReadChunkBytes = 256;

void barrier() {
  asm volatile("dsb\n\tisb" ::: "memory");
}

// Reads of bank 2 fill write-through cache lines (copy_checking_ecc): after a program or an
// erase the cache could hold what the flash held before.
void invalidate_data_cache(std::uintptr_t address, std::size_t bytes) {
  barrier();
  for (std::uintptr_t line = address & ~std::uintptr_t{kCacheLineBytes - 1}; line < address + bytes;
       line += kCacheLineBytes) {
    reg(kScbDcimvac) = static_cast<std::uint32_t>(line);
  }
  barrier();
}

// True if the double ECC error the flash flags lies in a flash word of [from, from + bytes):
// the flag is the bank's, and any read of the bank raises it, a neighbouring torn word's too.
bool double_error_within(std::uintptr_t from, std::size_t bytes) {
  if ((reg(kFlashSr2) & kFlashSrDbeccerr) == 0) {
    return false;
  }
  const std::uintptr_t word =
      kFlashBank2 + (reg(kFlashEccFa2r) & kEccFailWordMask) * kFlashWordBytes;
  return word + kFlashWordBytes > from && word < from + bytes;
}

// Copies flash to RAM, ignoring the bus error that a flash word with an uncorrectable ECC error
// raises: priority -1 (FAULTMASK) with CCR.BFHFNMIGN turns that precise BusFault into a no-op.
// False if the copy hit one (the BusFault status, or the flash's double-error flag with its
// fail address in the words copied, says so). At priority -1 the MPU is off (HFNMIENA = 0), so
// the copy reads through the default map's write-through cache: its lines are dropped after,
// where the MPU's map has the bank uncached.
bool copy_checking_ecc(std::uintptr_t from, std::span<std::byte> to) {
  reg(kFlashCcr2) = kFlashSrDbeccerr | kFlashSrSneccerr;
  reg(cortex_m::kScbCfsr) = kCfsrBfsrMask;  // write one to clear
  reg(kScbCcr) = reg(kScbCcr) | kCcrBfhfnmign;
  barrier();
  asm volatile("cpsid f" ::: "memory");
  const auto* source = reinterpret_cast<const volatile std::uint8_t*>(from);
  for (std::size_t k = 0; k < to.size(); ++k) {
    to[k] = static_cast<std::byte>(source[k]);
  }
  invalidate_data_cache(from, to.size());  // under the same (default) map that filled them
  asm volatile("cpsie f" ::: "memory");
  reg(kScbCcr) = reg(kScbCcr) & ~kCcrBfhfnmign;
  barrier();
  const bool faulted = (reg(cortex_m::kScbCfsr) & kCfsrBfsrMask) != 0;
  const bool double_error = double_error_within(from, to.size());
  reg(kFlashCcr2) = kFlashSrDbeccerr | kFlashSrSneccerr;
  reg(cortex_m::kScbCfsr) = kCfsrBfsrMask;
  return !faulted && !double_error;
}

bool unlock() {
  if ((reg(kFlashCr2) & kFlashCrLock) != 0) {
    reg(kFlashKeyr2) = kFlashKey1;
    reg(kFlashKeyr2) = kFlashKey2;
  }
  return (reg(kFlashCr2) & kFlashCrLock) == 0;  // a wrong sequence locks it until reset
}

void lock() {
  reg(kFlashCr2) = reg(kFlashCr2) | kFlashCrLock;
}

// What the flash reports after an operation, as a Status (and the flags cleared).
Status take_errors() {
  const std::uint32_t errors = reg(kFlashSr2) & kFlashSrWriteErrors;
  reg(kFlashCcr2) = kFlashSrAllFlags;
  // Write protection, or a sequence the flash refused (PGSERR, STRBERR, INCERR, OPERR): the
  // bank is not in a state that accepts this write.
  return errors == 0 ? Status::ok : Status::invalid_state;
}

}  // namespace

void FlashBank2::start(std::uint32_t core_hz, void (*while_waiting)()) {
  cycles_per_ms_ = core_hz / 1000u;
  while_waiting_ = while_waiting;
}

std::size_t FlashBank2::do_size() const {
  return kFlashBankBytes;
}
std::size_t FlashBank2::do_sector() const {
  return kFlashSectorBytes;
}
std::size_t FlashBank2::do_program_unit() const {
  return kFlashWordBytes;
}

Status FlashBank2::wait_until_idle(std::uint32_t timeout_ms) const {
  const std::uint32_t start = reg(kDwtCyccnt);
  const std::uint32_t limit = timeout_ms * cycles_per_ms_;
  while ((reg(kFlashSr2) & (kFlashSrQw | kFlashSrBsy | kFlashSrWbne)) != 0) {
    if (reg(kDwtCyccnt) - start > limit) {
      return Status::timeout;
    }
    if (while_waiting_ != nullptr) {
      while_waiting_();
    }
  }
  return Status::ok;
}

Status FlashBank2::do_read(std::size_t offset, std::span<std::byte> out) const {
  if (cycles_per_ms_ == 0) {
    return Status::invalid_state;
  }
  if (offset > kFlashBankBytes || out.size() > kFlashBankBytes - offset) {
    return Status::out_of_range;
  }
  for (std::size_t done = 0; done < out.size(); done += kReadChunkBytes) {
    const std::size_t n = out.size() - done < kReadChunkBytes ? out.size() - done : kReadChunkBytes;
    if (!copy_checking_ecc(kFlashBank2 + offset + done, out.subspan(done, n))) {
      return Status::no_record;  // an uncorrectable word: torn by a cut, it holds nothing valid
    }
  }
  return Status::ok;
}

Status FlashBank2::program_word(std::uintptr_t address, std::span<const std::uint32_t, 8> words) {
  WIPER_TRY(wait_until_idle(kProgramTimeoutMs));
  reg(kFlashCcr2) = kFlashSrAllFlags;
  reg(kFlashCr2) = (reg(kFlashCr2) & ~(kFlashCrSer | kFlashCrSnbMask | kFlashCrPsizeMask)) |
                   kFlashCrPg | kFlashCrPsizeX64;
  barrier();
  // Eight word stores fill the write buffer; the full flash word then programs by itself.
  auto* destination = reinterpret_cast<volatile std::uint32_t*>(address);
  for (std::size_t k = 0; k < words.size(); ++k) {
    destination[k] = words[k];
  }
  barrier();
  const Status waited = wait_until_idle(kProgramTimeoutMs);
  reg(kFlashCr2) = reg(kFlashCr2) & ~kFlashCrPg;
  WIPER_TRY(waited);
  return take_errors();
}

Status FlashBank2::do_program(std::size_t offset, std::span<const std::byte> bytes) {
  if (cycles_per_ms_ == 0) {
    return Status::invalid_state;
  }
  if (offset > kFlashBankBytes || bytes.size() > kFlashBankBytes - offset) {
    return Status::out_of_range;
  }
  if (offset % kFlashWordBytes != 0) {
    return Status::degenerate_input;
  }
  const std::size_t words = (bytes.size() + kFlashWordBytes - 1) / kFlashWordBytes;
  if (words * kFlashWordBytes > kFlashBankBytes - offset) {
    return Status::out_of_range;  // the padded last word would leave the bank
  }
  // Every word the program touches must be erased: a flash word is programmed once.
  for (std::size_t w = 0; w < words; ++w) {
    std::array<std::byte, kFlashWordBytes> current{};
    if (!copy_checking_ecc(kFlashBank2 + offset + w * kFlashWordBytes, current)) {
      return Status::not_erased;  // a torn word: ECC cannot vouch it is erased
    }
    for (const std::byte b : current) {
      if (b != std::byte{0xFF}) {
        return Status::not_erased;
      }
    }
  }
  if (!unlock()) {
    return Status::invalid_state;
  }
  Status status = Status::ok;
  for (std::size_t w = 0; w < words && status == Status::ok; ++w) {
    std::array<std::uint32_t, 8> word{};
    word.fill(0xFFFFFFFFu);  // erased flash: the bytes past the data stay as they are
    const std::size_t first = w * kFlashWordBytes;
    const std::size_t n =
        bytes.size() - first < kFlashWordBytes ? bytes.size() - first : kFlashWordBytes;
    std::memcpy(word.data(), bytes.data() + first, n);
    bool erased = true;
    for (const std::uint32_t value : word) {
      erased = erased && value == 0xFFFFFFFFu;
    }
    if (!erased) {
      status = program_word(kFlashBank2 + offset + first, word);
    }
  }
  lock();
  invalidate_data_cache(kFlashBank2 + offset, words * kFlashWordBytes);
  return status;
}

Status FlashBank2::program_over(std::size_t offset, std::span<const std::uint32_t, 8> words) {
  if (cycles_per_ms_ == 0) {
    return Status::invalid_state;
  }
  if (offset > kFlashBankBytes - kFlashWordBytes) {
    return Status::out_of_range;
  }
  if (offset % kFlashWordBytes != 0) {
    return Status::degenerate_input;
  }
  if (!unlock()) {
    return Status::invalid_state;
  }
  const Status status = program_word(kFlashBank2 + offset, words);
  lock();
  invalidate_data_cache(kFlashBank2 + offset, kFlashWordBytes);
  return status;
}

Status FlashBank2::do_erase(std::size_t offset) {
  if (cycles_per_ms_ == 0) {
    return Status::invalid_state;
  }
  if (offset >= kFlashBankBytes) {
    return Status::out_of_range;
  }
  const auto sector = static_cast<std::uint32_t>(offset / kFlashSectorBytes);
  if (!unlock()) {
    return Status::invalid_state;
  }
  Status status = wait_until_idle(kProgramTimeoutMs);
  if (status == Status::ok) {
    reg(kFlashCcr2) = kFlashSrAllFlags;
    reg(kFlashCr2) = (reg(kFlashCr2) & ~(kFlashCrPg | kFlashCrSnbMask | kFlashCrPsizeMask)) |
                     kFlashCrSer | kFlashCrPsizeX64 | (sector << kFlashCrSnbShift);
    reg(kFlashCr2) = reg(kFlashCr2) | kFlashCrStart;
    status = wait_until_idle(kEraseTimeoutMs);
    reg(kFlashCr2) = reg(kFlashCr2) & ~kFlashCrSer;
    if (status == Status::ok) {
      status = take_errors();
    }
  }
  lock();
  invalidate_data_cache(kFlashBank2 + sector * kFlashSectorBytes, kFlashSectorBytes);
  return status;
}

}  // namespace wiper::board::stm32h743
