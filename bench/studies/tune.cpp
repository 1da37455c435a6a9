#include "bench/studies/tune.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "analysis/inference.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/text_table.hpp"
#include "controllers/registry.hpp"
#include "damper/pso.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace sc = controllers;

double ObjectiveValue(const std::vector<RunRecord>& runs, const TuneObjective& objective) {
  double sum = 0.0;
  double worst_stroke = 0.0;
  double worst_saturation = 0.0;
  for (const auto& r : runs) {
    if (r.status != RunStatus::kOk) return std::numeric_limits<double>::infinity();
    const auto it = r.metrics.find(objective.metric);
    if (it == r.metrics.end()) {
      std::string known;
      for (const auto& [key, value] : r.metrics) known += (known.empty() ? "" : ", ") + key;
      throw std::invalid_argument("objective: the runs have no metric '" + objective.metric +
                                  "'; metrics: " + known);
    }
    sum += it->second;
    const auto stroke = r.metrics.find("stroke_max_abs_m");
    if (stroke != r.metrics.end()) worst_stroke = std::max(worst_stroke, stroke->second);
    const auto saturation = r.metrics.find("voltage_saturation_ratio");
    if (saturation != r.metrics.end()) worst_saturation = std::max(worst_saturation, saturation->second);
  }
  if (runs.empty()) throw std::invalid_argument("objective: no runs");
  const double violation = std::max(0.0, worst_stroke / objective.max_stroke_m - 1.0) +
                           std::max(0.0, worst_saturation / objective.max_saturation_ratio - 1.0);
  return sum / static_cast<double>(runs.size()) * (1.0 + objective.penalty_weight * violation);
}

