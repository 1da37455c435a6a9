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
#include "bench/studies/passive_seat.hpp"
#include "controllers/registry.hpp"
#include "damper/pso.hpp"
#include "scenarios/rng.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace sc = controllers;

namespace {

double ObjectiveMetric(const RunRecord& r, const std::string& metric) {
  const auto it = r.metrics.find(metric);
  if (it == r.metrics.end()) {
    std::string known;
    for (const auto& [key, value] : r.metrics) known += (known.empty() ? "" : ", ") + key;
    throw std::invalid_argument("objective: the runs have no metric '" + metric + "'; metrics: " + known);
  }
  return it->second;
}

// 0 V passive's `metric` on the road of `r`
double PassiveMetric(const RunRecord& r, const std::vector<RunRecord>& passive, const std::string& metric) {
  for (const RunRecord& p : passive) {
    if (p.scenario != r.scenario || p.repetition != r.repetition || p.layer != r.layer) continue;
    const double value = p.status == RunStatus::kOk ? ObjectiveMetric(p, metric) : 0.0;
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument("objective: 0 V passive's " + metric + " on " + r.scenario + " (repetition " +
                                  std::to_string(r.repetition) + ") is not a positive number: no ratio to it");
    }
    return value;
  }
  throw std::logic_error("objective: no 0 V passive run on " + r.scenario + " (repetition " +
                         std::to_string(r.repetition) + ")");
}

}  // namespace

