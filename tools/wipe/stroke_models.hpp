#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "algo/primitives/kernel_model.hpp"
#include "host_capacities.hpp"

namespace wiper::tools {

/// The learnt stroke's kernel models (Eq. (6)), x and y, in double as `wipe sim` runs them.
using StrokeModel = KernelModel<double, kMaxKernels>;
using StrokeModels = std::array<StrokeModel, 2>;

/// The models of a primitive written by `wipe learn` (its "parameters"). Throws InputError
/// naming `path` for anything that is not a valid kernel model.
StrokeModels stroke_models_from(const nlohmann::json& primitive, const std::string& path);

}  // namespace wiper::tools
