#pragma once

#include <memory>
#include <type_traits>
#include <utility>

#include "algo/core/assert.hpp"
#include "algo/core/status.hpp"

namespace wiper {

/// A value of type T, or the Status that says why there is none. No heap, no exceptions.
/// Reading the value of a failed Result is a programmer error (it asserts).
template <typename T>
class [[nodiscard]] Result {
  static_assert(!std::is_reference_v<T>, "Result holds values");

 public:
  // construct_at, not placement new: CppUTest's leak detector makes `new` a macro in tests.
  // Implicit on purpose: `return value;` and `return Status::x;` both read naturally.
  Result(const T& value) : status_(Status::ok) { std::construct_at(&storage_.value, value); }
  Result(T&& value) : status_(Status::ok) { std::construct_at(&storage_.value, std::move(value)); }
  Result(Status status) : status_(status) { WIPER_ASSERT(status != Status::ok); }

  Result(const Result& other) : status_(other.status_) {
    if (ok()) {
      std::construct_at(&storage_.value, other.storage_.value);
    }
  }
  Result& operator=(const Result& other) {
    if (this != &other) {
      destroy();
      status_ = other.status_;
      if (ok()) {
        std::construct_at(&storage_.value, other.storage_.value);
      }
    }
    return *this;
  }
  ~Result() { destroy(); }

  bool ok() const { return status_ == Status::ok; }
  Status status() const { return status_; }

  const T& value() const {
    WIPER_ASSERT(ok());
    return storage_.value;
  }
  T& value() {
    WIPER_ASSERT(ok());
    return storage_.value;
  }
  const T& operator*() const { return value(); }
  T& operator*() { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  T value_or(const T& fallback) const { return ok() ? storage_.value : fallback; }

 private:
  void destroy() {
    if (ok()) {
      std::destroy_at(&storage_.value);
    }
  }

  union Storage {
    Storage() {}
    ~Storage() {}
    Storage(const Storage&) = delete;
    Storage& operator=(const Storage&) = delete;
    T value;
  } storage_;
  Status status_;
};

}  // namespace wiper
