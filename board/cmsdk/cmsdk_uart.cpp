#include "cmsdk_uart.hpp"

namespace wiper::board {
namespace {

// Register offsets and bits, CMSDK TRM table 4-5.
constexpr std::uintptr_t kData = 0x00;
constexpr std::uintptr_t kState = 0x04;
constexpr std::uintptr_t kCtrl = 0x08;
constexpr std::uintptr_t kBaudDiv = 0x10;
constexpr std::uint32_t kStateTxFull = 1u << 0;
constexpr std::uint32_t kStateRxFull = 1u << 1;
constexpr std::uint32_t kStateRxOverrun = 1u << 3;
constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
constexpr std::uintptr_t kIntStatus = 0x0C;  // write-one-to-clear
constexpr std::uint32_t kCtrlRxInterruptEnable = 1u << 3;
constexpr std::uint32_t kIntRx = 1u << 1;
constexpr std::uint32_t kMinimumBaudDivisor = 16;

}  // namespace

bool CmsdkUart::start(std::uint32_t baud_divisor) {
  if (baud_divisor < kMinimumBaudDivisor) {
    return false;
  }
  reg(kCtrl) = 0;
  reg(kBaudDiv) = baud_divisor;
  reg(kState) = kStateRxOverrun;  // write-one-to-clear
  reg(kCtrl) = kCtrlTxEnable | kCtrlRxEnable;
  rx_overruns_ = 0;
  return true;
}

std::size_t CmsdkUart::do_write(std::span<const std::byte> bytes) {
  std::size_t written = 0;
  while (written < bytes.size() && (reg(kState) & kStateTxFull) == 0) {
    reg(kData) = static_cast<std::uint32_t>(bytes[written]);
    ++written;
  }
  return written;
}

void CmsdkUart::use_receive_interrupt() {
  interrupt_driven_ = true;
  reg(kCtrl) = reg(kCtrl) | kCtrlRxInterruptEnable;
}

void CmsdkUart::on_receive_interrupt() {
  receive_interrupts_ = receive_interrupts_ + 1u;
  reg(kIntStatus) = kIntRx;
  while ((reg(kState) & kStateRxFull) != 0) {
    const auto byte = static_cast<std::byte>(reg(kData) & 0xFFu);
    const std::uint32_t head = ring_head_;
    if (head - ring_tail_ < kRingBytes) {
      ring_[head % kRingBytes] = byte;
      ring_head_ = head + 1;
    } else {
      ++rx_overruns_;
    }
  }
}

std::size_t CmsdkUart::do_read(std::span<std::byte> buffer) {
  if (interrupt_driven_) {
    std::size_t count = 0;
    std::uint32_t tail = ring_tail_;
    const std::uint32_t head = ring_head_;
    while (count < buffer.size() && tail != head) {
      buffer[count++] = ring_[tail % kRingBytes];
      ++tail;
    }
    ring_tail_ = tail;
    return count;
  }
  const std::uint32_t state = reg(kState);
  if ((state & kStateRxOverrun) != 0) {
    ++rx_overruns_;
    reg(kState) = kStateRxOverrun;
  }
  std::size_t count = 0;
  while (count < buffer.size() && (reg(kState) & kStateRxFull) != 0) {
    buffer[count++] = static_cast<std::byte>(reg(kData) & 0xFFu);
  }
  return count;
}

}  // namespace wiper::board
