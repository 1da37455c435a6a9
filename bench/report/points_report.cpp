#include "bench/report/points_report.hpp"

#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>

#include "bench/engine/build_info.hpp"
#include "bench/report/gnuplot.hpp"
#include "io/format.hpp"
#include "plant/param_json.hpp"

namespace seatbench::bench {

namespace dm = damper;
using plant::Json;

namespace {

// value ± standard error, or "exact" when as many points as parameters leave none
std::string PointsValue(const dm::FittedParam& p) {
  return io::FormatWith("%.6g", p.value) +
         (std::isnan(p.std_error) ? " (exactly determined)" : " ± " + io::FormatWith("%.2g", p.std_error));
}

std::string PointsTableCsv(const dm::PeakForcePoints& points, const dm::PointsFit& fit) {
  std::string out = "line,amplitude_m,frequency_hz,peak_velocity_m_per_s," + points.command_column +
                    ",peak_force_published_n,peak_force_prior_n,peak_force_model_n,error_pct\n";
  for (const dm::PointResidual& r : fit.residuals) {
    const dm::PeakForcePoint& p = r.point;
    out += std::to_string(p.line) + "," + io::FormatNumber(p.amplitude_m, 9) + "," +
           io::FormatNumber(p.frequency_hz, 9) + "," + io::FormatNumber(p.PeakVelocity(), 9) + "," +
           io::FormatNumber(p.command, 9) + "," + io::FormatNumber(p.peak_force_n, 9) + "," +
           io::FormatNumber(r.prior_peak_force_n, 9) + "," + io::FormatNumber(r.model_peak_force_n, 9) + "," +
           io::FormatNumber(r.ErrorPct(), 6) + "\n";
  }
  return out;
}

std::string PointsCurvesCsv(const PointsStudy& s) {
  std::string out = s.points.command_column + ",frequency_hz,peak_velocity_m_per_s,peak_force_model_n\n";
  for (const PeakForceCurve& c : s.curves) {
    for (std::size_t k = 0; k < c.velocity_m_per_s.size(); ++k) {
      out += io::FormatNumber(c.command, 9) + "," + io::FormatNumber(c.frequency_hz, 9) + "," +
             io::FormatNumber(c.velocity_m_per_s[k], 9) + "," + io::FormatNumber(c.force_n[k], 9) + "\n";
    }
  }
  return out;
}

// peak force against peak velocity: the published points and the model's curve at each command
std::optional<std::string> PointsFigure(const PointsStudy& s, const std::string& points_csv,
                                        const std::string& curves_csv, std::ostream* log) {
  const std::string unit(dm::CommandUnitSymbol(s.points.unit));
  std::ostringstream gp;
  gp << FigureStart(FigureFormat::kPng, "points.png", 900, 600) << "set datafile separator ','\n"
     << "set key top left\nset title " << GnuplotQuote("peak force, published points and the " + s.fit.model + " fit")
     << "\nset xlabel 'peak velocity (m/s)'\nset ylabel 'peak force (N)'\nset xrange [0:*]\nset yrange [0:*]\nplot ";
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const PeakForceCurve& c = s.curves[i];
    const std::string colour = kFigurePalette[i % std::size(kFigurePalette)];
    const std::string at = io::FormatNumber(c.command, 9);
    gp << (i == 0 ? "" : ", ") << "'curves.csv' every ::1 using ($1==" << at << "?$3:1/0):4 with lines lw 2 lc rgb '"
       << colour << "' title " << GnuplotQuote("model, " + io::FormatNumber(c.command, 4) + " " + unit + ", " +
                                               io::FormatNumber(c.frequency_hz, 4) + " Hz")
       << ", 'points.csv' every ::1 using ($5==" << at << "?$4:1/0):6 with points pt 7 ps 1.2 lc rgb '" << colour
       << "' notitle";
  }
  gp << ", 1/0 with points pt 7 ps 1.2 lc rgb '" << kFigureReference << "' title 'published'\n";
  const GnuplotResult g =
      RunGnuplot(GnuplotCommand(), gp.str(), {{"points.csv", points_csv}, {"curves.csv", curves_csv}}, {"points.png"});
  if (!g.ok) {
    if (log != nullptr) *log << "identify: no points figure (" << g.message << ")\n";
    return std::nullopt;
  }
  return g.outputs.at("points.png");
}

}  // namespace

