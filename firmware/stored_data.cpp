#include "stored_data.hpp"

#include <cmath>

#include "algo/core/scalar_math.hpp"
#include "hal/little_endian.hpp"

namespace wiper::firmware {
namespace {

constexpr std::size_t kPrimitiveHeaderBytes = 16;
constexpr std::size_t kKernelBytes = 12;
constexpr std::size_t kPointBytes = 8;
constexpr std::size_t kPlanHeaderBytes = 4;
constexpr std::size_t kCopyBytes = 20;
constexpr float kShortestPeriodS = 0.01f;
constexpr float kLongestPeriodS = 60.0f;

std::size_t primitive_bytes(std::size_t kernels, std::size_t hull) {
  return kPrimitiveHeaderBytes + kKernelBytes * kernels + kPointBytes * hull;
}

std::size_t plan_bytes(std::size_t copies, std::size_t via) {
  return kPlanHeaderBytes + kCopyBytes * copies + kPointBytes * via;
}

void write_point(hal::LittleEndianWriter& w, const Point2<float>& p) {
  w.f32(p.x());
  w.f32(p.y());
}

Point2<float> read_point(hal::LittleEndianReader& r) {
  const float x = r.f32();
  return {x, r.f32()};
}

bool finite(const Point2<float>& p) {
  return is_finite(p.x()) && is_finite(p.y());
}

// Each kernel is at most |w| (Eq. (6)), so the weights' absolute sum bounds |f(φ)|: beyond this
// many metres a payload is no stroke, and its sum could overflow float (stored_payload_fuzz).
constexpr double kMaxWeightSumM = 1e6;

Status read_model(hal::LittleEndianReader& r, std::size_t count, Model& out) {
  std::array<GaussKernel<float>, kMaxKernels> kernels{};
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    kernels[i].weight = r.f32();
    kernels[i].center = r.f32();
    kernels[i].width = r.f32();
    weight_sum += std::fabs(static_cast<double>(kernels[i].weight));
  }
  if (std::isfinite(weight_sum) && weight_sum > kMaxWeightSumM) {
    return Status::out_of_range;  // (a NaN or an infinity is the model's non_finite_input)
  }
  Result<Model> model = Model::create(std::span<const GaussKernel<float>>(kernels.data(), count));
  WIPER_TRY(model.status());
  out = model.value();
  return Status::ok;
}

}  // namespace

std::size_t encoded_bytes(const Primitive& primitive) {
  return primitive_bytes(primitive.models[0].size() + primitive.models[1].size(),
                         primitive.hull.size());
}

Result<std::size_t> stored_primitive_bytes(std::span<const std::byte> bytes) {
  if (bytes.size() < kPrimitiveHeaderBytes) {
    return Status::corrupt_record;
  }
  hal::LittleEndianReader r(bytes);
  const std::size_t kernels_x = r.u8();
  const std::size_t kernels_y = r.u8();
  return primitive_bytes(kernels_x + kernels_y, r.u16());
}

Result<std::size_t> encode(const Primitive& primitive, std::span<std::byte> out) {
  const std::size_t bytes = encoded_bytes(primitive);
  if (bytes > out.size()) {
    return Status::over_capacity;
  }
  hal::LittleEndianWriter w(out);
  w.u8(static_cast<std::uint8_t>(primitive.models[0].size()));
  w.u8(static_cast<std::uint8_t>(primitive.models[1].size()));
  w.u16(static_cast<std::uint16_t>(primitive.hull.size()));
  w.f32(primitive.period_s);
  w.f32(primitive.nrms);
  w.u32(0);  // reserved
  for (const Model& model : primitive.models) {
    for (std::size_t i = 0; i < model.size(); ++i) {
      const GaussKernel<float> k = model.kernel(i);
      w.f32(k.weight);
      w.f32(k.center);
      w.f32(k.width);
    }
  }
  for (const Point2<float>& p : primitive.hull) {
    write_point(w, p);
  }
  return bytes;
}

