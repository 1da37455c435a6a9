#include "bench/report/headline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "bench/report/tables.hpp"
#include "bench/report/text_table.hpp"
#include "damper/mr_damper_params.hpp"

namespace seatbench::bench {

namespace {

using controllers::ActuationLayer;

// a law's mean command below this share of φ_max: it acts as 0 V passive
constexpr double kIdleCommandShare = 0.025;
// 0 V passive's damper force RMS below this share of f_y(0): the damper is locked
constexpr double kLockedForceShare = 0.5;

double MetricOr(const Metrics& m, const char* key, double fallback) {
  const auto it = m.find(key);
  return it == m.end() ? fallback : it->second;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

template <class T>
void AddOnce(std::vector<T>& list, const T& v) {
  if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
}

// the runs of one (blocks, layer, scenario, controller) that completed
std::vector<const RunRecord*> RunsOf(const std::vector<RunRecord>& records, const std::vector<int>& blocks,
                                     ActuationLayer layer, const std::string& scenario,
                                     const std::string& controller) {
  std::vector<const RunRecord*> out;
  for (const RunRecord& r : records) {
    if (r.layer == layer && r.scenario == scenario && r.controller == controller && !r.missing &&
        r.status == RunStatus::kOk && std::find(blocks.begin(), blocks.end(), r.block) != blocks.end()) {
      out.push_back(&r);
    }
  }
  return out;
}

double MeanMetric(const std::vector<const RunRecord*>& runs, const char* key) {
  std::vector<double> v;
  v.reserve(runs.size());
  for (const RunRecord* r : runs) v.push_back(MetricOr(r->metrics, key, std::nan("")));
  return Mean(v);
}

std::string Join(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : ", ") + s;
  return out;
}

bool IsLaw(const std::string& controller) {
  double v = 0.0;
  return controller != "passive" && !PassiveVoltage(controller, &v);
}

// the group's columns with their references
std::vector<HeadlineColumn> Columns(const std::vector<RunRecord>& records, const std::vector<int>& blocks,
                                    const std::vector<Frontier>& frontiers, double yield_force_n) {
  std::vector<std::pair<std::string, ActuationLayer>> keys;
  std::vector<ActuationLayer> layers;
  for (const RunRecord& r : records) {
    if (std::find(blocks.begin(), blocks.end(), r.block) == blocks.end()) continue;
    AddOnce(keys, std::make_pair(r.scenario, r.layer));
    AddOnce(layers, r.layer);
  }
  std::vector<HeadlineColumn> out;
  for (const auto& [scenario, layer] : keys) {
    HeadlineColumn c;
    c.scenario = scenario;
    c.layer = layer;
    c.label = scenario + (layer == layers.front() ? "" : "/" + LayerName(layer));
    const auto passive = RunsOf(records, blocks, layer, scenario, "passive");
    c.roads = static_cast<int>(passive.size());
    c.passive_a_w_m_per_s2 = MeanMetric(passive, "seat_a_w_m_per_s2");
    for (const Frontier& f : frontiers) {
      if (f.scenario != scenario || f.layer != layer) continue;
      c.frontier = true;
      c.best_passive = f.best_passive;
      for (const PassiveSetting& p : f.passive) {
        if (p.controller == f.best_passive) c.best_passive_a_w_m_per_s2 = p.mean.a_w_m_per_s2;
        if (p.controller == "passive" && p.impacts > 0.0 && f.best_passive != "passive") {
          c.impacts = "0 V passive hits the end stops (" + FormatWith("%.1f", p.impacts) + " impacts per run): the best "
                      "passive setting is the best without impacts";
        }
      }
    }
    const double force_rms = MeanMetric(passive, "damper_force_rms_n");
    if (force_rms < kLockedForceShare * yield_force_n) {
      c.locked = "stroke RMS " + FormatWith("%.2f", 1e3 * MeanMetric(passive, "stroke_rms_m")) + " mm, damper force RMS " +
                 FormatWith("%.0f", force_rms) + " N";
    }
    out.push_back(std::move(c));
  }
  return out;
}

// the law's cell on a column: its frontier gain, else its a_w reduction vs 0 V passive
HeadlineCell Cell(const std::vector<RunRecord>& records, const std::vector<int>& blocks,
                  const std::vector<Frontier>& frontiers, const HeadlineColumn& c, const std::string& law) {
  HeadlineCell cell;
  const auto runs = RunsOf(records, blocks, c.layer, c.scenario, law);
  if (runs.empty()) return cell;
  cell.present = true;
  cell.a_w_m_per_s2 = MeanMetric(runs, "seat_a_w_m_per_s2");
  cell.stroke_rms_m = MeanMetric(runs, "stroke_rms_m");
  const ControllerVerdict* verdict = nullptr;
  for (const Frontier& f : frontiers) {
    if (f.scenario != c.scenario || f.layer != c.layer) continue;
    for (const ControllerVerdict& v : f.controllers) {
      if (v.controller == law) verdict = &v;
    }
  }
  if (verdict != nullptr) {
    cell.figure = verdict->frontier_gain_pct;
  } else {
    std::vector<double> per_road;
    per_road.reserve(runs.size());
    for (const RunRecord* r : runs) {
      const double v = MetricOr(r->metrics, "seat_a_w_m_per_s2_reduction_pct", std::nan(""));
      if (std::isfinite(v)) per_road.push_back(v);
    }
    cell.figure = MakePairedFigure(per_road);
  }
  cell.indistinguishable = cell.figure.n >= 2 && !cell.figure.distinguishable;
  return cell;
}

// the causes of the group's ≈ cells, one line per cause
std::vector<std::string> Notes(const std::vector<RunRecord>& records, const HeadlineGroup& g, double phi_max_v,
                               double yield_force_n) {
  std::vector<std::string> locked, single, idle, impacts;
  int spread = 0;
  int spread_roads = 0;
  for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
    const HeadlineColumn& c = g.columns[ci];
    if (c.roads < 2) single.push_back(c.label);
    if (!c.impacts.empty()) impacts.push_back(c.label + ": " + c.impacts + ", " + c.best_passive + ".");
    if (!c.locked.empty()) {
      locked.push_back(c.label + " (" + c.locked + ")");
      continue;
    }
    for (const HeadlineRow& row : g.rows) {
      if (!row.cells[ci].indistinguishable) continue;
      const auto runs = RunsOf(records, g.blocks, c.layer, c.scenario, row.controller);
      if (MeanMetric(runs, "voltage_mean_v") < kIdleCommandShare * phi_max_v) {
        idle.push_back(row.controller + " on " + c.label);
      } else {
        ++spread;
        spread_roads = std::max(spread_roads, c.roads);
      }
    }
  }
  std::vector<std::string> notes;
  if (!locked.empty()) {
    notes.push_back(Join(locked) + ": 0 V passive's damper force is under half the 0 V yield force " +
                    FormatWith("%.0f", yield_force_n) +
                    " N, the damper is locked: no voltage makes it softer than at 0 V, so no law can do much better than "
                    "passive.");
  }
  if (!idle.empty()) {
    notes.push_back("≈ " + Join(idle) + ": mean command below " + FormatWith("%.2f", kIdleCommandShare * phi_max_v) +
                    " V, the law acts as 0 V passive.");
  }
  if (spread > 0) {
    notes.push_back("≈ " + std::to_string(spread) + (spread == 1 ? " cell" : " cells") +
                    ": within the spread over " + std::to_string(spread_roads) +
                    " roads (more roads, --repetitions, would tell).");
  }
  if (!single.empty()) notes.push_back(Join(single) + ": one run (a deterministic input), no interval.");
  notes.insert(notes.end(), impacts.begin(), impacts.end());
  return notes;
}

}  // namespace

