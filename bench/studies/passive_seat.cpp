#include "bench/studies/passive_seat.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "io/format.hpp"

namespace seatbench::bench {

namespace {

constexpr double kNoSeatValue = std::numeric_limits<double>::quiet_NaN();

// one run's figures the references read
struct SeatRoadPoint {
  double a_w = kNoSeatValue;
  double impacts = 0.0;
};

double SeatMetric(const RunRecord& r, const char* key, double fallback) {
  const auto it = r.metrics.find(key);
  return it == r.metrics.end() ? fallback : it->second;
}

using SeatRoads = std::map<int, SeatRoadPoint>;

double SeatAverage(const std::vector<double>& v) {
  if (v.empty()) return kNoSeatValue;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double SeatMeanAw(const SeatRoads& runs) {
  std::vector<double> v;
  for (const auto& [road, p] : runs) v.push_back(p.a_w);
  return SeatAverage(v);
}

// the mean over the roads both ran of `a` / `b` (a_w)
double SeatAwRatio(const SeatRoads& a, const SeatRoads& b) {
  std::vector<double> v;
  for (const auto& [road, p] : a) {
    const auto it = b.find(road);
    if (it != b.end()) v.push_back(p.a_w / it->second.a_w);
  }
  return SeatAverage(v);
}

// per road both ran: 100 (reference − law) / reference
PairedFigure SeatReduction(const SeatRoads& reference, const SeatRoads& law) {
  std::vector<double> per_road;
  for (const auto& [road, p] : law) {
    const auto it = reference.find(road);
    if (it != reference.end()) per_road.push_back(100.0 * (it->second.a_w - p.a_w) / it->second.a_w);
  }
  return MakePairedFigure(per_road);
}

PairedFigure NoSeatFigure() {
  PairedFigure f;
  f.mean = f.half_width = kNoSeatValue;
  return f;
}

std::string SeatSigned(const PairedFigure& f) { return io::FormatWith("%+.1f", f.mean) + " %"; }

}  // namespace

PairedFigure BlockMean(const std::vector<PairedFigure>& per_input) {
  std::vector<double> means;
  double variance = 0.0;
  bool interval = true;
  int n = std::numeric_limits<int>::max();
  for (const PairedFigure& f : per_input) {
    if (!std::isfinite(f.mean)) continue;
    means.push_back(f.mean);
    if (std::isfinite(f.half_width)) {
      variance += f.half_width * f.half_width;
    } else {
      interval = false;
    }
    n = std::min(n, f.n);
  }
  PairedFigure out;
  if (means.empty()) return NoSeatFigure();
  out.mean = SeatAverage(means);
  out.n = n;
  out.half_width = interval ? std::sqrt(variance) / static_cast<double>(means.size()) : kNoSeatValue;
  out.distinguishable = std::isfinite(out.half_width) && std::abs(out.mean) > out.half_width;
  return out;
}

std::vector<PassiveSeat> ComputePassiveSeats(const std::vector<RunRecord>& records,
                                             const std::vector<Frontier>& frontiers) {
  using Layer = controllers::ActuationLayer;
  const auto has_frontier = [&](const std::string& scenario, Layer layer) {
    return std::any_of(frontiers.begin(), frontiers.end(),
                       [&](const Frontier& f) { return f.scenario == scenario && f.layer == layer; });
  };
  // (block, layer) in record order; per key its inputs, and per (input, controller) the runs by road
  using Key = std::pair<int, Layer>;
  std::vector<Key> keys;
  std::map<Key, std::vector<std::string>> inputs, controllers;
  std::map<std::tuple<int, Layer, std::string, std::string>, SeatRoads> runs;
  for (const RunRecord& r : records) {
    if (!has_frontier(r.scenario, r.layer)) continue;
    const Key key{r.block, r.layer};
    if (!inputs.contains(key)) keys.push_back(key);
    auto& in = inputs[key];
    if (std::find(in.begin(), in.end(), r.scenario) == in.end()) in.push_back(r.scenario);
    auto& cs = controllers[key];
    if (std::find(cs.begin(), cs.end(), r.controller) == cs.end()) cs.push_back(r.controller);
    const double a_w = SeatMetric(r, "seat_a_w_m_per_s2", kNoSeatValue);
    if (r.missing || r.status != RunStatus::kOk || !(std::isfinite(a_w) && a_w > 0.0)) continue;
    runs[{r.block, r.layer, r.scenario, r.controller}][r.repetition] = {a_w, SeatMetric(r, "end_stop_impact_count", 0.0)};
  }
  const auto runs_of = [&](const Key& key, const std::string& input, const std::string& controller) -> const SeatRoads& {
    static const SeatRoads kNone;
    const auto it = runs.find({key.first, key.second, input, controller});
    return it == runs.end() ? kNone : it->second;
  };

  std::vector<PassiveSeat> out;
  for (const Key& key : keys) {
    PassiveSeat seat;
    std::tie(seat.block, seat.layer) = key;
    seat.inputs = inputs.at(key);
    // the candidates: passive settings that ran on every input, in voltage order
    std::vector<std::pair<double, std::string>> settings;
    std::vector<std::string> laws;
    for (const std::string& c : controllers.at(key)) {
      double v = 0.0;
      if (!PassiveVoltage(c, &v)) {
        laws.push_back(c);
        continue;
      }
      const bool everywhere = std::all_of(seat.inputs.begin(), seat.inputs.end(),
                                          [&](const std::string& in) { return !runs_of(key, in, c).empty(); });
      if (everywhere) settings.emplace_back(v, c);
    }
    std::sort(settings.begin(), settings.end());
    if (settings.empty() || settings.front().second != "passive") continue;  // no 0 V reference
    for (const auto& [v, c] : settings) {
      SeatCandidate cand{c, v, 0.0, 0.0, true};
      std::vector<double> ratios;
      for (const std::string& in : seat.inputs) {
        const SeatRoads& s = runs_of(key, in, c);
        ratios.push_back(SeatAwRatio(s, runs_of(key, in, "passive")));
        double impacts = 0.0;
        for (const auto& [road, p] : s) impacts += p.impacts;
        impacts /= static_cast<double>(s.size());
        cand.impacts += impacts;
        cand.impact_free = cand.impact_free && impacts == 0.0;
      }
      cand.mean_ratio = SeatAverage(ratios);
      seat.candidates.push_back(cand);
    }
    // impact-free first, then the fewest impacts; the least mean ratio; ties: the lower voltage
    const auto better = [](const SeatCandidate& a, const SeatCandidate& b) {
      if (a.impact_free != b.impact_free) return a.impact_free;
      if (!a.impact_free && a.impacts != b.impacts) return a.impacts < b.impacts;
      return a.mean_ratio < b.mean_ratio;
    };
    const SeatCandidate* chosen = &seat.candidates.front();
    for (const SeatCandidate& c : seat.candidates) {
      if (better(c, *chosen)) chosen = &c;
    }
    seat.setting = chosen->controller;
    seat.voltage_v = chosen->voltage_v;
    for (const std::string& in : seat.inputs) {
      seat.zero_v_a_w_m_per_s2.push_back(SeatMeanAw(runs_of(key, in, "passive")));
      seat.seat_a_w_m_per_s2.push_back(SeatMeanAw(runs_of(key, in, seat.setting)));
      std::string best = "passive";
      double best_a_w = kNoSeatValue;
      for (const Frontier& f : frontiers) {
        if (f.scenario != in || f.layer != seat.layer) continue;
        best = f.best_passive;
        for (const PassiveSetting& p : f.passive) {
          if (p.controller == best) best_a_w = p.mean.a_w_m_per_s2;
        }
      }
      seat.frontier_best.push_back(best);
      seat.frontier_best_a_w_m_per_s2.push_back(best_a_w);
    }
    for (const std::string& law : laws) {
      LawReferences refs;
      refs.controller = law;
      std::vector<PairedFigure> zero, vs_seat, gain;
      for (const std::string& in : seat.inputs) {
        ReferenceFigures r{NoSeatFigure(), NoSeatFigure(), NoSeatFigure()};
        const SeatRoads& mine = runs_of(key, in, law);
        if (!mine.empty()) {
          r.vs_seat_pct = SeatReduction(runs_of(key, in, seat.setting), mine);
          for (const Frontier& f : frontiers) {
            if (f.scenario != in || f.layer != seat.layer) continue;
            for (const ControllerVerdict& v : f.controllers) {
              if (v.controller != law) continue;
              r.vs_zero_v_pct = v.reduction_vs_passive_pct;
              r.frontier_gain_pct = v.frontier_gain_pct;
            }
          }
        }
        zero.push_back(r.vs_zero_v_pct);
        vs_seat.push_back(r.vs_seat_pct);
        gain.push_back(r.frontier_gain_pct);
        // two references that tell opposite stories about the same law on the same input; a
        // figure under half a percent (however tight its interval) tells no story either way
        const auto opposite = [](const PairedFigure& a, const PairedFigure& b) {
          constexpr double kStoryPct = 0.5;
          return a.distinguishable && b.distinguishable && std::abs(a.mean) >= kStoryPct &&
                 std::abs(b.mean) >= kStoryPct && (a.mean > 0.0) != (b.mean > 0.0);
        };
        if (opposite(r.vs_seat_pct, r.frontier_gain_pct)) {
          seat.sign_changes.push_back(law + " on " + in + ": " + SeatSigned(r.vs_seat_pct) + " vs the passive seat, " +
                                      SeatSigned(r.frontier_gain_pct) + " vs the frontier");
        } else if (opposite(r.vs_zero_v_pct, r.vs_seat_pct)) {
          seat.sign_changes.push_back(law + " on " + in + ": " + SeatSigned(r.vs_zero_v_pct) + " vs 0 V passive, " +
                                      SeatSigned(r.vs_seat_pct) + " vs the passive seat");
        }
        refs.inputs.push_back(r);
      }
      refs.block_mean = {BlockMean(zero), BlockMean(vs_seat), BlockMean(gain)};
      seat.laws.push_back(std::move(refs));
    }
    out.push_back(std::move(seat));
  }
  return out;
}

Json PassiveSeatsJson(const std::vector<PassiveSeat>& seats) {
  const auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  const auto figure = PairedFigureJson;
  const auto references = [&](const ReferenceFigures& r) {
    return Json{{"a_w_reduction_vs_zero_v_pct", figure(r.vs_zero_v_pct)},
                {"a_w_reduction_vs_passive_seat_pct", figure(r.vs_seat_pct)},
                {"frontier_gain_pct", figure(r.frontier_gain_pct)}};
  };
  Json out = Json::array();
  for (const PassiveSeat& s : seats) {
    Json j{{"block", s.block},
           {"layer", std::string(plant::EnumToString(s.layer))},
           {"inputs", s.inputs},
           {"passive_seat", s.setting},
           {"voltage_v", s.voltage_v},
           {"candidates", Json::array()},
           {"per_input", Json::array()},
           {"controllers", Json::array()},
           {"sign_changes", s.sign_changes}};
    for (const SeatCandidate& c : s.candidates) {
      j["candidates"].push_back({{"controller", c.controller}, {"voltage_v", c.voltage_v},
                                 {"mean_a_w_ratio_to_zero_v", number(c.mean_ratio)},
                                 {"end_stop_impacts_per_run", c.impacts}, {"impact_free", c.impact_free}});
    }
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      j["per_input"].push_back({{"scenario", s.inputs[i]},
                                {"zero_v_a_w_m_per_s2", number(s.zero_v_a_w_m_per_s2[i])},
                                {"passive_seat_a_w_m_per_s2", number(s.seat_a_w_m_per_s2[i])},
                                {"frontier_best", s.frontier_best[i]},
                                {"frontier_best_a_w_m_per_s2", number(s.frontier_best_a_w_m_per_s2[i])}});
    }
    for (const LawReferences& law : s.laws) {
      Json l{{"controller", law.controller}, {"block_mean", references(law.block_mean)}, {"per_input", Json::array()}};
      for (std::size_t i = 0; i < s.inputs.size(); ++i) {
        Json in = references(law.inputs[i]);
        in["scenario"] = s.inputs[i];
        l["per_input"].push_back(in);
      }
      j["controllers"].push_back(l);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace seatbench::bench
