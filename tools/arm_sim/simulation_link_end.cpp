#include "simulation_link_end.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace wiper::tools {

SimulationLinkEnd::SimulationLinkEnd(const std::string& to_arm, const std::string& from_arm) {
  in_ = ::open(to_arm.c_str(), O_RDONLY | O_NONBLOCK);
  out_ = in_ >= 0 ? ::open(from_arm.c_str(), O_WRONLY) : -1;
}

SimulationLinkEnd::~SimulationLinkEnd() {
  if (in_ >= 0) {
    ::close(in_);
  }
  if (out_ >= 0) {
    ::close(out_);
  }
}

bool SimulationLinkEnd::read_available() {
  for (;;) {
    const std::span<std::byte> space = records_.space();
    if (space.empty()) {
      return true;  // a whole buffer of records: taken before more is read
    }
    const ssize_t n = ::read(in_, space.data(), space.size());
    if (n > 0) {
      records_.filled(static_cast<std::size_t>(n));
      continue;
    }
    return n < 0;  // EAGAIN: nothing more now; 0: the board closed its end
  }
}

SimulationLinkEnd::Wait SimulationLinkEnd::next_cycle(std::string& console,
                                                      std::chrono::milliseconds timeout) {
  if (cycle_open_) {
    answer();  // a cycle left unanswered: the board's read must still return
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool open = true;
  for (;;) {
    hal::SimRecord record;
    while (records_.next(record)) {
      if (record.channel == hal::SimChannel::commands) {
        for (const std::byte b : record.payload) {
          console.push_back(static_cast<char>(b));
        }
        continue;
      }
      command_.assign(record.payload.begin(), record.payload.end());
      command_next_ = 0;
      cycle_open_ = true;
      return Wait::cycle;
    }
    if (records_.broken()) {
      throw std::runtime_error("the simulation link: a record the board cannot have sent");
    }
    if (!open) {
      return Wait::closed;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      return Wait::idle;
    }
    pollfd in{in_, POLLIN, 0};
    (void)::poll(&in, 1, static_cast<int>(std::min<long long>(left.count(), 100)));
    open = read_available();
  }
}

void SimulationLinkEnd::answer() {
  std::vector<std::byte> record;
  const std::size_t typed = std::min(typed_.size(), kTypedBytesPerCycle);
  std::array<std::byte, hal::kSimRecordHeaderBytes> header{};
  if (typed > 0) {
    hal::put_sim_record_header(hal::SimChannel::commands, typed, header);
    record.insert(record.end(), header.begin(), header.end());
    for (std::size_t k = 0; k < typed; ++k) {
      record.push_back(static_cast<std::byte>(typed_[k]));
    }
    typed_.erase(0, typed);
  }
  hal::put_sim_record_header(hal::SimChannel::bus, answer_.size(), header);
  record.insert(record.end(), header.begin(), header.end());
  record.insert(record.end(), answer_.begin(), answer_.end());
  answer_.clear();
  cycle_open_ = false;
  // Under PIPE_BUF, so one write arrives whole; a board gone mid-session fails it (SIGPIPE is
  // ignored), and the session ends at the next wait.
  (void)::write(out_, record.data(), record.size());
}

std::size_t SimulationLinkEnd::Bus::do_write(std::span<const std::byte> bytes) {
  end_.answer_.insert(end_.answer_.end(), bytes.begin(), bytes.end());
  return bytes.size();
}

std::size_t SimulationLinkEnd::Bus::do_read(std::span<std::byte> buffer) {
  const std::size_t count = std::min(buffer.size(), end_.command_.size() - end_.command_next_);
  std::memcpy(buffer.data(), end_.command_.data() + end_.command_next_, count);
  end_.command_next_ += count;
  return count;
}

}  // namespace wiper::tools
