// seatbench calibrate: the bounded search of SPEC §10 for the Assumed parameters and
// modelling choices that best match the paper's reported values (SPEC §9), its residuals,
// sensitivity and verdict, and the `paper_calibrated` preset.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <sstream>

#include "bench/results/atomic_output.hpp"
#include "bench/studies/calibration.hpp"
#include "bench/cli/cli.hpp"
#include "bench/engine/preset.hpp"
#include "bench/report/tables.hpp"
#include "controllers/tracking.hpp"

namespace seatbench::bench {

namespace {

namespace sc = controllers;

struct CalibrateOptions {
  JobOptions job;  // preset, params, out, seed, duration, jobs
  int budget = 240;
  int swarm = 16;
  std::vector<std::string> layers{"mr", "ideal_semiactive"};
  std::vector<std::string> switching{"sgn"};
  std::vector<std::string> free;  // paths of PaperCalibrationSpace(); empty: all
};

// the items with `separator` between them
std::string Joined(const std::vector<std::string>& items, const char* separator = ",") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string Num(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// SPEC §9 agreement: the reproduce verdict's tolerance (tables.hpp)
bool IsReduction(const TargetValue& t) { return IsReductionMetric(t.metric); }
double Gap(const TargetValue& t, double ours) { return PaperGap(t.metric, t.value, ours); }
bool Within(const TargetValue& t, double ours) { return WithinPaperTolerance(t.metric, t.value, ours); }

struct Sweep {
  std::string layer, switching;
  CalibrationSetup setup;
  CalibrationResult result;
};

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string ResidualTable(const Sweep& s) {
  std::ostringstream out;
  out << "| controller | value | ours | paper | gap | within |\n|---|---|---|---|---|---|\n";
  const auto& values = s.setup.target.values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double ours = s.result.at_best.ours[i];
    out << "| " << values[i].controller << " | " << values[i].metric << " | " << Num(ours) << " | "
        << Num(values[i].value) << " | " << Num(Gap(values[i], ours), 3) << (IsReduction(values[i]) ? " pts" : " %")
        << " | " << (Within(values[i], ours) ? "yes" : "no") << " |\n";
  }
  for (std::size_t k = 0; k < s.setup.target.ranking_metrics.size(); ++k) {
    out << "| ranking | " << s.setup.target.ranking_metrics[k] << " | "
        << s.result.at_best.ranking_inversions[k] << " pair(s) out of order | 0 | | "
        << (s.result.at_best.ranking_inversions[k] == 0 ? "yes" : "no") << " |\n";
  }
  return out.str();
}

std::string ParameterTable(const Sweep& s) {
  std::ostringstream out;
  out << "| parameter | best | bounds | at a bound | J at -5 % | J at +5 % | dJ/dln(value) |\n"
         "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.setup.dims.size(); ++i) {
    const auto& d = s.setup.dims[i];
    const auto& sens = s.result.sensitivity[i];
    out << "| " << d.path << " | " << Num(s.result.best[i], 5) << " | [" << Num(d.lower) << ", " << Num(d.upper)
        << "]" << (d.log_scale ? " log" : "") << " | " << (s.result.at_bound[i] ? "yes" : "") << " | "
        << Num(sens.minus) << " | " << Num(sens.plus) << " | " << Num(sens.normalised_gradient, 3) << " |\n";
  }
  return out.str();
}

// the verdict and what the paper's figures would need, from the best sweep
std::string Verdict(const std::vector<Sweep>& sweeps, const Sweep& best) {
  std::ostringstream out;
  const auto& values = best.setup.target.values;
  std::size_t within = 0;
  for (std::size_t i = 0; i < values.size(); ++i) within += Within(values[i], best.result.at_best.ours[i]) ? 1 : 0;
  int inversions = 0;
  for (int n : best.result.at_best.ranking_inversions) inversions += n;
  const bool reproduced = within == values.size() && inversions == 0;
  out << "## Verdict\n\n";
  out << (reproduced ? "REPRODUCED" : "NOT REPRODUCED within the bounds") << ": the closest set (layer "
      << best.layer << ", switching " << best.switching << ", J = " << Num(best.result.at_best.objective) << ") has "
      << within << " of " << values.size() << " reported values within tolerance (velocity RMS ±"
      << kPaperRmsTolerancePct << " %, reductions ±" << kPaperReductionTolerancePts << " points) and " << inversions
      << " ranking pair(s) out of order.\n\n";
  out << "Best objective per sweep (layer, switching): ";
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    out << (i ? "; " : "") << sweeps[i].layer << "/" << sweeps[i].switching << " J = "
        << Num(sweeps[i].result.at_best.objective);
  }
  out << ".\n\n";
  if (reproduced) return out.str();
  out << "What the paper's figures would require, at the closest set:\n\n";
  const auto& metrics = best.result.at_best.metrics;
  if (metrics.count("passive") != 0 && metrics.at("passive").count("seat_vel_rms_m_per_s") != 0) {
    const double ours = metrics.at("passive").at("seat_vel_rms_m_per_s");
    double q = 1.0;
    const Config c = CalibratedConfig(best.setup, best.result.best, "calibration");
    const Json& road = c.Scenario(best.setup.scenario).params;
    if (road.contains("intensity_q")) q = road["intensity_q"].get<double>();
    const double paper = PaperRows()[0].vel_rms;
    out << "- input intensity: passive seat velocity RMS " << Num(ours) << " m/s against the paper's " << paper
        << "; a linear response would need q·G_q ≈ " << Num(q * 3.2e-5 * (paper / ours) * (paper / ours), 3)
        << " m^3 (q = " << Num(q * (paper / ours) * (paper / ours), 3) << " at G_q 3.2e-5; the bounds allow q ≤ 32).\n";
    const damper::TanhCoefficients at0 = damper::CoefficientsAt(c.spec.damper, 0.0);
    const double stroke = metrics.at("passive").count("stroke_rms_m") ? metrics.at("passive").at("stroke_rms_m") : std::nan("");
    out << "- damper floor: at 0 V the damper adds k_d " << Num(at0.k_d_n_per_m) << " N/m and a pre-yield slope c_po + f_y·λ2 = "
        << Num(at0.c_po_n_s_per_m + at0.f_y_n * at0.lambda2_s_per_m) << " N·s/m (yield force " << Num(at0.f_y_n)
        << " N, yield velocity 1/λ2 = " << Num(1e3 / at0.lambda2_s_per_m) << " mm/s); the passive stroke RMS is "
        << Num(stroke * 1e3) << " mm. A controller can only add force to this floor, so reductions of 30-50 % "
           "need a damper whose 0 V force is far lower (or a layer without the floor: compare the sweeps' J).\n";
  }
  for (std::size_t i = 0; i < best.setup.dims.size(); ++i) {
    if (best.result.at_bound[i]) {
      out << "- " << best.setup.dims[i].path << " ends at a bound (" << Num(best.result.best[i], 5)
          << "): the match would improve beyond the literature range.\n";
    }
  }
  return out.str() + "\n";
}

