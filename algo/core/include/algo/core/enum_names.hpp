#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

namespace wiper {

/// The name of `value` from `names`, the enumerators' names in declaration order (the
/// enumeration counts from 0); `fallback` for a value outside it. Pair the table with a
/// static_assert that its size is the last enumerator + 1.
template <typename Enum, std::size_t N>
constexpr const char* enum_name(Enum value, const std::array<const char*, N>& names,
                                const char* fallback) {
  static_assert(std::is_enum_v<Enum>);
  const auto index = static_cast<std::size_t>(value);
  return index < N ? names[index] : fallback;
}

}  // namespace wiper
