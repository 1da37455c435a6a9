#include "bench/report/tables.hpp"

#include <unistd.h>

#include <cmath>
#include <optional>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "bench/engine/frontier.hpp"
#include "bench/report/text_table.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

double Get(const Metrics& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::nan("") : it->second;
}

struct SignalTable {
  const char* title;
  const char* prefix;
  const char* unit_suffix;
  const char* unit;
  int digits;
};

constexpr SignalTable kTables[] = {
    {"Table 3: seat acceleration", "seat_accel", "m_per_s2", "m/s^2", 4},
    {"Table 4: seat velocity", "seat_vel", "m_per_s", "m/s", 4},
    {"Table 5: seat displacement", "seat_disp", "m", "m", 5},
};

// controllers of a group in paper order first, then the other laws alphabetically, then the
// passive settings by voltage
std::vector<std::string> OrderedControllers(const std::map<GroupKey, Metrics>& groups,
                                            const std::string& scenario,
                                            controllers::ActuationLayer layer) {
  std::vector<std::string> present;
  std::vector<std::pair<double, std::string>> settings;
  for (const auto& [key, m] : groups) {
    if (key.scenario != scenario || key.layer != layer) continue;
    double v = 0.0;
    if (key.controller != "passive" && PassiveVoltage(key.controller, &v)) {
      settings.emplace_back(v, key.controller);
    } else {
      present.push_back(key.controller);
    }
  }
  std::vector<std::string> out;
  for (std::string_view c : controllers::PaperControllers()) {
    if (std::find(present.begin(), present.end(), c) != present.end()) out.emplace_back(c);
  }
  for (const auto& c : present) {
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  std::sort(settings.begin(), settings.end());
  for (const auto& [v, c] : settings) out.push_back(c);
  return out;
}

}  // namespace

std::string LayerName(controllers::ActuationLayer layer) { return std::string(plant::EnumToString(layer)); }

std::string PaperTables(const std::vector<RunRecord>& records) {
  const auto groups = MeanOverRepetitions(records);
  std::vector<std::pair<std::string, controllers::ActuationLayer>> blocks;
  for (const auto& [key, m] : groups) {
    const auto block = std::make_pair(key.scenario, key.layer);
    if (std::find(blocks.begin(), blocks.end(), block) == blocks.end()) blocks.push_back(block);
  }
  std::ostringstream out;
  for (const auto& [scenario, layer] : blocks) {
    int reps = 0;
    for (const auto& r : records) {
      if (r.scenario == scenario && r.layer == layer && r.controller == "passive") ++reps;
    }
    out << "## " << scenario << " — layer " << LayerName(layer);
    if (reps > 1) out << " (mean of " << reps << " seeds)";
    out << "\n\n";
    for (const SignalTable& t : kTables) {
      out << "### " << t.title << " (" << t.unit << ")\n\n";
      out << "| controller | Max | Min | mean abs | RMS | RMS reduction % |\n";
      out << "|---|---|---|---|---|---|\n";
      const std::string p = std::string(t.prefix) + "_";
      const std::string u = std::string("_") + t.unit_suffix;
      for (const auto& c : OrderedControllers(groups, scenario, layer)) {
        const Metrics& m = groups.at(GroupKey{scenario, layer, c});
        out << "| " << c << " | " << Fixed(Get(m, p + "max" + u), t.digits) << " | "
            << Fixed(Get(m, p + "min" + u), t.digits) << " | "
            << Fixed(Get(m, p + "mean_abs" + u), t.digits) << " | "
            << Fixed(Get(m, p + "rms" + u), t.digits) << " | "
            << Fixed(Get(m, p + "rms" + u + "_reduction_pct"), 1) << " |\n";
      }
      out << "\n";
    }
  }
  return out.str();
}

namespace {

constexpr PaperRow kPaperRows[] = {
    {"passive", 0.4705, -0.3863, 0.1333, 0.1642, 0.0, 0.0, 0.0},
    {"smc", 0.3253, -0.3208, 0.0857, 0.1126, 31.4, 31.0, 26.3},
    {"fuzzy_smc", 0.2498, -0.2539, 0.0756, 0.0973, 40.7, 44.7, 28.2},
    {"skyhook_backstepping", 0.2356, -0.2053, 0.0755, 0.0946, 42.4, 51.0, 30.0},
    {"backstepping_smc", 0.2176, -0.2064, 0.0727, 0.0913, 44.4, 52.6, 30.3},
};

}  // namespace

