#include "bench/report/identify_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include "bench/engine/build_info.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/report/residual_figures.hpp"
#include "plant/param_json.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace dm = damper;
using plant::Json;

namespace {

std::string WithError(double v, double se) { return io::FormatWith("%.6g", v) + " ± " + io::FormatWith("%.2g", se); }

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
         {"time_step_min_s", r.time_step_min_s},
         {"time_step_max_s", r.time_step_max_s},
         {"time_jitter_max_s", r.time_jitter_max_s},
         {"voltage_min_v", r.voltage_min_v},
         {"voltage_max_v", r.voltage_max_v},
         {"voltage_p999_v", r.voltage_p999_v},
         {"negative_voltage_samples", r.negative_voltage_samples},
         {"constant_voltage", r.constant_voltage},
         {"excluded_held_samples", r.excluded_clipped_samples}};
  Json held = Json::array();
  for (const auto& run : r.clipped_runs) {
    held.push_back({{"channel", run.channel}, {"kind", run.clipped ? "clipped" : "pinned"},
                    {"value", run.value}, {"samples", run.samples},
                    {"first_line", run.first_line}, {"last_line", run.last_line}});
  }
  j["held_runs"] = held;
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

Json ModelFitJson(const dm::ModelFit& f) {
  Json params = Json::array();
  for (const auto& p : f.table) {
    params.push_back({{"name", p.name},         {"unit", p.unit},
                      {"value", p.value},       {"std_error", p.std_error},
                      {"bounds", {p.bounds.lower, p.bounds.upper}},
                      {"on_bound", p.on_bound}, {"fixed", p.fixed}});
  }
  return {{"model", f.model}, {"offset_n", f.offset_n}, {"parameters", params}, {"fit", StatsJson(f.stats)}};
}

Json DamperFileJson(const dm::ModelFit& f) { return bench::DamperFileJson(f.params); }

// the relative standard error of a fitted value, or why there is none
std::string Identifiability(const dm::FittedParam& p) {
  if (p.fixed) return "fixed";
  if (p.on_bound) return "on a bound";
  if (!std::isfinite(p.std_error)) return "unconstrained";
  if (p.value == 0.0) return "-";
  return io::FormatWith("%.2g", 100.0 * p.std_error / std::abs(p.value)) + " %";
}

// force loops of one file: measured and each model's force
std::string LoopCsv(const dm::RigSeries& s, const std::vector<std::string>& models,
                    const std::vector<std::vector<double>>& forces) {
  std::string out = "time_s,displacement_m,velocity_m_per_s,acceleration_m_per_s2,voltage_v,force_measured_n";
  for (const auto& m : models) out += ",force_" + m + "_n";
  out += ",line\n";
  char buf[256];
  for (std::size_t i = 0; i < s.size(); ++i) {
    int n = std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.6g,%.9g", s.t_s[i], s.x_m[i],
                          s.xd_m_per_s[i], s.xdd_m_per_s2[i], s.phi_v[i], s.force_n[i]);
    out.append(buf, static_cast<std::size_t>(n));
    for (const auto& f : forces) {
      n = std::snprintf(buf, sizeof buf, ",%.9g", f[i]);
      out.append(buf, static_cast<std::size_t>(n));
    }
    n = std::snprintf(buf, sizeof buf, ",%zu\n", i < s.line.size() ? s.line[i] : 0);
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

// a data file's stem as a results file name: characters other than A-Z a-z 0-9 _ . + -
// become '_', at most 80 of them, never hidden
std::string Stem(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '+' && c != '-') c = '_';
  }
  if (stem.size() > 80) stem.resize(80);
  if (stem.empty() || stem.front() == '.') stem.insert(0, "data");
  return stem;
}

constexpr double kLoopFigureS = 0.3;  // a random test's loops blur beyond a few tenths of a second

