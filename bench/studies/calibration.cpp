#include "bench/studies/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bench/studies/matrix.hpp"
#include "bench/studies/paper_reference.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// the search coordinate of a value (log10 for log-scale dims) and back
double ToSearch(const CalibrationDim& d, double v) { return d.log_scale ? std::log10(v) : v; }
double FromSearch(const CalibrationDim& d, double u) { return d.log_scale ? std::pow(10.0, u) : u; }

std::vector<std::string> TargetControllers(const CalibrationTarget& t) {
  std::vector<std::string> out;
  auto add = [&](const std::string& c) {
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  };
  for (const auto& v : t.values) add(v.controller);
  for (const auto& c : t.ranking) add(c);
  return out;
}

}  // namespace

std::vector<CalibrationDim> PaperCalibrationSpace() {
  return {
      {"plant.m_s_kg", 60.0, 120.0},
      {"plant.k_s_n_per_m", 0.0, 30000.0},
      {"plant.c_s_n_s_per_m", 0.0, 1500.0},
      {"plant.m_v_kg", 240.0, 470.0},
      {"plant.k_v_n_per_m", 5700.0, 25000.0},
      {"plant.c_v_n_s_per_m", 300.0, 2000.0},
      {"plant.m_t_kg", 30.0, 60.0},
      {"plant.k_t_n_per_m", 135000.0, 250000.0},
      {"reference.c_sky_n_s_per_m", 500.0, 5000.0},
      // q·G_q sets the road; q from ISO-consistent ½ up to class D (G_q 1024e-6 / 3.2e-5 = 32)
      {"scenarios.paper_road.intensity_q", 0.1, 32.0, true},
      {"controllers.smc.c1_per_s2", 2.5, 250.0, true},
      {"controllers.smc.c2_per_s", 1.0, 100.0, true},
      {"controllers.smc.epsilon_m_per_s2", 0.3, 30.0, true},
      {"controllers.fuzzy_smc.epsilon_max_m_per_s2", 0.6, 60.0, true},
      {"controllers.backstepping_smc.c1_per_s", 1.0, 100.0, true},
      {"controllers.backstepping_smc.eta_m_per_s2", 0.3, 30.0, true},
  };
}

CalibrationTarget PaperCalibrationTarget() {
  CalibrationTarget t;
  for (const PaperRow& row : PaperRows()) t.ranking.emplace_back(row.controller);
  for (const PaperValue& v : PaperValues()) t.values.push_back({v.controller, v.metric, v.value});
  t.ranking_metrics = {"seat_accel_rms_m_per_s2", "seat_vel_rms_m_per_s", "seat_disp_rms_m"};
  t.ranking_weight = 0.1;
  return t;
}

Json CalibrationPointJson(const std::vector<CalibrationDim>& dims, const std::vector<double>& values) {
  Json j = Json::object();
  for (std::size_t i = 0; i < dims.size(); ++i) {
    std::string pointer = "/" + dims[i].path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    j[Json::json_pointer(pointer)] = values[i];
  }
  return j;
}

Config CalibratedConfig(const CalibrationSetup& setup, const std::vector<double>& values,
                        const std::string& source) {
  return ParseConfig(CalibrationPointJson(setup.dims, values), setup.base,
                     {plant::Provenance::kCalibrated, source});
}

CalibrationEvaluation EvaluateCalibration(const CalibrationSetup& setup, const std::vector<double>& values) {
  CalibrationEvaluation e;
  e.ours.assign(setup.target.values.size(), std::nan(""));
  e.ranking_inversions.assign(setup.target.ranking_metrics.size(), 0);
  std::vector<RunRecord> records;
  try {
    const Config config = CalibratedConfig(setup, values, "calibration");
    MatrixSpec matrix;
    matrix.controllers = TargetControllers(setup.target);
    matrix.scenarios = {setup.scenario};
    matrix.layers = {setup.layer};
    matrix.repetitions = setup.repetitions;
    matrix.jobs = setup.jobs;
    records = RunMatrix(config, matrix);
  } catch (const std::invalid_argument& ex) {
    e.objective = kInfinity;
    e.message = ex.what();
    return e;
  }
  for (const auto& r : records) {
    if (r.status != RunStatus::kOk) {
      e.objective = kInfinity;
      e.message = r.controller + " diverged: " + r.message;
      return e;
    }
  }
  for (auto& [key, m] : MeanOverRepetitions(records)) e.metrics[key.controller] = std::move(m);
  auto metric = [&](const std::string& controller, const std::string& name) {
    const Metrics& m = e.metrics.at(controller);
    const auto it = m.find(name);
    return it == m.end() ? std::nan("") : it->second;
  };
  double j = 0.0;
  for (std::size_t i = 0; i < setup.target.values.size(); ++i) {
    const TargetValue& t = setup.target.values[i];
    e.ours[i] = metric(t.controller, t.metric);
    const double r = (e.ours[i] - t.value) / std::max(std::abs(t.value), 1e-12);
    j += t.weight * r * r;
  }
  const auto& ranking = setup.target.ranking;
  for (std::size_t k = 0; k < setup.target.ranking_metrics.size(); ++k) {
    for (std::size_t i = 1; i < ranking.size(); ++i) {
      const auto& name = setup.target.ranking_metrics[k];
      if (!(metric(ranking[i], name) < metric(ranking[i - 1], name))) ++e.ranking_inversions[k];
    }
    j += setup.target.ranking_weight * e.ranking_inversions[k];
  }
  e.objective = std::isfinite(j) ? j : kInfinity;
  return e;
}