Json SweepJson(const Sweep& s) {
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
                              {"gap", Gap(values[i], ours)}, {"gap_unit", IsReduction(values[i]) ? "points" : "%"},
                              {"weight", values[i].weight}, {"within", Within(values[i], ours)}});
  }
  for (std::size_t k = 0; k < s.setup.target.ranking_metrics.size(); ++k) {
    j["ranking_inversions"][s.setup.target.ranking_metrics[k]] = s.result.at_best.ranking_inversions[k];
  }
  return j;
}

}  // namespace

CliCommand AddCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Search the Assumed parameters (SPEC 10 bounds), the road intensity and the gains by PSO for the "
                   "best match to the paper's Table 4, reductions and ranking; print the residuals, sensitivity and "
                   "verdict and write the paper_calibrated preset.");
  AddJobOptions(*cmd, o->job, "results/out/calibrate");
  // calibrate's own defaults, and no series: its runs are objective evaluations
  o->job.duration_s = 20.0;
  o->job.repetitions = 2;
  cmd->get_option("--duration")->description("simulated seconds per run")->capture_default_str();
  cmd->get_option("--repetitions")->description("seeds of the paper road per evaluation (default: 2)");
  cmd->remove_option(cmd->get_option("--save-series"));
  cmd->add_option("--budget", o->budget, "objective evaluations per sweep (each: the five controllers on the paper road)")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  cmd->add_option("--swarm", o->swarm, "particles")->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_option("--sweep-layers", o->layers, "actuation layers, one search each")->delimiter(',')->capture_default_str();
  cmd->add_option("--switching", o->switching, "switching functions (sgn, sat), one search each")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--free", o->free, "only these parameters of the space (comma separated paths; default: all)")
      ->delimiter(',');
  return {cmd, [o] {
            const Config base = LoadJobConfig(o->job);
            std::vector<CalibrationDim> dims;
            for (const auto& d : PaperCalibrationSpace()) {
              if (o->free.empty() || std::find(o->free.begin(), o->free.end(), d.path) != o->free.end()) dims.push_back(d);
            }
            for (const auto& f : o->free) {
              if (std::none_of(dims.begin(), dims.end(), [&](const auto& d) { return d.path == f; })) {
                std::vector<std::string> known;
                for (const auto& d : PaperCalibrationSpace()) known.push_back(d.path);
                throw std::invalid_argument("--free: unknown parameter '" + f + "'; known: " + Joined(known, ", "));
              }
            }
            const auto layers = ParseLayers(o->layers);
            for (const auto& sw : o->switching) {
              sc::SwitchingKind kind{};
              if (!plant::EnumFromString(sw, kind)) {
                throw std::invalid_argument("--switching: unknown '" + sw + "'; known: " + plant::EnumChoices<sc::SwitchingKind>());
              }
            }
            std::vector<Sweep> sweeps;
            const double cpu0 = CpuSeconds();
            for (std::size_t l = 0; l < layers.size(); ++l) {
              for (const auto& sw : o->switching) {
                Sweep s;
                s.layer = o->layers[l];
                s.switching = sw;
                Json fixed = Json::object();
                for (const char* c : {"smc", "fuzzy_smc", "backstepping_smc"}) fixed["controllers"][c]["switching"] = sw;
                s.setup.base = ParseConfig(fixed, base, {plant::Provenance::kCalibrated, "calibration sweep"});
                s.setup.dims = dims;
                s.setup.target = PaperCalibrationTarget();
                s.setup.layer = layers[l];
                s.setup.repetitions = *o->job.repetitions;
                s.setup.jobs = o->job.jobs;
                const std::string label = s.layer + "/" + sw;
                const int swarm = o->swarm;
                s.result = Calibrate(s.setup, o->budget, swarm, base.seed,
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
            const Sweep* best = &sweeps.front();
            for (const auto& s : sweeps) {
              if (s.result.at_best.objective < best->result.at_best.objective) best = &s;
            }
            std::ostringstream command;
            command << "seatbench calibrate --budget " << o->budget << " --swarm " << o->swarm << " --seed " << base.seed
                    << " --duration " << base.spec.sim.duration_s << " --repetitions " << *o->job.repetitions
                    << " --sweep-layers " << Joined(o->layers) << " --switching " << Joined(o->switching);
            if (!o->free.empty()) command << " --free " << Joined(o->free);
            std::ostringstream text;
            text << "# seatbench calibrate\n\n" << command.str() << "; objective J = sum of w·((ours − paper)/|paper|)^2 "
                 << "over the values below (w = 1) + 0.1 per ranking pair out of order; road seeds fixed; CPU "
                 << Num(CpuSeconds() - cpu0, 4) << " s.\n\n";
            text << "## Closest set (layer " << best->layer << ", switching " << best->switching << ")\n\n"
                 << ParameterTable(*best) << "\n## Residuals per reported value\n\n" << ResidualTable(*best) << "\n"
                 << Verdict(sweeps, *best);
            std::cout << text.str();

            Preset preset;
            preset.name = "paper_calibrated";
            preset.doc = "closest match to the paper's Table 4, reductions and ranking found by seatbench calibrate "
                         "(layer " + best->layer + ", switching " + best->switching + ")";
            Json params = CalibrationPointJson(best->setup.dims, best->result.best);
            for (const char* c : {"smc", "fuzzy_smc", "backstepping_smc"}) {
              params["controllers"][c]["switching"] = best->switching;
            }
            preset.parameters = params;
            for (const auto& path : ParameterPaths(params)) preset.provenance[path] = plant::Provenance::kCalibrated;
            preset.fit = SweepJson(*best);
            preset.fit["command"] = command.str();
            preset.fit["seed"] = base.seed;
            preset.fit["objective_definition"] =
                "sum over reported values of ((ours - paper)/|paper|)^2 + 0.1 per ranking pair out of order";
            Json all{{"command", command.str()}, {"cpu_s", CpuSeconds() - cpu0}, {"best_layer", best->layer},
                     {"best_switching", best->switching}};
            for (const auto& s : sweeps) all["sweeps"].push_back(SweepJson(s));
            WriteResultsDir(o->job.out_dir, {{"calibration.md", text.str()},
                                             {"calibration.json", all.dump(2) + "\n"},
                                             {"paper_calibrated.json", PresetJson(preset).dump(2) + "\n"}});
            std::cerr << "wrote " << o->job.out_dir << " (paper_calibrated.json: copy to bench/engine/presets/ to embed)\n";
            return 0;
          }};
}

}  // namespace seatbench::bench
