// The passive trade-off frontier (docs/model.md §12.4) on a linear-damper plant against its closed form.
//
// With f_y ≡ 0, m_f ≡ 0, k_d ≡ 0 and c_po(φ) = c0 + c1 φ the MR model is a linear dashpot, so
// passive at a constant voltage φ is a linear system driven by the paper road's white noise.
// Augmented with the road (an OU process) and the analogue ISO 2631-1 Wk weighting applied
// to the seat acceleration, its stationary covariance (tests/plant/lyapunov.hpp) gives the
// comfort J = a_w and the working space W = stroke RMS in closed form, and the simulated
// runs through Simulate and ComputeRunMetrics must reproduce both within 1 %.
//
// Tolerance. The estimators' own scatter is computed from the same covariance
// (lyapunov::RmsRelativeStandardError: the RMS of a Gaussian stationary y over a record T
// has relative standard error √(∫₀^∞ R² dτ / T) / σ²). With 6 roads of 580 s per setting
// it is 0.41–0.67 % for a_w (largest at ζ = 0.1) and 0.70–0.91 % for the stroke RMS, whose
// body-resonance content decorrelates slowly: there 1 % is only 1.1–2.5 standard errors, the
// most a ~25 s test affords (a run of 600 s costs ~0.6 s; a 3σ test of the stroke at 1 %
// needs ~25 000 s per setting). The hidden "[long]" case runs 40 roads, 0.16–0.26 % (a_w)
// and 0.27–0.35 % (stroke), so 1 % is 3–6 standard errors there; it measured every ratio
// within 0.18 % of 1 (0.9982 … 1.0000), no bias beyond the scatter. The 6-road ratios
// lie within 0.32 % (their errors are shared across settings: the same roads).
// Digital against analogue Wk: ComputeRunMetrics weights the 1 kHz samples with the
// bilinear sections pre-warped at each corner; integrating |H_digital|² against the
// seat-acceleration spectrum (aliasing included) gives an a_w within 5·10⁻⁶ of the
// analogue one at every setting, far below the scatter, so the analogue closed form stands.
// RK4 at h|λ| ≤ 0.08 and the road's linear interpolation between 1 ms samples are far
// below 0.1 % (tests/plant/linear_covariance_test.cpp).
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/iso2631.hpp"
#include "bench/engine/config.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/engine/metrics.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "tests/plant/lyapunov.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace lyapunov = plant::lyapunov;

// c_po(φ) = c0 + c1 φ, the seat's only damping (the plant's c_s is set to 0): on the 80 kg
// seat with its 10 kN/m spring, c_crit = 2 √(k_s m_s) = 1789 N·s/m, so the five settings
// 0, 0.625 … 2.5 V give c = 180 … 1780 N·s/m, damping ratios 0.10, 0.32, 0.55, 0.77, 0.99
constexpr double kCpo0 = 180.0;
constexpr double kCpo1 = 640.0;
constexpr double kVoltages[] = {0.0, 0.625, 1.25, 1.875, 2.5};
constexpr int kSettings = static_cast<int>(std::size(kVoltages));

// each run: kRunDurationS simulated, the first kRunSettleS (plant start-up from rest, Wk high-pass)
// left out of the metrics; the same roads for every setting (the frontier is paired by road)
constexpr double kRunDurationS = 600.0;
constexpr double kRunSettleS = 20.0;
constexpr double kSampleRateHz = 1000.0;

Config LinearDamperConfig() {
  Config c;
  c.spec.plant.c_s_n_s_per_m = 0.0;
  damper::MrDamperParams& d = c.spec.damper;
  d.kd2_n_per_m_v2 = d.kd1_n_per_m_v = d.kd0_n_per_m = 0.0;
  d.cpo2_n_s_per_m_v2 = 0.0;
  d.cpo1_n_s_per_m_v = kCpo1;
  d.cpo0_n_s_per_m = kCpo0;
  d.mf2_kg_per_v2 = d.mf1_kg_per_v = d.mf0_kg = 0.0;
  d.fy2_n_per_v2 = d.fy1_n_per_v = d.fy0_n = 0.0;
  d.f0_n = 0.0;
  d.include_offset_force = false;
  // RK4 at the controller period (h|λ|max ≈ 0.08 on the tyre mode): one plant step per sample
  c.spec.sim.dt_plant_s = 1e-3;
  c.spec.sim.dt_ctrl_s = 1.0 / kSampleRateHz;
  c.spec.sim.duration_s = kRunDurationS;
  c.spec.sim.settle_s = kRunSettleS;
  c.spec.Validate();
  return c;
}