std::vector<HeadlineGroup> ComputeHeadline(const std::vector<RunRecord>& records, const Config& config,
                                           const std::vector<HeadlineBlock>& blocks) {
  const std::vector<Frontier> frontiers = ComputeFrontiers(records);
  const auto info = [&](int block) {
    if (block >= 0 && static_cast<std::size_t>(block) < blocks.size()) return blocks[static_cast<std::size_t>(block)];
    HeadlineBlock b;
    b.yield_force_0v_n = damper::CoefficientsAt(config.spec.damper, 0.0).f_y_n;
    return b;
  };
  // the groups: blocks with the same parameters, in record order
  std::vector<std::vector<int>> groups;
  for (const RunRecord& r : records) {
    bool placed = false;
    for (auto& g : groups) {
      if (std::find(g.begin(), g.end(), r.block) != g.end()) {
        placed = true;
      } else if (!placed && info(g.front()).parameters == info(r.block).parameters) {
        g.push_back(r.block);
        placed = true;
      }
    }
    if (!placed) groups.push_back({r.block});
  }

  std::vector<HeadlineGroup> out;
  for (const std::vector<int>& members : groups) {
    const HeadlineBlock first = info(members.front());
    HeadlineGroup g;
    g.blocks = members;
    std::vector<std::string> names, layers, laws;
    for (const int b : members) names.push_back(info(b).name.empty() ? "block " + std::to_string(b) : info(b).name);
    for (const RunRecord& r : records) {
      if (std::find(members.begin(), members.end(), r.block) == members.end()) continue;
      AddOnce(layers, LayerName(r.layer));
      if (IsLaw(r.controller)) AddOnce(laws, r.controller);
    }
    g.title = Join(names) + (first.detail.empty() ? "" : " (" + first.detail + ")") +
              (layers.size() == 1 ? " — layer " : " — layers ") + Join(layers);
    g.columns = Columns(records, members, frontiers, first.yield_force_0v_n);
    for (const std::string& law : laws) {
      HeadlineRow row;
      row.controller = law;
      for (const HeadlineColumn& c : g.columns) row.cells.push_back(Cell(records, members, frontiers, c, law));
      g.rows.push_back(std::move(row));
    }
    // the score: the mean over the columns every law ran on (all columns when there are none)
    std::vector<bool> common(g.columns.size(), true);
    for (const HeadlineRow& row : g.rows) {
      for (std::size_t ci = 0; ci < common.size(); ++ci) {
        common[ci] = common[ci] && row.cells[ci].present && std::isfinite(row.cells[ci].figure.mean);
      }
    }
    const bool any_common = std::find(common.begin(), common.end(), true) != common.end();
    for (HeadlineRow& row : g.rows) {
      std::vector<double> means;
      for (std::size_t ci = 0; ci < common.size(); ++ci) {
        const HeadlineCell& cell = row.cells[ci];
        if ((common[ci] || !any_common) && cell.present && std::isfinite(cell.figure.mean)) {
          means.push_back(cell.figure.mean);
        }
      }
      row.score = means.empty() ? -std::numeric_limits<double>::infinity() : Mean(means);
    }
    std::stable_sort(g.rows.begin(), g.rows.end(),
                     [](const HeadlineRow& a, const HeadlineRow& b) { return a.score > b.score; });
    for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
      HeadlineCell* best = nullptr;
      int laws_here = 0;
      for (HeadlineRow& row : g.rows) {
        HeadlineCell& cell = row.cells[ci];
        if (!cell.present || !std::isfinite(cell.figure.mean)) continue;
        ++laws_here;
        if (best == nullptr || cell.figure.mean > best->figure.mean) best = &cell;
      }
      if (best != nullptr && laws_here >= 2) best->best = true;  // a best among at least two
    }
    g.notes = Notes(records, g, config.spec.damper.phi_max_v, first.yield_force_0v_n);
    out.push_back(std::move(g));
  }
  return out;
}

