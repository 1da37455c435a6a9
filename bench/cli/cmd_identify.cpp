// seatbench identify: the MR damper's Table 1 model fitted to rig data (SPEC §3.4, paper
// eq. 26): per-voltage parameters, the Table 1 coefficients, goodness of fit on fitted and
// held-out data, force loops for plotting and a parameter file for `seatbench run --params`.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/engine/build_info.hpp"
#include "controllers/param_json.hpp"
#include "damper/identification.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace dm = damper;

namespace {

struct IdentifyCli {
  std::vector<std::string> data_files;
  std::vector<std::string> holdout_files;
  double holdout_fraction = 0.0;
  std::string out_dir = "results/out/identify";
  std::string time_unit = "s", disp_unit = "m", force_unit = "N";
  double constant_voltage_v = -1.0;  // < 0: from the voltage column
  std::string mode = "auto";
  std::vector<std::string> bounds;
  std::uint64_t seed = 1;
  bool no_lm = false;
  dm::RigCsvOptions csv;
  dm::IdentifyOptions identify;
};

std::string FormatNum(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string WithError(double v, double se) { return FormatNum(v) + " ± " + FormatNum(se, "%.2g"); }

// "k_d=0:50000" → bounds["k_d"]
void ParseBounds(const std::vector<std::string>& specs, dm::IdentifyOptions& o) {
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    const auto colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    double lo = 0.0, hi = 0.0;
    std::size_t used_lo = 0, used_hi = 0;
    bool ok = eq != std::string::npos && colon != std::string::npos;
    if (ok) {
      try {
        const std::string lo_text = spec.substr(eq + 1, colon - eq - 1);
        const std::string hi_text = spec.substr(colon + 1);
        lo = std::stod(lo_text, &used_lo);
        hi = std::stod(hi_text, &used_hi);
        ok = used_lo == lo_text.size() && used_hi == hi_text.size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      throw std::invalid_argument("--bound '" + spec + "': expected NAME=LOWER:UPPER, e.g. k_d=0:50000");
    }
    o.bounds[spec.substr(0, eq)] = {lo, hi};
  }
}

Json QualityJson(const dm::FitQuality& q) {
  return {{"samples", q.samples},
          {"rmse_n", q.rmse_n},
          {"nrmse", q.nrmse},
          {"r2", q.r2},
          {"max_abs_error_n", q.max_abs_error_n}};
}

Json ParamsJson(const dm::TanhVoltageParams& p) {
  Json j = Json::object();
  for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
    j[std::string(dm::TanhVoltageParams::kNames[i])] = p[i];
  }
  return j;
}

Json BoundsJson(const std::array<dm::ParamBounds, dm::TanhVoltageParams::kCount>& b) {
  Json j = Json::object();
  for (std::size_t i = 0; i < b.size(); ++i) {
    j[std::string(dm::TanhVoltageParams::kNames[i])] = {b[i].lower, b[i].upper};
  }
  return j;
}

Json StatsJson(const dm::FitStats& s) {
  return {{"samples", s.samples},       {"free_params", s.free_params},
          {"pso_sse_n2", s.pso_sse},    {"sse_n2", s.sse},
          {"pso_iterations", s.pso_iterations}, {"evaluations", s.evaluations},
          {"lm_accepted", s.lm_accepted}, {"lm_note", s.lm_note},
          {"at_bound", s.at_bound}};
}

Json ImportJson(const dm::RigSeries& s) {
  const dm::RigImportReport& r = s.report;
  Json j{{"file", s.source},
         {"rows_read", r.rows_read},
         {"skipped_rows", r.skipped_rows},
         {"skipped_lines", r.skipped_lines},
         {"samples_used", s.size()},
         {"sample_rate_hz", r.sample_rate_hz},
         {"velocity", r.velocity_source},
         {"acceleration", r.acceleration_source},
         {"voltage_min_v", r.voltage_min_v},
         {"voltage_max_v", r.voltage_max_v},
         {"constant_voltage", r.constant_voltage}};
  if (r.sg_window > 0) {
    j["savitzky_golay"] = {{"window_samples", r.sg_window},
                           {"window_s", r.sg_window_s},
                           {"order", r.sg_order},
                           {"velocity_accurate_to_hz", r.sg_velocity_band_hz},
                           {"acceleration_accurate_to_hz", r.sg_acceleration_band_hz},
                           {"segments", r.segments},
                           {"dropped_samples", r.dropped_samples}};
  }
  return j;
}

// force loops of one file: measured, per-voltage fit (when there is one) and Table 1 model
std::string LoopCsv(const dm::RigSeries& s, const std::vector<double>& table1,
                    const std::vector<double>* voltage_fit) {
  std::string out =
      "time_s,displacement_m,velocity_m_per_s,acceleration_m_per_s2,voltage_v,force_measured_n,";
  if (voltage_fit != nullptr) out += "force_voltage_fit_n,";
  out += "force_table1_n,line\n";
  char buf[256];
  for (std::size_t i = 0; i < s.size(); ++i) {
    int n = std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.6g,%.9g,", s.t_s[i], s.x_m[i],
                          s.xd_m_per_s[i], s.xdd_m_per_s2[i], s.phi_v[i], s.force_n[i]);
    out.append(buf, static_cast<std::size_t>(n));
    if (voltage_fit != nullptr) {
      n = std::snprintf(buf, sizeof buf, "%.9g,", (*voltage_fit)[i]);
      out.append(buf, static_cast<std::size_t>(n));
    }
    n = std::snprintf(buf, sizeof buf, "%.9g,%zu\n", table1[i], i < s.line.size() ? s.line[i] : 0);
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

struct Evaluated {
  const dm::RigSeries* series;
  std::string set;  // "fitted" or "held_out"
  double phi_v;
  dm::FitQuality table1;
  std::string loop_file;
};

int RunIdentify(IdentifyCli& c) {
  // options
  dm::RigCsvOptions& csv = c.csv;
  csv.time_unit = dm::ParseTimeUnit(c.time_unit);
  csv.length_unit = dm::ParseLengthUnit(c.disp_unit);
  csv.force_unit = dm::ParseForceUnit(c.force_unit);
  if (c.constant_voltage_v >= 0.0) csv.constant_voltage_v = c.constant_voltage_v;
  dm::IdentifyOptions& opt = c.identify;
  if (!plant::EnumFromString(c.mode, opt.mode)) {
    throw std::invalid_argument("--mode '" + c.mode + "': expected one of " +
                                plant::EnumChoices<dm::IdentifyMode>());
  }
  opt.refine_lm = !c.no_lm;
  opt.voltage_tolerance_v = csv.voltage_tolerance_v;
  ParseBounds(c.bounds, opt);
  opt.Validate();

  // data
  std::vector<dm::RigSeries> fitted, held_out;
  for (const auto& f : c.data_files) {
    dm::RigSeries s = dm::ReadRigCsv(f, csv);
    if (c.holdout_fraction > 0.0) {
      auto [head, tail] = dm::SplitTail(s, c.holdout_fraction);
      fitted.push_back(std::move(head));
      if (tail.size() > 0) held_out.push_back(std::move(tail));
    } else {
      fitted.push_back(std::move(s));
    }
  }
  for (const auto& f : c.holdout_files) held_out.push_back(dm::ReadRigCsv(f, csv));
  for (const auto& s : fitted) {
    std::cerr << "read " << s.source << ": " << s.size() << " samples";
    if (s.report.skipped_rows > 0) std::cerr << ", " << s.report.skipped_rows << " bad rows skipped";
    std::cerr << "\n";
  }

  // fit
  scenarios::Rng rng(scenarios::DeriveSeed(c.seed, "identify", 0));
  const int report_every = std::max(1, opt.pso.iterations / 5);
  const auto progress = [&](std::string_view stage, const dm::PsoProgress& p) {
    if (p.iteration % report_every != 0 && p.iteration != p.iterations) return;
    std::fprintf(stderr, "[identify] %s: PSO iteration %d/%d, best SSE %.6g N^2\n",
                 std::string(stage).c_str(), p.iteration, p.iterations, p.best_value);
  };
  const dm::IdentificationResult r =
      dm::Identify(fitted, opt, [&rng] { return rng.Uniform01(); }, progress);

  // goodness of fit and loops
  std::map<std::string, std::string> files;
  std::vector<Evaluated> evaluated;
  std::map<std::string, int> stems;
  auto evaluate = [&](const dm::RigSeries& s, const std::string& set) {
    const std::vector<double> model = dm::ModelForce(r.table1, s);
    std::vector<double> per_voltage;
    if (set == "fitted" && r.mode == dm::IdentifyMode::kPerVoltage) {
      for (const auto& v : r.voltages) {
        if (std::find(v.sources.begin(), v.sources.end(), s.source) != v.sources.end()) {
          per_voltage = dm::ModelForce(v.params, s);
        }
      }
    }
    std::string stem = Stem(s.source) + (set == "fitted" ? "" : "_held_out");
    if (stems[stem]++ > 0) stem += "_" + std::to_string(stems[stem]);
    const std::string loop = "loops/" + stem + ".csv";
    files[loop] = LoopCsv(s, model, per_voltage.empty() ? nullptr : &per_voltage);
    evaluated.push_back({&s, set, s.MeanVoltage(), dm::CompareForces(s.force_n, model), loop});
  };
  for (const auto& s : fitted) evaluate(s, "fitted");
  for (const auto& s : held_out) evaluate(s, "held_out");

  // JSON report
  Json j;
  j["schema_version"] = {{"major", 1}, {"minor", 0}};
  j["build"] = BuildInfo();
  j["kind"] = "damper_identification";
  j["mode"] = std::string(plant::EnumToString(r.mode));
  j["seed"] = c.seed;
  j["pso"] = controllers::WriteParams(opt.pso);
  j["levenberg_marquardt"] = opt.refine_lm ? "Eigen unsupported NonLinearOptimization (lmder)" : "off";
  j["voltage_tolerance_v"] = opt.voltage_tolerance_v;
  j["holdout_fraction"] = c.holdout_fraction;
  Json inputs = Json::array();
  for (const auto& s : fitted) inputs.push_back(ImportJson(s));
  j["inputs"] = inputs;
  Json voltages = Json::array();
  for (const auto& v : r.voltages) {
    voltages.push_back({{"voltage_v", v.phi_v},
                        {"sources", v.sources},
                        {"params", ParamsJson(v.params)},
                        {"std_error", ParamsJson(v.std_error)},
                        {"bounds", BoundsJson(v.bounds)},
                        {"fit", StatsJson(v.stats)},
                        {"quality", QualityJson(v.quality)}});
  }
  j["per_voltage"] = voltages;
  if (r.mode == dm::IdentifyMode::kDirect) {
    j["direct"] = {{"nodes_v", r.nodes_v}, {"bounds", BoundsJson(r.direct_bounds)},
                   {"fit", StatsJson(r.direct)}};
  }
  Json curves = Json::object();
  for (const auto& cv : r.curves) {
    curves[std::string(cv.name)] = {{"p2", cv.coeff[2]}, {"p1", cv.coeff[1]}, {"p0", cv.coeff[0]},
                                    {"std_error_p2", cv.std_error[2]},
                                    {"std_error_p1", cv.std_error[1]},
                                    {"std_error_p0", cv.std_error[0]}};
  }
  j["table1"] = {{"degree", r.degree},
                 {"curves", curves},
                 {"lambda1_m_per_s", r.lambda1_m_per_s},
                 {"lambda1_std_error_m_per_s", r.lambda1_std_error},
                 {"f0_n", r.f0_n},
                 {"f0_std_error_n", r.f0_std_error}};
  j["damper"] = controllers::WriteParams(r.table1);
  j["usable_damper"] = r.validation_error.empty();
  if (!r.validation_error.empty()) j["validation_error"] = r.validation_error;
  Json quality = Json::array();
  for (const auto& e : evaluated) {
    quality.push_back({{"file", e.series->source}, {"set", e.set}, {"voltage_v", e.phi_v},
                       {"table1_model", QualityJson(e.table1)}, {"loop_csv", e.loop_file}});
  }
  j["goodness_of_fit"] = quality;
  files["identify.json"] = j.dump(2) + "\n";
  if (r.validation_error.empty()) {
    files["damper.json"] = Json{{"damper", controllers::WriteParams(r.table1)}}.dump(2) + "\n";
  }

  // Markdown report
  std::ostringstream md;
  md << "# seatbench identify\n\n"
     << "Mode `" << plant::EnumToString(r.mode) << "`, PSO swarm " << opt.pso.swarm_size << " x "
     << opt.pso.iterations << " iterations (seed " << c.seed << "), Levenberg-Marquardt "
     << (opt.refine_lm ? "on" : "off") << ". Force model: eq. 7 with its offset f0 (as measured).\n\n";
  if (!fitted.empty() && fitted.front().report.sg_window > 0) {
    const auto& rep = fitted.front().report;
    md << "Velocity and acceleration: Savitzky-Golay, window " << rep.sg_window << " samples ("
       << FormatNum(rep.sg_window_s) << " s), order " << rep.sg_order << "; within 1 % of the exact "
       << "derivative up to " << FormatNum(rep.sg_velocity_band_hz, "%.1f") << " Hz (velocity) and "
       << FormatNum(rep.sg_acceleration_band_hz, "%.1f") << " Hz (acceleration).\n\n";
  }
  md << "| input | samples used | bad rows skipped | voltage V | velocity | acceleration |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& s : fitted) {
    const auto& rep = s.report;
    std::string lines;
    for (const auto l : rep.skipped_lines) {
      lines += lines.empty() ? " (lines " : ", ";
      lines += std::to_string(l);
    }
    if (!lines.empty()) lines += rep.skipped_rows > rep.skipped_lines.size() ? ", ...)" : ")";
    md << "| " << s.source << " | " << s.size() << " | " << rep.skipped_rows << lines << " | "
       << FormatNum(rep.voltage_min_v, "%.3g")
       << (rep.constant_voltage ? "" : " to " + FormatNum(rep.voltage_max_v, "%.3g")) << " | "
       << rep.velocity_source << " | " << rep.acceleration_source << " |\n";
  }
  md << "\n";
  if (r.mode == dm::IdentifyMode::kPerVoltage) {
    md << "## Per-voltage parameters (eq. 26), value ± standard error\n\n| voltage V |";
    for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
      md << " " << dm::TanhVoltageParams::kNames[i] << " " << dm::TanhVoltageParams::kUnits[i] << " |";
    }
    md << " NRMSE | on a bound |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& v : r.voltages) {
      md << "| " << FormatNum(v.phi_v, "%.3g") << " |";
      for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
        md << " " << WithError(v.params[i], v.std_error[i]) << " |";
      }
      std::string bound;
      for (const auto& b : v.stats.at_bound) bound += (bound.empty() ? "" : ", ") + b;
      md << " " << FormatNum(v.quality.nrmse, "%.4f") << " | " << (bound.empty() ? "-" : bound) << " |\n";
    }
    md << "\n";
  } else {
    md << "## Direct fit over a time-varying voltage\n\nNodes (V):";
    for (const double n : r.nodes_v) md << " " << FormatNum(n, "%.3g");
    md << "; SSE " << FormatNum(r.direct.sse) << " N^2 (PSO " << FormatNum(r.direct.pso_sse) << "); LM: "
       << r.direct.lm_note << ".\n\n";
  }
  md << "## Table 1 coefficients (SI), p(phi) = p2 phi^2 + p1 phi + p0\n\n"
     << "| p | p2 | p1 | p0 |\n|---|---|---|---|\n";
  for (const auto& cv : r.curves) {
    md << "| " << cv.name << " | " << WithError(cv.coeff[2], cv.std_error[2]) << " | "
       << WithError(cv.coeff[1], cv.std_error[1]) << " | " << WithError(cv.coeff[0], cv.std_error[0])
       << " |\n";
  }
  md << "\nlambda1 = " << WithError(r.lambda1_m_per_s, r.lambda1_std_error) << " m/s, f0 = "
     << WithError(r.f0_n, r.f0_std_error) << " N, phi_max = " << FormatNum(r.table1.phi_max_v)
     << " V, voltage-curve degree " << r.degree << ".\n\n";
  // identifiability: the relative standard error of each curve at its worst voltage
  md << "Identifiability (largest relative standard error of the curve over [0, phi_max]):";
  for (const auto& cv : r.curves) {
    double worst = 0.0;
    for (int k = 0; k <= 50; ++k) {
      const double phi = r.table1.phi_max_v * k / 50;
      worst = std::max(worst, cv.StdErrorAt(phi) / std::max(std::abs(cv.At(phi)), 1e-300));
    }
    md << " " << cv.name << " " << FormatNum(100.0 * worst, "%.2g") << " %;";
  }
  md << " lambda1 " << FormatNum(100.0 * r.lambda1_std_error / std::max(std::abs(r.lambda1_m_per_s), 1e-300), "%.2g")
     << " %. A curve above a few % is weakly identified by these data.\n\n";
  md << "## Goodness of fit of the Table 1 model\n\n"
     << "| file | set | voltage V | samples | NRMSE | R^2 | max error N |\n|---|---|---|---|---|---|---|\n";
  for (const auto& e : evaluated) {
    md << "| " << e.series->source << " | " << e.set << " | " << FormatNum(e.phi_v, "%.3g") << " | "
       << e.table1.samples << " | " << FormatNum(e.table1.nrmse, "%.4f") << " | " << FormatNum(e.table1.r2, "%.5f")
       << " | " << FormatNum(e.table1.max_abs_error_n, "%.4g") << " |\n";
  }
  md << "\nNRMSE = RMSE / std(measured force); loops (force vs velocity and displacement, measured "
        "and model) in `loops/*.csv`.\n\n";
  if (r.validation_error.empty()) {
    md << "`damper.json` holds the fitted damper: `seatbench run --params damper.json` uses it.\n";
  } else {
    md << "**The fitted coefficients are not a usable damper** (" << r.validation_error
       << "); no damper.json was written.\n";
  }
  files["report.md"] = md.str();
  WriteResultsDir(c.out_dir, files);
  std::cout << md.str();
  std::cerr << "wrote " << c.out_dir << "\n";
  return r.validation_error.empty() ? 0 : 1;
}

}  // namespace

