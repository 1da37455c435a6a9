#include "controllers/registry.hpp"

#include <algorithm>
#include <array>
#include <mutex>
#include <stdexcept>

#include "controllers/add.hpp"
#include "io/format.hpp"
#include "controllers/backstepping_smc.hpp"
#include "controllers/fuzzy_smc.hpp"
#include "controllers/groundhook.hpp"
#include "controllers/hybrid_skyhook_groundhook.hpp"
#include "controllers/linear_damper.hpp"
#include "controllers/lqr_clipped.hpp"
#include "controllers/passive.hpp"
#include "controllers/sh_add.hpp"
#include "controllers/skyhook_backstepping.hpp"
#include "controllers/skyhook_continuous.hpp"
#include "controllers/skyhook_onoff.hpp"
#include "controllers/smc.hpp"

namespace seatbench::controllers {

namespace {

using enum GainScale;

// a built-in law: its class C, parameter struct P, and the gains `tune` searches
template <class C, class P>
ControllerEntry Law(std::string name, std::string description, std::vector<GainBox> gains = {}) {
  return ControllerEntry{
      std::move(name), std::move(description),
      [](const plant::PlantParams& model, const Json& params, const std::string& path) -> std::unique_ptr<Controller> {
        return std::make_unique<C>(model, plant::ReadParams<P>(params, path));
      },
      [](const Json& params, const std::string& path) { return plant::WriteParamsWithProvenance(plant::ReadParams<P>(params, path)); },
      std::move(gains), ""};
}

// the damper's voltage range (docs/model.md §3.1, φ_max 2.5 V) for the two-state laws
std::vector<GainBox> OnOffGains() {
  return {{"on_voltage_v", 0.0, 2.5, kLinear}, {"off_voltage_v", 0.0, 2.5, kLinear}};
}

// alphabetical; skyhook_backstepping's eq. 25 coefficients are fixed by its derivation; the
// skyhook/groundhook/viscous coefficients span 0.1-20 kN*s/m around their defaults; LQR's
// Bryson-style weights a decade either way of the law's defaults
std::deque<ControllerEntry> BuiltIn() {
  std::deque<ControllerEntry> t;
  t.push_back(Law<Add, AddParams>("add", "acceleration-driven damper, two-state voltage (Savaresi 2005)",
                                  OnOffGains()));
  t.push_back(Law<BacksteppingSmc, BacksteppingSmcParams>(
      "backstepping_smc", "back-stepping sliding mode control (eq. 14-22)",
      {{"c1_per_s", 0.5, 100.0, kLog}, {"eta_m_per_s2", 0.0, 30.0, kLinear}}));
  t.push_back(Law<FuzzySmc, FuzzySmcParams>("fuzzy_smc", "sliding mode with a fuzzy switching gain (eq. 24)",
                                            {{"c1_per_s2", 1.0, 1000.0, kLog},
                                             {"c2_per_s", 1.0, 100.0, kLog},
                                             {"epsilon_max_m_per_s2", 0.0, 60.0, kLinear},
                                             {"s_scale_m_per_s", 0.005, 0.5, kLog},
                                             {"sdot_scale_m_per_s2", 0.1, 10.0, kLog}}));
  t.push_back(Law<Groundhook, GroundhookParams>("groundhook", "clipped continuous groundhook force on the body velocity",
                                                {{"c_gnd_n_s_per_m", 100.0, 20000.0, kLog}}));
  t.push_back(Law<HybridSkyhookGroundhook, HybridSkyhookGroundhookParams>(
      "hybrid_skyhook_groundhook", "clipped skyhook and groundhook forces mixed by alpha (Ahmadian 2000)",
      {{"gain_n_s_per_m", 100.0, 20000.0, kLog}, {"alpha", 0.0, 1.0, kLinear}}));
  t.push_back(Law<LinearDamper, LinearDamperParams>("linear_damper", "linear viscous damper force c xdot, tracked",
                                                    {{"c_n_s_per_m", 100.0, 20000.0, kLog}}));
  t.push_back(Law<LqrClipped, LqrClippedParams>("lqr_clipped",
                                                "LQR on eq. 6, force clipped to the dissipative side (Dyke 1996)",
                                                {{"accel_scale_m_per_s2", 0.1, 10.0, kLog},
                                                 {"stroke_scale_m", 0.002, 0.2, kLog},
                                                 {"force_scale_n", 100.0, 10000.0, kLog}}));
  t.push_back(Law<Passive, PassiveParams>("passive", "MR damper at constant voltage, 0 V by default",
                                          {{"voltage_v", 0.0, 2.5, kLinear}}));
  t.push_back(Law<ShAdd, ShAddParams>("sh_add", "mixed skyhook-ADD, two-state voltage (Savaresi & Spelta 2007)",
                                      {{"on_voltage_v", 0.0, 2.5, kLinear},
                                       {"off_voltage_v", 0.0, 2.5, kLinear},
                                       {"crossover_hz", 0.5, 10.0, kLog}}));
  t.push_back(Law<SkyhookBackstepping, SkyhookBacksteppingParams>("skyhook_backstepping",
                                                                  "back-stepping on the skyhook reference (eq. 25)"));
  t.push_back(Law<SkyhookContinuous, SkyhookContinuousParams>(
      "skyhook_continuous", "clipped continuous skyhook force c_sky zs_dot (Karnopp)",
      {{"c_sky_n_s_per_m", 100.0, 20000.0, kLog}}));
  t.push_back(Law<SkyhookOnOff, SkyhookOnOffParams>("skyhook_onoff", "on-off skyhook, two-state voltage (Karnopp)",
                                                    OnOffGains()));
  t.push_back(Law<Smc, SmcParams>("smc", "sliding mode control (eq. 23)",
                                  {{"c1_per_s2", 1.0, 1000.0, kLog},
                                   {"c2_per_s", 1.0, 100.0, kLog},
                                   {"epsilon_m_per_s2", 0.0, 30.0, kLinear}}));
  return t;
}

constexpr std::array<std::string_view, 5> kPaperControllers{
    "passive", "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc"};

std::deque<ControllerEntry>& Entries() {
  static std::deque<ControllerEntry> entries = BuiltIn();
  return entries;
}

// guards registration against lookups from run threads (a lookup per run, not per step)
std::mutex& EntriesMutex() {
  static std::mutex m;
  return m;
}

bool SnakeCase(std::string_view name) {
  if (name.empty() || name.size() > 64 || name.front() < 'a' || name.front() > 'z') return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

const std::deque<ControllerEntry>& Registry() { return Entries(); }

std::span<const std::string_view> PaperControllers() { return kPaperControllers; }

std::string ControllerNames() {
  const std::lock_guard lock(EntriesMutex());
  std::string out;
  for (const auto& e : Entries()) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

const ControllerEntry& FindController(std::string_view name) {
  {
    const std::lock_guard lock(EntriesMutex());
    for (const auto& e : Entries()) {
      if (e.name == name) return e;
    }
  }
  throw std::invalid_argument("unknown controller '" + io::Shorten(name) +
                              "'; known controllers: " + ControllerNames());
}

const ControllerEntry& RegisterController(ControllerEntry entry, bool replace) {
  if (!SnakeCase(entry.name)) {
    throw std::invalid_argument("controller name '" + io::Shorten(entry.name) +
                                "' is not snake_case (a-z first, then a-z, 0-9, _; at most 64 characters)");
  }
  if (!entry.make || !entry.describe) {
    throw std::invalid_argument("controller '" + entry.name + "' has no make or describe function");
  }
  const std::lock_guard lock(EntriesMutex());
  for (auto& e : Entries()) {
    if (e.name != entry.name) continue;
    if (e.origin.empty()) {
      throw std::invalid_argument("controller '" + entry.name + "' (" + entry.origin +
                                  ") has the name of a built-in law; choose another name");
    }
    if (!replace) {
      throw std::invalid_argument("controller '" + entry.name + "' (" + entry.origin +
                                  ") is already registered (" + e.origin + ")");
    }
    e = std::move(entry);
    return e;
  }
  return Entries().emplace_back(std::move(entry));
}

}  // namespace seatbench::controllers
