#include "controllers/registry.hpp"

#include <array>
#include <stdexcept>

#include "controllers/add.hpp"
#include "controllers/backstepping_smc.hpp"
#include "controllers/fuzzy_smc.hpp"
#include "controllers/groundhook.hpp"
#include "controllers/hybrid_skyhook_groundhook.hpp"
#include "controllers/lqr_clipped.hpp"
#include "controllers/passive.hpp"
#include "controllers/sh_add.hpp"
#include "controllers/skyhook_backstepping.hpp"
#include "controllers/skyhook_continuous.hpp"
#include "controllers/skyhook_onoff.hpp"
#include "controllers/smc.hpp"

namespace seatbench::controllers {

namespace {

template <class C, class P>
std::unique_ptr<Controller> Make(const plant::PlantParams& model, const Json& params,
                                 const std::string& path) {
  return std::make_unique<C>(model, ReadParams<P>(params, path));
}

template <class P>
Json Describe(const Json& params, const std::string& path) {
  return WriteParamsWithProvenance(ReadParams<P>(params, path));
}

// alphabetical
const std::array kRegistry{
    ControllerEntry{"add", "acceleration-driven damper, two-state voltage (Savaresi 2005)",
                    Make<Add, AddParams>, Describe<AddParams>},
    ControllerEntry{"backstepping_smc", "back-stepping sliding mode control (eq. 14-22)",
                    Make<BacksteppingSmc, BacksteppingSmcParams>, Describe<BacksteppingSmcParams>},
    ControllerEntry{"fuzzy_smc", "sliding mode with a fuzzy switching gain (eq. 24)",
                    Make<FuzzySmc, FuzzySmcParams>, Describe<FuzzySmcParams>},
    ControllerEntry{"groundhook", "clipped continuous groundhook force on the body velocity",
                    Make<Groundhook, GroundhookParams>, Describe<GroundhookParams>},
    ControllerEntry{"hybrid_skyhook_groundhook",
                    "clipped skyhook and groundhook forces mixed by alpha (Ahmadian 2000)",
                    Make<HybridSkyhookGroundhook, HybridSkyhookGroundhookParams>,
                    Describe<HybridSkyhookGroundhookParams>},
    ControllerEntry{"lqr_clipped", "LQR on eq. 6, force clipped to the dissipative side (Dyke 1996)",
                    Make<LqrClipped, LqrClippedParams>, Describe<LqrClippedParams>},
    ControllerEntry{"passive", "MR damper at constant voltage, 0 V by default",
                    Make<Passive, PassiveParams>, Describe<PassiveParams>},
    ControllerEntry{"sh_add", "mixed skyhook-ADD, two-state voltage (Savaresi & Spelta 2007)",
                    Make<ShAdd, ShAddParams>, Describe<ShAddParams>},
    ControllerEntry{"skyhook_backstepping", "back-stepping on the skyhook reference (eq. 25)",
                    Make<SkyhookBackstepping, SkyhookBacksteppingParams>,
                    Describe<SkyhookBacksteppingParams>},
    ControllerEntry{"skyhook_continuous", "clipped continuous skyhook force c_sky zs_dot (Karnopp)",
                    Make<SkyhookContinuous, SkyhookContinuousParams>,
                    Describe<SkyhookContinuousParams>},
    ControllerEntry{"skyhook_onoff", "on-off skyhook, two-state voltage (Karnopp)",
                    Make<SkyhookOnOff, SkyhookOnOffParams>, Describe<SkyhookOnOffParams>},
    ControllerEntry{"smc", "sliding mode control (eq. 23)", Make<Smc, SmcParams>,
                    Describe<SmcParams>},
};

constexpr std::array<std::string_view, 5> kPaperControllers{
    "passive", "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc"};

}  // namespace

std::span<const ControllerEntry> Registry() { return kRegistry; }

std::span<const std::string_view> PaperControllers() { return kPaperControllers; }

std::string ControllerNames() {
  std::string out;
  for (const auto& e : kRegistry) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

const ControllerEntry& FindController(std::string_view name) {
  for (const auto& e : kRegistry) {
    if (e.name == name) return e;
  }
  throw std::invalid_argument("unknown controller '" + std::string(name) +
                              "'; known controllers: " + ControllerNames());
}

}  // namespace seatbench::controllers
