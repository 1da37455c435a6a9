#pragma once
// One of the damper forward models with its parameters: what a plant damper or a synthetic
// rig runs (the table of models and their JSON blocks: damper/registry.hpp).
#include <string_view>
#include <variant>

#include "damper/bingham_damper.hpp"
#include "damper/bouc_wen_damper.hpp"
#include "damper/mr_damper_params.hpp"

namespace seatbench::damper {

// tanh (Table 1, eq. 7), modified Bouc–Wen (Spencer 1997) or Bingham
using DamperModelParams = std::variant<MrDamperParams, BoucWenParams, BinghamParams>;

// "tanh", "bouc_wen", "bingham"
inline std::string_view ModelName(const DamperModelParams& model) {
  switch (model.index()) {
    case 0:
      return "tanh";
    case 1:
      return "bouc_wen";
    default:
      return "bingham";
  }
}

}  // namespace seatbench::damper
