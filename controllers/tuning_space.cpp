#include "controllers/tuning_space.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace seatbench::controllers {

namespace {

using enum GainScale;

// the damper's voltage range (SPEC §3.1, φ_max 2.5 V) for the two-state laws
constexpr std::array<GainBox, 2> kOnOff{{
    {"on_voltage_v", 0.0, 2.5, kLinear},
    {"off_voltage_v", 0.0, 2.5, kLinear},
}};
constexpr std::array<GainBox, 2> kBacksteppingSmc{{
    {"c1_per_s", 0.5, 100.0, kLog},
    {"eta_m_per_s2", 0.0, 30.0, kLinear},
}};
constexpr std::array<GainBox, 5> kFuzzySmc{{
    {"c1_per_s2", 1.0, 1000.0, kLog},
    {"c2_per_s", 1.0, 100.0, kLog},
    {"epsilon_max_m_per_s2", 0.0, 60.0, kLinear},
    {"s_scale_m_per_s", 0.005, 0.5, kLog},
    {"sdot_scale_m_per_s2", 0.1, 10.0, kLog},
}};
constexpr std::array<GainBox, 1> kGroundhook{{{"c_gnd_n_s_per_m", 100.0, 20000.0, kLog}}};
constexpr std::array<GainBox, 2> kHybrid{{
    {"gain_n_s_per_m", 100.0, 20000.0, kLog},
    {"alpha", 0.0, 1.0, kLinear},
}};
// Bryson-style weights: a decade either way of the law's defaults
constexpr std::array<GainBox, 3> kLqrClipped{{
    {"accel_scale_m_per_s2", 0.1, 10.0, kLog},
    {"stroke_scale_m", 0.002, 0.2, kLog},
    {"force_scale_n", 100.0, 10000.0, kLog},
}};
constexpr std::array<GainBox, 1> kPassive{{{"voltage_v", 0.0, 2.5, kLinear}}};
constexpr std::array<GainBox, 3> kShAdd{{
    {"on_voltage_v", 0.0, 2.5, kLinear},
    {"off_voltage_v", 0.0, 2.5, kLinear},
    {"crossover_hz", 0.5, 10.0, kLog},
}};
constexpr std::array<GainBox, 1> kSkyhookContinuous{{{"c_sky_n_s_per_m", 100.0, 20000.0, kLog}}};
constexpr std::array<GainBox, 3> kSmc{{
    {"c1_per_s2", 1.0, 1000.0, kLog},
    {"c2_per_s", 1.0, 100.0, kLog},
    {"epsilon_m_per_s2", 0.0, 30.0, kLinear},
}};

struct Row {
  std::string_view controller;
  std::span<const GainBox> gains;
};

// alphabetical; skyhook_backstepping's eq. 25 coefficients are fixed by its derivation; the
// skyhook/groundhook coefficients span 0.1-20 kN*s/m around the 2 kN*s/m defaults
constexpr std::array kTable{
    Row{"add", kOnOff},
    Row{"backstepping_smc", kBacksteppingSmc},
    Row{"fuzzy_smc", kFuzzySmc},
    Row{"groundhook", kGroundhook},
    Row{"hybrid_skyhook_groundhook", kHybrid},
    Row{"lqr_clipped", kLqrClipped},
    Row{"passive", kPassive},
    Row{"sh_add", kShAdd},
    Row{"skyhook_backstepping", {}},
    Row{"skyhook_continuous", kSkyhookContinuous},
    Row{"skyhook_onoff", kOnOff},
    Row{"smc", kSmc},
};

constexpr auto kNames = [] {
  std::array<std::string_view, kTable.size()> names{};
  for (std::size_t i = 0; i < kTable.size(); ++i) names[i] = kTable[i].controller;
  return names;
}();

}  // namespace

std::span<const GainBox> TunableGains(std::string_view controller) {
  for (const auto& row : kTable) {
    if (row.controller == controller) return row.gains;
  }
  throw std::invalid_argument("controller '" + std::string(controller) +
                              "' has no row in the tuning space (controllers/tuning_space.cpp)");
}

std::span<const std::string_view> TuningSpaceControllers() { return kNames; }

}  // namespace seatbench::controllers