std::span<const PaperRow> PaperRows() { return kPaperRows; }

namespace {

std::string GapPct(double ours, double paper) {
  if (!std::isfinite(ours) || paper == 0.0) return "n/a";
  return Fixed(100.0 * (ours - paper) / std::abs(paper), 1);
}

std::string GapPoints(double ours, double paper) {
  if (!std::isfinite(ours)) return "n/a";
  return Fixed(ours - paper, 1);
}

}  // namespace

std::vector<PaperValue> PaperValues() {
  std::vector<PaperValue> out;
  for (const PaperRow& row : kPaperRows) out.push_back({row.controller, "seat_vel_rms_m_per_s", row.vel_rms});
  for (const PaperRow& row : kPaperRows) {
    if (std::string_view(row.controller) == "passive") continue;
    out.push_back({row.controller, "seat_accel_rms_m_per_s2_reduction_pct", row.acc_red});
    out.push_back({row.controller, "seat_vel_rms_m_per_s_reduction_pct", row.vel_red});
    out.push_back({row.controller, "seat_disp_rms_m_reduction_pct", row.disp_red});
  }
  return out;
}

bool IsReductionMetric(std::string_view metric) { return metric.ends_with("_reduction_pct"); }

double PaperGap(std::string_view metric, double paper, double ours) {
  return IsReductionMetric(metric) ? ours - paper : 100.0 * (ours - paper) / std::abs(paper);
}

bool WithinPaperTolerance(std::string_view metric, double paper, double ours) {
  return std::isfinite(ours) && std::abs(PaperGap(metric, paper, ours)) <=
                                    (IsReductionMetric(metric) ? kPaperReductionTolerancePts : kPaperRmsTolerancePct);
}

namespace {

// the paper's signals, ranked passive > smc > fuzzy_smc > skyhook_backstepping > backstepping_smc
constexpr std::pair<const char*, const char*> kRankedSignals[] = {{"acceleration", "seat_accel_rms_m_per_s2"},
                                                                  {"velocity", "seat_vel_rms_m_per_s"},
                                                                  {"displacement", "seat_disp_rms_m"}};

// whether each controller's RMS lies below the previous one's in the paper's order; false
// with *missing set when a controller did not run
bool RankingHolds(const std::map<GroupKey, Metrics>& groups, const std::string& scenario,
                  controllers::ActuationLayer layer, const std::string& key, std::string* missing) {
  bool holds = true;
  double previous = std::numeric_limits<double>::infinity();
  for (const PaperRow& row : kPaperRows) {
    const auto it = groups.find(GroupKey{scenario, layer, row.controller});
    if (it == groups.end()) {
      *missing = row.controller;
      return false;
    }
    const double v = Get(it->second, key);
    if (!(v < previous)) holds = false;
    previous = v;
  }
  return holds;
}

std::vector<controllers::ActuationLayer> LayersOf(const std::map<GroupKey, Metrics>& groups,
                                                  const std::string& scenario) {
  std::vector<controllers::ActuationLayer> layers;
  for (const auto& [key, m] : groups) {
    if (key.scenario == scenario && std::find(layers.begin(), layers.end(), key.layer) == layers.end()) {
      layers.push_back(key.layer);
    }
  }
  return layers;
}

}  // namespace

std::vector<ReproduceScore> ScoreReproduction(const std::vector<RunRecord>& records, const std::string& scenario) {
  const auto groups = MeanOverRepetitions(records);
  std::vector<ReproduceScore> out;
  for (const auto layer : LayersOf(groups, scenario)) {
    ReproduceScore s;
    s.layer = layer;
    for (const PaperValue& v : PaperValues()) {
      const auto it = groups.find(GroupKey{scenario, layer, v.controller});
      if (it == groups.end()) continue;
      ++s.values;
      const double ours = Get(it->second, v.metric);
      if (WithinPaperTolerance(v.metric, v.value, ours)) ++s.within;
      const double tolerance = IsReductionMetric(v.metric) ? kPaperReductionTolerancePts : kPaperRmsTolerancePct;
      const double gap = std::isfinite(ours) ? PaperGap(v.metric, v.value, ours) / tolerance : 1e3;
      s.objective += gap * gap;
    }
    for (const auto& [signal, key] : kRankedSignals) {
      std::string missing;
      if (RankingHolds(groups, scenario, layer, key, &missing)) ++s.rankings_held;
    }
    out.push_back(s);
  }
  return out;
}