IdentifyReport RenderPointsIdentify(const PointsStudy& s, const PointsRequest& r, std::ostream* gnuplot_log) {
  const dm::PointsFit& fit = s.fit;
  const std::string unit(dm::CommandUnitSymbol(s.points.unit));
  IdentifyReport out;
  const Json damper = DamperFileJson(fit.params);

  Json j;
  j["schema_version"] = {{"major", 1}, {"minor", 0}};
  j["build"] = BuildInfo();
  j["kind"] = "damper_points_fit";
  j["seed"] = r.seed;
  j["source"] = s.points.source;
  j["command_column"] = s.points.command_column;
  j["command_unit"] = unit;
  j["model"] = fit.model;
  j["peak_force"] = "half the peak-to-peak force of the simulated steady cycle";
  j["simulation"] = {{"samples_per_period", r.options.samples_per_period},
                     {"settle_periods", r.options.settle_periods}};
  j["pso"] = plant::WriteParams(r.options.solver.pso);
  j["prior"] = {{"name", fit.prior}, {"scale", fit.prior_scale}};
  j["underdetermined"] = std::string(plant::EnumToString(r.options.underdetermined));
  j["regularised"] = fit.regularised();
  Json params = Json::array();
  for (const dm::FittedParam& p : fit.free) {
    params.push_back({{"name", p.name},
                      {"unit", p.unit},
                      {"value", p.value},
                      {"std_error", std::isnan(p.std_error) ? Json() : Json(p.std_error)},
                      {"bounds", {p.bounds.lower, p.bounds.upper}},
                      {"on_bound", p.on_bound}});
  }
  j["free_parameters"] = params;
  j["held_parameters"] = fit.held;
  j["held_by_design"] = fit.held_by_design;
  Json pts = Json::array();
  for (const dm::PointResidual& p : fit.residuals) {
    pts.push_back({{"line", p.point.line},
                   {"amplitude_m", p.point.amplitude_m},
                   {"frequency_hz", p.point.frequency_hz},
                   {"peak_velocity_m_per_s", p.point.PeakVelocity()},
                   {"command", p.point.command},
                   {"peak_force_published_n", p.point.peak_force_n},
                   {"peak_force_prior_n", p.prior_peak_force_n},
                   {"peak_force_model_n", p.model_peak_force_n},
                   {"error_pct", p.ErrorPct()}});
  }
  j["points"] = pts;
  j["rms_error_pct"] = fit.rms_error_pct;
  j["max_abs_error_pct"] = fit.max_abs_error_pct;
  j["fit"] = {{"sse", fit.stats.sse}, {"pso_sse", fit.stats.pso_sse}, {"evaluations", fit.stats.evaluations},
              {"lm_note", fit.stats.lm_note}, {"at_bound", fit.stats.at_bound}};
  j["provenance"] = "Calibrated: fitted by seatbench identify --points to the file's peak forces";
  j["damper"] = damper;
  j["usable_damper"] = s.usable();
  j["validation_error"] = fit.validation_error;
  out.files["points.json"] = j.dump(2) + "\n";
  out.files["points.csv"] = PointsTableCsv(s.points, fit);
  std::optional<std::string> figure;
  if (!s.curves.empty()) {
    out.files["points_curves.csv"] = PointsCurvesCsv(s);
    figure = PointsFigure(s, out.files["points.csv"], out.files["points_curves.csv"], gnuplot_log);
    if (figure) out.files["points.png"] = *figure;
  }
  if (s.usable()) out.files["damper.json"] = damper.dump(2) + "\n";

  std::ostringstream md;
  md << "# seatbench identify --points\n\n"
     << s.points.points.size() << " sine tests from " << s.points.source << " (command column `"
     << s.points.command_column << "`";
  if (s.points.unit == dm::CommandUnit::kAmpere) md << ": the model's command input takes amperes as they are, its V read as A";
  md << "). Model " << fit.model << ": each test simulated to steady state (" << r.options.settle_periods
     << " periods settled, " << r.options.samples_per_period
     << " samples per period), its peak force half the peak-to-peak force of the cycle; least squares over the "
        "relative errors (PSO "
     << r.options.solver.pso.swarm_size << " x " << r.options.solver.pso.iterations << ", seed " << r.seed
     << ", then Levenberg-Marquardt: " << fit.stats.lm_note << ").\n\n"
     << "**Shape prior:** " << fit.prior << ", every force coefficient scaled by s = "
     << io::FormatWith("%.4g", fit.prior_scale) << " and its command axis mapped onto [0, "
     << io::FormatNumber(fit.phi_max_v, 4) << "] " << unit
     << ".\n\n";
  if (fit.regularised()) {
    md << "**Regularised toward the prior** (the points do not determine every point parameter); held at the "
          "scaled prior:\n\n";
    for (const std::string& h : fit.held) md << "- " << h << "\n";
    md << "\n";
  } else {
    md << "**Determined:** the points free every point parameter of the model.\n\n";
  }
  md << "Always the scaled prior's: " << fit.held_by_design << ".\n\n"
     << "| parameter | value ± standard error | unit | bounds |\n|---|---|---|---|\n";
  for (const dm::FittedParam& p : fit.free) {
    md << "| " << p.name << " | " << PointsValue(p) << (p.on_bound ? " (on a bound)" : "") << " | " << p.unit
       << " | [" << io::FormatWith("%.3g", p.bounds.lower) << ", " << io::FormatWith("%.3g", p.bounds.upper)
       << "] |\n";
  }
  md << "\n## Points: published against model peak force\n\n"
     << "| line | amplitude m | frequency Hz | peak velocity m/s | command " << unit
     << " | published N | prior N | model N | error % |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const dm::PointResidual& p : fit.residuals) {
    md << "| " << p.point.line << " | " << io::FormatWith("%.4g", p.point.amplitude_m) << " | "
       << io::FormatWith("%.4g", p.point.frequency_hz) << " | " << io::FormatWith("%.4g", p.point.PeakVelocity())
       << " | " << io::FormatWith("%.4g", p.point.command) << " | " << io::FormatWith("%.6g", p.point.peak_force_n)
       << " | " << io::FormatWith("%.6g", p.prior_peak_force_n) << " | "
       << io::FormatWith("%.6g", p.model_peak_force_n) << " | " << io::FormatWith("%+.3f", p.ErrorPct()) << " |\n";
  }
  md << "\nRMS error " << io::FormatFixed(fit.rms_error_pct, 3) << " %, largest "
     << io::FormatFixed(fit.max_abs_error_pct, 3) << " %; the table is `points.csv`"
     << (s.curves.empty() ? std::string(".")
                          : std::string("; the model's peak force against peak velocity at each command is `points_curves.csv`") +
                                (figure ? ", drawn with the points in `points.png`." : "."))
     << "\n\n";
  if (s.usable()) {
    md << "`damper.json` holds the " << fit.model << " damper: `seatbench run --params damper.json` uses it"
       << (fit.model == "tanh" ? " in the plant and in the control model.\n"
                               : " in the plant (the control model keeps its own tanh damper).\n");
  } else {
    md << "**The fit is no usable damper** (" << fit.validation_error << "); no damper.json was written.\n";
  }
  out.markdown = md.str();
  out.files["report.md"] = out.markdown;
  return out;
}

}  // namespace seatbench::bench
