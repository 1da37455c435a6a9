#include "bench/report/tables.hpp"

#include <unistd.h>

#include <cmath>
#include <optional>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "bench/studies/frontier.hpp"
#include "bench/report/text_table.hpp"
#include "bench/studies/passive_seat.hpp"
#include "controllers/registry.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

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
        out << "| " << c << " | " << TableNumber(Get(m, p + "max" + u), t.digits) << " | "
            << TableNumber(Get(m, p + "min" + u), t.digits) << " | "
            << TableNumber(Get(m, p + "mean_abs" + u), t.digits) << " | "
            << TableNumber(Get(m, p + "rms" + u), t.digits) << " | "
            << TableNumber(Get(m, p + "rms" + u + "_reduction_pct"), 1) << " |\n";
      }
      out << "\n";
    }
  }
  return out.str();
}

namespace {

std::string GapPct(double ours, double paper) {
  if (!std::isfinite(ours) || paper == 0.0) return "n/a";
  return TableNumber(100.0 * (ours - paper) / std::abs(paper), 1);
}

std::string GapPoints(double ours, double paper) {
  if (!std::isfinite(ours)) return "n/a";
  return TableNumber(ours - paper, 1);
}

std::string ScoreText(const ReproduceScore& s) {
  return LayerName(s.layer) + " " + std::to_string(s.within) + "/" + std::to_string(s.values);
}

}  // namespace

std::string SeatRigSection(const std::vector<SeatRigScore>& scores, const std::string& parameters) {
  std::ostringstream out;
  out << "## Feng et al. 2025's seat rig: 0 A passive against on-off skyhook (docs/model.md §12.8)\n\n"
      << parameters << ". Their figures are for their ISO 7096 random input; a relative change is met within ±"
      << io::FormatNumber(kSeatRigTolerancePts, 3) << " points, of the rig or of their simulation (which differ).\n\n";
  TextTable t{{"quantity", "ours passive → skyhook", "ours %", "rig passive → skyhook", "rig %", "simulation", "simulation %"},
              {}};
  for (const SeatRigScore& s : scores) {
    const SeatRigFigure& f = *s.figure;
    t.rows.push_back({f.quantity, TableNumber(s.passive, 3) + " → " + TableNumber(s.skyhook, 3),
                      io::FormatWith("%+.1f", s.change_pct),
                      TableNumber(f.rig_passive, 2) + " → " + TableNumber(f.rig_skyhook, 2),
                      io::FormatWith("%+.1f", s.rig_change_pct),
                      TableNumber(f.sim_passive, 2) + " → " + TableNumber(f.sim_skyhook, 2),
                      io::FormatWith("%+.1f", s.sim_change_pct)});
  }
  out << t.Markdown() << "\n";
  for (const SeatRigScore& s : scores) {
    out << "- " << s.figure->quantity << ": ";
    if (s.meets_rig || s.meets_sim) {
      out << "REPRODUCED (" << (s.meets_rig && s.meets_sim ? "rig and simulation" : s.meets_rig ? "rig" : "simulation")
          << ")";
    } else {
      out << "NOT REPRODUCED";
    }
    out << ": ours " << io::FormatWith("%+.1f", s.change_pct) << " %, "
        << io::FormatWith("%+.1f", s.change_pct - s.rig_change_pct) << " points from the rig, "
        << io::FormatWith("%+.1f", s.change_pct - s.sim_change_pct) << " from their simulation.\n";
  }
  return out.str() + "\n";
}

