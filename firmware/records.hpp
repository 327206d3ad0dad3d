#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>

#include "algo/core/status.hpp"
#include "board_settings.hpp"
#include "hal/flash_storage.hpp"
#include "hal/record_store.hpp"
#include "stored_data.hpp"
#include "stroke_library.hpp"
#include "wipe_progress.hpp"

namespace wiper::firmware {

/// The board's records in flash (docs/persistence.md): the stroke library (up to kMaxStrokes
/// learnt primitives by name, and the one in use), the plan, the wipe's progress and the bench's
/// settings, each an A/B record store, in that order. Without storage the library lives in RAM
/// alone (a restart loses it) and every other call is a no-op that says so (invalid_state).
class Records {
 public:
  /// Lays the stores out on `storage` from byte 0. The record store's errors pass through
  /// (a flash too small); the records are unavailable then.
  Status open(hal::FlashStorage& storage);
  bool available() const { return library_store_.has_value(); }

  /// The library (a version-1 primitive record, one stroke, loads as the stroke "stroke" in
  /// use), the stroke in use into `primitive` and, if it loaded, the plan made with it.
  struct Loaded {
    bool primitive = false;
    bool plan = false;
    Status library = Status::ok;  ///< why no library loaded (none stored is ok: an empty one)
  };
  Loaded load(Primitive& primitive, Plan& plan);

  /// What the library holds (as last loaded or saved).
  const StrokeDirectory& strokes() const { return strokes_; }
  /// Library edits, each saved before strokes() shows it: the library is read (from flash, a
  /// version-1 record as in load()), edited, saved whole. Their errors: the library's read and
  /// the store's, and put()'s (over_capacity: a name beyond kMaxStrokes), no_record for a name
  /// the library does not hold. use_stroke() then decodes the stroke into `out`.
  Status put_stroke(const StrokeName& name, const Primitive& primitive);
  Status use_stroke(const StrokeName& name, Primitive& out);
  Status forget_stroke(const StrokeName& name);

  /// The newest valid progress: no_record without one; the store's and decoder's errors.
  Status load(WipeProgress& progress);
  /// The newest valid settings, likewise.
  Status load(BoardSettings& settings);

  /// Saves one record. The encoder's and the store's errors pass through.
  Status save(const Plan& plan);
  Status save(const WipeProgress& progress);
  Status save(const BoardSettings& settings);

  /// Erases the plan and its progress (a plan made for another frame or stroke): the plan no
  /// longer loads.
  Status erase_plan();
  /// Erases all four (a factory reset): load() finds nothing afterwards, strokes() is empty.
  Status erase();

 private:
  /// The library into library_: flash's newest (none: empty; a version-1 record: migrated),
  /// or, without storage, as it is.
  Status read_library();
  /// library_ into flash, then into strokes_.
  Status save_library();
  /// The library read, the index of `name` in it: no_record if it is not there.
  Result<std::size_t> find_stroke(const StrokeName& name);

  std::optional<hal::RecordStore> library_store_;
  std::optional<hal::RecordStore> version1_store_;  // the primitive record before the library
  std::optional<hal::RecordStore> plan_store_;
  std::optional<hal::RecordStore> progress_store_;
  std::optional<hal::RecordStore> settings_store_;
  // One buffer for every record: the library's payload is edited in place in it.
  std::array<std::byte, std::max(kPlanPayloadMax, kLibraryPayloadMax)> buffer_{};
  StrokeLibrary library_{buffer_};
  StrokeDirectory strokes_;
};

}  // namespace wiper::firmware
