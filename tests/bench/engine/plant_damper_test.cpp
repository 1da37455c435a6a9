// The plant damper (docs/model.md §12.5): the damper the seat feels, chosen apart from the model damper
// the laws and the inverse model assume. Plant = model is today's run bit for bit; a Bouc–Wen
// plant damper carries its state (z, y, u) in the plant's RK4 and matches the standalone
// integration `damper synth` uses; its runs converge in dt_plant; bad sections name their path.
// Tanh and Bingham with eta_per_s > 0 carry the command filter's state u the same way.
#include <catch2/catch.hpp>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <tuple>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "bench/engine/config.hpp"
#include "damper/registry.hpp"
#include "bench/engine/preset.hpp"
#include "damper/rig_synth.hpp"
#include "scenarios/rng.hpp"
#include "scenarios/road.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

Config SeatPreset() { return ApplyPreset(FindPreset("car_corner_seat"), Config{}); }

double SettledRms(const std::vector<double>& x, const SimulationParams& sim) {
  return analysis::ComputeStats(analysis::SettledTail(x, 1.0 / sim.dt_ctrl_s, sim.settle_s)).rms;
}

RunOutput Run(const RunSpec& spec, const Config& c, const std::string& controller,
              const scenarios::RoadProfile& road) {
  auto law = c.MakeController(controller);
  RunOutput out = Simulate(spec, *law, road);
  REQUIRE(out.status == RunStatus::kOk);
  return out;
}

// equal bit patterns (NaN included)
bool Bitwise(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
         });
}

TEST_CASE("plant damper = model damper is the run without a plant damper, bit for bit",
          "[plant_damper]") {
  const Config c;
  const auto controller = GENERATE(as<std::string>{}, "passive", "smc", "skyhook_onoff");
  const auto layer = GENERATE(controllers::ActuationLayer::kMr, controllers::ActuationLayer::kIdealSemiactive);
  RunSpec spec = c.spec;
  spec.sim.duration_s = 3.0;
  spec.actuation.layer = layer;
  const auto road = MakeRoad(c.Scenario("paper_road"), spec.sim.duration_s, spec.sim.dt_plant_s, 7);
  const RunOutput today = Run(spec, c, controller, road);
  spec.plant_damper = spec.damper;
  const RunOutput same = Run(spec, c, controller, road);
  CHECK(Bitwise(same.series.seat_accel_m_per_s2, today.series.seat_accel_m_per_s2));
  CHECK(Bitwise(same.series.stroke_m, today.series.stroke_m));
  CHECK(Bitwise(same.series.damper_force_n, today.series.damper_force_n));
  CHECK(Bitwise(same.series.voltage_v, today.series.voltage_v));
  // another plant damper changes the run wherever a voltage drives the damper
  spec.plant_damper = SeatPreset().spec.plant_damper;
  const RunOutput other = Run(spec, c, controller, road);
  // (voltage commands drive it on every layer; it logs the voltage then)
  const bool damper_in_loop = layer == controllers::ActuationLayer::kMr ||
                              std::any_of(today.series.voltage_v.begin(), today.series.voltage_v.end(),
                                          [](double v) { return !std::isnan(v); });
  CHECK(Bitwise(other.series.damper_force_n, today.series.damper_force_n) == !damper_in_loop);
}