namespace {

void CheckSpec(const Config& config, TuneSpec& spec) {
  if (spec.controllers.empty()) {
    for (const auto& e : sc::Registry()) spec.controllers.emplace_back(e.name);
  }
  for (const auto& name : spec.controllers) {
    sc::FindController(name);
  }
  if (spec.scenarios.empty()) throw std::invalid_argument("tune: no scenario selected");
  for (const auto& s : spec.scenarios) config.Scenario(s);
  if (spec.budget < 2) {
    throw std::invalid_argument("tune: --budget must be >= 2 evaluations (a swarm has >= 2 particles), got " +
                                std::to_string(spec.budget));
  }
  if (spec.swarm_size < 2) throw std::invalid_argument("tune: --swarm must be >= 2 particles");
  if (spec.training_seeds < 1) throw std::invalid_argument("tune: --training-seeds must be >= 1");
  if (spec.holdout_seeds < 2) {
    throw std::invalid_argument("tune: --holdout-seeds must be >= 2 (a confidence interval needs a spread)");
  }
  const TuneObjective& o = spec.objective;
  if (!(o.max_stroke_m > 0.0) || !std::isfinite(o.max_stroke_m)) {
    throw std::invalid_argument("tune: --max-stroke must be a finite value > 0 m");
  }
  if (!(o.max_saturation_ratio > 0.0 && o.max_saturation_ratio <= 1.0)) {
    throw std::invalid_argument("tune: --max-saturation must be in (0, 1]");
  }
  if (!(o.penalty_weight >= 0.0) || !std::isfinite(o.penalty_weight)) {
    throw std::invalid_argument("tune: --penalty-weight must be finite and >= 0");
  }
}

Config WithGains(const Config& config, const std::string& name, const Json& gains) {
  Config c = config;
  Json merged = config.ControllerParams(name);
  merged.update(gains);
  c.controller_params[name] = merged;
  return c;
}

// the search coordinate of a gain value: log for log-scaled boxes
double Encode(const sc::GainBox& box, double value) {
  return box.scale == sc::GainScale::kLog ? std::log(value) : value;
}
double Decode(const sc::GainBox& box, double u) {
  return box.scale == sc::GainScale::kLog ? std::exp(u) : u;
}

// `particle_jobs`: threads for the particles of one swarm iteration (the swarm is updated
// synchronously for any count, so the result does not depend on it)
TunedController TuneOne(const Config& config, const std::string& name, const TuneSpec& spec,
                        const EvaluationSet& training, int particle_jobs, const TuneProgressFn& progress) {
  TunedController t;
  t.name = name;
  const sc::ControllerEntry& entry = sc::FindController(name);
  t.boxes = entry.gains;
  const Json described = entry.describe(config.ControllerParams(name), "$.controllers." + name);
  const auto n = static_cast<Eigen::Index>(t.boxes.size());
  Eigen::VectorXd lower(n), upper(n), start(n);
  for (Eigen::Index d = 0; d < n; ++d) {
    const sc::GainBox& box = t.boxes[static_cast<std::size_t>(d)];
    const double value = described.at(box.key).at("value").get<double>();
    t.default_gains[box.key] = value;
    lower[d] = Encode(box, box.min);
    upper[d] = Encode(box, box.max);
    start[d] = Encode(box, std::clamp(value, box.min, box.max));
  }
  auto evaluate = [&](const Json& gains_json) {
    return ObjectiveValue(Evaluate(WithGains(config, name, gains_json), {name}, training), spec.objective);
  };
  t.default_objective = evaluate(t.default_gains);
  t.tuned_gains = t.default_gains;
  t.tuned_objective = t.default_objective;
  if (n == 0) return t;

  auto decode = [&](const Eigen::VectorXd& u) {
    // the defaults' own position stands for the exact default values
    if (u == start) return t.default_gains;
    Json g = Json::object();
    for (Eigen::Index d = 0; d < n; ++d) {
      const sc::GainBox& box = t.boxes[static_cast<std::size_t>(d)];
      g[box.key] = std::clamp(Decode(box, u[d]), box.min, box.max);
    }
    return g;
  };
  damper::PsoOptions options;
  options.swarm_size = std::min(spec.swarm_size, spec.budget);
  options.iterations = spec.budget / options.swarm_size - 1;
  scenarios::Rng rng(scenarios::DeriveSeed(spec.seed, "tune_pso_" + name, 0));
  const damper::PsoResult best = damper::MinimizePso(
      [&](const Eigen::VectorXd& u) {
        if (u == start) return t.default_objective;
        try {
          return evaluate(decode(u));
        } catch (const std::invalid_argument&) {
          // gains the law rejects together (e.g. an off voltage above the on voltage)
          return std::numeric_limits<double>::infinity();
        }
      },
      lower, upper, options, [&rng] { return rng.Uniform01(); },
      [&](const damper::PsoProgress& p) {
        if (!progress) return;
        std::ostringstream line;
        line << "tune " << name << ": iteration " << p.iteration << "/" << p.iterations
             << ", best objective " << FormatNumber(p.best_value, 6) << " (" << p.evaluations
             << " evaluations)";
        progress(line.str());
      },
      {start},
      [particle_jobs](std::size_t count, const std::function<void(std::size_t)>& fn) {
        ParallelFor(count, particle_jobs, fn);
      });
  t.evaluations = best.evaluations;
  if (best.best_value < t.default_objective) {
    t.tuned_gains = decode(best.best);
    t.tuned_objective = best.best_value;
  }
  return t;
}

}  // namespace

std::pair<EvaluationSet, EvaluationSet> TuneSets(const Config& config, const TuneSpec& spec) {
  EvaluationSet training{spec.scenarios, spec.layer, spec.training_seeds,
                         scenarios::DeriveSeed(spec.seed, "tune_training", 0)};
  EvaluationSet holdout{spec.scenarios, spec.layer, spec.holdout_seeds,
                        scenarios::DeriveSeed(spec.seed, "tune_holdout", 0)};
  const auto a = RoadSeeds(config, training);
  for (const auto seed : RoadSeeds(config, holdout)) {
    if (std::find(a.begin(), a.end(), seed) != a.end()) {
      throw std::logic_error("tune: road seed " + std::to_string(seed) +
                             " is in both the training and the held-out set");
    }
  }
  return {training, holdout};
}

