#include "bench/jobs/study_jobs.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "bench/engine/preset.hpp"
#include "bench/report/study_tables.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/folder_lock.hpp"
#include "controllers/tracking.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace sc = controllers;
namespace fs = std::filesystem;

namespace {

// the items with `separator` between them
std::string Joined(const std::vector<std::string>& items, const char* separator = ",") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}



double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int RunTuneJob(const StudyOptions& study, const TuneSpec& spec_in) {
  const Config config = LoadStudyConfig(study);
  TuneSpec spec = spec_in;
  spec.layer = ParseLayers({study.layer}).front();
  spec.seed = config.seed;
  spec.jobs = study.job.jobs;
  {
    std::ostringstream command;  // what regenerates the tuned gains (--jobs does not change them)
    command << "seatbench tune" << ParameterOptionsText(study.job)
            << (study.matrix_file.empty() ? "" : " --matrix " + study.matrix_file)
            << (spec.controllers.empty() ? "" : " --controllers " + Joined(spec.controllers))
            << " --scenarios " << Joined(spec.scenarios) << " --layer " << study.layer << " --duration "
            << config.spec.sim.duration_s << " --seed " << spec.seed << " --budget " << spec.budget << " --swarm "
            << spec.swarm_size << " --training-seeds " << spec.training_seeds << " --holdout-seeds "
            << spec.holdout_seeds << " --objective " << spec.objective.metric
            << (spec.objective.relative_to_passive ? " --relative" : "") << " --max-stroke "
            << spec.objective.max_stroke_m << " --max-saturation " << spec.objective.max_saturation_ratio
            << " --penalty-weight " << spec.objective.penalty_weight;
    spec.command = command.str();
    spec.command_line = ProcessCommandLine();
  }
  const TuneResult result = Tune(config, spec, [](const std::string& line) { std::cerr << line << "\n"; });
  const std::string tables = TuneTables(result, spec);
  std::cout << tables;
  std::vector<std::string> names;
  for (const auto& t : result.controllers) names.push_back(t.name);
  int diverged = 0;
  for (const auto* records : {&result.default_holdout, &result.tuned_holdout}) {
    for (const auto& r : *records) diverged += r.status == RunStatus::kOk ? 0 : 1;
  }
  auto summary = [&](const Config& c, const std::vector<RunRecord>& records) {
    return MatrixSummaryJson(DescribeConfig(c, names, spec.scenarios), records).dump(2) + "\n";
  };
  Json tune_json = TuneJson(result, spec);
  tune_json["parameters"] = DescribeConfig(config, names, spec.scenarios);
  // the held-out tuned runs again, from the tuned preset (the same plant, gains, roads and seeds)
  const std::string preset_path = (fs::path(study.job.out_dir) / "tuned_preset.json").string();
  std::ostringstream again;
  again << "seatbench run --preset " << preset_path
        << (study.matrix_file.empty() ? "" : " --matrix " + study.matrix_file) << " --controllers " << Joined(names)
        << " --scenarios " << Joined(spec.scenarios) << " --layers " << study.layer << " --seed "
        << result.holdout.seed << " --repetitions " << result.holdout.repetitions << " --duration "
        << config.spec.sim.duration_s;
  tune_json["holdout"]["tuned_runs_command"] = again.str();
  const Preset base = JobParametersPreset(study.job, config, "tuned", ParametersDoc(study.job));
  std::map<std::string, std::string> files{
      {"tune.json", tune_json.dump(2) + "\n"},
      {"tuned_params.json", TunedParamsJson(result).dump(2) + "\n"},
      {"tuned_preset.json", PresetJson(TunedPreset(result, spec, base)).dump(2) + "\n"},
      {"tuned_gains.json", TunedSectionJson(result).dump(2) + "\n"},
      {"tables.md", "# seatbench tune\n\n" + tables},
      {"holdout_default/summary.json", summary(config, result.default_holdout)},
      {"holdout_tuned/summary.json", summary(result.tuned_config, result.tuned_holdout)}};
  if (!study.job.preset.empty()) {
    // the preset with the --params files over it (none: the preset itself), its name and record kept
    const Preset named = FindPreset(study.job.preset);
    Preset on = JobParametersPreset(study.job, config, named.name, named.doc);
    on.fit = named.fit;
    files["preset_with_tuned.json"] = PresetJson(WithTunedSection(on, result, spec)).dump(2) + "\n";
  }
  WriteResultsDir(study.job.out_dir, files);
  std::cerr << "wrote " << study.job.out_dir
            << " (seatbench run --preset tuned_preset.json: the tuned gains as the laws' own on the plant tuned on, "
               "the held-out tuned runs again with tune.json's holdout.tuned_runs_command; --params tuned_params.json: "
               "the tuned gains alone; --params tuned_gains.json: <law>@tuned beside each law"
            << (study.job.preset.empty() ? ")\n"
                                         : "; preset_with_tuned.json: " + ParametersDoc(study.job) +
                                               " with <law>@tuned beside each law)\n");
  if (diverged > 0) std::cerr << diverged << " held-out run(s) diverged; see the summaries\n";
  return diverged > 0 ? 1 : 0;
}