namespace {

// the layer that comes closest: most values within tolerance, then the least objective
const ReproduceScore* Closest(const std::vector<ReproduceScore>& scores) {
  const ReproduceScore* best = nullptr;
  for (const ReproduceScore& s : scores) {
    if (best == nullptr || s.within > best->within || (s.within == best->within && s.objective < best->objective)) {
      best = &s;
    }
  }
  return best;
}

std::string ScoreText(const ReproduceScore& s) {
  return LayerName(s.layer) + " " + std::to_string(s.within) + "/" + std::to_string(s.values);
}

}  // namespace

std::string ReproduceVerdict(const std::vector<ReproduceScore>& ours, const std::string& parameters,
                             const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets) {
  std::ostringstream out;
  const bool reproduced = std::any_of(ours.begin(), ours.end(), [](const ReproduceScore& s) {
    return s.values > 0 && s.within == s.values && s.rankings_held == 3;
  });
  out << (reproduced ? "REPRODUCED" : "NOT REPRODUCED") << " (" << parameters
      << "): the paper's values within tolerance (velocity RMS ±" << kPaperRmsTolerancePct << " %, reductions ±"
      << kPaperReductionTolerancePts << " points) — ";
  for (std::size_t i = 0; i < ours.size(); ++i) out << (i ? ", " : "") << ScoreText(ours[i]);
  out << "; the paper's ranking holds for ";
  for (std::size_t i = 0; i < ours.size(); ++i) {
    out << (i ? ", " : "") << ours[i].rankings_held << " of 3 signals on " << LayerName(ours[i].layer);
  }
  out << ".";
  const std::pair<std::string, std::vector<ReproduceScore>>* closest = nullptr;
  for (const auto& p : presets) {
    const ReproduceScore* s = Closest(p.second);
    const ReproduceScore* c = closest == nullptr ? nullptr : Closest(closest->second);
    if (s != nullptr && (c == nullptr || s->within > c->within || (s->within == c->within && s->objective < c->objective))) {
      closest = &p;
    }
  }
  if (closest != nullptr) {
    out << " Closest preset: " << closest->first << " (" << ScoreText(*Closest(closest->second)) << ").";
  }
  out << "\n\n";
  if (!presets.empty()) {
    TextTable t;
    t.header = {"preset"};
    for (const ReproduceScore& s : presets.front().second) t.header.push_back(LayerName(s.layer) + " within");
    t.header.emplace_back("rankings held");
    for (const auto& [name, scores] : presets) {
      std::vector<std::string> row{name};
      int held = 0;
      for (const ReproduceScore& s : scores) {
        row.push_back(std::to_string(s.within) + "/" + std::to_string(s.values));
        held += s.rankings_held;
      }
      row.push_back(std::to_string(held) + "/" + std::to_string(3 * scores.size()));
      t.rows.push_back(row);
    }
    out << "Every embedded preset on the same roads:\n\n" << t.Markdown() << "\n";
  }
  return out.str();
}

