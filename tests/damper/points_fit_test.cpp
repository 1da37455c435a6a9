// Datasheet points (docs/model.md §3.6): peak forces of sine tests from a known damper are
// fitted back within 2 %; the parameters the points cannot determine are held at the prior and
// named; bad point files are refused naming the row and the column.
#include "damper/points_fit.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "scenarios/rng.hpp"

namespace {

namespace dm = seatbench::damper;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

struct Test {
  double amplitude_m, frequency_hz, command;
};

// the points file of `truth` at `tests`, in volts
std::string PointsFile(const std::string& name, const dm::DamperModelParams& truth, const std::vector<Test>& tests,
                       bool with_velocity = true) {
  const fs::path path = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".csv");
  std::ofstream out(path);
  out << "# synthetic datasheet\namplitude_m,frequency_hz,command_v,peak_force_n" << (with_velocity ? ",velocity_m_per_s" : "")
      << "\n";
  out.precision(12);
  for (const Test& t : tests) {
    out << t.amplitude_m << "," << t.frequency_hz << "," << t.command << ","
        << dm::SteadyPeakForce(truth, t.amplitude_m, t.frequency_hz, t.command);
    if (with_velocity) out << "," << 2.0 * std::numbers::pi * t.frequency_hz * t.amplitude_m;
    out << "\n";
  }
  return path.string();
}

dm::PointsFit Fit(const std::string& file, std::string_view model,
                  dm::UnderdeterminedPolicy policy = dm::UnderdeterminedPolicy::kPrior) {
  seatbench::scenarios::Rng rng(7);
  dm::PointsFitOptions o;
  o.underdetermined = policy;
  return dm::FitPeakForcePoints(dm::ReadPeakForcePoints(file), dm::DefaultShapePrior(model), o,
                                [&rng] { return rng.Uniform01(); });
}

