#include "bench/studies/headline_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "damper/mr_damper_params.hpp"
#include "io/format.hpp"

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

std::string JoinWith(const std::vector<std::string>& list, const char* separator) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : separator) + s;
  return out;
}
std::string Join(const std::vector<std::string>& list) { return JoinWith(list, ", "); }

// a law's end-stop impacts per run noted when this much above the passive seat's
constexpr double kStopImpactsNoted = 0.5;

bool IsLaw(const std::string& controller) {
  double v = 0.0;
  return controller != "passive" && !PassiveVoltage(controller, &v);
}

// the group's columns with their references
// the passive seat of (block, layer) that has `scenario` among its inputs, else nullptr
const PassiveSeat* SeatOf(const std::vector<PassiveSeat>& seats, const std::vector<int>& blocks, ActuationLayer layer,
                          const std::string& scenario) {
  for (const PassiveSeat& s : seats) {
    if (s.layer == layer && std::find(blocks.begin(), blocks.end(), s.block) != blocks.end() &&
        std::find(s.inputs.begin(), s.inputs.end(), scenario) != s.inputs.end()) {
      return &s;
    }
  }
  return nullptr;
}

std::vector<HeadlineColumn> Columns(const std::vector<RunRecord>& records, const std::vector<int>& blocks,
                                    const std::vector<Frontier>& frontiers, const std::vector<PassiveSeat>& seats,
                                    double yield_force_n) {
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
    c.label = scenario + (layer == layers.front() ? "" : "/" + std::string(plant::EnumToString(layer)));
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
          c.impacts = "0 V passive hits the end stops (" + io::FormatWith("%.1f", p.impacts) + " impacts per run): the best "
                      "passive setting is the best without impacts";
        }
      }
    }
    if (const PassiveSeat* seat = SeatOf(seats, blocks, layer, scenario)) {
      const auto at = std::find(seat->inputs.begin(), seat->inputs.end(), scenario) - seat->inputs.begin();
      c.seat = seat->setting;
      c.seat_a_w_m_per_s2 = seat->seat_a_w_m_per_s2[static_cast<std::size_t>(at)];
    }
    const double force_rms = MeanMetric(passive, "damper_force_rms_n");
    if (force_rms < kLockedForceShare * yield_force_n) {
      c.locked = "stroke RMS " + io::FormatWith("%.2f", 1e3 * MeanMetric(passive, "stroke_rms_m")) + " mm, damper force RMS " +
                 io::FormatWith("%.0f", force_rms) + " N";
    }
    out.push_back(std::move(c));
  }
  // a block-mean column after each seat's inputs
  for (const PassiveSeat& seat : seats) {
    if (std::find(blocks.begin(), blocks.end(), seat.block) == blocks.end()) continue;
    HeadlineColumn c;
    c.layer = seat.layer;
    c.label = "block mean" + (seat.layer == layers.front() ? "" : "/" + std::string(plant::EnumToString(seat.layer)));
    c.block_mean = true;
    c.frontier = true;
    c.seat = seat.setting;
    c.roads = 0;
    c.passive_a_w_m_per_s2 = c.best_passive_a_w_m_per_s2 = c.seat_a_w_m_per_s2 = std::nan("");
    out.push_back(std::move(c));
  }
  return out;
}

