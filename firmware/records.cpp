#include "records.hpp"

#include <span>

namespace wiper::firmware {
namespace {

// A slot holds the record's header (64 bytes with the program unit's padding, at most) and the
// largest payload, in whole sectors.
std::size_t slot_bytes(std::size_t payload_max, std::size_t sector) {
  return (payload_max + 64 + sector - 1) / sector * sector;
}

template <typename Record>
Status save_into(hal::RecordStore& store, const Record& record, std::span<std::byte> buffer) {
  const Result<std::size_t> n = encode(record, buffer);
  WIPER_TRY(n.status());
  return store.save(buffer.first(*n)).status();
}

template <typename Record>
bool load_from(const hal::RecordStore& store, std::span<std::byte> buffer, Record& out) {
  const Result<hal::StoredRecord> stored = store.load(buffer);
  return stored.ok() && decode(buffer.first(stored->payload_bytes), out) == Status::ok;
}

}  // namespace

Status Records::open(hal::FlashStorage& storage) {
  const std::size_t sector = storage.sector_bytes();
  // The library in place of the version-1 primitive record, which the library's slots cover
  // (one 128 KiB sector a slot on the STM32H743, as before; two 4 KiB sectors on the MPS2's).
  const std::size_t library_slot = slot_bytes(kLibraryPayloadMax, sector);
  const std::size_t plan_at = 2 * library_slot;
  const std::size_t plan_slot = slot_bytes(kPlanPayloadMax, sector);
  const std::size_t progress_at = plan_at + 2 * plan_slot;
  const std::size_t progress_slot = slot_bytes(kProgressPayloadBytes, sector);
  const std::size_t settings_at = progress_at + 2 * progress_slot;
  Result<hal::RecordStore> library = hal::RecordStore::create(
      storage, 0, library_slot, kPrimitiveRecordKind, kLibraryRecordVersion);
  Result<hal::RecordStore> version1 =
      hal::RecordStore::create(storage, 0, slot_bytes(kPrimitivePayloadMax, sector),
                               kPrimitiveRecordKind, kPrimitiveRecordVersion);
  Result<hal::RecordStore> plan =
      hal::RecordStore::create(storage, plan_at, plan_slot, kPlanRecordKind, kPlanRecordVersion);
  Result<hal::RecordStore> progress = hal::RecordStore::create(
      storage, progress_at, progress_slot, kProgressRecordKind, kProgressRecordVersion);
  Result<hal::RecordStore> settings =
      hal::RecordStore::create(storage, settings_at, slot_bytes(kSettingsPayloadBytes, sector),
                               kSettingsRecordKind, kSettingsRecordVersion);
  WIPER_TRY(library.status());
  WIPER_TRY(version1.status());
  WIPER_TRY(plan.status());
  WIPER_TRY(progress.status());
  WIPER_TRY(settings.status());
  library_store_.emplace(library.value());
  version1_store_.emplace(version1.value());
  plan_store_.emplace(plan.value());
  progress_store_.emplace(progress.value());
  settings_store_.emplace(settings.value());
  return Status::ok;
}

Status Records::read_library() {
  if (!available()) {
    return Status::ok;  // the library in RAM is the board's
  }
  const Result<hal::StoredRecord> stored = library_store_->load(buffer_);
  if (stored.ok()) {
    return library_.open(stored->payload_bytes);
  }
  if (stored.status() != Status::no_record && stored.status() != Status::incompatible_version) {
    return stored.status();
  }
  // No library yet: a primitive the firmware before it stored is the one stroke, in use. It
  // stays in flash until the first library is saved beside it.
  const Result<hal::StoredRecord> old = version1_store_->load(buffer_);
  Primitive primitive;  // out of the buffer before the library is made there
  const Status decoded =
      old.ok() ? decode(std::span(buffer_).first(old->payload_bytes), primitive) : old.status();
  library_.clear();
  if (decoded == Status::no_record) {
    // Neither: an empty library, or one of a later version that is not to be overwritten.
    return stored.status() == Status::no_record ? Status::ok : stored.status();
  }
  WIPER_TRY(decoded);
  return library_.put(StrokeName::fallback(), primitive);
}

Status Records::save_library() {
  if (available()) {
    WIPER_TRY(library_store_->save(library_.payload()).status());
  }
  strokes_ = library_.directory();
  return Status::ok;
}

Result<std::size_t> Records::find_stroke(const StrokeName& name) {
  WIPER_TRY(read_library());
  const std::optional<std::size_t> found = library_.directory().find(name);
  return found ? Result<std::size_t>(*found) : Result<std::size_t>(Status::no_record);
}

Records::Loaded Records::load(Primitive& primitive, Plan& plan) {
  Loaded loaded;
  if (!available()) {
    return loaded;
  }
  loaded.library = read_library();
  strokes_ = library_.directory();
  loaded.primitive =
      strokes_.used() != nullptr && library_.stroke(strokes_.in_use, primitive) == Status::ok;
  loaded.plan = loaded.primitive && load_from(*plan_store_, buffer_, plan);
  return loaded;
}

Status Records::put_stroke(const StrokeName& name, const Primitive& primitive) {
  WIPER_TRY(read_library());
  WIPER_TRY(library_.put(name, primitive));
  return save_library();
}

Status Records::use_stroke(const StrokeName& name, Primitive& out) {
  const Result<std::size_t> index = find_stroke(name);
  WIPER_TRY(index.status());
  WIPER_TRY(library_.use(*index));
  WIPER_TRY(save_library());
  return library_.stroke(*index, out);
}

Status Records::forget_stroke(const StrokeName& name) {
  const Result<std::size_t> index = find_stroke(name);
  WIPER_TRY(index.status());
  WIPER_TRY(library_.forget(*index));
  return save_library();
}

Status Records::load(WipeProgress& progress) {
  if (!available()) {
    return Status::invalid_state;
  }
  const Result<hal::StoredRecord> stored = progress_store_->load(buffer_);
  WIPER_TRY(stored.status());
  return decode(std::span(buffer_).first(stored->payload_bytes), progress);
}

Status Records::load(BoardSettings& settings) {
  if (!available()) {
    return Status::invalid_state;
  }
  const Result<hal::StoredRecord> stored = settings_store_->load(buffer_);
  WIPER_TRY(stored.status());
  return decode(std::span(buffer_).first(stored->payload_bytes), settings);
}

Status Records::save(const Plan& plan) {
  return available() ? save_into(*plan_store_, plan, buffer_) : Status::invalid_state;
}

Status Records::save(const WipeProgress& progress) {
  return available() ? save_into(*progress_store_, progress, buffer_) : Status::invalid_state;
}

Status Records::save(const BoardSettings& settings) {
  return available() ? save_into(*settings_store_, settings, buffer_) : Status::invalid_state;
}

Status Records::erase_plan() {
  if (!available()) {
    return Status::invalid_state;
  }
  const Status plan = plan_store_->erase();
  const Status progress = progress_store_->erase();
  return plan != Status::ok ? plan : progress;
}

Status Records::erase() {
  if (!available()) {
    return Status::invalid_state;
  }
  const Status library = library_store_->erase();  // (the version-1 record's slots with it)
  const Status plan = erase_plan();
  const Status settings = settings_store_->erase();
  library_.clear();
  strokes_ = library_.directory();
  return library != Status::ok ? library : (plan != Status::ok ? plan : settings);
}

}  // namespace wiper::firmware
