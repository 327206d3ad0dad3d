#pragma once

#include <array>
#include <cstddef>
#include <optional>

#include "algo/core/status.hpp"
#include "board_settings.hpp"
#include "hal/flash_storage.hpp"
#include "hal/record_store.hpp"
#include "stored_data.hpp"
#include "wipe_progress.hpp"

namespace wiper::firmware {

/// The board's records in flash (docs/persistence.md): the learnt primitive, the plan, the
/// wipe's progress and the bench's settings, each an A/B record store, in that order. Without
/// storage every call is a no-op that says so (invalid_state).
class Records {
 public:
  /// Lays the two stores out on `storage` from byte 0. The record store's errors pass through
  /// (a flash too small); the records are unavailable then.
  Status open(hal::FlashStorage& storage);
  bool available() const { return primitive_store_.has_value(); }

  /// The newest valid primitive and, if it loaded, the plan made with it; false where there is
  /// none (or it does not decode: `out` untouched then).
  struct Loaded {
    bool primitive = false;
    bool plan = false;
  };
  Loaded load(Primitive& primitive, Plan& plan);

  /// The newest valid progress: no_record without one; the store's and decoder's errors.
  Status load(WipeProgress& progress);
  /// The newest valid settings, likewise.
  Status load(BoardSettings& settings);

  /// Saves one record. The encoder's and the store's errors pass through.
  Status save(const Primitive& primitive);
  Status save(const Plan& plan);
  Status save(const WipeProgress& progress);
  Status save(const BoardSettings& settings);

  /// Erases the plan and its progress (a plan made for another frame): the plan no longer loads.
  Status erase_plan();
  /// Erases all four (a factory reset): load() finds nothing afterwards.
  Status erase();

 private:
  std::optional<hal::RecordStore> primitive_store_;
  std::optional<hal::RecordStore> plan_store_;
  std::optional<hal::RecordStore> progress_store_;
  std::optional<hal::RecordStore> settings_store_;
  std::array<std::byte, kPlanPayloadMax> buffer_{};
};

}  // namespace wiper::firmware