// the law's cell on a column: its gain over the block's passive seat (frontier columns; the
// block mean on a block-mean column), else its a_w reduction vs 0 V passive
HeadlineCell Cell(const std::vector<RunRecord>& records, const std::vector<int>& blocks,
                  const std::vector<PassiveSeat>& seats, const HeadlineColumn& c, const std::string& law) {
  HeadlineCell cell;
  if (c.block_mean) {
    for (const PassiveSeat& seat : seats) {
      if (seat.layer != c.layer || std::find(blocks.begin(), blocks.end(), seat.block) == blocks.end()) continue;
      for (const LawReferences& l : seat.laws) {
        if (l.controller != law) continue;
        cell.present = true;
        cell.figure = l.block_mean.vs_seat_pct;
      }
    }
    cell.indistinguishable = cell.present && std::isfinite(cell.figure.half_width) && !cell.figure.distinguishable;
    return cell;
  }
  const auto runs = RunsOf(records, blocks, c.layer, c.scenario, law);
  if (runs.empty()) return cell;
  cell.present = true;
  cell.a_w_m_per_s2 = MeanMetric(runs, "seat_a_w_m_per_s2");
  cell.stroke_rms_m = MeanMetric(runs, "stroke_rms_m");
  const ReferenceFigures* refs = nullptr;
  if (const PassiveSeat* seat = SeatOf(seats, blocks, c.layer, c.scenario)) {
    const auto at = static_cast<std::size_t>(std::find(seat->inputs.begin(), seat->inputs.end(), c.scenario) -
                                             seat->inputs.begin());
    for (const LawReferences& l : seat->laws) {
      if (l.controller == law) refs = &l.inputs[at];
    }
  }
  if (refs != nullptr) {
    cell.figure = refs->vs_seat_pct;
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
std::vector<std::string> Notes(const std::vector<RunRecord>& records, const HeadlineGroup& g,
                               const std::vector<PassiveSeat>& seats, double phi_max_v, double yield_force_n) {
  std::vector<std::string> locked, single, idle, impacts;
  int spread = 0;
  int spread_roads = 0;
  for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
    const HeadlineColumn& c = g.columns[ci];
    if (c.block_mean) continue;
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
                    io::FormatWith("%.0f", yield_force_n) +
                    " N, the damper is locked: no voltage makes it softer than at 0 V, so no law can do much better than "
                    "passive.");
  }
  if (!idle.empty()) {
    notes.push_back("≈ " + Join(idle) + ": mean command below " + io::FormatWith("%.2f", kIdleCommandShare * phi_max_v) +
                    " V, the law acts as 0 V passive.");
  }
  if (spread > 0) {
    notes.push_back("≈ " + std::to_string(spread) + (spread == 1 ? " cell" : " cells") +
                    ": within the spread over " + std::to_string(spread_roads) +
                    " roads (more roads, --repetitions, would tell).");
  }
  if (!single.empty()) notes.push_back(Join(single) + ": one run (a deterministic input), no interval.");
  notes.insert(notes.end(), impacts.begin(), impacts.end());
  // a law's a_w bought by hitting the stops the passive seat is chosen to stay off
  std::vector<std::string> stops;
  for (std::size_t ci = 0; ci < g.columns.size(); ++ci) {
    const HeadlineColumn& c = g.columns[ci];
    if (c.block_mean || c.seat.empty()) continue;
    const double seat = MeanMetric(RunsOf(records, g.blocks, c.layer, c.scenario, c.seat), "end_stop_impact_count");
    std::vector<std::string> laws;
    for (const HeadlineRow& row : g.rows) {
      const double law = MeanMetric(RunsOf(records, g.blocks, c.layer, c.scenario, row.controller), "end_stop_impact_count");
      if (law >= seat + kStopImpactsNoted) laws.push_back(row.controller + " " + io::FormatWith("%.1f", law));
    }
    if (!laws.empty()) {
      stops.push_back(c.label + " (passive seat " + io::FormatWith("%.1f", seat) + "): " + Join(laws));
    }
  }
  if (!stops.empty()) {
    notes.push_back("end-stop impacts per run, laws at least " + io::FormatWith("%.1f", kStopImpactsNoted) +
                    " above the passive seat (their a_w counts no impact): " + JoinWith(stops, "; ") + ".");
  }
  for (const PassiveSeat& seat : seats) {
    if (std::find(g.blocks.begin(), g.blocks.end(), seat.block) == g.blocks.end()) continue;
    std::string ratio = "n/a";
    for (const SeatCandidate& cand : seat.candidates) {
      if (cand.controller == seat.setting) ratio = io::FormatWith("%.3f", cand.mean_ratio);
    }
    notes.push_back("passive seat: " + seat.setting + " on every input (block-mean a_w " + ratio +
                    " × 0 V passive's); the per-input frontier rebuilds the seat for each input (tables.md: all "
                    "three references per law).");
    if (!seat.sign_changes.empty()) {
      notes.push_back(std::to_string(seat.sign_changes.size()) + " law/input pair(s) change sign between references, e.g. " +
                      seat.sign_changes.front() + ".");
    }
  }
  return notes;
}