double ObjectiveValue(const std::vector<RunRecord>& runs, const TuneObjective& objective,
                      const std::vector<RunRecord>& passive) {
  double sum = 0.0;
  double worst_stroke = 0.0;
  double worst_saturation = 0.0;
  double impacts = 0.0;
  for (const auto& r : runs) {
    if (r.status != RunStatus::kOk) return std::numeric_limits<double>::infinity();
    const double value = ObjectiveMetric(r, objective.metric);
    sum += objective.relative_to_passive ? value / PassiveMetric(r, passive, objective.metric) : value;
    const auto impact = r.metrics.find("end_stop_impact_count");
    if (impact != r.metrics.end()) impacts += impact->second;
    const auto stroke = r.metrics.find("stroke_max_abs_m");
    if (stroke != r.metrics.end()) worst_stroke = std::max(worst_stroke, stroke->second);
    const auto saturation = r.metrics.find("voltage_saturation_ratio");
    if (saturation != r.metrics.end()) worst_saturation = std::max(worst_saturation, saturation->second);
  }
  if (runs.empty()) throw std::invalid_argument("objective: no runs");
  const double violation = std::max(0.0, worst_stroke / objective.max_stroke_m - 1.0) +
                           std::max(0.0, worst_saturation / objective.max_saturation_ratio - 1.0) +
                           impacts / static_cast<double>(runs.size());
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
    throw std::invalid_argument("tune: the budget must be >= 2 evaluations (a swarm has >= 2 particles), got " +
                                std::to_string(spec.budget));
  }
  if (spec.swarm_size < 2) throw std::invalid_argument("tune: a swarm has >= 2 particles");
  if (spec.training_seeds < 1) throw std::invalid_argument("tune: at least 1 training road per scenario");
  if (spec.reference_points == 1 || spec.reference_points < 0 || spec.reference_points > kMaxFrontierPoints) {
    throw std::invalid_argument("tune: " + std::to_string(spec.reference_points) +
                                " reference voltages; use 0 (no references) or 2 to " + std::to_string(kMaxFrontierPoints));
  }
  if (spec.holdout_seeds < 2) {
    throw std::invalid_argument("tune: at least 2 held-out roads per scenario (a confidence interval needs a spread)");
  }
  const TuneObjective& o = spec.objective;
  if (!(o.max_stroke_m > 0.0) || !std::isfinite(o.max_stroke_m)) {
    throw std::invalid_argument("tune: the stroke limit must be a finite value > 0 m");
  }
  if (!(o.max_saturation_ratio > 0.0 && o.max_saturation_ratio <= 1.0)) {
    throw std::invalid_argument("tune: the saturation limit must be in (0, 1]");
  }
  if (!(o.penalty_weight >= 0.0) || !std::isfinite(o.penalty_weight)) {
    throw std::invalid_argument("tune: the penalty weight must be finite and >= 0");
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

// `particle_jobs`: threads for the particles of one swarm iteration, whose runs share batches
// (the swarm is updated synchronously, so the result depends on neither)
TunedController TuneOne(const Config& config, const std::string& name, const TuneSpec& spec,
                        const EvaluationSet& training, const std::vector<RunRecord>& passive, int particle_jobs,
                        const TuneProgressFn& progress) {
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
    return ObjectiveValue(Evaluate(WithGains(config, name, gains_json), {name}, training), spec.objective, passive);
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
  // a swarm's particles evaluated together: the runs of one road from every particle in one
  // batch (EvaluateEach); the default's position keeps its value
  const auto evaluate_swarm = [&](const std::vector<Eigen::VectorXd>& positions) {
    std::vector<double> values(positions.size(), std::numeric_limits<double>::infinity());
    std::vector<Config> configs;
    std::vector<std::size_t> evaluated;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if (positions[i] == start) {
        values[i] = t.default_objective;
        continue;
      }
      try {
        Config c = WithGains(config, name, decode(positions[i]));
        c.MakeController(name);
        configs.push_back(std::move(c));
        evaluated.push_back(i);
      } catch (const std::invalid_argument&) {
        // gains the law rejects together (e.g. an off voltage above the on voltage): +inf
      }
    }
    const std::vector<std::vector<RunRecord>> runs = EvaluateEach(configs, name, training, particle_jobs);
    for (std::size_t k = 0; k < evaluated.size(); ++k) {
      try {
        values[evaluated[k]] = ObjectiveValue(runs[k], spec.objective, passive);
      } catch (const std::invalid_argument&) {
        // runs the objective cannot score (e.g. no passive reference on their road): +inf
      }
    }
    return values;
  };
  const damper::PsoResult best = damper::MinimizePsoSwarm(
      evaluate_swarm,
      lower, upper, options, [&rng] { return rng.Uniform01(); },
      [&](const damper::PsoProgress& p) {
        if (!progress) return;
        std::ostringstream line;
        line << "tune " << name << ": iteration " << p.iteration << "/" << p.iterations
             << ", best objective " << io::FormatNumber(p.best_value, 6) << " (" << p.evaluations
             << " evaluations)";
        progress(line.str());
      },
      {start});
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
  result.duration_s = config.spec.sim.duration_s;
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
  if (spec.objective.relative_to_passive) {
    locked("tune: 0 V passive on the training roads (the objective's reference)");
    result.training_passive = Evaluate(config, {"passive"}, result.training, spec.jobs);
  }
  ParallelFor(spec.controllers.size(), controller_jobs, [&](std::size_t i) {
    result.controllers[i] = TuneOne(config, spec.controllers[i], spec, result.training, result.training_passive,
                                    particle_jobs, locked);
  });

  result.tuned_config = ApplyPreset(TunedPreset(result, spec), config);
  locked("tune: held-out evaluation of the default gains");
  result.default_holdout = Evaluate(config, spec.controllers, result.holdout, spec.jobs);
  locked("tune: held-out evaluation of the tuned gains");
  result.tuned_holdout = Evaluate(result.tuned_config, spec.controllers, result.holdout, spec.jobs);
  if (spec.reference_points == 0) return result;
  locked("tune: held-out references (0 V passive and the passive seat)");
  std::vector<std::string> references{"passive"};
  for (const auto& label : FrontierLabels(spec.reference_points, config.spec.damper.phi_max_v)) {
    references.push_back(label);
  }
  result.reference_holdout = Evaluate(config, references, result.holdout, spec.jobs);
  const auto seats = ComputePassiveSeats(result.reference_holdout, ComputeFrontiers(result.reference_holdout));
  if (!seats.empty()) {
    result.passive_seat = seats.front().setting;
    result.passive_seat_voltage_v = seats.front().voltage_v;
  }
  return result;
}

Json TunedParamsJson(const TuneResult& result) {
  Json controllers = Json::object();
  for (const auto& t : result.controllers) {
    if (!t.tuned_gains.empty()) controllers[t.name] = t.tuned_gains;
  }
  return {{"controllers", controllers}};
}