CalibrationResult Calibrate(const CalibrationSetup& setup, int budget, int swarm_size, std::uint64_t seed,
                            const CalibrationProgressFn& progress) {
  if (setup.dims.empty()) throw std::invalid_argument("calibration: no free parameter");
  const auto n = static_cast<Eigen::Index>(setup.dims.size());
  Eigen::VectorXd lower(n), upper(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const CalibrationDim& d = setup.dims[static_cast<std::size_t>(i)];
    if (!(d.lower <= d.upper) || (d.log_scale && !(d.lower > 0.0))) {
      throw std::invalid_argument("calibration: bad bounds for " + d.path + " [" + std::to_string(d.lower) +
                                  ", " + std::to_string(d.upper) + "]");
    }
    lower[i] = ToSearch(d, d.lower);
    upper[i] = ToSearch(d, d.upper);
  }
  auto values_of = [&](const Eigen::VectorXd& u) {
    std::vector<double> v(setup.dims.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = FromSearch(setup.dims[i], u[static_cast<Eigen::Index>(i)]);
    return v;
  };
  damper::PsoOptions options;
  options.swarm_size = std::max(2, std::min(swarm_size, budget));
  options.iterations = std::max(0, budget / options.swarm_size - 1);
  options.Validate();
  scenarios::Rng rng(scenarios::DeriveSeed(seed, "calibrate", 0));
  const std::int64_t total = static_cast<std::int64_t>(options.swarm_size) * (options.iterations + 1);
  std::int64_t done = 0;
  double best = kInfinity;
  const auto pso = damper::MinimizePso(
      [&](const Eigen::VectorXd& u) {
        const double j = EvaluateCalibration(setup, values_of(u)).objective;
        best = std::min(best, j);
        if (progress) progress(++done, total, best);
        return j;
      },
      lower, upper, options, [&rng] { return rng.Uniform01(); });

  CalibrationResult out;
  out.best = values_of(pso.best);
  out.evaluations = pso.evaluations;
  out.iterations = pso.iterations;
  out.at_best = EvaluateCalibration(setup, out.best);
  for (std::size_t i = 0; i < setup.dims.size(); ++i) {
    const CalibrationDim& d = setup.dims[i];
    const double v = out.best[i];
    const double u = ToSearch(d, v), lo = ToSearch(d, d.lower), hi = ToSearch(d, d.upper);
    out.at_bound.push_back(std::min(u - lo, hi - u) <= 0.01 * (hi - lo));
    auto objective_at = [&](double value) {
      std::vector<double> x = out.best;
      x[i] = std::clamp(value, d.lower, d.upper);
      return std::make_pair(EvaluateCalibration(setup, x).objective, x[i]);
    };
    CalibrationSensitivity s;
    s.path = d.path;
    const auto [jm, vm] = objective_at(v * 0.95);
    const auto [jp, vp] = objective_at(v * 1.05);
    s.minus = jm;
    s.plus = jp;
    s.normalised_gradient = vp > vm && vm > 0.0 ? (jp - jm) / std::log(vp / vm) : 0.0;
    out.sensitivity.push_back(s);
  }
  return out;
}

CalibrationAgreement Agreement(const CalibrationSweep& s) {
  CalibrationAgreement a;
  const auto& values = s.setup.target.values;
  a.values = values.size();
  for (std::size_t i = 0; i < values.size(); ++i) {
    a.within += WithinPaperTolerance(values[i].metric, values[i].value, s.result.at_best.ours[i]) ? 1 : 0;
  }
  for (int n : s.result.at_best.ranking_inversions) a.inversions += n;
  a.reproduced = a.within == a.values && a.inversions == 0;
  return a;
}

Json CalibrationSweepJson(const CalibrationSweep& s) {
  Json j{{"layer", s.layer}, {"switching", s.switching}, {"objective", s.result.at_best.objective},
         {"evaluations", s.result.evaluations}, {"iterations", s.result.iterations}};
  for (std::size_t i = 0; i < s.setup.dims.size(); ++i) {
    const auto& d = s.setup.dims[i];
    j["parameters"].push_back({{"path", d.path}, {"best", s.result.best[i]}, {"lower", d.lower}, {"upper", d.upper},
                               {"log_scale", d.log_scale}, {"at_bound", static_cast<bool>(s.result.at_bound[i])},
                               {"objective_minus_5pct", s.result.sensitivity[i].minus},
                               {"objective_plus_5pct", s.result.sensitivity[i].plus},
                               {"normalised_gradient", s.result.sensitivity[i].normalised_gradient}});
  }
  const auto& values = s.setup.target.values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double ours = s.result.at_best.ours[i];
    j["residuals"].push_back({{"controller", values[i].controller}, {"metric", values[i].metric},
                              {"ours", std::isfinite(ours) ? Json(ours) : Json()}, {"paper", values[i].value},
                              {"gap", PaperGap(values[i].metric, values[i].value, ours)}, {"gap_unit", IsReductionMetric(values[i].metric) ? "points" : "%"},
                              {"weight", values[i].weight}, {"within", WithinPaperTolerance(values[i].metric, values[i].value, ours)}});
  }
  for (std::size_t k = 0; k < s.setup.target.ranking_metrics.size(); ++k) {
    j["ranking_inversions"][s.setup.target.ranking_metrics[k]] = s.result.at_best.ranking_inversions[k];
  }
  return j;
}

}  // namespace seatbench::bench