std::string ReproduceTables(const std::vector<RunRecord>& records, const std::string& scenario) {
  const auto groups = MeanOverRepetitions(records);
  std::ostringstream out;
  for (const auto layer : LayersOf(groups, scenario)) {
    out << "## " << scenario << " — layer " << LayerName(layer) << " vs the paper\n\n";
    out << "### Table 4: seat velocity (m/s), ours / paper / gap %\n\n";
    out << "| controller | Max | Min | mean abs | RMS | RMS reduction % (gap in points) |\n";
    out << "|---|---|---|---|---|---|\n";
    for (const PaperRow& row : kPaperRows) {
      const auto it = groups.find(GroupKey{scenario, layer, row.controller});
      if (it == groups.end()) continue;
      const Metrics& m = it->second;
      auto cell = [&](const std::string& key, double paper) {
        const double ours = Get(m, key);
        return Fixed(ours, 4) + " / " + Fixed(paper, 4) + " / " + GapPct(ours, paper);
      };
      const double red = Get(m, "seat_vel_rms_m_per_s_reduction_pct");
      out << "| " << row.controller << " | " << cell("seat_vel_max_m_per_s", row.vel_max) << " | "
          << cell("seat_vel_min_m_per_s", row.vel_min) << " | "
          << cell("seat_vel_mean_abs_m_per_s", row.vel_mean) << " | "
          << cell("seat_vel_rms_m_per_s", row.vel_rms) << " | " << Fixed(red, 1) << " / "
          << Fixed(row.vel_red, 1) << " / " << GapPoints(red, row.vel_red) << " |\n";
    }
    // Tables 3 and 5: the paper's text gives only the RMS reductions
    for (const auto& [title, prefix, unit_suffix, unit, digits, paper_of] :
         {std::tuple<const char*, const char*, const char*, const char*, int, double PaperRow::*>{
              "Table 3: seat acceleration", "seat_accel", "m_per_s2", "m/s^2", 4, &PaperRow::acc_red},
          {"Table 5: seat displacement", "seat_disp", "m", "m", 5, &PaperRow::disp_red}}) {
      out << "\n### " << title << " (" << unit << "), ours; RMS reduction ours / paper / gap in points "
          << "(the paper's Max, Min, Mean and RMS are not in its text)\n\n";
      out << "| controller | Max | Min | mean abs | RMS | RMS reduction % |\n|---|---|---|---|---|---|\n";
      const std::string p = std::string(prefix) + "_";
      const std::string u = std::string("_") + unit_suffix;
      for (const PaperRow& row : kPaperRows) {
        const auto it = groups.find(GroupKey{scenario, layer, row.controller});
        if (it == groups.end()) continue;
        const Metrics& m = it->second;
        const double red = Get(m, p + "rms" + u + "_reduction_pct");
        out << "| " << row.controller << " | " << Fixed(Get(m, p + "max" + u), digits) << " | "
            << Fixed(Get(m, p + "min" + u), digits) << " | " << Fixed(Get(m, p + "mean_abs" + u), digits) << " | "
            << Fixed(Get(m, p + "rms" + u), digits) << " | " << Fixed(red, 1) << " / " << Fixed(row.*paper_of, 1)
            << " / " << GapPoints(red, row.*paper_of) << " |\n";
      }
    }
    for (const auto& [signal, key] : kRankedSignals) {
      std::string missing;
      const bool holds = RankingHolds(groups, scenario, layer, key, &missing);
      out << "\n- Ranking passive > smc > fuzzy_smc > skyhook_backstepping > backstepping_smc by "
          << signal << " RMS: ";
      if (!missing.empty()) {
        out << "not checked (" << missing << " was not run)";
        continue;
      }
      out << (holds ? "holds" : "does not hold");
      // the order we found, highest RMS first
      std::vector<std::pair<double, std::string>> ranked;
      for (const PaperRow& row : kPaperRows) {
        ranked.emplace_back(Get(groups.at(GroupKey{scenario, layer, row.controller}), key), row.controller);
      }
      std::sort(ranked.begin(), ranked.end(), std::greater<>());
      out << " (ours, highest RMS first: ";
      for (std::size_t i = 0; i < ranked.size(); ++i) out << (i ? " > " : "") << ranked[i].second;
      out << ")";
    }
    out << "\n\n";
  }
  return out.str();
}

