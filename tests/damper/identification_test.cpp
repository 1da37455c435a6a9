// Identification (eq. 26, Table 1) on synthetic rig data: the Table 1 curves are recovered,
// what the data cannot constrain is reported as such, a Bouc–Wen damper is approximated.
#include "damper/identification.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "damper/mr_tanh_damper.hpp"
#include "damper/rig_synth.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

constexpr double kPhiMax = 2.5;

// the rig test of the study's procedure: band-limited random stroke (0.5–10 Hz, 5 mm RMS,
// 4 s at 1 kHz) at each voltage, force noise σ = 1 % of the force RMS; written as a rig CSV
// (time, displacement, force, voltage) and read back, so velocity and acceleration come from
// the Savitzky–Golay differentiator as for real data
RigSeries RigTest(const DamperModelParams& model, double phi_v, std::uint64_t seed,
                  ExcitationKind kind = ExcitationKind::kRandom) {
  scenarios::Rng rng(scenarios::DeriveSeed(seed, "identification_test", 0));
  SynthExcitation e;
  e.kind = kind;
  e.amplitude_m = kind == ExcitationKind::kRandom ? 0.005 : 0.015;
  e.frequency_hz = 1.5;
  e.band_low_hz = 0.5;
  e.band_high_hz = 10.0;
  e.duration_s = 4.0;
  e.sample_rate_hz = 1000.0;
  SynthVoltage v;
  v.levels_v = {phi_v};
  SynthNoise n;
  n.force_fraction = 0.01;
  const RigSeries s = SynthesizeRig(model, e, v, n, RandomSourceOf(rng));
  // in memory, not a file in the temp folder: CTest runs each test case as its own process,
  // and the Table 1 cases, in parallel, would rewrite and read the same files at once
  std::istringstream csv(RigCsvText(s, false));
  return ReadRigCsv(csv, std::string(ModelName(model)) + "_" + std::to_string(seed) + ".csv",
                    RigCsvOptions{});
}

IdentifyOptions TestOptions() {
  IdentifyOptions o;
  o.pso.swarm_size = 30;
  o.pso.iterations = 200;
  return o;
}

IdentificationResult Run(const std::vector<RigSeries>& data, const IdentifyOptions& o,
                         std::uint64_t seed) {
  scenarios::Rng rng(seed);
  return Identify(data, o, [&rng] { return rng.Uniform01(); });
}

// the Table 1 test: six voltages 0–2.5 V, fitted once for all the checks below
const IdentificationResult& Table1Fit() {
  static const IdentificationResult result = [] {
    std::vector<RigSeries> data;
    std::uint64_t seed = 100;
    for (const double phi : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) data.push_back(RigTest(MrDamperParams{}, phi, seed++));
    return Run(data, TestOptions(), 1);
  }();
  return result;
}

// index of a curve in TanhVoltageParams
std::size_t ParamOf(std::size_t curve) { return curve < 4 ? curve : 5; }

// the largest relative deviation of a fitted curve from the Table 1 curve over [0, φ_max],
// and the largest deviation in units of the fit's own standard error of p(φ)
struct CurveError {
  double relative = 0.0;
  double sigmas = 0.0;
  double relative_std_error = 0.0;
};
CurveError CompareCurve(const IdentificationResult& r, std::size_t curve) {
  const MrDamperParams truth;
  CurveError e;
  for (int k = 0; k <= 50; ++k) {
    const double phi = kPhiMax * k / 50;
    const double want = ParamsAtVoltage(truth, phi)[ParamOf(curve)];
    const double got = r.curves[curve].At(phi);
    const double se = r.curves[curve].StdErrorAt(phi);
    e.relative = std::max(e.relative, std::abs(got - want) / std::abs(want));
    e.sigmas = std::max(e.sigmas, std::abs(got - want) / se);
    e.relative_std_error = std::max(e.relative_std_error, se / std::abs(want));
  }
  return e;
}

TEST_CASE("identify recovers the Table 1 curves of k_d, c_po, f_y and lambda2 within 3 %",
          "[damper][identify][accuracy]") {
  const IdentificationResult& r = Table1Fit();
  REQUIRE(r.mode == IdentifyMode::kPerVoltage);
  REQUIRE(r.voltages.size() == 6);
  CHECK(r.degree == 2);
  for (const std::size_t curve : {0u, 1u, 3u, 4u}) {
    const CurveError e = CompareCurve(r, curve);
    INFO(r.curves[curve].name << ": max deviation " << 100 * e.relative << " %, "
                              << e.sigmas << " standard errors");
    CHECK(e.relative < 0.03);
    // and the reported uncertainty is honest: within a simultaneous 99.9 % band (√χ²₃ = 4.03)
    CHECK(e.sigmas < 4.03);
  }
  CHECK_THAT(r.f0_n, WithinRel(80.0, 0.01));
  CHECK(r.validation_error.empty());
  CHECK_NOTHROW(MrTanhDamper(r.table1));
  // each per-voltage fit is at the noise level (σ = 1 % of the force RMS, slightly above
  // 1 % of the force's standard deviation because of the 80 N offset)
  for (const auto& v : r.voltages) {
    INFO(v.phi_v << " V");
    CHECK(v.quality.nrmse > 0.0095);
    CHECK(v.quality.nrmse < 0.0115);
  }
}

