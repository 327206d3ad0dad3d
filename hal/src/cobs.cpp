#include "hal/bus/cobs.hpp"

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

namespace {

// The blocks of `input` into `out`. Unchecked: `out` has room for input.size() − 1 bytes,
// which any frame fits (see cobs_decode), so no block needs a capacity check, half of a short
// block's cost (frames of small integers are mostly short blocks).
template <bool kCheckCapacity>
Status decode_blocks(std::span<const std::byte> input, std::span<std::byte> output,
                     std::size_t& size) {
  const std::byte* in = input.data();
  const std::byte* const end = in + input.size();
  std::byte* out = output.data();
  std::byte* const out_end = out + output.size();
  while (in != end) {
    const auto code = static_cast<std::uint8_t>(*in++);
    const std::size_t block = code - std::size_t{1};  // the data bytes that follow the code
    if (code == 0 || block > static_cast<std::size_t>(end - in)) {
      return Status::bad_encoding;
    }
    if (kCheckCapacity && block > static_cast<std::size_t>(out_end - out)) {
      return Status::over_capacity;
    }
    for (const std::byte* const block_end = in + block; in != block_end;) {
      const std::byte b = *in++;
      if (b == std::byte{0}) {
        return Status::bad_encoding;  // a zero inside a block
      }
      *out++ = b;
    }
    if (in == end) {
      break;
    }
    if (code != 0xFF) {  // a zero ended the block (not the last)
      if (kCheckCapacity && out == out_end) {
        return Status::over_capacity;
      }
      *out++ = std::byte{0};
    }
  }
  size = static_cast<std::size_t>(out - output.data());
  return Status::ok;
}

}  // namespace

Status cobs_decode(std::span<const std::byte> input, std::span<std::byte> output,
                   std::size_t& size) {
  size = 0;
  // A block of code c takes c bytes of the input and gives at most c (its c − 1 data bytes and
  // a zero unless it is the last), and the first code byte is overhead: a frame is at least a
  // byte shorter than its encoding.
  if (output.size() + 1 >= input.size()) {
    return decode_blocks<false>(input, output, size);
  }
  return decode_blocks<true>(input, output, size);
}

}  // namespace wiper::hal
