#include "usart.hpp"

#include "stm32h743_registers.hpp"

namespace wiper::board::stm32h743 {
namespace {

constexpr std::uint32_t kMinimumDivider = 16;  // RM0433: USARTDIV must be at least 16
constexpr std::uint32_t kRxErrorFlags = kIsrPe | kIsrFe | kIsrNe;
constexpr std::uint32_t kEnableAckPolls = 100'000;
// A frame's tail, short of the receive threshold, is taken after two characters of silence
// (5 µs at 4 Mbit/s).
constexpr std::uint32_t kReceiverTimeoutBits = 20;
// Interrupts come per half FIFO received (8 bytes, leaving 8 places, 20 µs at 4 Mbit/s, before
// an overrun) and per 12 transmit places empty (4 bytes, 10 µs, still to send): about 23 for a
// cycle's 62 + 166 bytes instead of one a byte (issue 21).
constexpr std::uint32_t kFifoThresholds =
    (kFifoHalf << kCr3RxftcfgShift) | kCr3Rxftie | (kFifoThreeQuarters << kCr3TxftcfgShift);

// Masks interrupts for its lifetime (and restores the caller's PRIMASK), so a poller and the
// interrupt handler never both take from the transmit ring.
class InterruptsMasked {
 public:
  InterruptsMasked() { asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask_)::"memory"); }
  ~InterruptsMasked() { asm volatile("msr primask, %0" ::"r"(primask_) : "memory"); }
  InterruptsMasked(const InterruptsMasked&) = delete;
  InterruptsMasked& operator=(const InterruptsMasked&) = delete;

 private:
  std::uint32_t primask_ = 0;  // written by the constructor's mrs
};

}  // namespace

bool Usart::start(std::uint32_t kernel_hz, std::uint32_t baud, std::uint8_t priority) {
  if (baud == 0 || !rx_.valid() || !tx_.valid()) {
    return false;
  }
  const std::uint64_t clock = kernel_hz;
  const bool over8 = (clock + baud / 2) / baud < kMinimumDivider;
  // By 8 the baud rate is 2 · kernel / USARTDIV, by 16 kernel / USARTDIV.
  const std::uint64_t numerator = over8 ? 2 * clock : clock;
  const std::uint64_t divider = (numerator + baud / 2) / baud;
  if (divider < kMinimumDivider || divider > 0xFFFFu) {
    return false;
  }
  const std::uint64_t actual = numerator / divider;
  const std::uint64_t error = actual > baud ? actual - baud : baud - actual;
  if (error * 100 > baud) {
    return false;
  }
  const auto usartdiv = static_cast<std::uint32_t>(divider);
  // By 8, BRR[3] stays clear and BRR[2:0] holds USARTDIV[3:0] shifted right once.
  const std::uint32_t brr = over8 ? (usartdiv & ~0xFu) | ((usartdiv & 0xFu) >> 1) : usartdiv;

  reg(kUsartCr1) = 0;                // FIFOEN, OVER8, the frame and the FIFO thresholds only change
  reg(kUsartCr2) = kCr2Rtoen;        // while UE = 0; 1 stop bit
  reg(kUsartCr3) = kFifoThresholds;  // no flow control, no DMA
  reg(kUsartRtor) = kReceiverTimeoutBits;
  reg(kUsartPresc) = 0;
  reg(kUsartBrr) = brr;
  reg(kUsartIcr) = kRxErrorFlags | kIsrOre | kIsrRtof;
  const std::uint32_t cr1 = kCr1Fifoen | (over8 ? kCr1Over8 : 0u) | kCr1Te | kCr1Re | kCr1Rtoie;
  reg(kUsartCr1) = cr1;
  reg(kUsartCr1) = cr1 | kCr1Ue;
  for (std::uint32_t poll = 0; poll < kEnableAckPolls; ++poll) {
    if ((reg(kUsartIsr) & (kIsrTeack | kIsrReack)) == (kIsrTeack | kIsrReack)) {
      break;
    }
  }
  started_ = true;

  reinterpret_cast<volatile std::uint8_t*>(kNvicIpr)[irq_] = priority;
  stm32h743::reg(kNvicIser + 4u * (irq_ / 32u)) = 1u << (irq_ % 32u);
  return true;
}

void Usart::service() {
  interrupts_ = interrupts_ + 1u;
  const std::uint32_t isr = reg(kUsartIsr);
  if ((isr & kIsrOre) != 0) {
    rx_lost_ = rx_lost_ + 1u;  // at least one byte: the FIFO was full
  }
  if ((isr & kRxErrorFlags) != 0) {
    rx_errors_ = rx_errors_ + 1u;
  }
  reg(kUsartIcr) = isr & (kRxErrorFlags | kIsrOre | kIsrRtof);
  while ((reg(kUsartIsr) & kIsrRxfne) != 0) {
    if (!rx_.push(static_cast<std::byte>(reg(kUsartRdr) & 0xFFu))) {
      rx_lost_ = rx_lost_ + 1u;
    }
  }
  while ((reg(kUsartIsr) & kIsrTxfnf) != 0) {
    std::byte byte;
    if (!tx_.pop(byte)) {
      reg(kUsartCr3) = reg(kUsartCr3) & ~kCr3Txftie;  // nothing left: stop asking
      break;
    }
    reg(kUsartTdr) = static_cast<std::uint32_t>(byte);
  }
}

void Usart::keep_alive() const {
  if (feed_ != nullptr) {
    feed_();
  }
}

void Usart::enable_tx_interrupt() {
  // The handler clears TXFTIE when the ring runs dry; set it again without racing that.
  const InterruptsMasked masked;
  reg(kUsartCr3) = reg(kUsartCr3) | kCr3Txftie;
}

void Usart::transmit_one() {
  const InterruptsMasked masked;
  std::byte byte;
  if ((reg(kUsartIsr) & kIsrTxfnf) != 0 && tx_.pop(byte)) {
    reg(kUsartTdr) = static_cast<std::uint32_t>(byte);
  }
}

std::size_t Usart::do_write(std::span<const std::byte> bytes) {
  if (!started_) {
    return 0;
  }
  const std::size_t queued = tx_.push(bytes);
  if (queued > 0) {
    enable_tx_interrupt();
  }
  return queued;
}

std::size_t Usart::do_read(std::span<std::byte> buffer) {
  return rx_.pop(buffer);
}

void Usart::write_all(std::span<const std::byte> bytes) {
  if (!started_) {
    return;  // before init() there is no port to write to
  }
  while (!bytes.empty()) {
    const std::size_t queued = write(bytes);
    bytes = bytes.subspan(queued);
    if (queued == 0) {
      transmit_one();
      keep_alive();
    }
  }
}

void Usart::drain() {
  if (!started_) {
    return;
  }
  while (!tx_.empty()) {
    transmit_one();
    keep_alive();
  }
  while ((reg(kUsartIsr) & kIsrTc) == 0) {
    keep_alive();
  }
}

void UsartConsole::do_write(const char* text, std::size_t length) {
  static constexpr std::byte kCrLf[] = {std::byte{'\r'}, std::byte{'\n'}};
  std::size_t start = 0;
  for (std::size_t k = 0; k < length; ++k) {
    if (text[k] == '\n') {
      usart_.write_all(std::as_bytes(std::span(text + start, k - start)));
      usart_.write_all(kCrLf);
      start = k + 1;
    }
  }
  usart_.write_all(std::as_bytes(std::span(text + start, length - start)));
}

}  // namespace wiper::board::stm32h743