// closed-form J and W of one setting, and the expected relative scatter of their estimates
struct ClosedForm {
  double a_w = 0.0;         // analogue Wk
  double stroke_rms = 0.0;
  double a_w_std_err = 0.0;  // relative, for `roads` records of kRunDurationS − kRunSettleS
  double stroke_std_err = 0.0;
  double a_w_digital_ratio = 0.0;  // a_w with the 1 kHz digital Wk over a_w with the analogue one
};

// the seat acceleration's spectrum and the two weightings integrated over frequency: the
// a_w of the analogue Wk (a check of the state-space realisation) and of the digital Wk
// that ApplyWeighting runs at 1 kHz on the sampled signal (aliasing included up to 4 fs)
struct SpectralAw {
  double analog = 0.0;
  double digital = 0.0;
};
SpectralAw SpectralWeightedRms(const lyapunov::LinearSystem& plant_road, const VectorXd& c_acc) {
  const Eigen::Index n = plant_road.a.rows();
  const MatrixXd eye = MatrixXd::Identity(n, n);
  const auto acc_psd = [&](double f_hz) {  // two-sided in f: variance = ∫_{−∞}^{∞} S df
    const Eigen::MatrixXcd m = std::complex<double>(0.0, 2.0 * std::numbers::pi * f_hz) * eye - plant_road.a;
    const std::complex<double> h = c_acc.cast<std::complex<double>>().dot(m.partialPivLu().solve(
        plant_road.g.cast<std::complex<double>>()));
    return plant_road.q * std::norm(h);
  };
  // trapezoid on a log grid 1 mHz … fs/2, ×2 for negative frequencies
  constexpr int kPoints = 40000;
  const double lo = std::log(1e-3), hi = std::log(0.5 * kSampleRateHz);
  SpectralAw out;
  double prev_f = 0.0, prev_a = 0.0, prev_d = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const double f = std::exp(lo + (hi - lo) * i / (kPoints - 1));
    double aliased = 0.0;
    for (int k = -4; k <= 4; ++k) aliased += acc_psd(f + k * kSampleRateHz);
    const double a = 2.0 * std::norm(analysis::AnalogResponse(analysis::Weighting::kWk, f)) * acc_psd(f);
    const double d = 2.0 * std::norm(analysis::DigitalResponse(analysis::Weighting::kWk, f, kSampleRateHz)) * aliased;
    if (i > 0) {
      out.analog += 0.5 * (a + prev_a) * (f - prev_f);
      out.digital += 0.5 * (d + prev_d) * (f - prev_f);
    }
    prev_f = f;
    prev_a = a;
    prev_d = d;
  }
  out.analog = std::sqrt(out.analog);
  out.digital = std::sqrt(out.digital);
  return out;
}