Status decode(std::span<const std::byte> payload, Primitive& out) {
  if (payload.size() < kPrimitiveHeaderBytes) {
    return Status::corrupt_record;
  }
  hal::LittleEndianReader r(payload);
  const std::size_t kernels_x = r.u8();
  const std::size_t kernels_y = r.u8();
  const std::size_t hull = r.u16();
  Primitive decoded;
  decoded.period_s = r.f32();
  decoded.nrms = r.f32();
  const std::uint32_t reserved = r.u32();
  if (payload.size() != primitive_bytes(kernels_x + kernels_y, hull) || reserved != 0) {
    return Status::corrupt_record;
  }
  if (kernels_x > kMaxKernels || kernels_y > kMaxKernels || hull > kMaxHullVertices) {
    return Status::over_capacity;
  }
  if (!is_finite(decoded.period_s) || !is_finite(decoded.nrms)) {
    return Status::non_finite_input;
  }
  if (decoded.period_s < kShortestPeriodS || decoded.period_s > kLongestPeriodS ||
      decoded.nrms < 0.0f || hull < 3) {
    return Status::out_of_range;
  }
  WIPER_TRY(read_model(r, kernels_x, decoded.models[0]));
  WIPER_TRY(read_model(r, kernels_y, decoded.models[1]));
  for (std::size_t i = 0; i < hull; ++i) {
    const Point2<float> p = read_point(r);
    if (!finite(p)) {
      return Status::non_finite_input;
    }
    WIPER_TRY(decoded.hull.push_back(p));
  }
  out = decoded;
  return Status::ok;
}

Result<std::size_t> encode(const Plan& plan, std::span<std::byte> out) {
  const std::size_t bytes = plan_bytes(plan.copies.size(), plan.via.size());
  if (bytes > out.size()) {
    return Status::over_capacity;
  }
  for (const ExecutionCopy<float>& copy : plan.copies) {
    if (copy.entry_phase != 0.0f || copy.reversed) {
      return Status::out_of_range;  // no field for it: never stored as another plan
    }
  }
  hal::LittleEndianWriter w(out);
  w.u16(static_cast<std::uint16_t>(plan.copies.size()));
  w.u16(static_cast<std::uint16_t>(plan.via.size()));
  for (const ExecutionCopy<float>& copy : plan.copies) {
    write_point(w, copy.anchor);
    w.f32(copy.rotation_rad);
    w.f32(copy.scale);
    w.u16(copy.first_via);
    w.u16(copy.via_count);
  }
  for (const Point2<float>& p : plan.via) {
    write_point(w, p);
  }
  return bytes;
}

Status decode(std::span<const std::byte> payload, Plan& out) {
  if (payload.size() < kPlanHeaderBytes) {
    return Status::corrupt_record;
  }
  hal::LittleEndianReader r(payload);
  const std::size_t copies = r.u16();
  const std::size_t via = r.u16();
  if (payload.size() != plan_bytes(copies, via)) {
    return Status::corrupt_record;
  }
  if (copies > kMaxCopies || via > kMaxVia) {
    return Status::over_capacity;
  }
  if (copies == 0) {
    return Status::empty_input;
  }
  // Two passes, so that no plan-sized copy sits on the stack: check everything, then write.
  for (const bool write : {false, true}) {
    hal::LittleEndianReader fields(payload, kPlanHeaderBytes);
    if (write) {
      out.copies.clear();
      out.via.clear();
    }
    std::size_t next_via = 0;  // the waypoints are listed copy by copy, in order
    for (std::size_t i = 0; i < copies; ++i) {
      ExecutionCopy<float> copy;
      copy.anchor = read_point(fields);
      copy.rotation_rad = fields.f32();
      copy.scale = fields.f32();
      copy.first_via = fields.u16();
      copy.via_count = fields.u16();
      if (!finite(copy.anchor) || !is_finite(copy.rotation_rad) || !is_finite(copy.scale)) {
        return Status::non_finite_input;
      }
      if (!(copy.scale > 0.0f) || copy.first_via != next_via || copy.via_count > via - next_via) {
        return Status::out_of_range;
      }
      next_via += copy.via_count;
      if (write) {
        (void)out.copies.push_back(copy);
      }
    }
    if (next_via != via) {
      return Status::corrupt_record;
    }
    for (std::size_t i = 0; i < via; ++i) {
      const Point2<float> p = read_point(fields);
      if (!finite(p)) {
        return Status::non_finite_input;
      }
      if (write) {
        (void)out.via.push_back(p);
      }
    }
  }
  return Status::ok;
}

}  // namespace wiper::firmware