// the force-velocity and force-displacement loops of the start of a file: measured and each model
std::optional<std::string> LoopFigure(const std::string& loop_csv, const std::vector<std::string>& models,
                                      const dm::RigSeries& s, std::ostream* log) {
  const double t_end = s.t_s.front() + std::min(kLoopFigureS, s.t_s.back() - s.t_s.front());
  std::ostringstream gp;
  gp << FigureStart(FigureFormat::kPng, "loops.png", 1200, 500) << "set datafile separator ','\n"
     << "set key outside right\nset multiplot layout 1,2 title "
     << GnuplotQuote("force loops, " + Stem(s.source) + ", first " + io::FormatWith("%.2g", t_end - s.t_s.front()) + " s")
     << "\n"
     << "set xlabel 'velocity (m/s)'\nset ylabel 'force (N)'\n";
  for (const char* x : {"3", "2"}) {
    if (std::string(x) == "2") gp << "set xlabel 'displacement (m)'\n";
    gp << "plot 'loop.csv' every ::1 using ($1<=" << t_end << "?$" << x
       << ":1/0):6 with lines lw 2 lc rgb '" << kFigureReference << "' title 'measured'";
    for (std::size_t m = 0; m < models.size(); ++m) {
      gp << ", '' every ::1 using ($1<=" << t_end << "?$" << x << ":1/0):" << 7 + m
         << " with lines lw 1 lc rgb '" << kFigurePalette[m % std::size(kFigurePalette)] << "' title "
         << GnuplotQuote(models[m]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const GnuplotResult g = RunGnuplot(GnuplotCommand(), gp.str(), {{"loop.csv", loop_csv}}, {"loops.png"});
  if (!g.ok) {
    if (log != nullptr) *log << "identify: no loop figure (" << g.message << ")\n";
    return std::nullopt;
  }
  return g.outputs.at("loops.png");
}

void InputsTable(std::ostringstream& md, const std::vector<EvaluatedFile>& inputs) {
  md << "| input | set | samples used | rate Hz | bad rows skipped | voltage V | velocity | acceleration |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const EvaluatedFile& e : inputs) {
    const dm::RigSeries& s = *e.series;
    const auto& rep = s.report;
    std::string lines;
    for (const auto l : rep.skipped_lines) {
      lines += lines.empty() ? " (lines " : ", ";
      lines += std::to_string(l);
    }
    if (!lines.empty()) lines += rep.skipped_rows > rep.skipped_lines.size() ? ", ...)" : ")";
    md << "| " << s.source << " | " << e.set << " | " << s.size() << " | "
       << io::FormatWith("%.1f", rep.sample_rate_hz) << " | " << rep.skipped_rows << lines << " | "
       << (rep.constant_voltage ? io::FormatWith("%.3g", rep.voltage_min_v)
                                : io::FormatWith("%.3g", rep.voltage_min_v) + " to " + io::FormatWith("%.3g", rep.voltage_max_v))
       << " | " << rep.velocity_source << " | " << rep.acceleration_source << " |\n";
  }
  md << "\n";
  std::vector<std::string> held;
  for (const EvaluatedFile& e : inputs) {
    for (auto& l : HeldRunLines(*e.series, e.series->report.excluded_clipped_samples > 0)) held.push_back(std::move(l));
  }
  if (!held.empty()) {
    md << "**Held channels** (runs of " << dm::kDefaultClippedMinRun << " or more identical samples):\n\n";
    for (const auto& l : held) md << "- " << l << "\n";
    md << "\n";
  }
}

// the tanh model's own sections: per-voltage parameters or the direct fit, Table 1, and how
// well the data identify each curve
void TanhSections(std::ostringstream& md, const dm::IdentificationResult& r, const dm::IdentifyOptions& opt) {
  std::vector<std::string> at_bound = r.direct.at_bound;
  if (r.mode == dm::IdentifyMode::kPerVoltage) {
    md << "Mode `per_voltage`.\n\n### Per-voltage parameters (eq. 26), value ± standard error\n\n| voltage V |";
    for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
      md << " " << dm::TanhVoltageParams::kNames[i] << " " << dm::TanhVoltageParams::kUnits[i] << " |";
    }
    md << " NRMSE | on a bound |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& v : r.voltages) {
      md << "| " << io::FormatWith("%.3g", v.phi_v) << " |";
      for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
        md << " " << WithError(v.params[i], v.std_error[i]) << " |";
      }
      std::string bound;
      for (const auto& b : v.stats.at_bound) bound += (bound.empty() ? "" : ", ") + b;
      md << " " << io::FormatWith("%.4f", v.quality.nrmse) << " | " << (bound.empty() ? "-" : bound) << " |\n";
      at_bound.insert(at_bound.end(), v.stats.at_bound.begin(), v.stats.at_bound.end());
    }
    md << "\n";
  } else {
    md << "Mode `direct`: curves in Bernstein form on [0, " << io::FormatWith("%.3g", r.table1.phi_max_v)
       << "] V (points";
    for (const double n : r.nodes_v) md << " " << io::FormatWith("%.3g", n);
    md << " V), so the bounds hold over the whole range; SSE " << io::FormatWith("%.6g", r.direct.sse) << " N^2 (PSO "
       << io::FormatWith("%.6g", r.direct.pso_sse) << "); LM: " << r.direct.lm_note << ".";
    if (!r.direct.at_bound.empty()) {
      std::string bound;
      for (const auto& b : r.direct.at_bound) bound += (bound.empty() ? "" : ", ") + b;
      md << " On a bound: " << bound << ".";
    }
    md << "\n\n";
  }
  md << "### Table 1 coefficients (SI), p(u) = p2 u^2 + p1 u + p0\n\n"
     << "| p | p2 | p1 | p0 | identifiability |\n|---|---|---|---|---|\n";
  // identifiability: the relative standard error of each curve at its worst voltage
  for (const auto& cv : r.curves) {
    double worst = 0.0;
    for (int k = 0; k <= 50; ++k) {
      const double phi = r.table1.phi_max_v * k / 50;
      worst = std::max(worst, cv.StdErrorAt(phi) / std::max(std::abs(cv.At(phi)), 1e-300));
    }
    const std::string ident = dm::OnBound(cv.name, at_bound) ? "on a bound (no standard error)"
                              : std::isfinite(worst)      ? io::FormatWith("%.2g", 100.0 * worst) + " %"
                                                          : "unconstrained";
    md << "| " << cv.name << " | " << WithError(cv.coeff[2], cv.std_error[2]) << " | "
       << WithError(cv.coeff[1], cv.std_error[1]) << " | " << WithError(cv.coeff[0], cv.std_error[0])
       << " | " << ident << " |\n";
  }
  const auto relative = [&](std::string_view name, double v, double se) {
    if (dm::OnBound(name, at_bound)) return std::string("on a bound");
    if (!std::isfinite(se)) return std::string("unconstrained");
    return io::FormatWith("%.2g", 100.0 * se / std::max(std::abs(v), 1e-300)) + " %";
  };
  md << "\nlambda1 = " << WithError(r.lambda1_m_per_s, r.lambda1_std_error) << " m/s ("
     << relative("lambda1", r.lambda1_m_per_s, r.lambda1_std_error) << "), f0 = "
     << WithError(r.f0_n, r.f0_std_error) << " N";
  if (r.lag) {
    md << ", eta = " << WithError(r.eta_per_s, r.eta_std_error) << " 1/s (time constant "
       << io::FormatWith("%.3g", 1e3 / r.eta_per_s) << " ms; " << relative("eta", r.eta_per_s, r.eta_std_error) << ")";
  } else if (r.mode == dm::IdentifyMode::kDirect) {
    md << ", no command lag" << (opt.lag ? "" : " (--no-lag)");
  }
  md << ", phi_max = " << io::FormatWith("%.6g", r.table1.phi_max_v) << " V, voltage-curve degree " << r.degree
     << ". Identifiability: the largest relative standard error over [0, phi_max]; above a few % the "
        "data identify it weakly.\n\n";
}

}  // namespace