namespace {

// how the tuned gains were found
Json TuningRecord(const TuneResult& result, const TuneSpec& spec) {
  Json objectives = Json::object();
  for (const auto& t : result.controllers) {
    objectives[t.name] = {{"default", t.default_objective}, {"tuned", t.tuned_objective}};
  }
  Json record{{"command", spec.command.empty() ? "seatbench tune" : spec.command},
              {"duration_s", result.duration_s},
              {"training_seeds", spec.training_seeds},
              {"holdout_seeds", spec.holdout_seeds},
              {"objective", spec.objective.metric},
              {"relative_to_passive", spec.objective.relative_to_passive},
              {"max_stroke_m", spec.objective.max_stroke_m},
              {"max_saturation_ratio", spec.objective.max_saturation_ratio},
              {"penalty_weight", spec.objective.penalty_weight},
              {"budget_evaluations", spec.budget},
              {"swarm_size", std::min(spec.swarm_size, spec.budget)},
              {"seed", spec.seed},
              {"layer", std::string(plant::EnumToString(spec.layer))},
              {"scenarios", spec.scenarios},
              {"training_road_seeds", result.training_road_seeds},
              {"training_objective", objectives}};
  if (!spec.command_line.empty()) record["command_line"] = spec.command_line;
  return record;
}

}  // namespace

Preset TunedPreset(const TuneResult& result, const TuneSpec& spec, Preset base) {
  Preset p = std::move(base);
  p.name = "tuned";
  p.doc = "controller gains tuned by seatbench tune (same swarm and budget for every law)" +
          (p.doc.empty() ? std::string() : ", over " + p.doc);
  p.parameters.merge_patch(TunedParamsJson(result));
  for (const auto& t : result.controllers) {
    for (const auto& item : t.tuned_gains.items()) {
      p.provenance["controllers." + t.name + "." + item.key()] = plant::Provenance::kCalibrated;
    }
  }
  p.fit = TuningRecord(result, spec);
  return p;
}

Json TunedSectionJson(const TuneResult& result) {
  Json tuned = Json::object();
  for (const auto& t : result.controllers) {
    if (t.boxes.empty() || t.name == "passive") continue;  // no gains; passive: the block's passive seat
    tuned[t.name] = t.tuned_gains;
  }
  return {{"tuned", tuned}};
}

Preset WithTunedSection(Preset base, const TuneResult& result, const TuneSpec& spec) {
  Json& tuned = base.parameters["tuned"];
  if (!tuned.is_object()) tuned = Json::object();
  const Json section = TunedSectionJson(result);
  for (const auto& [name, gains] : section["tuned"].items()) {
    tuned[name] = gains;
    for (const auto& item : gains.items()) {
      base.provenance["tuned." + name + "." + item.key()] = plant::Provenance::kCalibrated;
    }
  }
  if (!base.fit.is_object()) base.fit = Json::object();
  Json& tuning = base.fit["tuning"];
  if (!tuning.is_object()) tuning = Json::object();
  Json record = TuningRecord(result, spec);
  const Json objectives = record["training_objective"];
  record.erase("training_objective");
  for (const auto& t : result.controllers) {
    if (!tuned.contains(t.name)) continue;
    tuning[t.name] = record;
    tuning[t.name]["training_objective"] = objectives[t.name];
  }
  return base;
}

