#include "damper/bingham_damper.hpp"

#include <sstream>
#include <stdexcept>

namespace seatbench::damper {

void BinghamParams::Validate() const {
  plant::ValidateFields(*this, "bingham.");
  const double fc = fc0_n + fc1_n_per_v * phi_max_v;
  const double c0 = c00_n_s_per_m + c01_n_s_per_m_v * phi_max_v;
  if (fc < 0.0 || c0 < 0.0) {
    std::ostringstream out;
    out << "bingham: at phi_max_v = " << phi_max_v << " V the Coulomb force (" << fc
        << " N) and the viscous damping (" << c0 << " N*s/m) must both be >= 0";
    throw std::invalid_argument(out.str());
  }
}

BinghamDamper::BinghamDamper(const BinghamParams& params) : p_(params) { p_.Validate(); }

}  // namespace seatbench::damper
