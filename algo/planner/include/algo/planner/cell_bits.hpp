#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace wiper {

/// One bit per raster cell (by the grid's index), tested a word at a time over a row's run of
/// cells: the layout's "may a copy touch these?" tests on every proposal.
template <std::size_t MaxCells>
class CellBits {
 public:
  void clear() { words_.fill(0u); }
  void set(std::size_t cell, bool value) {
    const std::uint32_t bit = std::uint32_t{1} << (cell % 32);
    words_[cell / 32] = value ? (words_[cell / 32] | bit) : (words_[cell / 32] & ~bit);
  }
  bool test(std::size_t cell) const { return (words_[cell / 32] >> (cell % 32) & 1u) != 0; }
  /// Whether any of cells [first, last] (first <= last) is set.
  bool any_in(std::size_t first, std::size_t last) const {
    const std::size_t first_word = first / 32;
    const std::size_t last_word = last / 32;
    const std::uint32_t head = ~std::uint32_t{0} << (first % 32);
    const std::uint32_t tail = ~std::uint32_t{0} >> (31 - last % 32);
    if (first_word == last_word) {
      return (words_[first_word] & head & tail) != 0;
    }
    if ((words_[first_word] & head) != 0 || (words_[last_word] & tail) != 0) {
      return true;
    }
    for (std::size_t w = first_word + 1; w < last_word; ++w) {
      if (words_[w] != 0) {
        return true;
      }
    }
    return false;
  }

 private:
  std::array<std::uint32_t, (MaxCells + 31) / 32> words_{};
};

}  // namespace wiper
