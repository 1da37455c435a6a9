// seatbench identify: the MR damper's Table 1 model fitted to rig data (SPEC §3.4, paper
// eq. 26): per-voltage parameters, the Table 1 coefficients, goodness of fit on fitted and
// held-out data, force loops for plotting and a parameter file for `seatbench run --params`.
#include <cstdio>
#include <thread>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <variant>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/engine/build_info.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/report/gnuplot.hpp"
#include "controllers/param_json.hpp"
#include "damper/identification.hpp"
#include "damper/model_fit.hpp"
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
  std::string model = "tanh";
  std::string negative = "clamp";
  bool no_lag = false;
  int jobs = 1;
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

// the registry's JSON of a fitted damper: what `seatbench run --params` reads. tanh is the
// model damper (the plant's and the control model's); another model is the plant damper only.
Json DamperFileJson(const dm::ModelFit& f) {
  if (const auto* tanh = std::get_if<dm::MrDamperParams>(&f.params)) {
    return {{"damper", controllers::WriteParams(*tanh)}};
  }
  Json params = std::visit([](const auto& p) { return controllers::WriteParams(p); }, f.params);
  return {{"plant_damper", {{"model", f.model}, {"params", params}}}};
}

// the relative standard error of a fitted value, or why there is none
std::string Identifiability(const dm::FittedParam& p) {
  if (p.fixed) return "fixed";
  if (p.on_bound) return "on a bound";
  if (!std::isfinite(p.std_error)) return "unconstrained";
  if (p.value == 0.0) return "-";
  return FormatNum(100.0 * p.std_error / std::abs(p.value), "%.2g") + " %";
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

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// one model's goodness of fit on one file
struct Evaluated {
  const dm::RigSeries* series;
  std::string set;  // "fitted" or "held_out"
  std::vector<dm::FitQuality> quality;  // per model
  std::string loop_file;
};

// one model's figures for the ranking
struct Ranked {
  std::size_t model;  // index into the fits
  double fitted_nrmse, held_out_nrmse, aic;
  std::size_t free_params;
};

constexpr double kLoopFigureS = 0.3;  // a random test's loops blur beyond a few tenths of a second

// the force-velocity and force-displacement loops of the start of a file: measured and each model
std::optional<std::string> LoopFigure(const std::string& loop_csv, const std::vector<std::string>& models,
                                      const dm::RigSeries& s) {
  const double t_end = s.t_s.front() + std::min(kLoopFigureS, s.t_s.back() - s.t_s.front());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1200,500 font ',10'\nset output 'loops.png'\n"
     << "set datafile separator ','\n"
     << "set key outside right\nset grid\nset multiplot layout 1,2 title 'force loops, " << Stem(s.source)
     << ", first " << FormatNum(t_end - s.t_s.front(), "%.2g") << " s'\n"
     << "set xlabel 'velocity (m/s)'\nset ylabel 'force (N)'\n";
  for (const char* x : {"3", "2"}) {
    if (std::string(x) == "2") gp << "set xlabel 'displacement (m)'\n";
    gp << "plot 'loop.csv' every ::1 using ($1<=" << t_end << "?$" << x
       << ":1/0):6 with lines lw 2 lc rgb '#000000' title 'measured'";
    const char* colours[] = {"#d95f02", "#1b9e77", "#7570b3"};
    for (std::size_t m = 0; m < models.size(); ++m) {
      gp << ", '' every ::1 using ($1<=" << t_end << "?$" << x << ":1/0):" << 7 + m
         << " with lines lw 1 lc rgb '" << colours[m % 3] << "' title '" << models[m] << "'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const GnuplotResult g = RunGnuplot(GnuplotCommand(), gp.str(), {{"loop.csv", loop_csv}}, {"loops.png"});
  if (!g.ok) {
    std::cerr << "identify: no loop figure (" << g.message << ")\n";
    return std::nullopt;
  }
  return g.outputs.at("loops.png");
}

// one line per held run of a file: what, where, and what --exclude-clipped does
std::vector<std::string> HeldRunLines(const dm::RigSeries& s, bool excluded) {
  std::vector<std::string> lines;
  for (const auto& run : s.report.clipped_runs) {
    lines.push_back(s.source + ": " + run.channel + " held at " + FormatNum(run.value, "%.6g") + " for " +
                    std::to_string(run.samples) + " samples (lines " + std::to_string(run.first_line) + "-" +
                    std::to_string(run.last_line) + "), " +
                    (run.clipped ? "clipped at the channel's extreme" : "pinned inside its range") + "; " +
                    (excluded ? "excluded (--exclude-clipped)" : "kept: --exclude-clipped drops it"));
  }
  return lines;
}

void InputsTable(std::ostringstream& md, const std::vector<const dm::RigSeries*>& inputs,
                 const std::vector<std::string>& sets) {
  md << "| input | set | samples used | rate Hz | bad rows skipped | voltage V | velocity | acceleration |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const dm::RigSeries& s = *inputs[k];
    const auto& rep = s.report;
    std::string lines;
    for (const auto l : rep.skipped_lines) {
      lines += lines.empty() ? " (lines " : ", ";
      lines += std::to_string(l);
    }
    if (!lines.empty()) lines += rep.skipped_rows > rep.skipped_lines.size() ? ", ...)" : ")";
    md << "| " << s.source << " | " << sets[k] << " | " << s.size() << " | "
       << FormatNum(rep.sample_rate_hz, "%.1f") << " | " << rep.skipped_rows << lines << " | "
       << (rep.constant_voltage ? FormatNum(rep.voltage_min_v, "%.3g")
                                : FormatNum(rep.voltage_min_v, "%.3g") + " to " + FormatNum(rep.voltage_max_v, "%.3g"))
       << " | " << rep.velocity_source << " | " << rep.acceleration_source << " |\n";
  }
  md << "\n";
  std::vector<std::string> held;
  for (const auto* s : inputs) {
    for (auto& l : HeldRunLines(*s, s->report.excluded_clipped_samples > 0)) held.push_back(std::move(l));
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
      md << "| " << FormatNum(v.phi_v, "%.3g") << " |";
      for (std::size_t i = 0; i < dm::TanhVoltageParams::kCount; ++i) {
        md << " " << WithError(v.params[i], v.std_error[i]) << " |";
      }
      std::string bound;
      for (const auto& b : v.stats.at_bound) bound += (bound.empty() ? "" : ", ") + b;
      md << " " << FormatNum(v.quality.nrmse, "%.4f") << " | " << (bound.empty() ? "-" : bound) << " |\n";
      at_bound.insert(at_bound.end(), v.stats.at_bound.begin(), v.stats.at_bound.end());
    }
    md << "\n";
  } else {
    md << "Mode `direct`: curves in Bernstein form on [0, " << FormatNum(r.table1.phi_max_v, "%.3g")
       << "] V (points";
    for (const double n : r.nodes_v) md << " " << FormatNum(n, "%.3g");
    md << " V), so the bounds hold over the whole range; SSE " << FormatNum(r.direct.sse) << " N^2 (PSO "
       << FormatNum(r.direct.pso_sse) << "); LM: " << r.direct.lm_note << ".";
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
                              : std::isfinite(worst)      ? FormatNum(100.0 * worst, "%.2g") + " %"
                                                          : "unconstrained";
    md << "| " << cv.name << " | " << WithError(cv.coeff[2], cv.std_error[2]) << " | "
       << WithError(cv.coeff[1], cv.std_error[1]) << " | " << WithError(cv.coeff[0], cv.std_error[0])
       << " | " << ident << " |\n";
  }
  const auto relative = [&](std::string_view name, double v, double se) {
    if (dm::OnBound(name, at_bound)) return std::string("on a bound");
    if (!std::isfinite(se)) return std::string("unconstrained");
    return FormatNum(100.0 * se / std::max(std::abs(v), 1e-300), "%.2g") + " %";
  };
  md << "\nlambda1 = " << WithError(r.lambda1_m_per_s, r.lambda1_std_error) << " m/s ("
     << relative("lambda1", r.lambda1_m_per_s, r.lambda1_std_error) << "), f0 = "
     << WithError(r.f0_n, r.f0_std_error) << " N";
  if (r.lag) {
    md << ", eta = " << WithError(r.eta_per_s, r.eta_std_error) << " 1/s (time constant "
       << FormatNum(1e3 / r.eta_per_s, "%.3g") << " ms; " << relative("eta", r.eta_per_s, r.eta_std_error) << ")";
  } else if (r.mode == dm::IdentifyMode::kDirect) {
    md << ", no command lag" << (opt.lag ? "" : " (--no-lag)");
  }
  md << ", phi_max = " << FormatNum(r.table1.phi_max_v) << " V, voltage-curve degree " << r.degree
     << ". Identifiability: the largest relative standard error over [0, phi_max]; above a few % the "
        "data identify it weakly.\n\n";
}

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
  if (!plant::EnumFromString(c.negative, opt.negative_command)) {
    throw std::invalid_argument("--negative-command '" + c.negative + "': expected one of " +
                                plant::EnumChoices<dm::NegativeCommand>());
  }
  std::vector<std::string> models;
  if (c.model == "all") {
    models = {"tanh", "bouc_wen", "bingham"};
  } else if (c.model == "tanh" || c.model == "bouc_wen" || c.model == "bingham") {
    models = {c.model};
  } else {
    throw std::invalid_argument("--model '" + c.model + "': expected tanh, bouc_wen, bingham or all");
  }
  opt.refine_lm = !c.no_lm;
  opt.lag = !c.no_lag;
  opt.voltage_tolerance_v = csv.voltage_tolerance_v;
  opt.map = [jobs = c.jobs](std::size_t n, const std::function<void(std::size_t)>& fn) {
    ParallelFor(n, jobs, fn);
  };
  ParseBounds(c.bounds, opt);
  opt.Validate();
  if (!c.out_dir.empty()) CheckResultsDirReplaceable(c.out_dir);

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
  std::vector<const dm::RigSeries*> inputs;
  std::vector<std::string> sets;
  for (const auto& s : fitted) inputs.push_back(&s), sets.emplace_back("fitted");
  for (const auto& s : held_out) inputs.push_back(&s), sets.emplace_back("held_out");
  for (const auto* s : inputs) {
    std::cerr << "read " << s->source << ": " << s->size() << " samples at "
              << FormatNum(s->report.sample_rate_hz, "%.1f") << " Hz";
    if (s->report.skipped_rows > 0) std::cerr << ", " << s->report.skipped_rows << " bad rows skipped";
    std::cerr << "\n";
    for (const std::string& w : HeldRunLines(*s, csv.exclude_clipped)) std::cerr << "warning: " << w << "\n";
  }

  // fits, one after another (each spreads its swarm over --jobs)
  const int report_every = std::max(1, opt.pso.iterations / 5);
  const auto progress = [&](std::string_view stage, const dm::PsoProgress& p) {
    if (p.iteration % report_every != 0 && p.iteration != p.iterations) return;
    std::fprintf(stderr, "[identify] %s: PSO iteration %d/%d, best SSE %.6g N^2\n",
                 std::string(stage).c_str(), p.iteration, p.iterations, p.best_value);
  };
  std::optional<dm::IdentificationResult> tanh;
  std::vector<dm::ModelFit> fits;
  for (const auto& m : models) {
    scenarios::Rng rng(scenarios::DeriveSeed(c.seed, "identify", m == "tanh" ? 0 : (m == "bouc_wen" ? 1 : 2)));
    const dm::Uniform01Fn uniform = [&rng] { return rng.Uniform01(); };
    if (m == "tanh") {
      tanh = dm::Identify(fitted, opt, uniform, progress);
      fits.push_back(dm::TanhModelFit(*tanh, opt.negative_command));
    } else if (m == "bouc_wen") {
      fits.push_back(dm::FitBoucWen(fitted, opt, uniform, progress));
    } else {
      fits.push_back(dm::FitBingham(fitted, opt, uniform, progress));
    }
  }

  // goodness of fit and loops
  std::map<std::string, std::string> files;
  std::vector<Evaluated> evaluated;
  std::map<std::string, int> stems;
  std::vector<std::string> names;
  names.reserve(fits.size());
  for (const auto& f : fits) names.push_back(f.model);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const dm::RigSeries& s = *inputs[k];
    std::vector<std::vector<double>> forces;
    Evaluated e{&s, sets[k], {}, {}};
    for (const auto& f : fits) {
      forces.push_back(dm::PredictForce(f, s));
      e.quality.push_back(dm::CompareForces(s.force_n, forces.back()));
    }
    std::string stem = Stem(s.source) + (sets[k] == "fitted" ? "" : "_held_out");
    if (stems[stem]++ > 0) stem += "_" + std::to_string(stems[stem]);
    e.loop_file = "loops/" + stem + ".csv";
    files[e.loop_file] = LoopCsv(s, names, forces);
    evaluated.push_back(std::move(e));
  }
  // ranking: held-out NRMSE when there are held-out data, else AIC on the fitted data;
  // an unusable damper ranks last
  std::vector<Ranked> ranking;
  for (std::size_t m = 0; m < fits.size(); ++m) {
    double fit_sse = 0.0, fit_sst = 0.0, out_sse = 0.0, out_sst = 0.0;
    std::size_t n_fit = 0;
    for (const auto& e : evaluated) {
      const auto& q = e.quality[m];
      const double sse = q.rmse_n * q.rmse_n * static_cast<double>(q.samples);
      const double sst = q.nrmse > 0.0 ? sse / (q.nrmse * q.nrmse) : 0.0;
      if (e.set == "fitted") {
        fit_sse += sse, fit_sst += sst, n_fit += q.samples;
      } else {
        out_sse += sse, out_sst += sst;
      }
    }
    const auto k = fits[m].stats.free_params;
    ranking.push_back({m, std::sqrt(fit_sse / fit_sst),
                       out_sst > 0.0 ? std::sqrt(out_sse / out_sst) : std::nan(""),
                       dm::Aic(fit_sse, n_fit, k), k});
  }
  const bool by_held_out = !held_out.empty();
  std::stable_sort(ranking.begin(), ranking.end(), [&](const Ranked& a, const Ranked& b) {
    const bool ua = fits[a.model].validation_error.empty(), ub = fits[b.model].validation_error.empty();
    if (ua != ub) return ua;
    return by_held_out ? a.held_out_nrmse < b.held_out_nrmse : a.aic < b.aic;
  });
  const dm::ModelFit& chosen = fits[ranking.front().model];
  const bool usable = chosen.validation_error.empty();
  std::optional<std::string> figure;
  if (!evaluated.empty()) {
    const Evaluated& shown = evaluated.back();  // held-out when there are any
    figure = LoopFigure(files[shown.loop_file], names, *shown.series);
    if (figure) files["loops.png"] = *figure;
  }

  // JSON report
  Json j;
  j["schema_version"] = {{"major", 1}, {"minor", 1}};
  j["build"] = BuildInfo();
  j["kind"] = "damper_identification";
  j["seed"] = c.seed;
  j["pso"] = controllers::WriteParams(opt.pso);
  j["levenberg_marquardt"] = opt.refine_lm ? "Eigen unsupported NonLinearOptimization (lmder)" : "off";
  j["voltage_tolerance_v"] = opt.voltage_tolerance_v;
  j["negative_command"] = std::string(plant::EnumToString(opt.negative_command));
  j["lag"] = opt.lag;
  j["holdout_fraction"] = c.holdout_fraction;
  Json inputs_json = Json::array();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    Json in = ImportJson(*inputs[k]);
    in["set"] = sets[k];
    inputs_json.push_back(in);
  }
  j["inputs"] = inputs_json;
  Json models_json = Json::array();
  for (const auto& f : fits) models_json.push_back(ModelFitJson(f));
  j["models"] = models_json;
  if (tanh) {
    const dm::IdentificationResult& r = *tanh;
    Json t;
    t["mode"] = std::string(plant::EnumToString(r.mode));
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
    t["per_voltage"] = voltages;
    if (r.mode == dm::IdentifyMode::kDirect) {
      t["direct"] = {{"bernstein_points_v", r.nodes_v}, {"bounds", BoundsJson(r.direct_bounds)},
                     {"fit", StatsJson(r.direct)}};
    }
    Json curves = Json::object();
    for (const auto& cv : r.curves) {
      curves[std::string(cv.name)] = {{"p2", cv.coeff[2]}, {"p1", cv.coeff[1]}, {"p0", cv.coeff[0]},
                                      {"std_error_p2", cv.std_error[2]},
                                      {"std_error_p1", cv.std_error[1]},
                                      {"std_error_p0", cv.std_error[0]}};
    }
    t["table1"] = {{"degree", r.degree},
                   {"curves", curves},
                   {"lambda1_m_per_s", r.lambda1_m_per_s},
                   {"lambda1_std_error_m_per_s", r.lambda1_std_error},
                   {"f0_n", r.f0_n},
                   {"f0_std_error_n", r.f0_std_error},
                   {"eta_per_s", r.eta_per_s},
                   {"eta_std_error_per_s", r.eta_std_error}};
    j["tanh"] = t;
  }
  Json rank_json = Json::array();
  for (const auto& rk : ranking) {
    rank_json.push_back({{"model", fits[rk.model].model},
                         {"free_params", rk.free_params},
                         {"fitted_nrmse", rk.fitted_nrmse},
                         {"held_out_nrmse", by_held_out ? Json(rk.held_out_nrmse) : Json()},
                         {"aic", rk.aic},
                         {"usable_damper", fits[rk.model].validation_error.empty()},
                         {"validation_error", fits[rk.model].validation_error}});
  }
  j["ranking"] = {{"by", by_held_out ? "held_out_nrmse" : "aic"}, {"models", rank_json}};
  j["chosen"] = chosen.model;
  j["damper"] = DamperFileJson(chosen);
  j["usable_damper"] = usable;
  Json quality = Json::array();
  for (const auto& e : evaluated) {
    Json per = Json::object();
    for (std::size_t m = 0; m < fits.size(); ++m) per[fits[m].model] = QualityJson(e.quality[m]);
    quality.push_back({{"file", e.series->source}, {"set", e.set}, {"models", per}, {"loop_csv", e.loop_file}});
  }
  j["goodness_of_fit"] = quality;
  files["identify.json"] = j.dump(2) + "\n";
  if (usable) files["damper.json"] = DamperFileJson(chosen).dump(2) + "\n";

  // Markdown report
  std::ostringstream md;
  md << "# seatbench identify\n\n"
     << "Models " << c.model << ", PSO swarm " << opt.pso.swarm_size << " x " << opt.pso.iterations
     << " iterations (seed " << c.seed << "), Levenberg-Marquardt " << (opt.refine_lm ? "on" : "off")
     << ", command lag " << (opt.lag ? "fitted" : "off") << ", commands below 0 V "
     << (opt.negative_command == dm::NegativeCommand::kClamp ? "clamped to 0 V" : "taken as |phi|")
     << ". Forces as measured (offsets included).\n\n";
  if (!fitted.empty() && fitted.front().report.sg_window > 0) {
    const auto& rep = fitted.front().report;
    md << "Velocity and acceleration: Savitzky-Golay, window " << rep.sg_window << " samples ("
       << FormatNum(rep.sg_window_s) << " s), order " << rep.sg_order << "; within 1 % of the exact "
       << "derivative up to " << FormatNum(rep.sg_velocity_band_hz, "%.1f") << " Hz (velocity) and "
       << FormatNum(rep.sg_acceleration_band_hz, "%.1f") << " Hz (acceleration).\n\n";
  }
  InputsTable(md, inputs, sets);
  md << "## Models, best first (by " << (by_held_out ? "held-out NRMSE" : "AIC on the fitted data") << ")\n\n"
     << "| model | free parameters | NRMSE fitted | NRMSE held out | AIC | on a bound | usable damper |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& rk : ranking) {
    const dm::ModelFit& f = fits[rk.model];
    std::string bound;
    for (const auto& b : f.stats.at_bound) bound += (bound.empty() ? "" : ", ") + b;
    md << "| " << (&f == &chosen ? "**" + f.model + "**" : f.model) << " | " << rk.free_params << " | "
       << FormatNum(rk.fitted_nrmse, "%.4f") << " | "
       << (by_held_out ? FormatNum(rk.held_out_nrmse, "%.4f") : "-") << " | " << FormatNum(rk.aic, "%.6g")
       << " | " << (bound.empty() ? "-" : bound) << " | "
       << (f.validation_error.empty() ? "yes" : "no: " + f.validation_error) << " |\n";
  }
  md << "\nNRMSE = RMSE / std(measured force); AIC = n ln(SSE/n) + 2k.\n\n";
  for (const auto& f : fits) {
    md << "## " << f.model << "\n\n";
    if (f.model == "tanh" && tanh) {
      TanhSections(md, *tanh, opt);
    } else {
      md << "| parameter | value ± standard error | unit | identifiability | bounds |\n|---|---|---|---|---|\n";
      for (const auto& p : f.table) {
        md << "| " << p.name << " | " << WithError(p.value, p.std_error) << " | " << p.unit << " | "
           << Identifiability(p) << " | "
           << (p.fixed ? "fixed" : "[" + FormatNum(p.bounds.lower, "%.3g") + ", " + FormatNum(p.bounds.upper, "%.3g") + "]")
           << " |\n";
      }
      md << "\nForce offset " << FormatNum(f.offset_n, "%.4g")
         << " N (the rig's; not part of the plant damper). SSE " << FormatNum(f.stats.sse) << " N^2 (PSO "
         << FormatNum(f.stats.pso_sse) << "); LM: " << f.stats.lm_note << ".\n\n";
    }
  }
  md << "## Goodness of fit per file (NRMSE)\n\n| file | set | samples |";
  for (const auto& f : fits) md << " " << f.model << " |";
  md << "\n|---|---|---|";
  for (std::size_t m = 0; m < fits.size(); ++m) md << "---|";
  md << "\n";
  for (const auto& e : evaluated) {
    md << "| " << e.series->source << " | " << e.set << " | " << e.series->size() << " |";
    for (const auto& q : e.quality) md << " " << FormatNum(q.nrmse, "%.4f") << " |";
    md << "\n";
  }
  md << "\nForce loops (measured and every model) in `loops/*.csv`"
     << (figure ? "; `loops.png` shows the first 0.3 s of the last file." : ".") << "\n\n";
  if (usable) {
    md << "`damper.json` holds the " << chosen.model << " damper: `seatbench run --params damper.json` uses it"
       << (chosen.model == "tanh" ? " in the plant and in the control model.\n"
                                  : " in the plant (the control model keeps its own tanh damper).\n");
  } else {
    md << "**No fitted model is a usable damper** (" << chosen.model << ": " << chosen.validation_error
       << "); no damper.json was written.\n";
  }
  files["report.md"] = md.str();
  WriteResultsDir(c.out_dir, files);
  std::cout << md.str();
  std::cerr << "wrote " << c.out_dir << "\n";
  return usable ? 0 : 1;
}

}  // namespace