TEST_CASE("a Bouc-Wen plant damper in the loop equals the standalone integration on its stroke",
          "[plant_damper][bouc_wen]") {
  const Config c = SeatPreset();
  const auto controller = GENERATE(as<std::string>{}, "passive", "skyhook_onoff");
  // the preset's damper, and with n = 1.5, a falling rate of its own and a second pole (a
  // fourth state in the loop)
  const bool richer = GENERATE(false, true);
  RunSpec spec = c.spec;
  if (richer) {
    auto& bw = std::get<damper::BoucWenParams>(*spec.plant_damper);
    bw.n = 1.5;
    bw.eta_discharge_per_s = 60.0;
    bw.eta2_per_s = 300.0;
  }
  spec.sim.duration_s = 4.0;
  spec.sim.dt_plant_s = 2e-5;
  const auto road = MakeRoad(c.Scenario("hil_sine"), spec.sim.duration_s, spec.sim.dt_plant_s, 1);
  const RunOutput out = Run(spec, c, controller, road);
  const Series& s = out.series;
  REQUIRE(s.size() > 100);

  // replay the recorded stroke (x, ẋ, ẍ at the samples) and held voltage through Step
  const damper::BoucWenDamper bw(std::get<damper::BoucWenParams>(*spec.plant_damper));
  damper::BoucWenDamper::State st = bw.RestState(s.stroke_m[0], 0.0);
  double w = 0.0;  // the second pole's output
  const double h = spec.sim.dt_ctrl_s;
  double max_err = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    const double f = bw.Force(st, s.stroke_m[k], s.stroke_vel_m_per_s[k]);
    max_err = std::max(max_err, std::abs(f - s.damper_force_n[k]));
    sum2 += f * f;
    const double phi = std::isnan(s.voltage_v[k]) ? 0.0 : s.voltage_v[k];
    const damper::StrokeKinematics a{s.stroke_m[k], s.stroke_vel_m_per_s[k],
                                     s.seat_accel_m_per_s2[k] - s.body_accel_m_per_s2[k]};
    const damper::StrokeKinematics b{s.stroke_m[k + 1], s.stroke_vel_m_per_s[k + 1],
                                     s.seat_accel_m_per_s2[k + 1] - s.body_accel_m_per_s2[k + 1]};
    st = bw.Step(st, h, phi, w, [&](double tau) { return damper::QuinticHermite(a, b, h, tau); });
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(s.size() - 1));
  INFO((richer ? "richer" : "preset") << " damper: max |F_loop - F_standalone| = " << max_err << " N, force RMS "
                                      << rms << " N");
  REQUIRE(rms > 10.0);  // the damper works
  CHECK(max_err <= 1e-6 * rms);
}

TEST_CASE("a Bouc-Wen plant damper's run converges in dt_plant (< 0.1 %)", "[plant_damper][bouc_wen][dt_halving][accuracy]") {
  const Config c = SeatPreset();
  const auto controller = GENERATE(as<std::string>{}, "passive", "skyhook_onoff");
  RunSpec spec = c.spec;
  spec.sim.duration_s = 10.0;
  constexpr double kCoarse = 1e-4, kFine = 5e-5;
  // one road: the coarse one is every second sample of the fine one, which sees it refined
  // linearly (the same continuous input, so the difference is the integrator's)
  const auto base_road = MakeRoad(c.Scenario("paper_road"), spec.sim.duration_s, kCoarse, 3);
  scenarios::RoadProfile fine_road{kFine, {}};
  for (std::size_t i = 0; i + 1 < base_road.z0_m.size(); ++i) {
    fine_road.z0_m.push_back(base_road.z0_m[i]);
    fine_road.z0_m.push_back(0.5 * (base_road.z0_m[i] + base_road.z0_m[i + 1]));
  }
  fine_road.z0_m.push_back(base_road.z0_m.back());
  spec.sim.dt_plant_s = kCoarse;
  const RunOutput coarse = Run(spec, c, controller, base_road);
  spec.sim.dt_plant_s = kFine;
  const RunOutput fine = Run(spec, c, controller, fine_road);
  for (const auto& [name, a, b] :
       {std::tuple{"stroke", &coarse.series.stroke_m, &fine.series.stroke_m},
        std::tuple{"damper force", &coarse.series.damper_force_n, &fine.series.damper_force_n}}) {
    INFO(name << " RMS " << SettledRms(*a, spec.sim) << " vs " << SettledRms(*b, spec.sim));
    CHECK_THAT(SettledRms(*a, spec.sim), WithinRel(SettledRms(*b, spec.sim), 1e-3));
  }
}