Json DamperFileJson(const dm::DamperModelParams& params) {
  if (const auto* tanh = std::get_if<dm::MrDamperParams>(&params)) {
    return {{"damper", plant::WriteParams(*tanh)}};
  }
  Json values = std::visit([](const auto& p) { return plant::WriteParams(p); }, params);
  // the registry's model (a variant's fit, bouc_wen_n, is a bouc_wen damper)
  return {{"plant_damper", {{"model", std::string(dm::ModelName(params))}, {"params", values}}}};
}

IdentifyReport RenderIdentify(const IdentifyStudy& s, const IdentifyRequest& r, std::ostream* gnuplot_log) {
  IdentifyReport out;
  const bool by_held_out = s.by_held_out();
  const dm::ModelFit& chosen = s.chosen();
  const bool usable = s.usable();
  // force loops per file, each under a name no other loop file has (two inputs may share a stem)
  std::vector<std::string> names;
  names.reserve(s.fits.size());
  for (const auto& f : s.fits) names.push_back(f.model);
  std::vector<std::string> loop_files;
  for (const EvaluatedFile& e : s.evaluated) {
    const std::string base = "loops/" + Stem(e.series->source) + (e.set == "fitted" ? "" : "_held_out");
    std::string file = base + ".csv";
    for (int n = 2; out.files.count(file) > 0; ++n) file = base + "_" + std::to_string(n) + ".csv";
    out.files[file] = LoopCsv(*e.series, names, e.forces);
    loop_files.push_back(file);
  }
  std::optional<std::string> figure;
  if (!s.evaluated.empty()) {
    // the last file: a held-out one when there are any
    figure = LoopFigure(out.files[loop_files.back()], names, *s.evaluated.back().series, gnuplot_log);
    if (figure) out.files["loops.png"] = *figure;
  }

  // JSON report
  Json j;
  j["schema_version"] = {{"major", 1}, {"minor", 1}};
  j["build"] = BuildInfo();
  j["kind"] = "damper_identification";
  j["seed"] = r.seed;
  j["pso"] = plant::WriteParams(r.options.pso);
  j["levenberg_marquardt"] = r.options.refine_lm ? "Eigen unsupported NonLinearOptimization (lmder)" : "off";
  j["voltage_tolerance_v"] = r.options.voltage_tolerance_v;
  j["negative_command"] = std::string(plant::EnumToString(r.options.negative_command));
  j["lag"] = r.options.lag;
  j["holdout_fraction"] = r.holdout_fraction;
  j["holdout"] = {{"scheme", std::string(SchemeName(s.scheme))}, {"text", SchemeText(r)}, {"kfold", r.kfold}};
  Json folds_json = Json::array();
  for (const auto& fold : s.folds) {
    Json per = Json::object();
    for (std::size_t m = 0; m < s.fits.size(); ++m) per[s.fits[m].model] = fold.quality[m].nrmse;
    folds_json.push_back({{"block", fold.source}, {"nrmse", per}});
  }
  j["holdout"]["folds"] = folds_json;
  Json inputs_json = Json::array();
  for (const EvaluatedFile& e : s.evaluated) {
    Json in = ImportJson(*e.series);
    in["set"] = e.set;
    inputs_json.push_back(in);
  }
  j["inputs"] = inputs_json;
  Json models_json = Json::array();
  for (const auto& f : s.fits) models_json.push_back(ModelFitJson(f));
  j["models"] = models_json;
  if (s.tanh) {
    const dm::IdentificationResult& t1 = *s.tanh;
    Json t;
    t["mode"] = std::string(plant::EnumToString(t1.mode));
    Json voltages = Json::array();
    for (const auto& v : t1.voltages) {
      voltages.push_back({{"voltage_v", v.phi_v},
                          {"sources", v.sources},
                          {"params", ParamsJson(v.params)},
                          {"std_error", ParamsJson(v.std_error)},
                          {"bounds", BoundsJson(v.bounds)},
                          {"fit", StatsJson(v.stats)},
                          {"quality", QualityJson(v.quality)}});
    }
    t["per_voltage"] = voltages;
    if (t1.mode == dm::IdentifyMode::kDirect) {
      t["direct"] = {{"bernstein_points_v", t1.nodes_v}, {"bounds", BoundsJson(t1.direct_bounds)},
                     {"fit", StatsJson(t1.direct)}};
    }
    Json curves = Json::object();
    for (const auto& cv : t1.curves) {
      curves[std::string(cv.name)] = {{"p2", cv.coeff[2]}, {"p1", cv.coeff[1]}, {"p0", cv.coeff[0]},
                                      {"std_error_p2", cv.std_error[2]},
                                      {"std_error_p1", cv.std_error[1]},
                                      {"std_error_p0", cv.std_error[0]}};
    }
    t["table1"] = {{"degree", t1.degree},
                   {"curves", curves},
                   {"lambda1_m_per_s", t1.lambda1_m_per_s},
                   {"lambda1_std_error_m_per_s", t1.lambda1_std_error},
                   {"f0_n", t1.f0_n},
                   {"f0_std_error_n", t1.f0_std_error},
                   {"eta_per_s", t1.eta_per_s},
                   {"eta_std_error_per_s", t1.eta_std_error}};
    j["tanh"] = t;
  }
  Json rank_json = Json::array();
  for (const auto& rk : s.ranking) {
    rank_json.push_back({{"model", s.fits[rk.model].model},
                         {"free_params", rk.free_params},
                         {"fitted_nrmse", rk.fitted_nrmse},
                         {"held_out_nrmse", by_held_out ? Json(rk.held_out_nrmse) : Json()},
                         {"aic", rk.aic},
                         {"usable_damper", s.fits[rk.model].validation_error.empty()},
                         {"validation_error", s.fits[rk.model].validation_error}});
  }
  j["ranking"] = {{"by", by_held_out ? "held_out_nrmse" : "aic"}, {"models", rank_json}};
  j["chosen"] = chosen.model;
  j["damper"] = DamperFileJson(chosen);
  j["usable_damper"] = usable;
  Json quality = Json::array();
  for (std::size_t k = 0; k < s.evaluated.size(); ++k) {
    const EvaluatedFile& e = s.evaluated[k];
    Json per = Json::object();
    for (std::size_t m = 0; m < s.fits.size(); ++m) per[s.fits[m].model] = QualityJson(e.quality[m]);
    quality.push_back({{"file", e.series->source}, {"set", e.set}, {"models", per}, {"loop_csv", loop_files[k]}});
  }
  j["goodness_of_fit"] = quality;
  out.files["identify.json"] = j.dump(2) + "\n";
  if (usable) out.files["damper.json"] = DamperFileJson(chosen).dump(2) + "\n";

  // Markdown report
  std::ostringstream md;
  md << "# seatbench identify\n\n"
     << "Models " << r.model << ", PSO swarm " << r.options.pso.swarm_size << " x " << r.options.pso.iterations
     << " iterations (seed " << r.seed << "), Levenberg-Marquardt " << (r.options.refine_lm ? "on" : "off")
     << ", command lag " << (r.options.lag ? "fitted" : "off") << ", commands below 0 V "
     << (r.options.negative_command == dm::NegativeCommand::kClamp ? "clamped to 0 V" : "taken as |phi|")
     << ". Forces as measured (offsets included).\n\n";
  if (!s.fitted.empty() && s.fitted.front().report.sg_window > 0) {
    const auto& rep = s.fitted.front().report;
    md << "Velocity and acceleration: Savitzky-Golay, window " << rep.sg_window << " samples ("
       << io::FormatWith("%.6g", rep.sg_window_s) << " s), order " << rep.sg_order << "; within 1 % of the exact "
       << "derivative up to " << io::FormatWith("%.1f", rep.sg_velocity_band_hz) << " Hz (velocity) and "
       << io::FormatWith("%.1f", rep.sg_acceleration_band_hz) << " Hz (acceleration).\n\n";
  }
  InputsTable(md, s.evaluated);
  md << "## Models, best first (by " << (by_held_out ? "held-out NRMSE" : "AIC on the fitted data") << ")\n\n"
     << "Held out: " << SchemeText(r) << ".\n\n"
     << "| model | free parameters | NRMSE fitted | NRMSE held out | AIC | on a bound | usable damper | fit s |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& rk : s.ranking) {
    const dm::ModelFit& f = s.fits[rk.model];
    std::string bound;
    for (const auto& b : f.stats.at_bound) bound += (bound.empty() ? "" : ", ") + b;
    md << "| " << (&f == &chosen ? "**" + f.model + "**" : f.model) << " | " << rk.free_params << " | "
       << io::FormatWith("%.4f", rk.fitted_nrmse) << " | "
       << (by_held_out ? io::FormatWith("%.4f", rk.held_out_nrmse) : "-") << " | " << io::FormatWith("%.6g", rk.aic)
       << " | " << (bound.empty() ? "-" : bound) << " | "
       << (f.validation_error.empty() ? "yes" : "no: " + f.validation_error) << " | "
       << io::FormatWith("%.1f", s.fit_seconds[rk.model]) << " |\n";
  }
  md << "\nNRMSE = RMSE / std(measured force); AIC = n ln(SSE/n) + 2k.\n\n";
  for (const auto& f : s.fits) {
    md << "## " << f.model << "\n\n";
    if (f.model == "tanh" && s.tanh) {
      TanhSections(md, *s.tanh, r.options);
    } else {
      md << "| parameter | value ± standard error | unit | identifiability | bounds |\n|---|---|---|---|---|\n";
      for (const auto& p : f.table) {
        md << "| " << p.name << " | " << WithError(p.value, p.std_error) << " | " << p.unit << " | "
           << Identifiability(p) << " | "
           << (p.fixed ? "fixed" : "[" + io::FormatWith("%.3g", p.bounds.lower) + ", " + io::FormatWith("%.3g", p.bounds.upper) + "]")
           << " |\n";
      }
      md << "\nForce offset " << io::FormatWith("%.4g", f.offset_n)
         << " N (the rig's; not part of the plant damper). SSE " << io::FormatWith("%.6g", f.stats.sse) << " N^2 (PSO "
         << io::FormatWith("%.6g", f.stats.pso_sse) << "); LM: " << f.stats.lm_note << ".\n\n";
    }
  }
  md << "## Goodness of fit per file (NRMSE)\n\n| file | set | samples |";
  for (const auto& f : s.fits) md << " " << f.model << " |";
  md << "\n|---|---|---|";
  for (std::size_t m = 0; m < s.fits.size(); ++m) md << "---|";
  md << "\n";
  for (const auto& e : s.evaluated) {
    md << "| " << e.series->source << " | " << e.set << " | " << e.series->size() << " |";
    for (const auto& q : e.quality) md << " " << io::FormatWith("%.4f", q.nrmse) << " |";
    md << "\n";
  }
  md << "\nForce loops (measured and every model) in `loops/*.csv`"
     << (figure ? "; `loops.png` shows the first 0.3 s of the last file." : ".") << "\n\n";
  const ResidualFigures residuals = RenderResidualFigures(s, gnuplot_log);
  out.files.insert(residuals.files.begin(), residuals.files.end());
  md << residuals.markdown;
  if (usable) {
    md << "`damper.json` holds the " << chosen.model << " fit's " << damper::ModelName(chosen.params)
       << " damper: `seatbench run --params damper.json` uses it"
       << (chosen.model == "tanh" ? " in the plant and in the control model.\n"
                                  : " in the plant (the control model keeps its own tanh damper).\n");
  } else {
    md << "**No fitted model is a usable damper** (" << chosen.model << ": " << chosen.validation_error
       << "); no damper.json was written.\n";
  }
  out.markdown = md.str();
  out.files["report.md"] = out.markdown;
  return out;
}

}  // namespace seatbench::bench