TuneResult Tune(const Config& config, const TuneSpec& spec_in, const TuneProgressFn& progress) {
  TuneSpec spec = spec_in;
  CheckSpec(config, spec);
  TuneResult result;
  std::tie(result.training, result.holdout) = TuneSets(config, spec);
  result.training_road_seeds = RoadSeeds(config, result.training);
  result.holdout_road_seeds = RoadSeeds(config, result.holdout);

  std::mutex progress_mutex;
  const TuneProgressFn locked = [&](const std::string& line) {
    const std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress(line);
  };
  result.controllers.resize(spec.controllers.size());
  // the threads go to the controllers first, the rest to each swarm's particles (one controller
  // on 2 threads: its particles in pairs)
  const int controller_jobs = std::max(1, std::min(spec.jobs, static_cast<int>(spec.controllers.size())));
  const int particle_jobs = std::max(1, spec.jobs / controller_jobs);
  ParallelFor(spec.controllers.size(), controller_jobs, [&](std::size_t i) {
    result.controllers[i] = TuneOne(config, spec.controllers[i], spec, result.training, particle_jobs, locked);
  });

  result.tuned_config = ApplyPreset(TunedPreset(result, spec), config);
  locked("tune: held-out evaluation of the default gains");
  result.default_holdout = Evaluate(config, spec.controllers, result.holdout, spec.jobs);
  locked("tune: held-out evaluation of the tuned gains");
  result.tuned_holdout = Evaluate(result.tuned_config, spec.controllers, result.holdout, spec.jobs);
  return result;
}

Json TunedParamsJson(const TuneResult& result) {
  Json controllers = Json::object();
  for (const auto& t : result.controllers) {
    if (!t.tuned_gains.empty()) controllers[t.name] = t.tuned_gains;
  }
  return {{"controllers", controllers}};
}

Preset TunedPreset(const TuneResult& result, const TuneSpec& spec) {
  Preset p;
  p.name = "tuned";
  p.doc = "controller gains tuned by seatbench tune (same swarm and budget for every law)";
  p.parameters = TunedParamsJson(result);
  Json objectives = Json::object();
  for (const auto& t : result.controllers) {
    for (const auto& item : t.tuned_gains.items()) {
      p.provenance["controllers." + t.name + "." + item.key()] = plant::Provenance::kCalibrated;
    }
    objectives[t.name] = {{"default", t.default_objective}, {"tuned", t.tuned_objective}};
  }
  p.fit = {{"command", "seatbench tune"},
           {"objective", spec.objective.metric},
           {"budget_evaluations", spec.budget},
           {"seed", spec.seed},
           {"scenarios", spec.scenarios},
           {"training_road_seeds", result.training_road_seeds},
           {"training_objective", objectives}};
  return p;
}