std::string HeadlineCellText(const HeadlineCell& cell) {
  if (!cell.present || !std::isfinite(cell.figure.mean)) return "—";
  std::string text = FormatWith("%+.1f", cell.figure.mean);
  if (text == "-0.0") text = "+0.0";
  if (std::isfinite(cell.figure.half_width)) text += "±" + FormatWith("%.1f", cell.figure.half_width);
  if (cell.best) text = "[" + text + "]";
  if (cell.indistinguishable) text = "≈" + text;
  return text;
}

namespace {

// the group's table: the reference rows, then a row per law
TextTable GroupTable(const HeadlineGroup& g) {
  TextTable t;
  bool any_frontier = false;
  t.header = {"controller"};
  for (const HeadlineColumn& c : g.columns) {
    t.header.push_back(c.label);
    any_frontier = any_frontier || c.frontier;
  }
  std::vector<std::string> passive{"0 V passive a_w m/s²"};
  std::vector<std::string> best{"best passive a_w m/s²"};
  for (const HeadlineColumn& c : g.columns) {
    passive.push_back(FormatWith("%.3f", c.passive_a_w_m_per_s2));
    if (!c.frontier) {
      best.emplace_back("—");
      continue;
    }
    std::string setting = c.best_passive == "passive" ? "0V" : c.best_passive.substr(c.best_passive.find('@') + 1);
    best.push_back(FormatWith("%.3f", c.best_passive_a_w_m_per_s2) + " " + setting);
  }
  t.rows.push_back(passive);
  if (any_frontier) t.rows.push_back(best);
  for (const HeadlineRow& row : g.rows) {
    std::vector<std::string> cells{row.controller};
    for (const HeadlineCell& cell : row.cells) cells.push_back(HeadlineCellText(cell));
    t.rows.push_back(cells);
  }
  return t;
}

std::string GroupCaption(const HeadlineGroup& g) {
  bool frontier = false;
  bool plain = false;
  int roads = 0;
  for (const HeadlineColumn& c : g.columns) {
    (c.frontier ? frontier : plain) = true;
    roads = std::max(roads, c.roads);
  }
  std::string what = frontier && plain ? "frontier gain % where the scenario has a frontier, else a_w reduction vs 0 V passive %"
                     : frontier        ? "frontier gain % (a_w below the passive frontier at the same stroke)"
                                       : "a_w reduction vs 0 V passive %";
  return g.title + ": " + what + ", up to " + std::to_string(roads) + (roads == 1 ? " road" : " roads");
}

}  // namespace

