#include "simulation_link.hpp"

#include <cstring>

#include "semihosting.hpp"

namespace wiper::board {

bool SimulationLink::open(const char* to_arm, const char* from_arm) {
  to_arm_ = semihosting::open(to_arm, 4);
  from_arm_ = to_arm_ >= 0 ? semihosting::open(from_arm, 0) : -1;
  return to_arm_ >= 0 && from_arm_ >= 0 && typed_.valid();
}

bool SimulationLink::send(hal::SimChannel channel, std::span<const std::byte> payload) {
  if (to_arm_ < 0 || payload.size() > kMaxPayloadBytes) {
    return false;
  }
  std::array<std::byte, hal::kSimRecordHeaderBytes + kMaxPayloadBytes> record{};
  hal::put_sim_record_header(
      channel, payload.size(),
      std::span<std::byte, hal::kSimRecordHeaderBytes>(record.data(), hal::kSimRecordHeaderBytes));
  std::memcpy(record.data() + hal::kSimRecordHeaderBytes, payload.data(), payload.size());
  return semihosting::write(
      to_arm_,
      std::span<const std::byte>(record.data(), hal::kSimRecordHeaderBytes + payload.size()));
}

void SimulationLink::receive_answer() {
  hal::SimRecord record;
  for (;;) {
    while (records_.next(record)) {
      if (record.channel == hal::SimChannel::commands) {
        commands_dropped_ +=
            static_cast<std::uint32_t>(record.payload.size() - typed_.push(record.payload));
        continue;
      }
      answer_size_ = record.payload.size();  // the reader's records fit answer_
      std::memcpy(answer_.data(), record.payload.data(), answer_size_);
      answer_next_ = 0;
      --unanswered_;
      return;
    }
    const std::span<std::byte> space = records_.space();
    const std::size_t read =
        records_.broken() || space.empty() ? 0 : semihosting::read(from_arm_, space);
    if (read == 0) {
      unanswered_ = 0;  // the arm is gone (or speaks another link): no answer will come
      return;
    }
    records_.filled(read);
  }
}

std::size_t SimulationLink::send_chunks(hal::SimChannel channel, std::span<const std::byte> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const std::size_t chunk =
        bytes.size() - sent < kMaxPayloadBytes ? bytes.size() - sent : kMaxPayloadBytes;
    if (!send(channel, bytes.subspan(sent, chunk))) {
      break;
    }
    unanswered_ += channel == hal::SimChannel::bus ? 1u : 0u;
    sent += chunk;
  }
  return sent;
}

std::size_t SimulationLink::Bus::do_write(std::span<const std::byte> bytes) {
  return link_.send_chunks(hal::SimChannel::bus, bytes);
}

std::size_t SimulationLink::Bus::do_read(std::span<std::byte> buffer) {
  if (link_.answer_next_ == link_.answer_size_ && link_.unanswered_ > 0) {
    link_.receive_answer();
  }
  const std::size_t left = link_.answer_size_ - link_.answer_next_;
  const std::size_t count = buffer.size() < left ? buffer.size() : left;
  std::memcpy(buffer.data(), link_.answer_.data() + link_.answer_next_, count);
  link_.answer_next_ += count;
  return count;
}

std::size_t SimulationLink::Commands::do_write(std::span<const std::byte> bytes) {
  return link_.send_chunks(hal::SimChannel::commands, bytes);
}

}  // namespace wiper::board