std::string MatrixSummaryTable(const std::vector<RunRecord>& records) {
  // collect per (scenario, layer) block and controller the values over seeds
  struct Cell {
    std::vector<double> rms, reduction;
  };
  std::vector<std::pair<std::string, controllers::ActuationLayer>> blocks;
  std::vector<std::string> controller_order;
  std::map<GroupKey, Cell> cells;
  for (const auto& r : records) {
    const auto block = std::make_pair(r.scenario, r.layer);
    if (std::find(blocks.begin(), blocks.end(), block) == blocks.end()) blocks.push_back(block);
    if (std::find(controller_order.begin(), controller_order.end(), r.controller) == controller_order.end()) {
      controller_order.push_back(r.controller);
    }
    Cell& c = cells[GroupKey{r.scenario, r.layer, r.controller}];
    c.rms.push_back(Get(r.metrics, "seat_accel_rms_m_per_s2"));
    c.reduction.push_back(Get(r.metrics, "seat_accel_rms_m_per_s2_reduction_pct"));
  }
  auto mean_sd = [](const std::vector<double>& v) {
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double var = 0.0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
    return std::make_pair(mean, sd);
  };
  std::ostringstream out;
  out << "## Matrix summary: seat acceleration RMS (m/s^2), mean ± sd over seeds, and reduction vs "
         "passive (%)\n\n| scenario | layer | seeds |";
  for (const auto& c : controller_order) out << " " << c << " |";
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < controller_order.size(); ++i) out << "---|";
  out << "\n";
  for (const auto& [scenario, layer] : blocks) {
    std::size_t seeds = 0;
    std::ostringstream row;
    for (const auto& c : controller_order) {
      const auto it = cells.find(GroupKey{scenario, layer, c});
      if (it == cells.end()) {
        row << " — |";
        continue;
      }
      seeds = std::max(seeds, it->second.rms.size());
      const auto [m, sd] = mean_sd(it->second.rms);
      const auto [red, red_sd] = mean_sd(it->second.reduction);
      row << " " << Fixed(m, 4);
      if (it->second.rms.size() > 1) row << " ± " << Fixed(sd, 4);
      row << " (" << Fixed(red, 1);
      if (it->second.rms.size() > 1) row << " ± " << Fixed(red_sd, 1);
      row << ") |";
    }
    out << "| " << scenario << " | " << LayerName(layer) << " | " << seeds << " |" << row.str() << "\n";
  }
  return out.str() + "\n";
}

std::string FailedRunsTable(const std::vector<RunRecord>& records) {
  std::ostringstream out;
  for (const auto& r : records) {
    if (r.missing || r.status == RunStatus::kOk) continue;
    if (out.tellp() == 0) out << "## Failed runs\n\n| run | seed | failure |\n|---|---|---|\n";
    out << "| " << RunLabel(r) << " | " << r.seed << " | " << r.message << " |\n";
  }
  if (out.tellp() > 0) out << "\n";
  return out.str();
}

std::string HilTables(const std::vector<RunRecord>& records) {
  const auto groups = MeanOverRepetitions(records);
  std::ostringstream out;
  for (const auto& [key, m] : groups) {
    if (key.layer != controllers::ActuationLayer::kHil || key.controller != "backstepping_smc") continue;
    const auto passive = groups.find(GroupKey{key.scenario, key.layer, "passive"});
    out << "## " << key.scenario << " on the emulated HIL bench (paper Fig. 18–23)\n\n";
    out << "| quantity | ours | paper |\n|---|---|---|\n";
    out << "| BSMC force produced − demanded, RMS (N) | " << Fixed(Get(m, "force_error_rms_n"), 1) << " | (Fig. 18, not tabulated) |\n";
    out << "| BSMC force lag, produced behind demanded (s) | " << Fixed(Get(m, "force_lag_s"), 3) << " | — |\n";
    out << "| BSMC cylinder − model stroke, RMS (m) | " << Fixed(Get(m, "cylinder_stroke_diff_rms_m"), 5) << " | 0.0021 |\n";
    if (passive != groups.end()) {
      const Metrics& p = passive->second;
      out << "| seat acceleration RMS, passive − BSMC (m/s^2) | "
          << Fixed(Get(p, "seat_accel_rms_m_per_s2") - Get(m, "seat_accel_rms_m_per_s2"), 4) << " | 0.3643 |\n";
      out << "| seat velocity RMS, passive − BSMC (m/s) | "
          << Fixed(Get(p, "seat_vel_rms_m_per_s") - Get(m, "seat_vel_rms_m_per_s"), 4) << " | 0.0318 |\n";
    }
    out << "| BSMC e1 / e2 / e3 / s RMS | " << Fixed(Get(m, "e1_rms_m_s"), 6) << " m·s / "
        << Fixed(Get(m, "e2_rms_m"), 6) << " m / " << Fixed(Get(m, "e3_rms_m_per_s"), 5) << " m/s / "
        << Fixed(Get(m, "s_rms_si"), 5) << " | (Fig. 22–23) |\n\n";
  }
  return out.str();
}