int RunRobustJob(const StudyOptions& study, const RobustSpec& spec_in, const std::string& distributions_file) {
  const Config config = LoadStudyConfig(study);
  RobustSpec spec = spec_in;
  spec.layer = ParseLayers({study.layer}).front();
  spec.seed = config.seed;
  spec.jobs = study.job.jobs;
  const auto distributions = distributions_file.empty()
                                 ? DefaultDistributions(config)
                                 : LoadDistributionFile(distributions_file, config);
  const RobustResult result =
      RunRobust(config, spec, distributions, [](const std::string& line) { std::cerr << line << "\n"; });
  const std::string tables = RobustTables(result, spec);
  std::cout << tables;
  Json robust_json = RobustJson(result, spec);
  robust_json["parameters"] = DescribeConfig(config, result.controllers, {spec.scenario});
  robust_json["command_line"] = ProcessCommandLine();
  WriteResultsDir(study.job.out_dir, {{"robust.json", robust_json.dump(2) + "\n"},
                                      {"tables.md", "# seatbench robust\n\n" + tables}});
  std::cerr << "wrote " << study.job.out_dir << "\n";
  int diverged = 0;
  for (const auto& [name, count] : result.diverged) diverged += count;
  return diverged > 0 ? 1 : 0;
}

int RunCalibrateJob(const CalibrateRequest& o) {
  const Config base = LoadJobConfig(o.job);
  std::vector<CalibrationDim> dims;
  for (const auto& d : PaperCalibrationSpace()) {
    if (o.free.empty() || std::find(o.free.begin(), o.free.end(), d.path) != o.free.end()) dims.push_back(d);
  }
  for (const auto& f : o.free) {
    if (std::none_of(dims.begin(), dims.end(), [&](const auto& d) { return d.path == f; })) {
      std::vector<std::string> known;
      for (const auto& d : PaperCalibrationSpace()) known.push_back(d.path);
      throw std::invalid_argument("--free: unknown parameter '" + f + "'; known: " + Joined(known, ", "));
    }
  }
  const auto layers = ParseLayers(o.layers);
  for (const auto& sw : o.switching) {
    sc::SwitchingKind kind{};
    if (!plant::EnumFromString(sw, kind)) {
      throw std::invalid_argument("--switching: unknown '" + sw + "'; known: " + plant::EnumChoices<sc::SwitchingKind>());
    }
  }
  std::vector<CalibrationSweep> sweeps;
  const double cpu0 = CpuSeconds();
  for (std::size_t l = 0; l < layers.size(); ++l) {
    for (const auto& sw : o.switching) {
      CalibrationSweep s;
      s.layer = o.layers[l];
      s.switching = sw;
      Json fixed = Json::object();
      for (const char* c : {"smc", "fuzzy_smc", "backstepping_smc"}) fixed["controllers"][c]["switching"] = sw;
      s.setup.base = ParseConfig(fixed, base, {plant::Provenance::kCalibrated, "calibration sweep"});
      s.setup.dims = dims;
      s.setup.target = PaperCalibrationTarget();
      s.setup.layer = layers[l];
      s.setup.repetitions = *o.job.repetitions;
      s.setup.jobs = o.job.jobs;
      const std::string label = s.layer + "/" + sw;
      const int swarm = o.swarm;
      s.result = Calibrate(s.setup, o.budget, swarm, base.seed,
                           [&](std::int64_t done, std::int64_t total, double best) {
                             if (done % swarm == 0 || done == total) {
                               std::fprintf(stderr, "[calibrate %s] %lld/%lld evaluations, best J %.5g, cpu %.0f s\n",
                                            label.c_str(), static_cast<long long>(done),
                                            static_cast<long long>(total), best, CpuSeconds() - cpu0);
                             }
                           });
      sweeps.push_back(std::move(s));
    }
  }
  const CalibrationSweep* best = &sweeps.front();
  for (const auto& s : sweeps) {
    if (s.result.at_best.objective < best->result.at_best.objective) best = &s;
  }
  std::ostringstream command;
  command << "seatbench calibrate" << ParameterOptionsText(o.job) << " --budget " << o.budget << " --swarm " << o.swarm << " --seed " << base.seed
          << " --duration " << base.spec.sim.duration_s << " --repetitions " << *o.job.repetitions
          << " --sweep-layers " << Joined(o.layers) << " --switching " << Joined(o.switching);
  if (!o.free.empty()) command << " --free " << Joined(o.free);
  std::ostringstream text;
  text << "# seatbench calibrate\n\n" << command.str() << "; objective J = sum of w·((ours − paper)/|paper|)^2 "
       << "over the values below (w = 1) + 0.1 per ranking pair out of order; road seeds fixed; CPU "
       << io::FormatNumber(CpuSeconds() - cpu0, 4) << " s.\n\n";
  text << "## Closest set (layer " << best->layer << ", switching " << best->switching << ")\n\n"
       << CalibrationParameterTable(*best) << "\n## Residuals per reported value\n\n" << CalibrationResidualTable(*best) << "\n"
       << CalibrationVerdict(sweeps, *best);
  std::cout << text.str();

  // the calibrated values over what --preset and --params set (the plant searched from)
  const std::string given = ParametersDoc(o.job);
  Preset preset = JobParametersPreset(o.job, base, "paper_calibrated", "");
  preset.doc = "closest match to the paper's Table 4, reductions and ranking found by seatbench calibrate "
               "(layer " + best->layer + ", switching " + best->switching + (given.empty() ? "" : "; over " + given) + ")";
  Json params = CalibrationPointJson(best->setup.dims, best->result.best);
  for (const char* c : {"smc", "fuzzy_smc", "backstepping_smc"}) {
    params["controllers"][c]["switching"] = best->switching;
  }
  preset.parameters.merge_patch(params);
  for (const auto& path : ParameterPaths(params)) preset.provenance[path] = plant::Provenance::kCalibrated;
  preset.fit = CalibrationSweepJson(*best);
  preset.fit["command"] = command.str();
  preset.fit["command_line"] = ProcessCommandLine();
  preset.fit["seed"] = base.seed;
  preset.fit["objective_definition"] =
      "sum over reported values of ((ours - paper)/|paper|)^2 + 0.1 per ranking pair out of order";
  const MatrixSpec paper = ReproduceMatrix();
  Json all{{"command", command.str()}, {"command_line", ProcessCommandLine()}, {"cpu_s", CpuSeconds() - cpu0},
           {"best_layer", best->layer}, {"best_switching", best->switching},
           {"parameters", DescribeConfig(base, paper.controllers, paper.scenarios)}};
  for (const auto& s : sweeps) all["sweeps"].push_back(CalibrationSweepJson(s));
  WriteResultsDir(o.job.out_dir, {{"calibration.md", text.str()},
                                   {"calibration.json", all.dump(2) + "\n"},
                                   {"paper_calibrated.json", PresetJson(preset).dump(2) + "\n"}});
  std::cerr << "wrote " << o.job.out_dir << " (paper_calibrated.json: copy to bench/engine/presets/ to embed)\n";
  return 0;
}

}  // namespace seatbench::bench
