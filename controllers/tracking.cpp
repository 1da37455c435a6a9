#include "controllers/tracking.hpp"

namespace seatbench::controllers {

TrackingTerms ComputeTracking(const Observation& obs, const plant::PlantParams& model) noexcept {
  using namespace plant;
  const State& z = obs.plant;
  const State& zr = obs.reference;
  const double e2 = z[kZs] - zr[kZs];
  const double e3 = z[kVs] - zr[kVs];
  const double dzv = z[kZv] - zr[kZv];
  const double dvv = z[kVv] - zr[kVv];
  const double n = -model.k_s_n_per_m * e2 - model.c_s_n_s_per_m * e3 + model.k_s_n_per_m * dzv +
                   model.c_s_n_s_per_m * dvv + obs.c_sh_n_s_per_m * zr[kVs];
  return TrackingTerms{obs.e1_m_s, e2, e3, n};
}

}  // namespace seatbench::controllers