TEST_CASE("the plant damper section: model and parameters, strict, errors name the path",
          "[plant_damper][config]") {
  const Config bw = ParseConfig(Json::parse(R"({"plant_damper": {"model": "bouc_wen", "params": {"eta_per_s": 120}}})"));
  REQUIRE(bw.spec.plant_damper.has_value());
  CHECK(std::get<damper::BoucWenParams>(*bw.spec.plant_damper).eta_per_s == 120.0);
  CHECK(std::get<damper::BoucWenParams>(*bw.spec.plant_damper).a == damper::BoucWenParams{}.a);
  CHECK(bw.origins.count("plant_damper.eta_per_s") == 1);
  // a later file overrides one field over the earlier one's model
  const Config over = ParseConfig(Json::parse(R"({"plant_damper": {"model": "bouc_wen", "params": {"a": 50}}})"), bw);
  CHECK(std::get<damper::BoucWenParams>(*over.spec.plant_damper).eta_per_s == 120.0);
  CHECK(std::get<damper::BoucWenParams>(*over.spec.plant_damper).a == 50.0);
  // tanh takes identify's parameter file as its params
  const Config tanh = ParseConfig(
      Json::parse(R"({"plant_damper": {"model": "tanh", "params": {"damper": {"fy0_n": 50}}}})"));
  CHECK(std::get<damper::MrDamperParams>(*tanh.spec.plant_damper).fy0_n == 50.0);
  CHECK_FALSE(Config{}.spec.plant_damper.has_value());
  // and describes itself only when set
  CHECK(DescribeConfig(bw, {}, {}).contains("plant_damper"));
  CHECK_FALSE(DescribeConfig(Config{}, {}, {}).contains("plant_damper"));

  const auto [text, path] = GENERATE(
      std::pair<const char*, const char*>{R"({"plant_damper": {"model": "spring"}})", "$.plant_damper.model"},
      std::pair<const char*, const char*>{R"({"plant_damper": {"params": {}}})", "$.plant_damper.model"},
      std::pair<const char*, const char*>{R"({"plant_damper": {"model": "bouc_wen", "parms": {}}})", "$.plant_damper"},
      std::pair<const char*, const char*>{R"({"plant_damper": {"model": "bingham", "params": {"fc0": 1}}})",
                                          "$.plant_damper.params.fc0"},
      std::pair<const char*, const char*>{R"({"plant_damper": {"model": "bouc_wen", "params": {"eta_per_s": -5}}})",
                                          "$.plant_damper.params"},
      std::pair<const char*, const char*>{R"({"plant_damper": {"model": "bouc_wen", "params": {"a": "big"}}})",
                                          "$.plant_damper.params.a"},
      std::pair<const char*, const char*>{R"({"plant_damper": "bouc_wen"})", "$.plant_damper"});
  INFO(text);
  CHECK_THROWS_WITH(ParseConfig(Json::parse(text)), Contains(path));
}

TEST_CASE("the damper registry: every model parses its defaults and describes every field", "[plant_damper][registry]") {
  for (const auto& e : damper::DamperRegistry()) {
    INFO(e.name);
    const damper::DamperModelParams p = e.parse(Json::object(), "$", {});
    CHECK(damper::ModelName(p) == e.name);
    CHECK(&damper::EntryOf(p) == &e);
    const Json d = e.describe(p);
    CHECK_FALSE(d.empty());
    for (const auto& item : d.items()) CHECK(item.value().contains("provenance"));
    CHECK_THROWS_WITH(e.parse(Json::parse(R"({"bogus": 1})"), "$.x", {}), Contains("$.x.bogus"));
  }
  CHECK_THROWS_WITH(damper::FindDamperModel("spring"), Contains("bingham, bouc_wen, tanh"));
}

// the force at the velocity peak of a 1 Hz sine of peak velocity v (x = 0 there), the plant
// damper at constant voltage φ, from the synthetic rig (`damper synth`)
double PeakVelocityForce(const damper::DamperModelParams& model, double v, double phi) {
  damper::SynthExcitation e;
  e.kind = damper::ExcitationKind::kSine;
  e.frequency_hz = 1.0;
  e.amplitude_m = v / (2.0 * std::numbers::pi);
  e.duration_s = 3.0;
  damper::SynthVoltage u;
  u.levels_v = {phi};
  scenarios::Rng rng(1);
  const damper::RigSeries s = damper::SynthesizeRig(model, e, u, {}, damper::RandomSourceOf(rng));
  const std::size_t k = 2000;  // t = 2 s: the third cycle's velocity peak
  REQUIRE_THAT(s.t_s[k], Catch::Matchers::WithinAbs(2.0, 1e-9));
  REQUIRE_THAT(s.xd_m_per_s[k], WithinRel(v, 1e-9));
  return s.force_n[k];
}