std::string HeadlineText(const std::vector<HeadlineGroup>& groups) {
  std::ostringstream out;
  out << "Headline (positive: better than passive; mean ± 95 % interval over roads; [best]; ≈ "
         "indistinguishable from passive):\n";
  for (const HeadlineGroup& g : groups) {
    out << "\n" << GroupCaption(g) << "\n" << GroupTable(g).Plain(false);
    for (const std::string& n : g.notes) out << n << "\n";
  }
  return out.str();
}

std::string HeadlineMarkdown(const std::vector<HeadlineGroup>& groups) {
  std::ostringstream out;
  out << "## Headline\n\nPer scenario group, each controller's frontier gain (a_w below the passive frontier at "
         "the same stroke RMS) where the scenario has a passive frontier, else its a_w reduction against 0 V "
         "passive; % (positive: better), the mean over roads ± the 95 % interval, paired by road. [best] is the "
         "best of its column; ≈ marks an interval that includes zero (indistinguishable from passive). Rows are "
         "ranked by their mean over the columns.\n\n";
  for (const HeadlineGroup& g : groups) {
    out << "### " << GroupCaption(g) << "\n\n" << GroupTable(g).Markdown() << "\n";
    for (const std::string& n : g.notes) out << "- " << n << "\n";
    if (!g.notes.empty()) out << "\n";
  }
  return out.str();
}

std::vector<LatencyRow> ControlCycleLatency(const std::vector<RunRecord>& records) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> p50;
  std::map<std::string, LatencyRow> rows;
  for (const RunRecord& r : records) {
    if (r.missing || r.status != RunStatus::kOk || r.timing.control_cycle.max_s <= 0.0) continue;
    AddOnce(order, r.controller);
    LatencyRow& row = rows[r.controller];
    row.controller = r.controller;
    row.p99_us = std::max(row.p99_us, 1e6 * r.timing.control_cycle.p99_s);
    row.max_us = std::max(row.max_us, 1e6 * r.timing.control_cycle.max_s);
    ++row.runs;
    p50[r.controller].push_back(1e6 * r.timing.control_cycle.p50_s);
  }
  std::vector<LatencyRow> out;
  out.reserve(order.size());
  for (const std::string& c : order) {
    std::vector<double>& v = p50[c];
    std::sort(v.begin(), v.end());
    LatencyRow row = rows[c];
    row.p50_us = v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    out.push_back(row);
  }
  return out;
}

std::string LatencyHeadline(const std::vector<LatencyRow>& rows, double budget_s) {
  if (rows.empty()) return "";
  const auto worst_p99 = std::max_element(rows.begin(), rows.end(), [](const LatencyRow& a, const LatencyRow& b) {
    return a.p99_us < b.p99_us;
  });
  const auto worst_max = std::max_element(rows.begin(), rows.end(), [](const LatencyRow& a, const LatencyRow& b) {
    return a.max_us < b.max_us;
  });
  const double budget_us = 1e6 * budget_s;
  return "Control cycle (in-run, simulated time): p99 ≤ " + FormatWith("%.2f", worst_p99->p99_us) + " µs (" +
         worst_p99->controller + "), max " + FormatWith("%.1f", worst_max->max_us) + " µs (" + worst_max->controller +
         ") against the " + FormatWith("%.0f", budget_us) + " µs control period" +
         (worst_max->max_us > budget_us ? ": a cycle overran the period" : "") + ".\n";
}

std::string LatencyMarkdown(const std::vector<LatencyRow>& rows, double budget_s) {
  if (rows.empty()) return "";
  TextTable t;
  t.header = {"controller", "runs", "p50 µs (median of runs)", "p99 µs (worst run)", "max µs (worst run)",
              "max / period"};
  for (const LatencyRow& r : rows) {
    t.rows.push_back({r.controller, std::to_string(r.runs), FormatWith("%.3f", r.p50_us), FormatWith("%.3f", r.p99_us),
                      FormatWith("%.1f", r.max_us), FormatWith("%.4f", r.max_us / (1e6 * budget_s))});
  }
  return "## Control-cycle latency\n\nObservation → controller → gate and inverse model → command, timed in every "
         "run with steady_clock (the cost of a cycle inside a simulation, not a paced real-time loop), against "
         "the control period dt_ctrl_s = " + FormatWith("%.0f", 1e6 * budget_s) + " µs.\n\n" + t.Markdown() + "\n";
}

}  // namespace seatbench::bench
