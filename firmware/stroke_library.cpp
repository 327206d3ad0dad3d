#include "stroke_library.hpp"

#include <cstring>

#include "hal/little_endian.hpp"

namespace wiper::firmware {
namespace {

constexpr std::size_t kLibraryHeaderBytes = 4;

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

}  // namespace

Result<StrokeName> StrokeName::parse(std::string_view text) {
  if (text.empty() || text.size() > kMaxStrokeNameChars || !(text[0] >= 'a' && text[0] <= 'z')) {
    return Status::malformed_input;
  }
  StrokeName name;
  for (const char c : text) {
    if (!name_char(c)) {
      return Status::malformed_input;
    }
    name.chars_[name.size_++] = c;
  }
  return name;
}

StrokeName StrokeName::fallback() {
  return parse("stroke").value();
}

std::optional<std::size_t> StrokeDirectory::find(const StrokeName& name) const {
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    if (strokes[i].name == name) {
      return i;
    }
  }
  return std::nullopt;
}

StrokeLibrary::StrokeLibrary(std::span<std::byte> buffer) : buffer_(buffer) {
  clear();
}

void StrokeLibrary::write_header(std::size_t count, std::uint8_t in_use) {
  hal::LittleEndianWriter w(buffer_);
  w.u8(static_cast<std::uint8_t>(count));
  w.u8(in_use);
  w.u16(0);  // reserved
}

void StrokeLibrary::clear() {
  directory_ = {};
  bytes_ = 0;
  if (buffer_.size() >= kLibraryHeaderBytes) {
    write_header(0, StrokeDirectory::kNoneInUse);
    bytes_ = kLibraryHeaderBytes;
  }
  offsets_[0] = bytes_;
}

Status StrokeLibrary::open(std::size_t bytes) {
  StrokeDirectory found;
  std::array<std::size_t, kMaxStrokes + 1> offsets{};
  Status status = bytes > buffer_.size()        ? Status::over_capacity
                  : bytes < kLibraryHeaderBytes ? Status::corrupt_record
                                                : Status::ok;
  std::size_t at = kLibraryHeaderBytes;
  if (status == Status::ok) {
    const std::span<const std::byte> payload = buffer_.first(bytes);
    hal::LittleEndianReader r(payload);
    const std::size_t count = r.u8();
    found.in_use = r.u8();
    status = r.u16() != 0          ? Status::corrupt_record
             : count > kMaxStrokes ? Status::over_capacity
             : found.in_use != StrokeDirectory::kNoneInUse && found.in_use >= count
                 ? Status::out_of_range
                 : Status::ok;
    Primitive check;  // each stroke is decoded whole: the one `use` takes later must load
    for (std::size_t i = 0; status == Status::ok && i < count; ++i) {
      offsets[i] = at;
      if (bytes - at < kStrokeNameBytes) {
        status = Status::corrupt_record;
        break;
      }
      const auto length = static_cast<std::size_t>(payload[at]);
      const auto* chars = reinterpret_cast<const char*>(payload.data() + at + 1);
      const Result<StrokeName> name = length <= kMaxStrokeNameChars
                                          ? StrokeName::parse({chars, length})
                                          : Result<StrokeName>(Status::corrupt_record);
      bool padded = true;
      for (std::size_t k = length; name.ok() && k < kMaxStrokeNameChars; ++k) {
        padded = padded && chars[k] == '\0';
      }
      if (!name.ok() || !padded || found.find(*name)) {
        status = Status::corrupt_record;  // (a name twice: `use` could not tell them apart)
        break;
      }
      at += kStrokeNameBytes;
      const Result<std::size_t> n = stored_primitive_bytes(payload.subspan(at));
      status = !n.ok() || *n > bytes - at ? Status::corrupt_record
                                          : decode(payload.subspan(at, *n), check);
      if (status == Status::ok) {
        at += *n;
        (void)found.strokes.push_back({*name, check.period_s, check.nrms,
                                       static_cast<std::uint8_t>(check.models[0].size()),
                                       static_cast<std::uint16_t>(check.hull.size())});
      }
    }
    if (status == Status::ok && at != bytes) {
      status = Status::corrupt_record;
    }
  }
  if (status != Status::ok) {
    clear();
    return status;
  }
  offsets[found.strokes.size()] = at;
  directory_ = found;
  offsets_ = offsets;
  bytes_ = bytes;
  return Status::ok;
}

Status StrokeLibrary::stroke(std::size_t index, Primitive& out) const {
  if (index >= directory_.strokes.size()) {
    return Status::out_of_range;
  }
  const std::size_t at = offsets_[index] + kStrokeNameBytes;
  return decode(buffer_.subspan(at, offsets_[index + 1] - at), out);
}

Status StrokeLibrary::put(const StrokeName& name, const Primitive& primitive) {
  const std::optional<std::size_t> index = directory_.find(name);
  if (!index && directory_.strokes.full()) {
    return Status::over_capacity;
  }
  std::array<std::byte, kPrimitivePayloadMax> encoded{};
  const Result<std::size_t> n = encode(primitive, encoded);
  WIPER_TRY(n.status());
  {
    Primitive check;
    WIPER_TRY(decode(std::span(encoded).first(*n), check));
  }
  const std::size_t count = directory_.strokes.size();
  const std::size_t at = index ? offsets_[*index] : bytes_;
  const std::size_t old_end = index ? offsets_[*index + 1] : bytes_;
  const std::size_t end = at + kStrokeNameBytes + *n;
  const std::size_t total = bytes_ - (old_end - at) + (end - at);
  if (total > buffer_.size()) {
    return Status::over_capacity;
  }
  // The strokes after it move to where this one now ends; the order is kept.
  std::memmove(buffer_.data() + end, buffer_.data() + old_end, bytes_ - old_end);
  const std::string_view chars = name.view();
  std::memset(buffer_.data() + at, 0, kStrokeNameBytes);
  buffer_[at] = static_cast<std::byte>(chars.size());
  std::memcpy(buffer_.data() + at + 1, chars.data(), chars.size());
  std::memcpy(buffer_.data() + at + kStrokeNameBytes, encoded.data(), *n);
  write_header(index ? count : count + 1, static_cast<std::uint8_t>(index ? *index : count));
  return open(total);
}

Status StrokeLibrary::use(std::size_t index) {
  if (index >= directory_.strokes.size()) {
    return Status::out_of_range;
  }
  directory_.in_use = static_cast<std::uint8_t>(index);
  write_header(directory_.strokes.size(), directory_.in_use);
  return Status::ok;
}

Status StrokeLibrary::forget(std::size_t index) {
  const std::size_t count = directory_.strokes.size();
  if (index >= count) {
    return Status::out_of_range;
  }
  const std::uint8_t in_use = directory_.in_use;
  const std::uint8_t kept = in_use == index ? StrokeDirectory::kNoneInUse
                            : in_use != StrokeDirectory::kNoneInUse && in_use > index
                                ? static_cast<std::uint8_t>(in_use - 1)
                                : in_use;
  const std::size_t at = offsets_[index];
  const std::size_t next = offsets_[index + 1];
  std::memmove(buffer_.data() + at, buffer_.data() + next, bytes_ - next);
  write_header(count - 1, kept);
  return open(bytes_ - (next - at));
}

}  // namespace wiper::firmware
