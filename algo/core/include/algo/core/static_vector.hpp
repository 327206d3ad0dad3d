#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "algo/core/assert.hpp"
#include "algo/core/status.hpp"

namespace wiper {

/// A vector whose capacity is fixed at compile time. Storage is inline (no heap); going past the
/// capacity is reported as Status::over_capacity and changes nothing. Functions that do not care
/// about the capacity take a std::span of the elements instead of the StaticVector itself.
template <typename T, std::size_t Capacity>
class StaticVector {
  static_assert(Capacity > 0, "a zero-capacity StaticVector cannot hold anything");

 public:
  using value_type = T;

  StaticVector() = default;
  ~StaticVector() = default;
  // Copies only the elements in use: the rest may be uninitialised (Eigen types do not
  // zero themselves), and reading them would be undefined.
  StaticVector(const StaticVector& other) : size_(other.size_) {
    for (std::size_t i = 0; i < size_; ++i) {
      items_[i] = other.items_[i];
    }
  }
  StaticVector& operator=(const StaticVector& other) {
    if (this != &other) {
      for (std::size_t i = 0; i < other.size_; ++i) {
        items_[i] = other.items_[i];
      }
      size_ = other.size_;
    }
    return *this;
  }

  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }

  Status push_back(const T& value) {
    if (full()) {
      return Status::over_capacity;
    }
    items_[size_++] = value;
    return Status::ok;
  }

  /// Replaces the contents with `values`; on over_capacity the old contents stay.
  Status assign(std::span<const T> values) {
    if (values.size() > Capacity) {
      return Status::over_capacity;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      items_[i] = values[i];
    }
    size_ = values.size();
    return Status::ok;
  }

  /// Resizes to `count` elements; added elements are `fill`. Over capacity changes nothing.
  Status resize(std::size_t count, const T& fill = T{}) {
    if (count > Capacity) {
      return Status::over_capacity;
    }
    for (std::size_t i = size_; i < count; ++i) {
      items_[i] = fill;
    }
    size_ = count;
    return Status::ok;
  }

  void pop_back() {
    WIPER_ASSERT(size_ > 0);
    --size_;
  }
  void clear() { size_ = 0; }

  T& operator[](std::size_t index) {
    WIPER_ASSERT(index < size_);
    return items_[index];
  }
  const T& operator[](std::size_t index) const {
    WIPER_ASSERT(index < size_);
    return items_[index];
  }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }
  T* data() { return items_.data(); }
  const T* data() const { return items_.data(); }

  std::span<T> span() { return {items_.data(), size_}; }
  std::span<const T> span() const { return {items_.data(), size_}; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t size_ = 0;
};

}  // namespace wiper
