#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/result.hpp"
#include "hal/flash_storage.hpp"

namespace wiper::hal {

/// Where a record came from.
struct StoredRecord {
  std::uint32_t sequence = 0;     ///< +1 per save, wraps mod 2³² (compared in serial order)
  std::size_t payload_bytes = 0;  ///< what load() wrote
  std::uint8_t slot = 0;          ///< 0 = A, 1 = B
};

/// A versioned, CRC-checked record kept in two flash slots (A/B) so that a power cut at any
/// point of a save leaves the previous record or the saved one, never a torn one
/// (docs/persistence.md). Each slot is whole sectors: a 24-byte header (padded to the flash's
/// program unit), then the payload.
///
/// A save erases the slot that does not hold the newest valid record, programs the payload and
/// only then the header, whose CRC covers itself and whose payload CRC covers the payload: until
/// the header's last byte is programmed the target slot does not validate, and the old slot is
/// never touched. Load picks the valid slot with the later sequence number.
class RecordStore {
 public:
  static constexpr std::size_t kHeaderBytes = 24;
  static constexpr std::uint32_t kMagic = 0x43455257u;  // "WREC" little-endian

  /// A store on `flash` at [first_byte, first_byte + 2 · slot_bytes). out_of_range if that
  /// leaves the flash or does not start or end on sector boundaries, degenerate_input if a
  /// slot cannot hold a header and one payload byte or the program unit does not divide the
  /// sector. `kind` tells records apart (a primitive
  /// from a plan); `version` is the payload's format.
  static Result<RecordStore> create(FlashStorage& flash, std::size_t first_byte,
                                    std::size_t slot_bytes, std::uint16_t kind,
                                    std::uint16_t version);

  /// The largest payload a save takes.
  std::size_t capacity_bytes() const { return slot_bytes_ - payload_offset_; }
  /// Where the payload starts in a slot: the header rounded up to the flash's program unit.
  std::size_t payload_offset() const { return payload_offset_; }

  /// Copies the newest valid record's payload into `payload`. no_record if neither slot holds a
  /// valid record of this kind; incompatible_version if the newest was written in another
  /// format version; over_capacity if `payload` is too small for it (nothing written then);
  /// a read error of the flash as it comes.
  Result<StoredRecord> load(std::span<std::byte> payload) const;

  /// Stores `payload` as the newest record. empty_input for no bytes, over_capacity beyond
  /// capacity_bytes(); the flash's error (timeout for a power cut) if a write fails — the
  /// previous record then still loads. On ok the saved record has been read back and checked.
  Result<StoredRecord> save(std::span<const std::byte> payload);

  /// Erases both slots (a factory reset): load() answers no_record afterwards.
  Status erase();

 private:
  struct SlotHeader {
    std::uint16_t version = 0;
    std::uint32_t sequence = 0;
    std::size_t payload_bytes = 0;
  };
  struct Newest {
    bool found = false;
    std::uint8_t slot = 0;
    SlotHeader header{};
  };

  RecordStore(FlashStorage& flash, std::size_t first_byte, std::size_t slot_bytes,
              std::uint16_t kind, std::uint16_t version)
      : flash_(&flash),
        first_byte_(first_byte),
        slot_bytes_(slot_bytes),
        payload_offset_((kHeaderBytes + flash.program_unit_bytes() - 1) /
                        flash.program_unit_bytes() * flash.program_unit_bytes()),
        kind_(kind),
        version_(version) {}

  std::size_t slot_offset(std::uint8_t slot) const { return first_byte_ + slot * slot_bytes_; }
  /// ok and `header` filled if the slot holds an intact record of this kind (any version).
  Status read_valid(std::uint8_t slot, SlotHeader& header) const;
  Result<Newest> newest() const;
  Status erase_slot(std::uint8_t slot);

  FlashStorage* flash_;
  std::size_t first_byte_;
  std::size_t slot_bytes_;
  std::size_t payload_offset_;
  std::uint16_t kind_;
  std::uint16_t version_;
};

}  // namespace wiper::hal