TEST_CASE("identify: m_f and lambda1 are weakly identifiable from 1 % noise data, and say so",
          "[damper][identify][accuracy]") {
  const IdentificationResult& r = Table1Fit();
  // the inertia force m_f·ẍ is ~1 % of the damper force here: its curve's own standard error
  // exceeds the 3 % target, so 3 % recovery cannot be asserted; the deviation stays within
  // the reported uncertainty
  const CurveError mf = CompareCurve(r, 2);
  INFO("m_f: max deviation " << 100 * mf.relative << " %, " << mf.sigmas
                             << " standard errors, relative standard error up to "
                             << 100 * mf.relative_std_error << " %");
  CHECK(mf.relative_std_error > 0.03);
  CHECK(mf.sigmas < 4.03);
  CHECK(mf.relative < 4.03 * mf.relative_std_error);
  // λ1 = 1.6e-5 m/s shifts the tanh by λ1·λ2 ≈ 0.2 % of its width: a weak parameter
  const double l1 = MrDamperParams{}.lambda1_m_per_s;
  INFO("lambda1 " << r.lambda1_m_per_s << " ± " << r.lambda1_std_error);
  CHECK(r.lambda1_std_error > 0.2 * l1);
  CHECK(std::abs(r.lambda1_m_per_s - l1) < 4.03 * r.lambda1_std_error);
}

TEST_CASE("identify: the fitted Table 1 model predicts the force at untested voltages",
          "[damper][identify][accuracy]") {
  // the honest end-to-end check, m_f included: noise-free force of the fitted model vs the
  // true model on a fresh stroke at voltages between the tested ones. A 3 % parameter
  // tolerance gives at most a 3 % force error, hence the bound.
  const IdentificationResult& r = Table1Fit();
  for (const double phi : {0.25, 1.25, 2.25}) {
    scenarios::Rng rng(99);
    SynthExcitation e;
    e.kind = ExcitationKind::kRandom;
    e.amplitude_m = 0.005;
    e.duration_s = 2.0;
    SynthVoltage v;
    v.levels_v = {phi};
    const RigSeries clean = SynthesizeRig(MrDamperParams{}, e, v, SynthNoise{}, RandomSourceOf(rng));
    const FitQuality q = CompareForces(clean.force_n, ModelForce(r.table1, clean));
    INFO(phi << " V: NRMSE " << q.nrmse);
    CHECK(q.nrmse < 0.03);
  }
}

TEST_CASE("identify: a single-frequency sine cannot separate k_d from m_f", "[damper][identify][accuracy]") {
  // ẍ = −ω² x exactly: k_d x + m_f ẍ = (k_d − m_f ω²) x, one direction in θ is free
  const RigSeries s = RigTest(MrDamperParams{}, 1.0, 7, ExcitationKind::kSine);
  const IdentificationResult r = Run({s}, TestOptions(), 2);
  REQUIRE(r.voltages.size() == 1);
  const VoltageFit& v = r.voltages.front();
  const TanhVoltageParams truth = ParamsAtVoltage(MrDamperParams{}, 1.0);
  CHECK_FALSE(std::isfinite(v.std_error.k_d_n_per_m));
  CHECK_FALSE(std::isfinite(v.std_error.m_f_kg));
  // the damping, yield and shape parameters are still found, and the force fits
  CHECK_THAT(v.params.c_po_n_s_per_m, WithinRel(truth.c_po_n_s_per_m, 0.03));
  CHECK_THAT(v.params.f_y_n, WithinRel(truth.f_y_n, 0.03));
  CHECK_THAT(v.params.lambda2_s_per_m, WithinRel(truth.lambda2_s_per_m, 0.03));
  CHECK(v.quality.nrmse < 0.0115);
  // one voltage: constant curves
  CHECK(r.degree == 0);
  CHECK(r.curves[1].coeff[2] == 0.0);
}

TEST_CASE("identify is deterministic for a seed, and fixed parameters stay fixed", "[damper][identify]") {
  RigSeries s = RigTest(MrDamperParams{}, 2.0, 11);
  s = SplitTail(s, 0.75).first;  // 1 s is enough here
  IdentifyOptions o = TestOptions();
  o.pso.iterations = 60;
  o.bounds["lambda1"] = {1.6e-5, 1.6e-5};
  const IdentificationResult a = Run({s}, o, 5);
  const IdentificationResult b = Run({s}, o, 5);
  for (std::size_t p = 0; p < TanhVoltageParams::kCount; ++p) {
    CHECK(a.voltages[0].params[p] == b.voltages[0].params[p]);
  }
  CHECK(a.voltages[0].params.lambda1_m_per_s == 1.6e-5);
  CHECK(a.voltages[0].std_error.lambda1_m_per_s == 0.0);
  CHECK(a.voltages[0].stats.free_params == 6);
  // PSO alone gets close; LM only improves
  o.refine_lm = false;
  const IdentificationResult pso_only = Run({s}, o, 5);
  CHECK(pso_only.voltages[0].stats.sse == pso_only.voltages[0].stats.pso_sse);
  CHECK(a.voltages[0].stats.sse <= pso_only.voltages[0].stats.sse);
}

