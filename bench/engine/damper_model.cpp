#include "bench/engine/damper_model.hpp"

#include <stdexcept>

#include "bench/engine/config.hpp"

namespace seatbench::bench {

damper::DamperModelParams ParseDamperModel(const controllers::Json& j, std::string_view model,
                                           const std::string& source) {
  try {
    if (model == "tanh") {
      if (j.is_object() && j.contains("damper")) return ParseConfig(j).spec.damper;
      return controllers::ReadParams<damper::MrDamperParams>(j, "$");
    }
    if (model == "bouc_wen") return controllers::ReadParams<damper::BoucWenParams>(j, "$");
    if (model == "bingham") return controllers::ReadParams<damper::BinghamParams>(j, "$");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  throw std::invalid_argument("--model '" + std::string(model) +
                              "': expected tanh, bouc_wen or bingham");
}

}  // namespace seatbench::bench
