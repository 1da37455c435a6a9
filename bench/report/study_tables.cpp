#include "bench/report/study_tables.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench/report/text_table.hpp"
#include "bench/studies/paper_reference.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

namespace sc = controllers;

std::string Cell(const analysis::MeanInterval& ci) {
  return io::FormatNumber(ci.mean, 4) + " ± " + io::FormatNumber(ci.half_width, 2);
}

std::string Significance(double holm_p) {
  if (std::isnan(holm_p)) return "n/a";
  return holm_p <= 0.05 ? "yes" : "no";
}

// "+1.2 ± 0.8" (the relative difference in % with its 95 % half-width; "n/a" without one)
std::string EffectText(const PairedFigure& f) {
  if (!std::isfinite(f.mean)) return "n/a";
  return (f.mean >= 0.0 ? "+" : "") + io::FormatNumber(f.mean, 3) +
         (std::isfinite(f.half_width) ? " ± " + io::FormatNumber(f.half_width, 2) : "");
}

std::string BoxText(const sc::GainBox& box) {
  return "[" + io::FormatNumber(box.min, 4) + ", " + io::FormatNumber(box.max, 4) + "] " +
         (box.scale == sc::GainScale::kLog ? "log" : "linear");
}



}  // namespace

std::string TuneTables(const TuneResult& r, const TuneSpec& spec) {
  std::ostringstream out;
  out << "## Tuned gains (objective: mean " << spec.objective.metric
      << (spec.objective.relative_to_passive ? " over 0 V passive's on the same road" : "") << " on the training seeds, "
      << "penalised above stroke " << io::FormatNumber(spec.objective.max_stroke_m, 4)
      << " m and saturation " << io::FormatNumber(spec.objective.max_saturation_ratio, 4)
      << " and per end-stop impact)\n\n";
  TextTable gains{{"controller", "gain", "box", "default", "tuned", "at bound", "objective default", "objective tuned",
                   "evaluations"},
                  {}};
  std::vector<std::string> at_bound;
  for (const auto& t : r.controllers) {
    if (t.boxes.empty()) {
      gains.rows.push_back({t.name, "(none)", "", "", "", "", io::FormatNumber(t.default_objective, 6),
                            io::FormatNumber(t.tuned_objective, 6), "0"});
    }
    for (std::size_t i = 0; i < t.boxes.size(); ++i) {
      const std::string key(t.boxes[i].key);
      const double tuned = t.tuned_gains[key].get<double>();
      const std::string at = AtBound(t.boxes[i], tuned);
      if (!at.empty()) at_bound.push_back(t.name + " " + key + " = " + io::FormatNumber(tuned, 6) + " (" + at + ")");
      gains.rows.push_back({i == 0 ? t.name : "", key, BoxText(t.boxes[i]),
                            io::FormatNumber(t.default_gains[key].get<double>(), 6), io::FormatNumber(tuned, 6), at,
                            i == 0 ? io::FormatNumber(t.default_objective, 6) : "",
                            i == 0 ? io::FormatNumber(t.tuned_objective, 6) : "",
                            i == 0 ? std::to_string(t.evaluations) : ""});
    }
  }
  out << gains.Markdown() << "\n";
  if (!at_bound.empty()) {
    std::string list;
    for (const auto& g : at_bound) list += (list.empty() ? "" : ", ") + g;
    out << "At a bound of its box (within " << io::FormatNumber(100.0 * kAtBoundTolerance, 3)
        << " % of its width): " << list
        << ". The search may have stopped at the box, not at an optimum: a wider box (the law's tunable gains) "
           "would tell.\n\n";
  }
  const auto& metrics = HeadlineMetrics();
  for (const auto& scenario : spec.scenarios) {
    const int n = static_cast<int>(MetricValues(r.tuned_holdout, r.controllers.front().name, scenario,
                                                metrics.front()).size());
    out << "## " << scenario << ", held-out seeds: mean ± 95 % CI half-width (t, n = " << n << ")\n\n";
    TextTable table{{"controller", "gains"}, {}};
    for (const auto& m : metrics) table.header.push_back(m);
    // the references first, on the same roads
    const std::string seat = r.passive_seat.empty() ? std::string()
                                                    : "passive seat at " + io::FormatNumber(r.passive_seat_voltage_v, 4) + " V";
    for (const auto& [label, controller] : {std::pair<std::string, std::string>{"0 V passive", "passive"},
                                            {seat, r.passive_seat}}) {
      if (label.empty() || r.reference_holdout.empty()) continue;
      std::vector<std::string> row{label, "reference"};
      for (const auto& m : metrics) row.push_back(Cell(HoldoutInterval(r.reference_holdout, controller, scenario, m)));
      table.rows.push_back(std::move(row));
    }
    for (const auto& t : r.controllers) {
      for (const bool tuned : {false, true}) {
        if (tuned && t.boxes.empty()) continue;
        std::vector<std::string> row{t.name, t.boxes.empty() ? "fixed" : (tuned ? "tuned" : "default")};
        for (const auto& m : metrics) {
          row.push_back(Cell(HoldoutInterval(tuned ? r.tuned_holdout : r.default_holdout, t.name, scenario, m)));
        }
        table.rows.push_back(std::move(row));
      }
    }
    out << table.Markdown() << "\n";
    if (!r.passive_seat.empty()) {
      out << "References: 0 V passive, and the passive seat (" << r.passive_seat
          << "): the one passive voltage of " << spec.reference_points
          << " from 0 to phi_max with the least mean a_w ratio to 0 V passive over every scenario's held-out roads "
             "(impact-free first), as a matrix block chooses its seat.\n\n";
    }
    const std::string& m = spec.objective.metric;
    out << "Paired t-tests on " << m << " over the same held-out roads, Holm-corrected within each "
        << "table, significant when the adjusted p <= 0.05; the effect is the relative difference road by road, its "
        << "mean ± the 95 % interval (paired by road, as the headline's):\n\n";
    TextTable pairs{{"a (tuned)", "b (tuned)", "mean a - b", "(a - b)/b %", "t", "p", "Holm p", "significant"},
                    {}};
    for (const auto& c : BetweenControllers(r, scenario, m)) {
      pairs.rows.push_back({c.a, c.b, io::FormatNumber(c.test.mean_difference, 4), EffectText(c.relative_pct),
                            io::FormatNumber(c.test.t, 4), io::FormatNumber(c.test.p_value, 3),
                            io::FormatNumber(c.holm_p, 3), Significance(c.holm_p)});
    }
    out << pairs.Markdown() << "\n";
    TextTable own{{"controller", "mean tuned - default", "(tuned - default)/default %", "t", "p", "Holm p",
                   "significant"},
                  {}};
    for (const auto& c : TunedVsDefault(r, scenario, m)) {
      own.rows.push_back({c.a, io::FormatNumber(c.test.mean_difference, 4), EffectText(c.relative_pct),
                          io::FormatNumber(c.test.t, 4), io::FormatNumber(c.test.p_value, 3),
                          io::FormatNumber(c.holm_p, 3), Significance(c.holm_p)});
    }
    out << own.Markdown() << "\n";
  }
  return out.str();
}