TEST_CASE("the seat preset's Bouc-Wen meets docs/model.md §12.2: slope, yield and on/off ratio at 0.1 m/s",
          "[plant_damper][seat]") {
  const Config c = SeatPreset();
  const damper::DamperModelParams& bw = *c.spec.plant_damper;
  const double phi_max = std::get<damper::BoucWenParams>(bw).phi_max_v;
  const double c_cr = 2.0 * std::sqrt(c.spec.plant.k_s_n_per_m * c.spec.plant.m_s_kg);
  // off state: the post-yield line through the forces at 0.05 and 0.1 m/s
  const double off_05 = PeakVelocityForce(bw, 0.05, 0.0);
  const double off_10 = PeakVelocityForce(bw, 0.1, 0.0);
  const double slope = (off_10 - off_05) / 0.05;
  const double yield = off_10 - slope * 0.1;
  const double on_10 = PeakVelocityForce(bw, 0.1, phi_max);
  INFO("c_cr " << c_cr << " N*s/m; off: slope " << slope << " N*s/m (" << slope / c_cr << " c_cr), yield " << yield
               << " N, F(0.1 m/s) " << off_10 << " N; on (" << phi_max << " V): " << on_10 << " N, ratio "
               << on_10 / off_10);
  CHECK(slope >= 0.2 * c_cr);
  CHECK(slope <= 0.5 * c_cr);
  CHECK(yield > 0.0);
  CHECK(yield <= 100.0);
  CHECK(on_10 / off_10 >= 5.0);
  // the plant and model dampers share the voltage range
  CHECK(c.spec.damper.phi_max_v == phi_max);
  CHECK(c.spec.end_stops.enabled);
}

TEST_CASE("Validate covers a Bouc-Wen plant damper's state", "[plant_damper][bouc_wen]") {
  // Spencer 1997's prototype set: its pre-yield state (rate (A·α + k0)/(c0 + c1) up to
  // 1765 1/s at 2.5 V) tightens the step limit below that of the plant with the damper's
  // linear part alone, and below RK4's 2.785/η for the filter
  RunSpec spec;
  const damper::BoucWenParams spencer;
  const double limit = StiffestStableStep(spec.plant, damper::DamperModelParams{spencer}, spec.end_stops);
  const damper::BoucWenDamper bw(spencer);
  const auto lin = bw.LinearAtRest(spencer.phi_max_v);
  const double linear_part =
      plant::MaxStableRk4Step(plant::QuarterSeatModel(spec.plant).ALinearDamper(lin.force(0), lin.force(1)));
  INFO("limit " << limit << " s; the damper's linear part alone " << linear_part << " s");
  CHECK(limit < 0.5 * linear_part);
  CHECK(limit < 2.785 / spencer.eta_per_s);
  spec.plant_damper = spencer;
  spec.sim.dt_plant_s = spec.sim.dt_ctrl_s = 0.6 * limit;
  spec.sim.duration_s = 2000 * spec.sim.dt_ctrl_s;
  CHECK_THROWS_WITH(spec.Validate(), Contains("plant damper") && Contains("internal state"));
  spec.sim.dt_plant_s = spec.sim.dt_ctrl_s = 0.4 * limit;
  spec.sim.duration_s = 2000 * spec.sim.dt_ctrl_s;
  CHECK_NOTHROW(spec.Validate());
}

// the command filter u̇ = −η (u − φ) of the tanh and Bingham plant dampers (docs/model.md §3.5)

damper::DamperModelParams WithEta(damper::DamperModelParams p, double eta_per_s) {
  std::visit([&](auto& q) { q.eta_per_s = eta_per_s; }, p);
  return p;
}

// the force the direct path logs at sample k with the field at u: the stroke at k, sgn ẍ of
// the hold (the previous sample's ẍ) and, for tanh, m_f(u) ẍ
double LoggedForceAt(const damper::DamperModelParams& p, const Series& s, std::size_t k, double u) {
  const double xdd = s.seat_accel_m_per_s2[k] - s.body_accel_m_per_s2[k];
  if (const auto* b = std::get_if<damper::BinghamParams>(&p)) {
    return damper::BinghamDamper(*b).Force(u, s.stroke_vel_m_per_s[k]);
  }
  const damper::MrTanhDamper tanh(std::get<damper::MrDamperParams>(p));
  const double xdd_prev = k == 0 ? 0.0 : s.seat_accel_m_per_s2[k - 1] - s.body_accel_m_per_s2[k - 1];
  const damper::TanhCoefficients c = tanh.At(u);
  return tanh.ForceWithoutInertia(c, s.stroke_m[k], s.stroke_vel_m_per_s[k], damper::MrTanhDamper::Sign(xdd_prev)) +
         c.m_f_kg * xdd;
}