CliCommand AddIdentifyCommand(CLI::App& app) {
  auto c = std::make_shared<IdentifyCli>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Fit MR damper models to rig data by PSO (eq. 26) and Levenberg-Marquardt: the modified tanh "
      "(paper eq. 7, Table 1), Bouc-Wen (Spencer 1997) and Bingham, each with the command lag; "
      "parameters with standard errors, goodness of fit on fitted and held-out data, force loops, "
      "and damper.json of the best model for `seatbench run --params`. Exit 1 when no fitted model "
      "is a physical damper, 2 on unusable input.");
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
  cmd->add_flag("--exclude-clipped", c->csv.exclude_clipped,
                "drop the samples of held channels (runs of identical values: clipped at an extreme, "
                "or pinned); a dropped stretch splits the file like a time gap");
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
  cmd->add_option("--mode", c->mode, "tanh fit: auto | per_voltage | direct (time-varying voltage)")
      ->capture_default_str();
  cmd->add_option("--model", c->model,
                  "tanh | bouc_wen | bingham | all (fit each, rank by held-out NRMSE, else AIC, and "
                  "write damper.json for the best)")
      ->capture_default_str();
  cmd->add_flag("--no-lag", c->no_lag, "fit without the command lag du/dt = -eta (u - phi)");
  cmd->add_option("--negative-command", c->negative,
                  "a command below 0 V acts as 0 V (clamp) or as its magnitude (abs)")
      ->capture_default_str();
  c->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd->add_option("--jobs", c->jobs, "threads evaluating the swarm (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--swarm", c->identify.pso.swarm_size, "PSO particles")->capture_default_str();
  cmd->add_option("--iterations", c->identify.pso.iterations, "PSO iterations (tanh, bingham)")
      ->capture_default_str();
  cmd->add_option("--bouc-wen-iterations", c->identify.bouc_wen_iterations,
                  "PSO iterations of the Bouc-Wen fit (each costs 10-20 tanh evaluations)")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--seed", c->seed, "seed of the PSO's random numbers")
      ->check(SeedValidator())
      ->capture_default_str();
  cmd->add_flag("--no-lm", c->no_lm, "skip the Levenberg-Marquardt refinement");
  cmd->add_option("--bound", c->bounds,
                  "NAME=LOWER:UPPER overriding a default bound of the tanh fit (k_d, c_po, m_f, f_y, lambda1, "
                  "lambda2, f0; LOWER = UPPER fixes it)");
  cmd->add_option("--phi-max", c->identify.phi_max_v,
                  "phi_max_v of the fitted damper (V; default: the 99.9th percentile of the command)");
  return {cmd, [c] { return RunIdentify(*c); }};
}

}  // namespace seatbench::bench