ClosedForm ClosedFormAt(const Config& c, double voltage_v, int roads) {
  const plant::QuarterSeatModel model(c.spec.plant);
  const double c_d = damper::CoefficientsAt(c.spec.damper, voltage_v).c_po_n_s_per_m;
  // the built-in paper_road scenario is the default PaperRoadParams
  REQUIRE(c.Scenario("paper_road").params.empty());
  const lyapunov::LinearSystem plant_road = lyapunov::PlantOnPaperRoad(model, c_d, scenarios::PaperRoadParams{});
  // the seat acceleration is row ż_s of A·X (the road acts on the seat only through the
  // states), so the weighting's input is a combination of the states
  const VectorXd c_acc = plant_road.a.row(plant::kVs).transpose();
  lyapunov::LinearSystem s = plant_road;
  VectorXd c_aw = c_acc;
  for (const analysis::AnalogBiquad& h : analysis::AnalogSections(analysis::Weighting::kWk)) {
    c_aw = lyapunov::AppendSection(s, c_aw, h);
  }
  VectorXd c_stroke = VectorXd::Zero(s.a.rows());
  c_stroke[plant::kZs] = 1.0;
  c_stroke[plant::kZv] = -1.0;
  const MatrixXd k = lyapunov::KroneckerSum(s.a);
  const MatrixXd p = lyapunov::StationaryCovariance(s, k);
  REQUIRE(lyapunov::LyapunovResidual(s, p) < 1e-10);

  const double record_s = roads * (kRunDurationS - kRunSettleS);
  ClosedForm cf;
  cf.a_w = std::sqrt(c_aw.dot(p * c_aw));
  cf.stroke_rms = std::sqrt(c_stroke.dot(p * c_stroke));
  cf.a_w_std_err = lyapunov::RmsRelativeStandardError(c_aw, p, k, record_s);
  cf.stroke_std_err = lyapunov::RmsRelativeStandardError(c_stroke, p, k, record_s);
  const SpectralAw spectral = SpectralWeightedRms(plant_road, c_acc);
  // the realisation of the cascade against its frequency response, integrated
  CHECK_THAT(spectral.analog, WithinRel(cf.a_w, 1e-4));
  cf.a_w_digital_ratio = spectral.digital / spectral.analog;
  return cf;
}

// the simulated runs of one setting, one record per road
std::vector<RunRecord> SimulateSetting(const Config& c, double voltage_v, int roads) {
  std::vector<RunRecord> records;
  const std::string label = PassiveLabel(voltage_v);
  for (int rep = 0; rep < roads; ++rep) {
    const std::uint64_t seed = 0xc0de0000u + static_cast<std::uint64_t>(rep);
    const scenarios::RoadProfile road = MakeRoad(c.Scenario("paper_road"), kRunDurationS, c.spec.sim.dt_plant_s, seed);
    const auto passive = c.MakeController(label);
    const RunOutput out = Simulate(c.spec, *passive, road, SeriesLog::kMetrics);
    REQUIRE(out.status == RunStatus::kOk);
    RunRecord r;
    r.controller = label;
    r.scenario = "paper_road";
    r.layer = controllers::ActuationLayer::kMr;
    r.repetition = rep;
    r.group = rep;
    r.seed = seed;
    r.metrics = ComputeRunMetrics(out, c.spec.sim, c.spec.damper.phi_max_v, c.analysis, c.spec.end_stops);
    records.push_back(std::move(r));
  }
  return records;
}

// the RMS over all roads' samples (equal record lengths: the root of the mean square)
double PooledRms(const std::vector<RunRecord>& records, const char* key) {
  double sum_sq = 0.0;
  for (const RunRecord& r : records) sum_sq += r.metrics.at(key) * r.metrics.at(key);
  return std::sqrt(sum_sq / static_cast<double>(records.size()));
}