TEST_CASE("a tanh or Bingham plant damper with eta_per_s = 0 has no lag: the force at the held command, bit for bit",
          "[plant_damper][command_filter]") {
  const Config c;
  const damper::DamperModelParams model =
      GENERATE(damper::DamperModelParams{damper::MrDamperParams{}}, damper::DamperModelParams{damper::BinghamParams{}});
  INFO(damper::ModelName(model));
  RunSpec spec = c.spec;
  spec.sim.duration_s = 3.0;
  spec.plant_damper = WithEta(model, 0.0);
  const auto road = MakeRoad(c.Scenario("paper_road"), spec.sim.duration_s, spec.sim.dt_plant_s, 7);
  const Series s = Run(spec, c, "skyhook_onoff", road).series;
  std::size_t same = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    same += std::bit_cast<std::uint64_t>(LoggedForceAt(model, s, k, s.voltage_v[k])) ==
            std::bit_cast<std::uint64_t>(s.damper_force_n[k]);
  }
  CHECK(same == s.size());
}

TEST_CASE("the command filter: a step in the command reaches the force as 1 - exp(-eta t)",
          "[plant_damper][command_filter]") {
  const Config c;
  const damper::DamperModelParams model =
      GENERATE(damper::DamperModelParams{damper::MrDamperParams{}}, damper::DamperModelParams{damper::BinghamParams{}});
  INFO(damper::ModelName(model));
  constexpr double kEta = 200.0, kPhi = 2.5;
  RunSpec spec = c.spec;
  spec.sim.duration_s = 0.05;  // ten time constants
  spec.sim.settle_s = 0.0;
  spec.plant_damper = WithEta(model, kEta);
  const auto road = MakeRoad(c.Scenario("hil_sine"), spec.sim.duration_s, spec.sim.dt_plant_s, 1);
  // the filter starts at 0 V, the command is kPhi from t = 0
  const Series s = Run(spec, c, PassiveLabel(kPhi), road).series;
  REQUIRE(s.size() == 50);
  // RK4 on u̇ = −η u: per step R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 for e^z, z = −η h, so after n
  // steps |u − u_exact| ≤ n |R(z) − e^z| φ (|R|, e^z ≤ 1), plus rounding of n ulps
  const double h = spec.sim.dt_plant_s;
  const double z = -kEta * h;
  const double r_err = std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0 - std::exp(z));
  const auto steps_per_sample = static_cast<double>(spec.sim.SubSteps());
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = static_cast<double>(k) * spec.sim.dt_ctrl_s;
    const double u = kPhi * (1.0 - std::exp(-kEta * t));
    const double du = static_cast<double>(k) * steps_per_sample * (r_err + 4e-16) * kPhi;
    // the force's slope in u by a central difference (the curves are quadratic in u at most)
    const double slope = std::abs(LoggedForceAt(model, s, k, u + 1e-3) - LoggedForceAt(model, s, k, u - 1e-3)) / 2e-3;
    const double err = std::abs(s.damper_force_n[k] - LoggedForceAt(model, s, k, u));
    const double tol = 2.0 * slope * du + 1e-12 * std::abs(s.damper_force_n[k]);
    INFO("t = " << t << " s: F = " << s.damper_force_n[k] << " N, at u_exact " << LoggedForceAt(model, s, k, u)
                << " N, tolerance " << tol << " N");
    CHECK(err <= tol);
  }
  // the field part of the force (Bingham: affine in u, so exactly u/φ) at t = 1/η, 2/η, 5/η
  if (std::holds_alternative<damper::BinghamParams>(model)) {
    for (const std::size_t k : {5u, 10u, 25u}) {
      const double f0 = LoggedForceAt(model, s, k, 0.0), f1 = LoggedForceAt(model, s, k, kPhi);
      const double t = static_cast<double>(k) * spec.sim.dt_ctrl_s;
      CHECK_THAT((s.damper_force_n[k] - f0) / (f1 - f0), WithinRel(1.0 - std::exp(-kEta * t), 1e-9));
    }
  }
}