std::string WriteText(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& file) {
  try {
    dm::ReadPeakForcePoints(file);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("points fit: a known tanh damper's peak forces are recovered within 2 %", "[damper][points]") {
  // a damper outside the prior's family: other curves than Table 1's, on [0, 2] V
  dm::MrDamperParams truth;
  truth.phi_max_v = 2.0;
  truth.fy2_n_per_v2 = -120.0;
  truth.fy1_n_per_v = 520.0;
  truth.fy0_n = 90.0;
  truth.cpo2_n_s_per_m_v2 = 40.0;
  truth.cpo1_n_s_per_m_v = 500.0;
  truth.cpo0_n_s_per_m = 600.0;
  truth.lambda2_0_s_per_m = 90.0;
  std::vector<Test> tests;
  for (const double u : {0.0, 1.0, 2.0}) {
    for (const double a : {0.004, 0.008, 0.016}) tests.push_back({a, 2.0, u});
  }
  const dm::PointsFit fit = Fit(PointsFile("points_tanh", truth, tests), "tanh");
  CHECK(fit.validation_error.empty());
  // three commands with three velocities each: every point parameter is free
  CHECK(fit.held.empty());
  CHECK(fit.free.size() == 7);
  for (const dm::PointResidual& r : fit.residuals) {
    INFO("command " << r.point.command << " V, amplitude " << r.point.amplitude_m << " m");
    CHECK(std::abs(r.ErrorPct()) < 2.0);
  }
  // and between the points: other commands, amplitudes and frequencies
  for (const Test& t : {Test{0.006, 1.5, 0.5}, Test{0.012, 2.5, 1.5}, Test{0.01, 1.0, 1.8}}) {
    INFO("command " << t.command << " V, amplitude " << t.amplitude_m << " m, " << t.frequency_hz << " Hz");
    CHECK_THAT(dm::SteadyPeakForce(fit.params, t.amplitude_m, t.frequency_hz, t.command),
               WithinRel(dm::SteadyPeakForce(truth, t.amplitude_m, t.frequency_hz, t.command), 0.02));
  }
  CHECK(std::get<dm::MrDamperParams>(fit.params).phi_max_v == 2.0);
}

TEST_CASE("points fit: a known Bingham damper from four points", "[damper][points]") {
  dm::BinghamParams truth;
  truth.fc0_n = 60.0;
  truth.fc1_n_per_v = 400.0;
  truth.c00_n_s_per_m = 500.0;
  truth.c01_n_s_per_m_v = 300.0;
  truth.phi_max_v = 2.0;
  const dm::PointsFit fit =
      Fit(PointsFile("points_bingham", truth, {{0.005, 2.0, 0.0}, {0.02, 2.0, 0.0}, {0.005, 2.0, 2.0}, {0.02, 2.0, 2.0}}),
          "bingham");
  CHECK(fit.held.empty());
  REQUIRE(fit.free.size() == 4);
  CHECK(fit.max_abs_error_pct < 0.5);
  const auto& p = std::get<dm::BinghamParams>(fit.params);
  CHECK_THAT(p.fc0_n, WithinRel(60.0, 0.02));
  CHECK_THAT(p.fc0_n + 2.0 * p.fc1_n_per_v, WithinRel(860.0, 0.02));
  // as many points as free parameters: no standard error
  CHECK(std::isnan(fit.free.front().std_error));
}

TEST_CASE("points fit: two points hold what they cannot determine, or are refused", "[damper][points]") {
  // the published seat rig's layout (SPEC §12.8): one amplitude and frequency, two commands
  const std::string file = WriteText("points_two", "amplitude_m,frequency_hz,command_a,peak_force_n\n"
                                                   "0.008,2,0,216.61\n0.008,2,2,1151.91\n");
  const dm::PointsFit fit = Fit(file, "tanh");
  CHECK(fit.regularised());
  REQUIRE(fit.free.size() == 2);
  CHECK(fit.free[0].name == "f_y(0 A)");
  CHECK(fit.free[1].name == "f_y(2 A)");
  REQUIRE(fit.held.size() == 3);
  CHECK_THAT(fit.held[0], Contains("f_y(1 A)"));
  CHECK_THAT(fit.held[1], Contains("c_po (the scaled prior's curve"));
  CHECK_THAT(fit.held[2], Contains("lambda2"));
  CHECK(fit.max_abs_error_pct < 0.1);
  CHECK_THAT(fit.prior, Contains("Table 1"));

  try {
    Fit(file, "tanh", dm::UnderdeterminedPolicy::kRefuse);
    FAIL("an underdetermined fit was not refused");
  } catch (const std::invalid_argument& e) {
    CHECK_THAT(e.what(), Contains("determine 2 of the 7") && Contains("c_po") && Contains("lambda2"));
  }
}

TEST_CASE("points fit: bad point files are refused naming the row and the column", "[damper][points][bad-input]") {
  const std::string header = "amplitude_m,frequency_hz,command_v,peak_force_n\n";
  CHECK_THAT(ErrorOf(WriteText("pts_missing", "amplitude_m,command_v,peak_force_n\n0.01,0,100\n0.01,1,300\n")),
             Contains("line 1") && Contains("no column 'frequency_hz'"));
  CHECK_THAT(ErrorOf(WriteText("pts_negative", header + "0.01,2,0,100\n-0.01,2,1,300\n")),
             Contains("line 3") && Contains("amplitude_m"));
  CHECK_THAT(ErrorOf(WriteText("pts_unit", "amplitude_m,frequency_hz,command,peak_force_n\n0.01,2,0,100\n0.01,2,1,300\n")),
             Contains("line 1") && Contains("'command' does not name its unit"));
  CHECK_THAT(ErrorOf(WriteText("pts_unit_ma", "amplitude_m,frequency_hz,command_ma,peak_force_n\n0.01,2,0,100\n")),
             Contains("line 1") && Contains("'command_ma' does not name its unit"));
  CHECK_THAT(ErrorOf(WriteText("pts_one", header + "0.01,2,0,100\n")), Contains("line 1") && Contains("at least 2"));
  CHECK_THAT(ErrorOf(WriteText("pts_text", header + "0.01,2,0,100\n\n0.01,2,one,300\n")),
             Contains("line 4") && Contains("column 'command_v'") && Contains("not a finite number"));
  CHECK_THAT(ErrorOf(WriteText("pts_velocity",
                               "amplitude_m,frequency_hz,command_v,peak_force_n,velocity_m_per_s\n"
                               "0.008,2,0,216.61,0.1005\n0.008,2,2,1151.91,0.2\n")),
             Contains("line 3") && Contains("velocity_m_per_s") && Contains("2 pi f A"));
  CHECK_THAT(ErrorOf(WriteText("pts_force", header + "0.01,2,0,100\n0.01,2,1,0\n")),
             Contains("line 3") && Contains("peak_force_n"));
}
