#include "stroke_models.hpp"

#include <vector>

#include "command_line.hpp"

namespace wiper::tools {
namespace {

StrokeModel model_of(const nlohmann::json& kernels, const std::string& what) {
  if (!kernels.is_array() || kernels.empty() || kernels.size() > kMaxKernels) {
    throw InputError(what + ": 1 to " + std::to_string(kMaxKernels) + " kernels expected");
  }
  std::vector<GaussKernel<double>> list;
  for (const nlohmann::json& k : kernels) {
    if (!k.contains("w") || !k.contains("c") || !k.contains("h") || !k["w"].is_number() ||
        !k["c"].is_number() || !k["h"].is_number()) {
      throw InputError(what + ": a kernel needs numbers w, c and h");
    }
    list.push_back({k["w"].get<double>(), k["c"].get<double>(), k["h"].get<double>()});
  }
  Result<StrokeModel> model = StrokeModel::create(list);
  if (!model.ok()) {
    throw InputError(what + ": not a valid kernel model (" +
                     std::string(to_string(model.status())) + ")");
  }
  return model.value();
}

}  // namespace

StrokeModels stroke_models_from(const nlohmann::json& primitive, const std::string& path) {
  if (!primitive.contains("parameters") || !primitive["parameters"].contains("x") ||
      !primitive["parameters"].contains("y")) {
    throw InputError("'" + path + "' has no kernel parameters (write it with wipe learn)");
  }
  return {model_of(primitive["parameters"]["x"], "'" + path + "' x"),
          model_of(primitive["parameters"]["y"], "'" + path + "' y")};
}

}  // namespace wiper::tools
