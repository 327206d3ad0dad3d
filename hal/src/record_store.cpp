#include "hal/record_store.hpp"

#include <algorithm>
#include <array>

#include "hal/bus/crc32c.hpp"
#include "hal/little_endian.hpp"

namespace wiper::hal {
namespace {

constexpr std::size_t kHeaderCrcBytes = 20;  // the header up to its own CRC
constexpr std::size_t kChunkBytes = 64;      // payload CRCs are computed through this buffer

// Serial-number order (RFC 1982): a is later than b if it is less than 2³¹ ahead.
bool later(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace

Result<RecordStore> RecordStore::create(FlashStorage& flash, std::size_t first_byte,
                                        std::size_t slot_bytes, std::uint16_t kind,
                                        std::uint16_t version) {
  const std::size_t sector = flash.sector_bytes();
  const std::size_t size = flash.size_bytes();
  if (sector == 0 || slot_bytes == 0 || first_byte % sector != 0 || slot_bytes % sector != 0 ||
      first_byte > size || slot_bytes > (size - first_byte) / 2) {
    return Status::out_of_range;
  }
  const std::size_t unit = flash.program_unit_bytes();
  if (unit == 0 || sector % unit != 0 || slot_bytes <= (kHeaderBytes + unit - 1) / unit * unit) {
    return Status::degenerate_input;
  }
  return RecordStore(flash, first_byte, slot_bytes, kind, version);
}

Status RecordStore::read_valid(std::uint8_t slot, SlotHeader& header) const {
  std::array<std::byte, kHeaderBytes> raw{};
  WIPER_TRY(flash_->read(slot_offset(slot), raw));
  LittleEndianReader r(raw);
  const std::uint32_t magic = r.u32();
  const std::uint16_t kind = r.u16();
  SlotHeader found;
  found.version = r.u16();
  found.sequence = r.u32();
  found.payload_bytes = r.u32();
  const std::uint32_t payload_crc = r.u32();
  const std::uint32_t header_crc = r.u32();
  if (magic != kMagic || header_crc != crc32c(std::span(raw).first(kHeaderCrcBytes)) ||
      kind != kind_ || found.payload_bytes == 0 || found.payload_bytes > capacity_bytes()) {
    return Status::no_record;
  }
  std::array<std::byte, kChunkBytes> chunk{};
  std::uint32_t crc = 0;
  for (std::size_t done = 0; done < found.payload_bytes;) {
    const std::size_t n = std::min(kChunkBytes, found.payload_bytes - done);
    WIPER_TRY(flash_->read(slot_offset(slot) + payload_offset_ + done, std::span(chunk).first(n)));
    crc = crc32c(std::span(chunk).first(n), crc);
    done += n;
  }
  if (crc != payload_crc) {
    return Status::no_record;
  }
  header = found;
  return Status::ok;
}

Result<RecordStore::Newest> RecordStore::newest() const {
  Newest best;
  for (std::uint8_t slot = 0; slot < 2; ++slot) {
    SlotHeader header;
    const Status status = read_valid(slot, header);
    if (status == Status::no_record) {
      continue;  // erased, torn or another kind: not a candidate
    }
    if (status != Status::ok) {
      return status;
    }
    if (!best.found || later(header.sequence, best.header.sequence)) {
      best = {true, slot, header};
    }
  }
  return best;
}

Result<StoredRecord> RecordStore::load(std::span<std::byte> payload) const {
  const Result<Newest> newest_record = newest();
  WIPER_TRY(newest_record.status());
  const Newest& n = newest_record.value();
  if (!n.found) {
    return Status::no_record;
  }
  if (n.header.version != version_) {
    return Status::incompatible_version;
  }
  if (n.header.payload_bytes > payload.size()) {
    return Status::over_capacity;
  }
  WIPER_TRY(
      flash_->read(slot_offset(n.slot) + payload_offset_, payload.first(n.header.payload_bytes)));
  return StoredRecord{n.header.sequence, n.header.payload_bytes, n.slot};
}

Status RecordStore::erase_slot(std::uint8_t slot) {
  for (std::size_t at = 0; at < slot_bytes_; at += flash_->sector_bytes()) {
    WIPER_TRY(flash_->erase_sector(slot_offset(slot) + at));
  }
  return Status::ok;
}

Result<StoredRecord> RecordStore::save(std::span<const std::byte> payload) {
  if (payload.empty()) {
    return Status::empty_input;
  }
  if (payload.size() > capacity_bytes()) {
    return Status::over_capacity;
  }
  const Result<Newest> newest_record = newest();
  WIPER_TRY(newest_record.status());
  const Newest& n = newest_record.value();
  const std::uint8_t target = n.found ? static_cast<std::uint8_t>(1 - n.slot) : 0;
  const std::uint32_t sequence = n.found ? n.header.sequence + 1 : 1;

  WIPER_TRY(erase_slot(target));
  WIPER_TRY(flash_->program(slot_offset(target) + payload_offset_, payload));
  // The header last: the record exists from its last byte on.
  std::array<std::byte, kHeaderBytes> raw{};
  LittleEndianWriter w(raw);
  w.u32(kMagic);
  w.u16(kind_);
  w.u16(version_);
  w.u32(sequence);
  w.u32(static_cast<std::uint32_t>(payload.size()));
  w.u32(crc32c(payload));
  w.u32(crc32c(std::span(raw).first(kHeaderCrcBytes)));
  WIPER_TRY(flash_->program(slot_offset(target), raw));

  SlotHeader written;
  const Status check = read_valid(target, written);
  if (check == Status::no_record || (check == Status::ok && written.sequence != sequence)) {
    return Status::timeout;  // the flash did not keep what was programmed
  }
  WIPER_TRY(check);
  return StoredRecord{sequence, payload.size(), target};
}

Status RecordStore::erase() {
  WIPER_TRY(erase_slot(0));
  return erase_slot(1);
}

}  // namespace wiper::hal