CliCommand AddIdentifyCommand(CLI::App& app) {
  auto c = std::make_shared<IdentifyCli>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Fit the modified tanh MR damper (paper eq. 7, Table 1) to rig data by PSO (eq. 26) and "
      "Levenberg-Marquardt: per-voltage parameters, Table 1 coefficients, goodness of fit, force "
      "loops and damper.json for `seatbench run --params`. Exit 1 when the fitted curves are not a "
      "physical damper, 2 on unusable input.");
  cmd->add_option("data", c->data_files, "rig CSV files (one test voltage each, or a voltage column)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", c->out_dir, "results folder (replaced atomically)")->capture_default_str();
  cmd->add_option("--holdout", c->holdout_files, "rig CSV files used only to check the fit")
      ->check(CLI::ExistingFile);
  cmd->add_option("--holdout-fraction", c->holdout_fraction,
                  "hold out the last fraction of each data file (by time)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  cmd->add_option("--time-col", c->csv.time_col, "time column")->capture_default_str();
  cmd->add_option("--disp-col", c->csv.disp_col, "displacement (stroke) column")->capture_default_str();
  cmd->add_option("--force-col", c->csv.force_col, "force column")->capture_default_str();
  cmd->add_option("--voltage-col", c->csv.voltage_col, "command voltage column")->capture_default_str();
  cmd->add_option("--vel-col", c->csv.vel_col,
                  "velocity column (default: velocity_m_per_s if present, else Savitzky-Golay)");
  cmd->add_option("--acc-col", c->csv.acc_col,
                  "acceleration column (default: acceleration_m_per_s2 if present, else Savitzky-Golay)");
  cmd->add_option("--voltage", c->constant_voltage_v,
                  "voltage of files without a voltage column (V)")
      ->check(CLI::Range(0.0, 24.0));
  cmd->add_option("--time-unit", c->time_unit, "s or ms")->capture_default_str();
  cmd->add_option("--disp-unit", c->disp_unit,
                  "m, cm or mm (also for velocity and acceleration columns, per s and s^2)")
      ->capture_default_str();
  cmd->add_option("--force-unit", c->force_unit, "N or kN")->capture_default_str();
  cmd->add_flag("--skip-bad-rows", c->csv.skip_bad_rows,
                "skip (and count) rows with missing or non-numeric values instead of failing");
  cmd->add_option("--sg-window", c->csv.savitzky_golay.window,
                  "Savitzky-Golay window in samples, odd (0: ~20 ms)")
      ->capture_default_str();
  cmd->add_option("--sg-order", c->csv.savitzky_golay.order, "Savitzky-Golay polynomial order")
      ->capture_default_str();
  cmd->add_option("--voltage-tol", c->csv.voltage_tolerance_v,
                  "a file whose voltage spans at most this is a constant-voltage file (V)")
      ->capture_default_str();
  cmd->add_option("--mode", c->mode, "auto | per_voltage | direct (time-varying voltage)")
      ->capture_default_str();
  cmd->add_option("--swarm", c->identify.pso.swarm_size, "PSO particles")->capture_default_str();
  cmd->add_option("--iterations", c->identify.pso.iterations, "PSO iterations")->capture_default_str();
  cmd->add_option("--seed", c->seed, "seed of the PSO's random numbers")
      ->check(SeedValidator())
      ->capture_default_str();
  cmd->add_flag("--no-lm", c->no_lm, "skip the Levenberg-Marquardt refinement");
  cmd->add_option("--bound", c->bounds,
                  "NAME=LOWER:UPPER overriding a default bound (k_d, c_po, m_f, f_y, lambda1, "
                  "lambda2, f0; LOWER = UPPER fixes it)");
  cmd->add_option("--phi-max", c->identify.phi_max_v,
                  "phi_max_v of the fitted damper (V; default: the highest voltage in the data)");
  return {cmd, [c] { return RunIdentify(*c); }};
}

}  // namespace seatbench::bench