std::string ReproduceVerdict(const std::vector<ReproduceScore>& ours, const std::string& parameters,
                             const std::vector<std::pair<std::string, std::vector<ReproduceScore>>>& presets) {
  std::ostringstream out;
  out << (Reproduced(ours) ? "REPRODUCED" : "NOT REPRODUCED") << " (" << parameters
      << "): the paper's values within tolerance (velocity RMS ±" << kPaperRmsTolerancePct << " %, reductions ±"
      << kPaperReductionTolerancePts << " points) — ";
  for (std::size_t i = 0; i < ours.size(); ++i) out << (i ? ", " : "") << ScoreText(ours[i]);
  out << "; the paper's ranking holds for ";
  for (std::size_t i = 0; i < ours.size(); ++i) {
    out << (i ? ", " : "") << ours[i].rankings_held << " of 3 signals on " << LayerName(ours[i].layer);
  }
  out << ".";
  if (const auto* closest = ClosestPreset(presets)) {
    out << " Closest preset: " << closest->first << " (" << ScoreText(*ClosestLayer(closest->second)) << ").";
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
    for (const PaperRow& row : PaperRows()) {
      const auto it = groups.find(GroupKey{scenario, layer, row.controller});
      if (it == groups.end()) continue;
      const Metrics& m = it->second;
      auto cell = [&](const std::string& key, double paper) {
        const double ours = Get(m, key);
        return TableNumber(ours, 4) + " / " + TableNumber(paper, 4) + " / " + GapPct(ours, paper);
      };
      const double red = Get(m, "seat_vel_rms_m_per_s_reduction_pct");
      out << "| " << row.controller << " | " << cell("seat_vel_max_m_per_s", row.vel_max) << " | "
          << cell("seat_vel_min_m_per_s", row.vel_min) << " | "
          << cell("seat_vel_mean_abs_m_per_s", row.vel_mean) << " | "
          << cell("seat_vel_rms_m_per_s", row.vel_rms) << " | " << TableNumber(red, 1) << " / "
          << TableNumber(row.vel_red, 1) << " / " << GapPoints(red, row.vel_red) << " |\n";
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
      for (const PaperRow& row : PaperRows()) {
        const auto it = groups.find(GroupKey{scenario, layer, row.controller});
        if (it == groups.end()) continue;
        const Metrics& m = it->second;
        const double red = Get(m, p + "rms" + u + "_reduction_pct");
        out << "| " << row.controller << " | " << TableNumber(Get(m, p + "max" + u), digits) << " | "
            << TableNumber(Get(m, p + "min" + u), digits) << " | " << TableNumber(Get(m, p + "mean_abs" + u), digits) << " | "
            << TableNumber(Get(m, p + "rms" + u), digits) << " | " << TableNumber(red, 1) << " / " << TableNumber(row.*paper_of, 1)
            << " / " << GapPoints(red, row.*paper_of) << " |\n";
      }
    }
    for (const auto& [signal, key] : RankedSignals()) {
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
      for (const PaperRow& row : PaperRows()) {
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
      row << " " << TableNumber(m, 4);
      if (it->second.rms.size() > 1) row << " ± " << TableNumber(sd, 4);
      row << " (" << TableNumber(red, 1);
      if (it->second.rms.size() > 1) row << " ± " << TableNumber(red_sd, 1);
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
    out << "| BSMC force produced − demanded, RMS (N) | " << TableNumber(Get(m, "force_error_rms_n"), 1) << " | (Fig. 18, not tabulated) |\n";
    out << "| BSMC force lag, produced behind demanded (s) | " << TableNumber(Get(m, "force_lag_s"), 3) << " | — |\n";
    out << "| BSMC cylinder − model stroke, RMS (m) | " << TableNumber(Get(m, "cylinder_stroke_diff_rms_m"), 5) << " | 0.0021 |\n";
    if (passive != groups.end()) {
      const Metrics& p = passive->second;
      out << "| seat acceleration RMS, passive − BSMC (m/s^2) | "
          << TableNumber(Get(p, "seat_accel_rms_m_per_s2") - Get(m, "seat_accel_rms_m_per_s2"), 4) << " | 0.3643 |\n";
      out << "| seat velocity RMS, passive − BSMC (m/s) | "
          << TableNumber(Get(p, "seat_vel_rms_m_per_s") - Get(m, "seat_vel_rms_m_per_s"), 4) << " | 0.0318 |\n";
    }
    out << "| BSMC e1 / e2 / e3 / s RMS | " << TableNumber(Get(m, "e1_rms_m_s"), 6) << " m·s / "
        << TableNumber(Get(m, "e2_rms_m"), 6) << " m / " << TableNumber(Get(m, "e3_rms_m_per_s"), 5) << " m/s / "
        << TableNumber(Get(m, "s_rms_si"), 5) << " | (Fig. 22–23) |\n\n";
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
  if (seat_limit) out << "SEAT limit on this input: " << TableNumber(*seat_limit, 0) << " % (ISO 7096).\n\n";
  std::vector<const ControllerVerdict*> order;
  for (const ControllerVerdict& c : f.controllers) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const ControllerVerdict* a, const ControllerVerdict* b) {
    return a->frontier_gain_pct.mean > b->frontier_gain_pct.mean;
  });
  TextTable t;
  t.header = {"controller", "a_w m/s^2", "SEAT %", "stroke RMS mm", "stroke peak mm", "impacts/run",
              "vs 0 V passive %", "vs best passive %", "frontier gain %"};
  for (const ControllerVerdict* c : order) {
    t.rows.push_back({c->controller, TableNumber(c->mean.a_w_m_per_s2, 3), TableNumber(c->seat_pct, 1),
                      TableNumber(1e3 * c->mean.stroke_rms_m, 2),
                      TableNumber(1e3 * c->stroke_peak_m, 1), TableNumber(c->impacts, 1), FigureText(c->reduction_vs_passive_pct),
                      FigureText(c->reduction_vs_best_pct),
                      FigureText(c->frontier_gain_pct) + (c->clipped ? " (clipped)" : "")});
  }
  out << t.Markdown() << "\n";
  TextTable p;
  p.header = {"passive setting", "a_w m/s^2", "SEAT %", "stroke RMS mm", "stroke peak mm", "impacts/run",
              "on the frontier"};
  for (const PassiveSetting& s : f.passive) {
    p.rows.push_back({s.controller, TableNumber(s.mean.a_w_m_per_s2, 3), TableNumber(s.seat_pct, 1),
                      TableNumber(1e3 * s.mean.stroke_rms_m, 2),
                      TableNumber(1e3 * s.stroke_peak_m, 1), TableNumber(s.impacts, 1), s.on_frontier ? "yes" : "no"});
  }
  out << p.Markdown() << "\n";
  return out.str();
}

std::string PassiveSeatTables(const std::vector<RunRecord>& records, const std::vector<HeadlineBlock>& blocks) {
  const std::vector<PassiveSeat> seats = ComputePassiveSeats(records, ComputeFrontiers(records));
  if (seats.empty()) return "";
  std::ostringstream out;
  out << "## Against the three passive references\n\n"
         "Per block with a frontier, each law's seat a_w reduction (%, positive: better; mean over roads ± the 95 % "
         "interval paired by road, * where it excludes zero) against: **0 V** passive (what most papers report); the "
         "block's **passive seat**, one constant voltage chosen once for every input (the least block-mean a_w "
         "ratio to 0 V among the settings without end-stop impacts on any input: the seat a buyer compares "
         "against); and the per-input **frontier** (its gain: the passive seat rebuilt for each input, an "
         "oracle). Cells read 0 V / seat / frontier. The block mean averages the inputs (its interval combines "
         "theirs).\n\n";
  for (const PassiveSeat& seat : seats) {
    const std::string name = seat.block >= 0 && static_cast<std::size_t>(seat.block) < blocks.size() &&
                                     !blocks[static_cast<std::size_t>(seat.block)].name.empty()
                                 ? blocks[static_cast<std::size_t>(seat.block)].name
                                 : "block " + std::to_string(seat.block);
    out << "### " << name << " — layer " << LayerName(seat.layer) << ": passive seat " << seat.setting << "\n\n";
    TextTable choice{{"passive setting", "block-mean a_w / a_w(0 V)", "end-stop impacts per run (all inputs)",
                      "chosen"},
                     {}};
    for (const SeatCandidate& c : seat.candidates) {
      choice.rows.push_back({c.controller, TableNumber(c.mean_ratio, 3), TableNumber(c.impacts, 2),
                             c.controller == seat.setting ? "yes" : ""});
    }
    out << choice.Markdown() << "\n";
    TextTable t{{"controller"}, {}};
    for (const std::string& in : seat.inputs) t.header.push_back(in);
    t.header.emplace_back("block mean");
    std::vector<std::string> seat_row{"passive seat a_w (m/s^2)"};
    std::vector<std::string> best_row{"per-input best passive a_w (m/s^2)"};
    for (std::size_t i = 0; i < seat.inputs.size(); ++i) {
      seat_row.push_back(TableNumber(seat.seat_a_w_m_per_s2[i], 3) + " (0 V " + TableNumber(seat.zero_v_a_w_m_per_s2[i], 3) +
                         ")");
      best_row.push_back(TableNumber(seat.frontier_best_a_w_m_per_s2[i], 3) + " " + seat.frontier_best[i]);
    }
    seat_row.push_back(seat.setting);
    best_row.emplace_back("");
    t.rows.push_back(seat_row);
    t.rows.push_back(best_row);
    const auto cell = [](const ReferenceFigures& r) {
      return FigureText(r.vs_zero_v_pct) + " / " + FigureText(r.vs_seat_pct) + " / " + FigureText(r.frontier_gain_pct);
    };
    for (const LawReferences& law : seat.laws) {
      std::vector<std::string> row{law.controller};
      for (const ReferenceFigures& r : law.inputs) row.push_back(cell(r));
      row.push_back(cell(law.block_mean));
      t.rows.push_back(row);
    }
    out << t.Markdown() << "\n";
    if (!seat.sign_changes.empty()) {
      out << "Where the references disagree in sign (both intervals exclude zero): a law that beats the one passive "
             "seat but not the seat rebuilt for that input (the frontier), or that beats 0 V but not the passive "
             "seat:\n\n";
      for (const std::string& c : seat.sign_changes) out << "- " << c << "\n";
      out << "\n";
    }
  }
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