TEST_CASE("identify with a time-varying voltage fits the Table 1 curves directly",
          "[damper][identify][accuracy]") {
  scenarios::Rng rng(scenarios::DeriveSeed(3, "identification_test_direct", 0));
  SynthExcitation e;
  e.kind = ExcitationKind::kRandom;
  e.amplitude_m = 0.005;
  e.duration_s = 8.0;
  SynthVoltage v;
  v.kind = VoltageKind::kRandom;
  v.low_v = 0.0;
  v.high_v = kPhiMax;
  v.step_s = 0.25;
  SynthNoise n;
  n.force_fraction = 0.01;
  const RigSeries s = SynthesizeRig(MrDamperParams{}, e, v, n, RandomSourceOf(rng));
  IdentifyOptions o = TestOptions();
  o.pso.swarm_size = 40;
  o.pso.iterations = 150;
  o.lag = false;  // the data have none
  const IdentificationResult r = Run({s}, o, 4);
  REQUIRE(r.mode == IdentifyMode::kDirect);
  CHECK(r.nodes_v.size() == 3);
  for (const std::size_t curve : {0u, 1u, 3u, 4u}) {
    const CurveError err = CompareCurve(r, curve);
    INFO(r.curves[curve].name << ": max deviation " << 100 * err.relative << " %");
    CHECK(err.relative < 0.03);
  }
  const CurveError mf = CompareCurve(r, 2);
  CHECK(mf.sigmas < 4.03);
  CHECK(CompareForces(s.force_n, ModelForce(r.table1, s)).nrmse < 0.0115);
  SECTION("per_voltage refuses a varying voltage") {
    o.mode = IdentifyMode::kPerVoltage;
    CHECK_THROWS_WITH(Run({s}, o, 4), Contains("time-varying voltage"));
  }
}

TEST_CASE("identify: the tanh model approximates a Bouc-Wen damper", "[damper][identify][accuracy]") {
  // Spencer's Bouc–Wen damper has a pre-yield hysteresis loop (the evolutionary variable z)
  // and a low-velocity roll-off (c1) that the tanh family lacks; the λ1·sgn(ẍ) term is the
  // tanh's only hysteresis. Bound: NRMSE < 0.10 (R² > 0.99) at every voltage — the structural
  // error, ten times the 1 % noise floor — and the tanh must explain at least half of what a
  // linear viscous + stiffness + offset model misses.
  std::vector<RigSeries> data;
  std::uint64_t seed = 200;
  for (const double phi : {0.0, 0.75, 1.5, 2.25}) data.push_back(RigTest(BoucWenParams{}, phi, seed++));
  const IdentificationResult r = Run(data, TestOptions(), 3);
  REQUIRE(r.voltages.size() == 4);
  for (std::size_t g = 0; g < data.size(); ++g) {
    const RigSeries& s = data[g];
    Eigen::MatrixXd a(static_cast<Eigen::Index>(s.size()), 3);
    Eigen::VectorXd y(a.rows());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      a.row(row) << s.xd_m_per_s[i], s.x_m[i], 1.0;
      y[row] = s.force_n[i];
    }
    const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
    const Eigen::VectorXd linear_fit = a * c;
    const double linear =
        CompareForces(s.force_n, std::vector<double>(linear_fit.data(), linear_fit.data() + linear_fit.size()))
            .nrmse;
    const double tanh = r.voltages[g].quality.nrmse;
    const double table1 = CompareForces(s.force_n, ModelForce(r.table1, s)).nrmse;
    INFO(r.voltages[g].phi_v << " V: tanh " << tanh << ", Table 1 curves " << table1 << ", linear "
                             << linear);
    CHECK(tanh < 0.10);
    CHECK(table1 < 0.10);
    CHECK(tanh < 0.5 * linear);
  }
}

TEST_CASE("identify rejects unusable options and data", "[damper][identify]") {
  const RigSeries s = SplitTail(RigTest(MrDamperParams{}, 0.5, 12), 0.9).first;
  IdentifyOptions o = TestOptions();
  o.bounds["k_dd"] = {0, 1};
  CHECK_THROWS_WITH(Run({s}, o, 1), Contains("unknown parameter 'k_dd'") && Contains("lambda2"));
  o.bounds.clear();
  o.bounds["f_y"] = {10, 1};
  CHECK_THROWS_WITH(Run({s}, o, 1), Contains("bound of f_y"));
  CHECK_THROWS_WITH(Run({}, TestOptions(), 1), Contains("no data"));
  o.bounds.clear();
  o.mode = IdentifyMode::kDirect;
  CHECK_THROWS_WITH(Run({s}, o, 1), Contains("two or more voltages"));
}

}  // namespace
}  // namespace seatbench::damper
