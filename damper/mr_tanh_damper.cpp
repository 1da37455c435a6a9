#include "damper/mr_tanh_damper.hpp"

#include <sstream>
#include <stdexcept>

namespace seatbench::damper {

void MrDamperParams::Validate() const {
  plant::ValidateFields(*this, "damper.");
  // coefficient curves must stay physical over the whole voltage range
  auto check = [this](double phi) {
    const TanhCoefficients c = CoefficientsAt(*this, phi);
    auto fail = [&](const char* what, double value) {
      std::ostringstream out;
      out << "damper: " << what << "(phi) = " << value << " at phi = " << phi
          << " V is negative; the Table 1 coefficients must keep it >= 0 over [0, phi_max_v = "
          << phi_max_v << " V]";
      throw std::invalid_argument(out.str());
    };
    if (c.c_po_n_s_per_m < 0.0) fail("c_po", c.c_po_n_s_per_m);
    if (c.m_f_kg < 0.0) fail("m_f", c.m_f_kg);
    if (c.f_y_n < 0.0) fail("f_y", c.f_y_n);
    if (c.lambda2_s_per_m < 0.0) fail("lambda2", c.lambda2_s_per_m);
  };
  const int kSamples = 50;
  for (int i = 0; i <= kSamples; ++i) check(phi_max_v * i / kSamples);
  // a quadratic's minimum may fall between the samples: check each curve's vertex too
  const double curves[][2] = {{cpo2_n_s_per_m_v2, cpo1_n_s_per_m_v},
                              {mf2_kg_per_v2, mf1_kg_per_v},
                              {fy2_n_per_v2, fy1_n_per_v},
                              {lambda2_2_s_per_m_v2, lambda2_1_s_per_m_v}};
  for (const auto& [p2, p1] : curves) {
    const double vertex = p2 > 0.0 ? -p1 / (2.0 * p2) : -1.0;
    if (vertex > 0.0 && vertex < phi_max_v) check(vertex);
  }
}

MrTanhDamper::MrTanhDamper(const MrDamperParams& params) : p_(params) { p_.Validate(); }

}  // namespace seatbench::damper
