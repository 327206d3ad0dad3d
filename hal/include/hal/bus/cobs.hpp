#pragma once

#include <cstddef>
#include <span>

#include "algo/core/status.hpp"

namespace wiper::hal {

/// Consistent Overhead Byte Stuffing: a frame becomes bytes without 0x00, so 0x00 delimits
/// frames on a byte stream (the UART transport). Overhead: one byte per 254, plus one.
constexpr std::size_t cobs_max_encoded_size(std::size_t size) {
  return size + size / 254 + 1;
}

/// Encodes `input` into `output` (no delimiter); returns the encoded size, or 0 if `output` is
/// smaller than cobs_max_encoded_size(input.size()).
std::size_t cobs_encode(std::span<const std::byte> input, std::span<std::byte> output);

/// Decodes one encoded frame (without its delimiter) into `output`; `size` gets the decoded
/// size. bad_encoding for a zero byte or a code running past the end, over_capacity when
/// `output` is too small; `size` is 0 then.
Status cobs_decode(std::span<const std::byte> input, std::span<std::byte> output,
                   std::size_t& size);

}  // namespace wiper::hal
