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

static_assert(kPlanPayloadMax >= kPrimitivePayloadMax, "one buffer serves both records");

Status Records::open(hal::FlashStorage& storage) {
  const std::size_t primitive_slot = slot_bytes(kPrimitivePayloadMax, storage.sector_bytes());
  const std::size_t plan_slot = slot_bytes(kPlanPayloadMax, storage.sector_bytes());
  Result<hal::RecordStore> primitive = hal::RecordStore::create(
      storage, 0, primitive_slot, kPrimitiveRecordKind, kPrimitiveRecordVersion);
  Result<hal::RecordStore> plan = hal::RecordStore::create(storage, 2 * primitive_slot, plan_slot,
                                                           kPlanRecordKind, kPlanRecordVersion);
  Result<hal::RecordStore> progress =
      hal::RecordStore::create(storage, 2 * (primitive_slot + plan_slot),
                               slot_bytes(kProgressPayloadBytes, storage.sector_bytes()),
                               kProgressRecordKind, kProgressRecordVersion);
  const std::size_t progress_slot = slot_bytes(kProgressPayloadBytes, storage.sector_bytes());
  Result<hal::RecordStore> settings =
      hal::RecordStore::create(storage, 2 * (primitive_slot + plan_slot + progress_slot),
                               slot_bytes(kSettingsPayloadBytes, storage.sector_bytes()),
                               kSettingsRecordKind, kSettingsRecordVersion);
  WIPER_TRY(primitive.status());
  WIPER_TRY(plan.status());
  WIPER_TRY(progress.status());
  WIPER_TRY(settings.status());
  primitive_store_.emplace(primitive.value());
  plan_store_.emplace(plan.value());
  progress_store_.emplace(progress.value());
  settings_store_.emplace(settings.value());
  return Status::ok;
}

Records::Loaded Records::load(Primitive& primitive, Plan& plan) {
  Loaded loaded;
  if (!available()) {
    return loaded;
  }
  loaded.primitive = load_from(*primitive_store_, buffer_, primitive);
  loaded.plan = loaded.primitive && load_from(*plan_store_, buffer_, plan);
  return loaded;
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

Status Records::save(const Primitive& primitive) {
  return available() ? save_into(*primitive_store_, primitive, buffer_) : Status::invalid_state;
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
  const Status primitive = primitive_store_->erase();
  const Status plan = erase_plan();
  const Status settings = settings_store_->erase();
  return primitive != Status::ok ? primitive : (plan != Status::ok ? plan : settings);
}

}  // namespace wiper::firmware