namespace {

struct PairComparison {
  std::string a, b;  // controller names (or "default"/"tuned" of one controller)
  analysis::PairedTest test{};
  double holm_p = std::numeric_limits<double>::quiet_NaN();
};

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Holm over the family of tests given (one metric on one scenario); a pair with a diverged
// run gets no test
void HolmFamily(std::vector<PairComparison>& family) {
  std::vector<double> p;
  std::vector<std::size_t> where;
  for (std::size_t i = 0; i < family.size(); ++i) {
    if (std::isnan(family[i].test.p_value)) continue;
    p.push_back(family[i].test.p_value);
    where.push_back(i);
  }
  const std::vector<double> adjusted = analysis::HolmAdjust(p);
  for (std::size_t k = 0; k < where.size(); ++k) family[where[k]].holm_p = adjusted[k];
}

analysis::PairedTest TestOrNan(const std::vector<double>& a, const std::vector<double>& b) {
  if (!AllFinite(a) || !AllFinite(b) || a.size() != b.size() || a.size() < 2) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  return analysis::PairedTTest(a, b);
}

// every pair of tuned controllers, on the same held-out roads
std::vector<PairComparison> BetweenControllers(const TuneResult& r, const std::string& scenario,
                                               const std::string& metric) {
  std::vector<PairComparison> family;
  for (std::size_t i = 0; i < r.controllers.size(); ++i) {
    for (std::size_t j = i + 1; j < r.controllers.size(); ++j) {
      const auto& a = r.controllers[i].name;
      const auto& b = r.controllers[j].name;
      family.push_back({a, b, TestOrNan(MetricValues(r.tuned_holdout, a, scenario, metric),
                                        MetricValues(r.tuned_holdout, b, scenario, metric))});
    }
  }
  HolmFamily(family);
  return family;
}

// tuned vs default gains of each controller with tunable gains
std::vector<PairComparison> TunedVsDefault(const TuneResult& r, const std::string& scenario,
                                           const std::string& metric) {
  std::vector<PairComparison> family;
  for (const auto& t : r.controllers) {
    if (t.boxes.empty()) continue;
    family.push_back({t.name, t.name, TestOrNan(MetricValues(r.tuned_holdout, t.name, scenario, metric),
                                                MetricValues(r.default_holdout, t.name, scenario, metric))});
  }
  HolmFamily(family);
  return family;
}

analysis::MeanInterval Interval(const std::vector<RunRecord>& records, const std::string& controller,
                                const std::string& scenario, const std::string& metric) {
  return analysis::MeanConfidenceInterval(MetricValues(records, controller, scenario, metric), 0.95);
}

std::string Cell(const analysis::MeanInterval& ci) {
  return FormatNumber(ci.mean, 4) + " ± " + FormatNumber(ci.half_width, 2);
}

Json IntervalJson(const analysis::MeanInterval& ci) {
  auto num = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  return {{"mean", num(ci.mean)}, {"ci95_half_width", num(ci.half_width)},
          {"ci95_lower", num(ci.lower)}, {"ci95_upper", num(ci.upper)}, {"n", ci.n}};
}

Json PairJson(const PairComparison& c) {
  auto num = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  return {{"a", c.a}, {"b", c.b}, {"mean_difference", num(c.test.mean_difference)},
          {"t", num(c.test.t)}, {"dof", num(c.test.dof)}, {"p_value", num(c.test.p_value)},
          {"holm_p_value", num(c.holm_p)}, {"significant_5pct", c.holm_p <= 0.05}};
}

std::string Significance(double holm_p) {
  if (std::isnan(holm_p)) return "n/a";
  return holm_p <= 0.05 ? "yes" : "no";
}

std::string BoxText(const sc::GainBox& box) {
  return "[" + FormatNumber(box.min, 4) + ", " + FormatNumber(box.max, 4) + "] " +
         (box.scale == sc::GainScale::kLog ? "log" : "linear");
}

}  // namespace

std::string TuneTables(const TuneResult& r, const TuneSpec& spec) {
  std::ostringstream out;
  out << "## Tuned gains (objective: mean " << spec.objective.metric << " on the training seeds, "
      << "penalised above stroke " << FormatNumber(spec.objective.max_stroke_m, 4)
      << " m and saturation " << FormatNumber(spec.objective.max_saturation_ratio, 4) << ")\n\n";
  TextTable gains{{"controller", "gain", "box", "default", "tuned", "objective default", "objective tuned",
                   "evaluations"},
                  {}};
  for (const auto& t : r.controllers) {
    if (t.boxes.empty()) {
      gains.rows.push_back({t.name, "(none)", "", "", "", FormatNumber(t.default_objective, 6),
                            FormatNumber(t.tuned_objective, 6), "0"});
    }
    for (std::size_t i = 0; i < t.boxes.size(); ++i) {
      const std::string key(t.boxes[i].key);
      gains.rows.push_back({i == 0 ? t.name : "", key, BoxText(t.boxes[i]),
                            FormatNumber(t.default_gains[key].get<double>(), 6),
                            FormatNumber(t.tuned_gains[key].get<double>(), 6),
                            i == 0 ? FormatNumber(t.default_objective, 6) : "",
                            i == 0 ? FormatNumber(t.tuned_objective, 6) : "",
                            i == 0 ? std::to_string(t.evaluations) : ""});
    }
  }
  out << gains.Markdown() << "\n";
  const auto& metrics = HeadlineMetrics();
  for (const auto& scenario : spec.scenarios) {
    const int n = static_cast<int>(MetricValues(r.tuned_holdout, r.controllers.front().name, scenario,
                                                metrics.front()).size());
    out << "## " << scenario << ", held-out seeds: mean ± 95 % CI half-width (t, n = " << n << ")\n\n";
    TextTable table{{"controller", "gains"}, {}};
    for (const auto& m : metrics) table.header.push_back(m);
    for (const auto& t : r.controllers) {
      for (const bool tuned : {false, true}) {
        if (tuned && t.boxes.empty()) continue;
        std::vector<std::string> row{t.name, t.boxes.empty() ? "fixed" : (tuned ? "tuned" : "default")};
        for (const auto& m : metrics) {
          row.push_back(Cell(Interval(tuned ? r.tuned_holdout : r.default_holdout, t.name, scenario, m)));
        }
        table.rows.push_back(std::move(row));
      }
    }
    out << table.Markdown() << "\n";
    const std::string& m = spec.objective.metric;
    out << "Paired t-tests on " << m << " over the same held-out roads, Holm-corrected within each "
        << "table, significant when the adjusted p <= 0.05:\n\n";
    TextTable pairs{{"a (tuned)", "b (tuned)", "mean a - b", "t", "p", "Holm p", "significant"}, {}};
    for (const auto& c : BetweenControllers(r, scenario, m)) {
      pairs.rows.push_back({c.a, c.b, FormatNumber(c.test.mean_difference, 4), FormatNumber(c.test.t, 4),
                            FormatNumber(c.test.p_value, 3), FormatNumber(c.holm_p, 3),
                            Significance(c.holm_p)});
    }
    out << pairs.Markdown() << "\n";
    TextTable own{{"controller", "mean tuned - default", "t", "p", "Holm p", "significant"}, {}};
    for (const auto& c : TunedVsDefault(r, scenario, m)) {
      own.rows.push_back({c.a, FormatNumber(c.test.mean_difference, 4), FormatNumber(c.test.t, 4),
                          FormatNumber(c.test.p_value, 3), FormatNumber(c.holm_p, 3), Significance(c.holm_p)});
    }
    out << own.Markdown() << "\n";
  }
  return out.str();
}