std::vector<std::string> TuneMatrixBlocks(const Config& job, MatrixDefinition& matrix, int budget, int jobs,
                                          const TuneProgressFn& progress) {
  std::vector<std::string> lines;
  for (std::size_t b = 0; b < matrix.blocks.size(); ++b) {
    MatrixSpec& block = matrix.blocks[b];
    if (block.frontier_points == 0) continue;  // judged against 0 V passive: nothing to be fair to
    Config config = BlockConfig(job, block);
    TuneSpec spec;
    spec.scenarios = block.scenarios;
    spec.layer = block.layers.front();
    spec.budget = budget;
    spec.objective.relative_to_passive = true;
    spec.seed = config.seed;
    spec.jobs = jobs;
    spec.reference_points = 0;  // the gains are all this keeps
    // a block without committed tuned laws: `seatbench tune --relative`'s defaults at the job's
    // duration; else the committed laws' settings (any one record: they were tuned by one command)
    double duration_s = config.spec.sim.duration_s;
    int committed_budget = 0;
    const Preset preset = block.preset.empty() ? Preset{} : FindPreset(block.preset);
    if (preset.fit.is_object() && preset.fit.contains("tuning") && !preset.fit["tuning"].empty()) {
      const Json& r = preset.fit["tuning"].begin().value();
      committed_budget = r.value("budget_evaluations", 0);
      spec.swarm_size = r.value("swarm_size", spec.swarm_size);
      spec.training_seeds = r.value("training_seeds", spec.training_seeds);
      spec.holdout_seeds = r.value("holdout_seeds", spec.holdout_seeds);
      duration_s = r.value("duration_s", duration_s);
      spec.objective.relative_to_passive = r.value("relative_to_passive", true);
      spec.objective.max_stroke_m = r.value("max_stroke_m", spec.objective.max_stroke_m);
      spec.objective.max_saturation_ratio = r.value("max_saturation_ratio", spec.objective.max_saturation_ratio);
      spec.objective.penalty_weight = r.value("penalty_weight", spec.objective.penalty_weight);
    }
    config.spec.sim.duration_s = duration_s;
    config.spec.Validate();
    for (const std::string& label : block.controllers) {
      const ControllerLabel parsed = ParseControllerLabel(label);
      if (parsed.tuned || parsed.law != label || label == "passive") continue;
      if (sc::FindController(label).gains.empty() || config.tuned_params.count(label) > 0) continue;
      spec.controllers.push_back(label);
    }
    const std::string name = b < matrix.block_names.size() && !matrix.block_names[b].empty()
                                 ? matrix.block_names[b]
                                 : "block " + std::to_string(b);
    if (spec.controllers.empty()) continue;
    if (progress) progress("tune (block " + name + "): " + std::to_string(spec.controllers.size()) + " law(s)");
    const Json section = TunedSectionJson(Tune(config, spec, progress));
    std::string tuned;
    for (const auto& [law, gains] : section["tuned"].items()) {
      block.parameters["tuned"][law] = gains;
      const auto at = std::find(block.controllers.begin(), block.controllers.end(), law);
      block.controllers.insert(at + 1, law + std::string(kTunedSuffix));
      tuned += (tuned.empty() ? "" : ", ") + law + std::string(kTunedSuffix);
    }
    lines.push_back("block " + name + ": tuned " + tuned + " (" + std::to_string(budget) + " evaluations each, " +
                    std::to_string(spec.training_seeds) + " training roads per input × " + io::FormatNumber(duration_s, 6) +
                    " s)");
    if (committed_budget > 0 && committed_budget != budget) {
      lines.push_back("warning: block " + name + "'s committed tuned laws had " + std::to_string(committed_budget) +
                      " evaluations each, these " + std::to_string(budget) + ": tune with " +
                      std::to_string(committed_budget) + " to compare on equal terms");
    }
  }
  return lines;
}

namespace {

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

// the test of a against b road by road, with the relative difference's interval
PairComparison Compared(const std::string& a, const std::string& b, const std::vector<double>& va,
                        const std::vector<double>& vb) {
  PairComparison c;
  c.a = a;
  c.b = b;
  c.test = TestOrNan(va, vb);
  if (AllFinite(va) && AllFinite(vb) && va.size() == vb.size()) {
    std::vector<double> per_road;
    for (std::size_t i = 0; i < va.size(); ++i) per_road.push_back(100.0 * (va[i] - vb[i]) / vb[i]);
    c.relative_pct = MakePairedFigure(per_road);
  } else {
    c.relative_pct = MakePairedFigure({});
  }
  return c;
}

Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json IntervalJson(const analysis::MeanInterval& ci) {
  return {{"mean", Num(ci.mean)}, {"ci95_half_width", Num(ci.half_width)},
          {"ci95_lower", Num(ci.lower)}, {"ci95_upper", Num(ci.upper)}, {"n", ci.n}};
}

Json PairJson(const PairComparison& c) {
  return {{"a", c.a}, {"b", c.b}, {"mean_difference", Num(c.test.mean_difference)},
          {"relative_difference_pct", PairedFigureJson(c.relative_pct)},
          {"t", Num(c.test.t)}, {"dof", Num(c.test.dof)}, {"p_value", Num(c.test.p_value)},
          {"holm_p_value", Num(c.holm_p)}, {"significant_5pct", c.holm_p <= 0.05}};
}

}  // namespace

std::string AtBound(const sc::GainBox& box, double value) {
  const double lo = Encode(box, box.min);
  const double hi = Encode(box, box.max);
  const double u = Encode(box, value);
  const double tolerance = kAtBoundTolerance * (hi - lo);
  if (u <= lo + tolerance) return "lower";
  if (u >= hi - tolerance) return "upper";
  return "";
}