namespace {

// "+3.1 ± 1.2 *": mean ± 95 % half-width, * when the interval excludes zero
std::string FigureText(const PairedFigure& f) {
  if (f.n == 0 || !std::isfinite(f.mean)) return "n/a";
  std::ostringstream out;
  out << std::showpos << std::fixed << std::setprecision(1) << f.mean << std::noshowpos;
  if (std::isfinite(f.half_width)) {
    out << " ± " << std::setprecision(1) << f.half_width << (f.distinguishable ? " *" : "");
  } else {
    out << " (1 road)";
  }
  return out.str();
}

}  // namespace

std::string FrontierIntro() {
  return "## Against the passive frontier\n\n"
         "Seat a_w against passive at constant voltages on the same roads. Reductions and the frontier gain "
         "(a_w below the passive frontier at the same stroke RMS) are % (positive: better), the mean over "
         "roads ± the 95 % interval, paired by road; * marks an interval that excludes zero. "
         "A gain marked (clipped) lies outside the stroke range the passive settings span.\n\n";
}

std::string FrontierHeading(const Frontier& f) {
  return f.scenario + " — layer " + LayerName(f.layer) + " (" + std::to_string(f.roads) +
         (f.roads == 1 ? " road" : " roads") + "; best passive " + f.best_passive + ")";
}

std::string FrontierSection(const Frontier& f, const Config& config) {
  std::ostringstream out;
  std::optional<double> seat_limit;
  for (const ScenarioDef& s : config.scenarios) {
    if (s.name == f.scenario) seat_limit = SeatLimitPct(s);
  }
  if (seat_limit) out << "SEAT limit on this input: " << Fixed(*seat_limit, 0) << " % (ISO 7096).\n\n";
  std::vector<const ControllerVerdict*> order;
  for (const ControllerVerdict& c : f.controllers) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const ControllerVerdict* a, const ControllerVerdict* b) {
    return a->frontier_gain_pct.mean > b->frontier_gain_pct.mean;
  });
  TextTable t;
  t.header = {"controller", "a_w m/s^2", "SEAT %", "stroke RMS mm", "stroke peak mm", "impacts/run",
              "vs 0 V passive %", "vs best passive %", "frontier gain %"};
  for (const ControllerVerdict* c : order) {
    t.rows.push_back({c->controller, Fixed(c->mean.a_w_m_per_s2, 3), Fixed(c->seat_pct, 1),
                      Fixed(1e3 * c->mean.stroke_rms_m, 2),
                      Fixed(1e3 * c->stroke_peak_m, 1), Fixed(c->impacts, 1), FigureText(c->reduction_vs_passive_pct),
                      FigureText(c->reduction_vs_best_pct),
                      FigureText(c->frontier_gain_pct) + (c->clipped ? " (clipped)" : "")});
  }
  out << t.Markdown() << "\n";
  TextTable p;
  p.header = {"passive setting", "a_w m/s^2", "SEAT %", "stroke RMS mm", "stroke peak mm", "impacts/run",
              "on the frontier"};
  for (const PassiveSetting& s : f.passive) {
    p.rows.push_back({s.controller, Fixed(s.mean.a_w_m_per_s2, 3), Fixed(s.seat_pct, 1),
                      Fixed(1e3 * s.mean.stroke_rms_m, 2),
                      Fixed(1e3 * s.stroke_peak_m, 1), Fixed(s.impacts, 1), s.on_frontier ? "yes" : "no"});
  }
  out << p.Markdown() << "\n";
  return out.str();
}

std::string FrontierTables(const std::vector<RunRecord>& records, const Config& config) {
  const std::vector<Frontier> frontiers = ComputeFrontiers(records);
  if (frontiers.empty()) return "";
  std::string out = FrontierIntro();
  for (const Frontier& f : frontiers) out += "### " + FrontierHeading(f) + "\n\n" + FrontierSection(f, config);
  return out;
}

}  // namespace seatbench::bench