Json TuneJson(const TuneResult& r, const TuneSpec& spec) {
  Json j;
  j["kind"] = "tune";
  j["settings"] = {{"scenarios", spec.scenarios},
                   {"layer", std::string(plant::EnumToString(spec.layer))},
                   {"budget_evaluations", spec.budget},
                   {"swarm_size", std::min(spec.swarm_size, spec.budget)},
                   {"seed", spec.seed},
                   {"objective",
                    {{"metric", spec.objective.metric},
                     {"max_stroke_m", spec.objective.max_stroke_m},
                     {"max_saturation_ratio", spec.objective.max_saturation_ratio},
                     {"penalty_weight", spec.objective.penalty_weight}}},
                   {"confidence", "95 % Student-t interval of the mean over held-out seeds"},
                   {"significance", "two-sided paired t-test over the same held-out roads, Holm "
                                    "correction per scenario and metric, alpha 0.05"}};
  j["training"] = {{"base_seed", r.training.seed}, {"repetitions", r.training.repetitions},
                   {"road_seeds", r.training_road_seeds}};
  j["holdout"] = {{"base_seed", r.holdout.seed}, {"repetitions", r.holdout.repetitions},
                  {"road_seeds", r.holdout_road_seeds}};
  for (const auto& t : r.controllers) {
    Json c;
    for (const auto& box : t.boxes) {
      c["boxes"][box.key] = {
          {"min", box.min}, {"max", box.max},
          {"scale", box.scale == sc::GainScale::kLog ? "log" : "linear"}, {"provenance", "Assumed"}};
    }
    c["default_gains"] = t.default_gains;
    c["tuned_gains"] = t.tuned_gains;
    c["training_objective"] = {{"default", t.default_objective}, {"tuned", t.tuned_objective}};
    c["evaluations"] = t.evaluations;
    for (const auto& scenario : spec.scenarios) {
      for (const auto& m : HeadlineMetrics()) {
        c["holdout"][scenario][m] = {{"default", IntervalJson(Interval(r.default_holdout, t.name, scenario, m))},
                                     {"tuned", IntervalJson(Interval(r.tuned_holdout, t.name, scenario, m))}};
      }
    }
    j["controllers"][t.name] = c;
  }
  for (const auto& scenario : spec.scenarios) {
    for (const auto& m : HeadlineMetrics()) {
      Json between = Json::array();
      for (const auto& c : BetweenControllers(r, scenario, m)) between.push_back(PairJson(c));
      Json own = Json::array();
      for (const auto& c : TunedVsDefault(r, scenario, m)) own.push_back(PairJson(c));
      j["significance"][scenario][m] = {{"between_tuned_controllers", between}, {"tuned_vs_default", own}};
    }
  }
  return j;
}

}  // namespace seatbench::bench