void CheckAgainstClosedForm(int roads) {
  const Config c = LinearDamperConfig();
  std::vector<RunRecord> records;
  std::vector<TradeOffPoint> closed;
  for (const double v : kVoltages) {
    const ClosedForm cf = ClosedFormAt(c, v, roads);
    const std::vector<RunRecord> runs = SimulateSetting(c, v, roads);
    const double a_w = PooledRms(runs, "seat_a_w_m_per_s2");
    const double stroke = PooledRms(runs, "stroke_rms_m");
    INFO(PassiveLabel(v) << ": a_w " << a_w << " closed " << cf.a_w << " ratio " << a_w / cf.a_w << " se "
                         << 100 * cf.a_w_std_err << " % digital " << cf.a_w_digital_ratio << "; stroke " << stroke
                         << " closed " << cf.stroke_rms << " ratio " << stroke / cf.stroke_rms << " se "
                         << 100 * cf.stroke_std_err << " %");
    CHECK_THAT(cf.a_w_digital_ratio, WithinAbs(1.0, 1e-4));
    CHECK_THAT(a_w, WithinRel(cf.a_w, 0.01));
    CHECK_THAT(stroke, WithinRel(cf.stroke_rms, 0.01));
    closed.push_back({cf.stroke_rms, cf.a_w});
    records.insert(records.end(), runs.begin(), runs.end());
  }

  // the frontier of those runs: a controller that copies a passive setting's metrics on
  // every road ("as_<label>") is that setting seen as a law
  std::vector<RunRecord> with_copies = records;
  for (const RunRecord& r : records) {
    RunRecord copy = r;
    copy.controller = "as_" + r.controller;
    with_copies.push_back(std::move(copy));
  }
  const std::vector<Frontier> frontiers = ComputeFrontiers(with_copies);
  REQUIRE(frontiers.size() == 1);
  const Frontier& f = frontiers.front();
  CHECK(f.roads == roads);
  REQUIRE(f.passive.size() == static_cast<std::size_t>(kSettings));
  REQUIRE(f.controllers.size() == static_cast<std::size_t>(kSettings));
  // the closed form's frontier: its non-dominated settings, W ascending and J descending
  const std::vector<TradeOffPoint> closed_curve = FrontierCurve(closed);
  REQUIRE(f.curve.size() == closed_curve.size());
  for (std::size_t j = 0; j < closed_curve.size(); ++j) {
    // the same settings in the same order: each simulated curve point lies within 1 % of its closed form
    CHECK_THAT(f.curve[j].stroke_rms_m, WithinRel(closed_curve[j].stroke_rms_m, 0.01));
    CHECK_THAT(f.curve[j].a_w_m_per_s2, WithinRel(closed_curve[j].a_w_m_per_s2, 0.01));
    if (j > 0) CHECK(f.curve[j].a_w_m_per_s2 < f.curve[j - 1].a_w_m_per_s2);
  }
  for (int i = 0; i < kSettings; ++i) {
    const PassiveSetting& p = f.passive[static_cast<std::size_t>(i)];
    const ControllerVerdict& law = f.controllers[static_cast<std::size_t>(i)];
    const bool closed_on_frontier =
        std::any_of(closed_curve.begin(), closed_curve.end(), [&](const TradeOffPoint& c_pt) {
          return c_pt.stroke_rms_m == closed[static_cast<std::size_t>(i)].stroke_rms_m;
        });
    // the setting's gain in closed form: 0 on the frontier, negative below it (J_f(W) < J);
    // W beyond the frontier's range (a dominated setting using more travel) is clipped
    const TradeOffPoint& q = closed[static_cast<std::size_t>(i)];
    bool closed_clipped = false;
    const double j_f = FrontierValue(closed_curve, q.stroke_rms_m, &closed_clipped);
    const double closed_gain = 100.0 * (j_f - q.a_w_m_per_s2) / j_f;
    INFO(p.controller << ": on the frontier " << p.on_frontier << " (closed form " << closed_on_frontier
                      << "), frontier gain as a law " << law.frontier_gain_pct.mean << " ± "
                      << law.frontier_gain_pct.half_width << " % (closed form " << closed_gain << " %), clipped "
                      << law.clipped << " (closed form " << closed_clipped << ")");
    CHECK(p.controller == PassiveLabel(kVoltages[i]));
    CHECK(law.controller == "as_" + p.controller);
    CHECK(p.on_frontier == closed_on_frontier);
    CHECK(law.frontier_gain_pct.n == roads);
    CHECK(law.clipped == closed_clipped);
    if (closed_on_frontier) {
      // a frontier point is the frontier at its own W on every road: gain exactly 0
      CHECK(law.frontier_gain_pct.mean == 0.0);
      CHECK(law.frontier_gain_pct.half_width == 0.0);
      CHECK_FALSE(law.frontier_gain_pct.distinguishable);
    } else {
      CHECK(law.frontier_gain_pct.mean < 0.0);
      CHECK_THAT(law.frontier_gain_pct.mean, WithinAbs(closed_gain, 1.0));
    }
  }
}

TEST_CASE("frontier: a_w and stroke RMS against damping match the Lyapunov covariance", "[frontier][covariance][accuracy]") {
  CheckAgainstClosedForm(6);
}

TEST_CASE("frontier against the Lyapunov covariance, long records", "[.][long][frontier][covariance]") {
  CheckAgainstClosedForm(40);
}

}  // namespace
}  // namespace seatbench::bench
