#include "wipe_progress.hpp"

#include <array>

#include "hal/bus/crc32c.hpp"
#include "hal/little_endian.hpp"

namespace wiper::firmware {

std::uint32_t fingerprint(const Plan& plan) {
  std::array<std::byte, 25> bytes{};
  std::uint32_t crc = 0;
  for (const ExecutionCopy<float>& copy : plan.copies) {
    hal::LittleEndianWriter w(bytes);
    w.f32(copy.anchor.x());
    w.f32(copy.anchor.y());
    w.f32(copy.rotation_rad);
    w.f32(copy.scale);
    w.u16(copy.first_via);
    w.u16(copy.via_count);
    w.f32(copy.entry_phase);
    w.u8(copy.reversed ? 1 : 0);
    crc = hal::crc32c(bytes, crc);
  }
  for (const Point2<float>& p : plan.via) {
    hal::LittleEndianWriter w(bytes);
    w.f32(p.x());
    w.f32(p.y());
    crc = hal::crc32c(std::span(bytes).first(8), crc);
  }
  return crc;
}

Result<std::size_t> encode(const WipeProgress& progress, std::span<std::byte> out) {
  if (out.size() < kProgressPayloadBytes) {
    return Status::over_capacity;
  }
  hal::LittleEndianWriter w(out);
  w.u32(progress.plan_fingerprint);
  w.u16(progress.next_copy);
  w.u16(progress.copies);
  return kProgressPayloadBytes;
}

Status decode(std::span<const std::byte> payload, WipeProgress& out) {
  if (payload.size() != kProgressPayloadBytes) {
    return Status::corrupt_record;
  }
  hal::LittleEndianReader r(payload);
  WipeProgress decoded;
  decoded.plan_fingerprint = r.u32();
  decoded.next_copy = r.u16();
  decoded.copies = r.u16();
  if (decoded.copies > kMaxCopies || decoded.next_copy > decoded.copies) {
    return Status::out_of_range;
  }
  out = decoded;
  return Status::ok;
}

void RetainedProgress::write(const WipeProgress& progress) {
  if (!available()) {
    return;
  }
  std::array<std::byte, kBytes> block{};
  hal::LittleEndianWriter w(block);
  w.u32(kMagic);
  (void)encode(progress, std::span(block).subspan(4, kProgressPayloadBytes));
  hal::LittleEndianWriter(block, 4 + kProgressPayloadBytes)
      .u32(hal::crc32c(std::span(block).first(4 + kProgressPayloadBytes)));
  for (std::size_t k = 0; k < kBytes; ++k) {
    memory_[k] = block[k];
  }
}

Status RetainedProgress::read(WipeProgress& out) const {
  if (!available()) {
    return Status::no_record;
  }
  const std::span<const std::byte> block = memory_.first(kBytes);
  const std::uint32_t magic = hal::LittleEndianReader(block).u32();
  const std::uint32_t crc = hal::LittleEndianReader(block, 4 + kProgressPayloadBytes).u32();
  if (magic != kMagic || crc != hal::crc32c(block.first(4 + kProgressPayloadBytes))) {
    return Status::no_record;
  }
  return decode(block.subspan(4, kProgressPayloadBytes), out);
}

}  // namespace wiper::firmware
