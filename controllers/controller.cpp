#include "controllers/controller.hpp"

#include <cmath>

namespace seatbench::controllers {

Command Controller::Step(const Observation& obs) noexcept {
  const bool finite = obs.plant.allFinite() && obs.reference.allFinite() &&
                      std::isfinite(obs.e1_m_s) && std::isfinite(obs.c_sh_n_s_per_m) &&
                      std::isfinite(obs.stroke_accel_m_per_s2) &&
                      std::isfinite(obs.seat_accel_m_per_s2) && obs.dt_s > 0.0;
  if (!finite) return Command{};
  return DoStep(obs);
}

}  // namespace seatbench::controllers