std::string RobustTables(const RobustResult& r, const RobustSpec& spec) {
  std::ostringstream out;
  out << "## Robustness on " << spec.scenario << " (" << plant::EnumToString(spec.layer) << "): "
      << r.samples.size() << " parameter samples, " << r.failed_samples << " rejected\n\n";
  TextTable table{{"controller", "metric", "median", "5 %", "95 %", "worst", "worst sample", "runs", "diverged"}, {}};
  std::vector<int> worst_samples;
  for (const auto& c : r.controllers) {
    bool first = true;
    for (const auto& m : HeadlineMetrics()) {
      const MetricSpread& s = r.spread.at(c).at(m);
      table.rows.push_back({first ? c : "", m, io::FormatNumber(s.median, 4), io::FormatNumber(s.p05, 4),
                            io::FormatNumber(s.p95, 4), io::FormatNumber(s.worst, 4),
                            s.worst_sample < 0 ? "-" : std::to_string(s.worst_sample), std::to_string(s.n),
                            first ? std::to_string(r.diverged.at(c)) : ""});
      if (s.worst_sample >= 0 &&
          std::find(worst_samples.begin(), worst_samples.end(), s.worst_sample) == worst_samples.end()) {
        worst_samples.push_back(s.worst_sample);
      }
      first = false;
    }
  }
  out << table.Markdown() << "\n";
  std::sort(worst_samples.begin(), worst_samples.end());
  out << "Worst-case samples (plant parameters; damper coefficients in robust.json):\n\n";
  TextTable params{{"sample"}, {}};
  for (const auto& d : r.distributions) {
    if (d.section == "plant") params.header.push_back(d.key);
  }
  for (const int i : worst_samples) {
    std::vector<std::string> row{std::to_string(i)};
    for (const auto& d : r.distributions) {
      if (d.section == "plant") row.push_back(io::FormatNumber(r.samples[static_cast<std::size_t>(i)].parameters[d.section][d.key].get<double>(), 5));
    }
    params.rows.push_back(std::move(row));
  }
  out << params.Markdown() << "\n";
  for (const auto& s : r.samples) {
    if (s.failed) out << "- sample " << s.index << " rejected: " << s.message << "\n";
  }
  return out.str();
}

