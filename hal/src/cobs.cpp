#include "hal/bus/cobs.hpp"

#include <cstring>

namespace wiper::hal {

std::size_t cobs_encode(std::span<const std::byte> input, std::span<std::byte> output) {
  if (output.size() < cobs_max_encoded_size(input.size())) {
    return 0;
  }
  std::size_t code_at = 0;  // where the current block's code byte goes
  std::size_t out = 1;
  std::uint8_t code = 1;
  for (const std::byte b : input) {
    if (b == std::byte{0}) {
      output[code_at] = std::byte{code};
      code_at = out++;
      code = 1;
      continue;
    }
    output[out++] = b;
    if (++code == 0xFF) {  // a full block of 254 non-zero bytes
      output[code_at] = std::byte{code};
      code_at = out++;
      code = 1;
    }
  }
  output[code_at] = std::byte{code};
  return out;
}

Status cobs_decode(std::span<const std::byte> input, std::span<std::byte> output,
                   std::size_t& size) {
  size = 0;
  std::size_t in = 0;
  std::size_t out = 0;
  while (in < input.size()) {
    const auto code = static_cast<std::uint8_t>(input[in++]);
    const std::size_t block = code - std::size_t{1};  // the data bytes that follow the code
    if (code == 0 || in + block > input.size()) {
      return Status::bad_encoding;
    }
    if (std::memchr(input.data() + in, 0, block) != nullptr) {
      return Status::bad_encoding;  // a zero inside a block
    }
    if (out + block > output.size()) {
      return Status::over_capacity;
    }
    std::memcpy(output.data() + out, input.data() + in, block);
    in += block;
    out += block;
    if (code != 0xFF && in < input.size()) {  // a zero ended the block, unless it was the last
      if (out == output.size()) {
        return Status::over_capacity;
      }
      output[out++] = std::byte{0};
    }
  }
  size = out;
  return Status::ok;
}

}  // namespace wiper::hal
