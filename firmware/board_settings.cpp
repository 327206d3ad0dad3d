#include "board_settings.hpp"

#include <cmath>

#include "algo/core/scalar_math.hpp"
#include "capacities.hpp"
#include "hal/little_endian.hpp"

namespace wiper::firmware {

Result<TableFrame<float>> BoardSettings::table() const {
  if (!origin.allFinite() || !normal.allFinite() || !x_axis.allFinite()) {
    return Status::non_finite_input;
  }
  const float n = normal.norm();
  const float a = x_axis.norm();
  if (!(n > 1e-6f) || !(a > 1e-6f) || !(std::fabs(normal.dot(x_axis)) <= kAxisTolerance * n * a)) {
    return Status::degenerate_input;
  }
  return TableFrame<float>::create(origin, normal, x_axis);
}

Status BoardSettings::validate() const {
  WIPER_TRY(table().status());
  if (!is_finite(force_n) || !is_finite(speed) || !is_finite(tool_m)) {
    return Status::non_finite_input;
  }
  if (!(force_n >= kForceMinN && force_n <= kForceMaxN) ||
      !(speed >= kSpeedMin && speed <= kSpeedMax) ||
      !(tool_m >= 0.0f && tool_m <= kMaxToolRadiusM)) {
    return Status::out_of_range;
  }
  return Status::ok;
}

Result<std::size_t> encode(const BoardSettings& settings, std::span<std::byte> out) {
  if (out.size() < kSettingsPayloadBytes) {
    return Status::over_capacity;
  }
  hal::LittleEndianWriter w(out);
  for (const Eigen::Vector3f* v : {&settings.origin, &settings.normal, &settings.x_axis}) {
    for (Eigen::Index i = 0; i < 3; ++i) {
      w.f32((*v)(i));
    }
  }
  w.f32(settings.force_n);
  w.f32(settings.speed);
  w.f32(settings.tool_m);
  return kSettingsPayloadBytes;
}

Status decode(std::span<const std::byte> payload, BoardSettings& out) {
  if (payload.size() != kSettingsPayloadBytes) {
    return Status::corrupt_record;
  }
  hal::LittleEndianReader r(payload);
  BoardSettings settings;
  for (Eigen::Vector3f* v : {&settings.origin, &settings.normal, &settings.x_axis}) {
    for (Eigen::Index i = 0; i < 3; ++i) {
      (*v)(i) = r.f32();
    }
  }
  settings.force_n = r.f32();
  settings.speed = r.f32();
  settings.tool_m = r.f32();
  WIPER_TRY(settings.validate());
  out = settings;
  return Status::ok;
}

}  // namespace wiper::firmware