std::string CalibrationResidualTable(const CalibrationSweep& s) {
  std::ostringstream out;
  out << "| controller | value | ours | paper | gap | within |\n|---|---|---|---|---|---|\n";
  const auto& values = s.setup.target.values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double ours = s.result.at_best.ours[i];
    out << "| " << values[i].controller << " | " << values[i].metric << " | " << io::FormatNumber(ours, 4) << " | "
        << io::FormatNumber(values[i].value, 4) << " | " << io::FormatNumber(PaperGap(values[i].metric, values[i].value, ours), 3) << (IsReductionMetric(values[i].metric) ? " pts" : " %")
        << " | " << (WithinPaperTolerance(values[i].metric, values[i].value, ours) ? "yes" : "no") << " |\n";
  }
  for (std::size_t k = 0; k < s.setup.target.ranking_metrics.size(); ++k) {
    out << "| ranking | " << s.setup.target.ranking_metrics[k] << " | "
        << s.result.at_best.ranking_inversions[k] << " pair(s) out of order | 0 | | "
        << (s.result.at_best.ranking_inversions[k] == 0 ? "yes" : "no") << " |\n";
  }
  return out.str();
}

std::string CalibrationParameterTable(const CalibrationSweep& s) {
  std::ostringstream out;
  out << "| parameter | best | bounds | at a bound | J at -5 % | J at +5 % | dJ/dln(value) |\n"
         "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.setup.dims.size(); ++i) {
    const auto& d = s.setup.dims[i];
    const auto& sens = s.result.sensitivity[i];
    out << "| " << d.path << " | " << io::FormatNumber(s.result.best[i], 5) << " | [" << io::FormatNumber(d.lower, 4) << ", " << io::FormatNumber(d.upper, 4)
        << "]" << (d.log_scale ? " log" : "") << " | " << (s.result.at_bound[i] ? "yes" : "") << " | "
        << io::FormatNumber(sens.minus, 4) << " | " << io::FormatNumber(sens.plus, 4) << " | " << io::FormatNumber(sens.normalised_gradient, 3) << " |\n";
  }
  return out.str();
}

std::string CalibrationVerdict(const std::vector<CalibrationSweep>& sweeps, const CalibrationSweep& best) {
  std::ostringstream out;
  const CalibrationAgreement agreement = Agreement(best);
  const std::size_t within = agreement.within;
  const int inversions = agreement.inversions;
  const bool reproduced = agreement.reproduced;
  out << "## Verdict\n\n";
  out << (reproduced ? "REPRODUCED" : "NOT REPRODUCED within the bounds") << ": the closest set (layer "
      << best.layer << ", switching " << best.switching << ", J = " << io::FormatNumber(best.result.at_best.objective, 4) << ") has "
      << within << " of " << agreement.values << " reported values within tolerance (velocity RMS ±"
      << kPaperRmsTolerancePct << " %, reductions ±" << kPaperReductionTolerancePts << " points) and " << inversions
      << " ranking pair(s) out of order.\n\n";
  out << "Best objective per sweep (layer, switching): ";
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    out << (i ? "; " : "") << sweeps[i].layer << "/" << sweeps[i].switching << " J = "
        << io::FormatNumber(sweeps[i].result.at_best.objective, 4);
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
    out << "- input intensity: passive seat velocity RMS " << io::FormatNumber(ours, 4) << " m/s against the paper's " << paper
        << "; a linear response would need q·G_q ≈ " << io::FormatNumber(q * 3.2e-5 * (paper / ours) * (paper / ours), 3)
        << " m^3 (q = " << io::FormatNumber(q * (paper / ours) * (paper / ours), 3) << " at G_q 3.2e-5; the bounds allow q ≤ 32).\n";
    const damper::TanhCoefficients at0 = damper::CoefficientsAt(c.spec.damper, 0.0);
    const double stroke = metrics.at("passive").count("stroke_rms_m") ? metrics.at("passive").at("stroke_rms_m") : std::nan("");
    out << "- damper floor: at 0 V the damper adds k_d " << io::FormatNumber(at0.k_d_n_per_m, 4) << " N/m and a pre-yield slope c_po + f_y·λ2 = "
        << io::FormatNumber(at0.c_po_n_s_per_m + at0.f_y_n * at0.lambda2_s_per_m, 4) << " N·s/m (yield force " << io::FormatNumber(at0.f_y_n, 4)
        << " N, yield velocity 1/λ2 = " << io::FormatNumber(1e3 / at0.lambda2_s_per_m, 4) << " mm/s); the passive stroke RMS is "
        << io::FormatNumber(stroke * 1e3, 4) << " mm. A controller can only add force to this floor, so reductions of 30-50 % "
           "need a damper whose 0 V force is far lower (or a layer without the floor: compare the sweeps' J).\n";
  }
  for (std::size_t i = 0; i < best.setup.dims.size(); ++i) {
    if (best.result.at_bound[i]) {
      out << "- " << best.setup.dims[i].path << " ends at a bound (" << io::FormatNumber(best.result.best[i], 5)
          << "): the match would improve beyond the literature range.\n";
    }
  }
  return out.str() + "\n";
}

}  // namespace seatbench::bench
