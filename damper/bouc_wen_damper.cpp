#include "damper/bouc_wen_damper.hpp"

#include <algorithm>
#include <cmath>

namespace seatbench::damper {

void BoucWenParams::Validate() const {
  plant::ValidateFields(*this, "bouc_wen.");
}

BoucWenDamper::BoucWenDamper(const BoucWenParams& params) : p_(params) {
  p_.Validate();
  z_sat_ = std::pow(p_.a / std::max(p_.gamma_per_m2 + p_.beta_per_m2, 1e-300), 1.0 / p_.n);
  eta_down_ = p_.eta_discharge_per_s > 0.0 ? p_.eta_discharge_per_s : p_.eta_per_s;
}

}  // namespace seatbench::damper