TEST_CASE("the command filter: a very fast filter approaches the run without one", "[plant_damper][command_filter]") {
  const Config c;
  const damper::DamperModelParams model =
      GENERATE(damper::DamperModelParams{damper::MrDamperParams{}}, damper::DamperModelParams{damper::BinghamParams{}});
  INFO(damper::ModelName(model));
  RunSpec spec = c.spec;
  spec.sim.duration_s = 3.0;
  const auto road = MakeRoad(c.Scenario("paper_road"), spec.sim.duration_s, spec.sim.dt_plant_s, 7);
  spec.plant_damper = WithEta(model, 0.0);
  const Series none = Run(spec, c, "skyhook_onoff", road).series;
  // the stroke's RMS difference from the run without a filter, relative to its RMS
  auto difference = [&](const Series& s) {
    double e2 = 0.0, s2 = 0.0;
    for (std::size_t k = 0; k < none.size(); ++k) {
      e2 += std::pow(s.stroke_m[k] - none.stroke_m[k], 2);
      s2 += std::pow(none.stroke_m[k], 2);
    }
    return std::sqrt(e2 / s2);
  };
  auto with_eta = [&](double eta) {
    spec.plant_damper = WithEta(model, eta);
    return difference(Run(spec, c, "skyhook_onoff", road).series);
  };
  // the integrator's own resolution: the run without a filter at dt_plant / 2 on the same road
  // refined linearly (tanh ~1e-9; Bingham's Coulomb sgn(ẋ) makes its trajectory ~2 % sensitive)
  scenarios::RoadProfile fine_road{0.5 * spec.sim.dt_plant_s, {}};
  for (std::size_t i = 0; i + 1 < road.z0_m.size(); ++i) {
    fine_road.z0_m.push_back(road.z0_m[i]);
    fine_road.z0_m.push_back(0.5 * (road.z0_m[i] + road.z0_m[i + 1]));
  }
  fine_road.z0_m.push_back(road.z0_m.back());
  RunSpec fine = spec;
  fine.sim.dt_plant_s = fine_road.dt_s;
  fine.plant_damper = WithEta(model, 0.0);
  const double floor = difference(Run(fine, c, "skyhook_onoff", fine_road).series);
  // the lag withholds about ΔF/η of impulse at each switch: the stroke difference falls as 1/η
  // down to the integrator's resolution
  const double e2 = with_eta(1e2), e3 = with_eta(1e3), e4 = with_eta(1e4);
  INFO("stroke RMS difference / RMS at eta = 1e2, 1e3, 1e4 1/s: " << e2 << ", " << e3 << ", " << e4
                                                                  << "; at dt_plant / 2 without a filter " << floor);
  CHECK(e3 < 0.2 * e2);
  CHECK(e4 < std::max(0.2 * e3, floor));
  CHECK(e4 < 1e-2);
}

TEST_CASE("Validate covers the command filter of a tanh or Bingham plant damper", "[plant_damper][command_filter]") {
  const damper::DamperModelParams model =
      GENERATE(damper::DamperModelParams{damper::MrDamperParams{}}, damper::DamperModelParams{damper::BinghamParams{}});
  INFO(damper::ModelName(model));
  RunSpec spec;  // dt_plant 1e-4 s
  const double plain = StiffestStableStep(spec.plant, model, spec.end_stops);
  // RK4 is stable to h η ≈ 2.785 on the real axis: the filter binds above 2.785 / plain
  CHECK(StiffestStableStep(spec.plant, WithEta(model, 1.0), spec.end_stops) == plain);
  CHECK_THAT(StiffestStableStep(spec.plant, WithEta(model, 1e5), spec.end_stops), WithinRel(2.785 / 1e5, 1e-3));
  spec.plant_damper = WithEta(model, 2e4);  // limit 1.39e-4 s, with the margin 7e-5 s
  CHECK_THROWS_WITH(spec.Validate(), Contains("plant damper's command filter, eta_per_s = 20000 1/s") &&
                                         Contains("use dt_plant_s <= 6.96"));
  spec.plant_damper = WithEta(model, 1e4);
  CHECK_NOTHROW(spec.Validate());
  // the model damper is the plant damper when none is set
  if (const auto* tanh = std::get_if<damper::MrDamperParams>(&model)) {
    spec.plant_damper.reset();
    spec.damper = *tanh;
    spec.damper.eta_per_s = 2e4;
    CHECK_THROWS_WITH(spec.Validate(), Contains("with the damper's command filter"));
  }
}

}  // namespace
}  // namespace seatbench::bench
