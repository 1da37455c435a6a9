#include "controllers/on_off.hpp"

#include <sstream>
#include <stdexcept>

namespace seatbench::controllers {

void OnOffVoltages::Validate(const std::string& prefix) const {
  plant::ValidateFields(*this, prefix);
  if (off_voltage_v > on_voltage_v) {
    std::ostringstream msg;
    msg << prefix << "off_voltage_v = " << off_voltage_v << " exceeds " << prefix
        << "on_voltage_v = " << on_voltage_v << " (the off state must not damp more)";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace seatbench::controllers
