#include "damper/bouc_wen_damper.hpp"

namespace seatbench::damper {

void BoucWenParams::Validate() const {
  auto copy = *this;
  plant::ValidateFields(copy, "bouc_wen.");
}

BoucWenDamper::BoucWenDamper(const BoucWenParams& params) : p_(params) { p_.Validate(); }

}  // namespace seatbench::damper