std::vector<PairComparison> BetweenControllers(const TuneResult& r, const std::string& scenario,
                                               const std::string& metric) {
  std::vector<PairComparison> family;
  for (std::size_t i = 0; i < r.controllers.size(); ++i) {
    for (std::size_t j = i + 1; j < r.controllers.size(); ++j) {
      const auto& a = r.controllers[i].name;
      const auto& b = r.controllers[j].name;
      family.push_back(Compared(a, b, MetricValues(r.tuned_holdout, a, scenario, metric),
                                MetricValues(r.tuned_holdout, b, scenario, metric)));
    }
  }
  HolmFamily(family);
  return family;
}

std::vector<PairComparison> TunedVsDefault(const TuneResult& r, const std::string& scenario,
                                           const std::string& metric) {
  std::vector<PairComparison> family;
  for (const auto& t : r.controllers) {
    if (t.boxes.empty()) continue;
    family.push_back(Compared(t.name, t.name, MetricValues(r.tuned_holdout, t.name, scenario, metric),
                              MetricValues(r.default_holdout, t.name, scenario, metric)));
  }
  HolmFamily(family);
  return family;
}

analysis::MeanInterval HoldoutInterval(const std::vector<RunRecord>& records, const std::string& controller,
                                       const std::string& scenario, const std::string& metric) {
  return analysis::MeanConfidenceInterval(MetricValues(records, controller, scenario, metric), 0.95);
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
                     {"relative_to_passive", spec.objective.relative_to_passive},
                     {"max_stroke_m", spec.objective.max_stroke_m},
                     {"max_saturation_ratio", spec.objective.max_saturation_ratio},
                     {"penalty_weight", spec.objective.penalty_weight}}},
                   {"confidence", "95 % Student-t interval of the mean over held-out seeds"},
                   {"significance", "two-sided paired t-test over the same held-out roads, Holm "
                                    "correction per scenario and metric, alpha 0.05"},
                   {"command", spec.command.empty() ? "seatbench tune" : spec.command}};
  if (!spec.command_line.empty()) j["settings"]["command_line"] = spec.command_line;
  j["training"] = {{"base_seed", r.training.seed}, {"repetitions", r.training.repetitions},
                   {"road_seeds", r.training_road_seeds}};
  j["holdout"] = {{"base_seed", r.holdout.seed}, {"repetitions", r.holdout.repetitions},
                  {"road_seeds", r.holdout_road_seeds}};
  for (const auto& t : r.controllers) {
    Json c;
    for (const auto& box : t.boxes) {
      const std::string at = AtBound(box, t.tuned_gains[box.key].get<double>());
      c["boxes"][box.key] = {
          {"min", box.min}, {"max", box.max},
          {"scale", box.scale == sc::GainScale::kLog ? "log" : "linear"}, {"provenance", "Assumed"},
          {"at_bound", at.empty() ? Json(nullptr) : Json(at)}};
    }
    c["default_gains"] = t.default_gains;
    c["tuned_gains"] = t.tuned_gains;
    c["training_objective"] = {{"default", t.default_objective}, {"tuned", t.tuned_objective}};
    c["evaluations"] = t.evaluations;
    for (const auto& scenario : spec.scenarios) {
      for (const auto& m : HeadlineMetrics()) {
        c["holdout"][scenario][m] = {{"default", IntervalJson(HoldoutInterval(r.default_holdout, t.name, scenario, m))},
                                     {"tuned", IntervalJson(HoldoutInterval(r.tuned_holdout, t.name, scenario, m))}};
      }
    }
    j["controllers"][t.name] = c;
  }
  if (!r.reference_holdout.empty()) {
    Json& references = j["references"];
    references["passive_seat"] = {{"setting", r.passive_seat}, {"voltage_v", r.passive_seat_voltage_v}};
    references["definition"] =
        "0 V passive, and the passive seat: the one passive voltage of " + std::to_string(spec.reference_points) +
        " from 0 to phi_max with the least mean a_w ratio to 0 V passive over every scenario's held-out roads, "
        "impact-free first (docs/model.md 12.6)";
    for (const auto& scenario : spec.scenarios) {
      for (const auto& m : HeadlineMetrics()) {
        references["holdout"][scenario][m] = {
            {"zero_v_passive", IntervalJson(HoldoutInterval(r.reference_holdout, "passive", scenario, m))},
            {"passive_seat", IntervalJson(HoldoutInterval(r.reference_holdout, r.passive_seat, scenario, m))}};
      }
    }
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
