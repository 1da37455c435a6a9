#include "controllers/controller.hpp"

#include <cmath>

namespace seatbench::controllers {

Command Controller::Step(const Observation& obs) noexcept {
  const bool finite = obs.plant.allFinite() && obs.reference.allFinite() &&
                      std::isfinite(obs.e1_m_s) && std::isfinite(obs.c_sh_n_s_per_m) &&
                      std::isfinite(obs.stroke_accel_m_per_s2) &&
                      std::isfinite(obs.seat_accel_m_per_s2) && obs.dt_s > 0.0;
  if (!finite) return Command{};
  Command c = DoStep(obs);
  // a non-finite command is the law's failure, whichever route the law came by (built in,
  // plug-in, Python), not a divergence of the plant it would cause
  const double value = c.force_based ? c.force_n : c.voltage_v;
  if (!std::isfinite(value) && failure_.empty()) [[unlikely]] {
    Fail(std::string("its step returned the ") + (c.force_based ? "force " : "voltage ") + std::to_string(value) +
         (c.force_based ? " N" : " V") + "; a law's command must be a finite number");
    return Command{};
  }
  return c;
}

}  // namespace seatbench::controllers