// "@tuned: …; at their own gains (block mean): add +7.9 (tuned +8.2), …": the rows the
// headline left out for their tuned twins, on the block-mean column (else the rows' score)
std::string UntunedNote(const std::vector<RunRecord>& records, const HeadlineGroup& g,
                        const std::vector<PassiveSeat>& seats, const std::vector<std::string>& untuned) {
  const auto mean_column = std::find_if(g.columns.begin(), g.columns.end(),
                                        [](const HeadlineColumn& c) { return c.block_mean; });
  std::vector<std::string> items;
  for (const std::string& law : untuned) {
    const auto tuned = std::find_if(g.rows.begin(), g.rows.end(), [&](const HeadlineRow& r) {
      return r.controller == law + std::string(kTunedSuffix);
    });
    if (tuned == g.rows.end()) continue;
    if (mean_column == g.columns.end()) {
      items.push_back(law);
      continue;
    }
    const auto ci = static_cast<std::size_t>(mean_column - g.columns.begin());
    const HeadlineCell own = Cell(records, g.blocks, seats, *mean_column, law);
    items.push_back(law + " " + io::FormatWith("%+.1f", own.figure.mean) + " (tuned " +
                    io::FormatWith("%+.1f", tuned->cells[ci].figure.mean) + ")");
  }
  return "@tuned: gains tuned for this block, every law by the same swarm and budget on training roads apart "
         "from these (the preset's fit.tuning); at their own gains (tables.md)" +
         std::string(mean_column == g.columns.end() ? ": " : ", block mean: ") + Join(items) + ".";
}

}  // namespace

std::vector<HeadlineGroup> ComputeHeadline(const std::vector<RunRecord>& records, const Config& config,
                                           const std::vector<HeadlineBlock>& blocks) {
  const std::vector<Frontier> frontiers = ComputeFrontiers(records);
  const std::vector<PassiveSeat> seats = ComputePassiveSeats(records, frontiers);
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
      AddOnce(layers, std::string(plant::EnumToString(r.layer)));
      if (IsLaw(r.controller)) AddOnce(laws, r.controller);
    }
    g.block_names = names;
    g.title = Join(names) + (first.detail.empty() ? "" : " (" + first.detail + ")") +
              (layers.size() == 1 ? " — layer " : " — layers ") + Join(layers);
    g.columns = Columns(records, members, frontiers, seats, first.yield_force_0v_n);
    // a law run at its own and at tuned gains shows once, tuned (docs/model.md §12.7); its
    // default gains' block mean goes to a note
    const std::vector<std::string> untuned = UntunedTwins(laws);
    for (const std::string& law : laws) {
      if (std::find(untuned.begin(), untuned.end(), law) != untuned.end()) continue;
      HeadlineRow row;
      row.controller = law;
      for (const HeadlineColumn& c : g.columns) row.cells.push_back(Cell(records, members, seats, c, law));
      g.rows.push_back(std::move(row));
    }
    // the score: the mean over the columns every law ran on (all columns when there are none)
    std::vector<bool> common(g.columns.size(), true);
    for (std::size_t ci = 0; ci < common.size(); ++ci) common[ci] = !g.columns[ci].block_mean;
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
        if (g.columns[ci].block_mean) continue;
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
    g.notes = Notes(records, g, seats, config.spec.damper.phi_max_v, first.yield_force_0v_n);
    if (!untuned.empty()) g.notes.push_back(UntunedNote(records, g, seats, untuned));
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<LatencyRow> ControlCycleLatency(const std::vector<RunRecord>& records, double period_s) {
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
    row.stalled_runs += r.timing.control_cycle.max_s > period_s ? 1 : 0;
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

Json HeadlineReferencesJson(const std::vector<HeadlineGroup>& groups) {
  Json out = Json::array();
  for (const HeadlineGroup& g : groups) {
    Json columns = Json::array();
    for (const HeadlineColumn& c : g.columns) {
      if (c.block_mean) continue;
      Json col{{"scenario", c.scenario},
               {"layer", std::string(plant::EnumToString(c.layer))},
               {"roads", c.roads},
               {"zero_v_passive_a_w_m_per_s2", c.passive_a_w_m_per_s2}};
      if (c.frontier) {
        double voltage_v = 0.0;
        PassiveVoltage(c.seat, &voltage_v);
        col["passive_seat"] = {{"setting", c.seat}, {"voltage_v", voltage_v}, {"a_w_m_per_s2", c.seat_a_w_m_per_s2}};
        col["frontier_best"] = {{"setting", c.best_passive}, {"a_w_m_per_s2", c.best_passive_a_w_m_per_s2}};
      }
      columns.push_back(std::move(col));
    }
    out.push_back({{"title", g.title}, {"blocks", g.block_names}, {"columns", columns}});
  }
  return out;
}

}  // namespace seatbench::bench
