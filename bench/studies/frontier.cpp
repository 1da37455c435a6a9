#include "bench/studies/frontier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "analysis/inference.hpp"
#include "bench/engine/config.hpp"

namespace seatbench::bench {

namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// one run's point (the metrics a frontier reads); false when the run has none (failed, missing)
bool ReadPoint(const RunRecord& r, OperatingPoint* p) {
  if (r.missing || r.status != RunStatus::kOk) return false;
  const auto get = [&](const char* key, double fallback) {
    const auto it = r.metrics.find(key);
    return it == r.metrics.end() ? fallback : it->second;
  };
  p->mean = {get("stroke_rms_m", kNoValue), get("seat_a_w_m_per_s2", kNoValue)};
  p->vdv_m_per_s1_75 = get("seat_vdv_m_per_s1_75", kNoValue);
  p->stroke_peak_m = get("stroke_max_abs_m", kNoValue);
  p->impacts = get("end_stop_impact_count", 0.0);
  p->seat_pct = get("seat_seat_pct", kNoValue);
  return std::isfinite(p->mean.stroke_rms_m) && std::isfinite(p->mean.a_w_m_per_s2) && p->mean.a_w_m_per_s2 > 0.0;
}

double Percent(double reference, double value) { return 100.0 * (reference - value) / reference; }

// the runs of one law on one (scenario, layer), by repetition
using ByRoad = std::map<int, OperatingPoint>;

// the means over the given roads of one law's runs
OperatingPoint MeanOver(const std::string& law, const ByRoad& runs, const std::vector<int>& roads) {
  OperatingPoint m;
  m.controller = law;
  for (int r : roads) {
    const OperatingPoint& p = runs.at(r);
    m.mean.stroke_rms_m += p.mean.stroke_rms_m;
    m.mean.a_w_m_per_s2 += p.mean.a_w_m_per_s2;
    m.vdv_m_per_s1_75 += p.vdv_m_per_s1_75;
    m.stroke_peak_m += p.stroke_peak_m;
    m.impacts += p.impacts;
    m.seat_pct += p.seat_pct;
  }
  const double n = static_cast<double>(roads.size());
  m.mean.stroke_rms_m /= n;
  m.mean.a_w_m_per_s2 /= n;
  m.vdv_m_per_s1_75 /= n;
  m.stroke_peak_m /= n;
  m.impacts /= n;
  m.seat_pct /= n;
  return m;
}

}  // namespace

PairedFigure MakePairedFigure(const std::vector<double>& per_road) {
  PairedFigure f;
  f.n = static_cast<int>(per_road.size());
  if (per_road.empty()) {
    f.mean = f.half_width = kNoValue;
    return f;
  }
  const analysis::MeanInterval ci = analysis::MeanConfidenceInterval(per_road, 0.95);
  f.mean = ci.mean;
  f.half_width = ci.half_width;
  f.distinguishable = f.n >= 2 && (ci.lower > 0.0 || ci.upper < 0.0);
  return f;
}

std::vector<TradeOffPoint> FrontierCurve(std::vector<TradeOffPoint> points) {
  std::sort(points.begin(), points.end(), [](const TradeOffPoint& a, const TradeOffPoint& b) {
    return std::tie(a.stroke_rms_m, a.a_w_m_per_s2) < std::tie(b.stroke_rms_m, b.a_w_m_per_s2);
  });
  // W ascending: a point is non-dominated when its J is below every J at less or equal W
  std::vector<TradeOffPoint> curve;
  for (const TradeOffPoint& p : points) {
    if (curve.empty() || p.a_w_m_per_s2 < curve.back().a_w_m_per_s2) curve.push_back(p);
  }
  return curve;
}

double FrontierValue(const std::vector<TradeOffPoint>& curve, double w, bool* clipped) {
  if (clipped != nullptr) *clipped = false;
  if (curve.empty()) return kNoValue;
  if (w <= curve.front().stroke_rms_m || w >= curve.back().stroke_rms_m) {
    const bool at_front = w <= curve.front().stroke_rms_m;
    const TradeOffPoint& end = at_front ? curve.front() : curve.back();
    if (clipped != nullptr) *clipped = w != end.stroke_rms_m;
    return end.a_w_m_per_s2;
  }
  // the segment [a, b] with a.W < w <= b.W
  const auto b = std::lower_bound(curve.begin(), curve.end(), w,
                                  [](const TradeOffPoint& p, double x) { return p.stroke_rms_m < x; });
  if (b->stroke_rms_m == w) return b->a_w_m_per_s2;
  const auto a = b - 1;
  const double s = (w - a->stroke_rms_m) / (b->stroke_rms_m - a->stroke_rms_m);
  return a->a_w_m_per_s2 + s * (b->a_w_m_per_s2 - a->a_w_m_per_s2);
}

bool PassiveVoltage(const std::string& controller, double* voltage_v) {
  if (controller.rfind("passive", 0) != 0) return false;
  try {
    const ControllerLabel label = ParseControllerLabel(controller);
    if (label.law != "passive") return false;
    *voltage_v = label.params.contains("voltage_v") ? label.params["voltage_v"].get<double>() : 0.0;
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

std::vector<Frontier> ComputeFrontiers(const std::vector<RunRecord>& records) {
  // (scenario, layer) in record order, and per law the runs by road
  using Key = std::pair<std::string, controllers::ActuationLayer>;
  std::vector<Key> order;
  std::map<Key, std::vector<std::string>> laws;  // in record order
  std::map<Key, std::map<std::string, ByRoad>> runs;
  for (const RunRecord& r : records) {
    const Key key{r.scenario, r.layer};
    if (!runs.contains(key)) order.push_back(key);
    auto& by_law = runs[key];
    if (!by_law.contains(r.controller)) laws[key].push_back(r.controller);
    OperatingPoint p;
    auto& by_road = by_law[r.controller];
    if (ReadPoint(r, &p)) by_road[r.repetition] = p;
  }

  std::vector<Frontier> out;
  for (const Key& key : order) {
    Frontier f;
    std::tie(f.scenario, f.layer) = key;
    const auto& by_law = runs.at(key);
    std::vector<std::pair<double, std::string>> settings;
    for (const std::string& law : laws.at(key)) {
      double v = 0.0;
      if (PassiveVoltage(law, &v)) settings.emplace_back(v, law);
    }
    std::sort(settings.begin(), settings.end());
    if (settings.size() < 2 || settings.front().first != 0.0) continue;
    // the roads on which every passive setting ran
    std::vector<int> roads;
    for (const auto& run : by_law.at(settings.front().second)) {
      const int rep = run.first;
      const bool all = std::all_of(settings.begin(), settings.end(),
                                   [&](const auto& s) { return by_law.at(s.second).contains(rep); });
      if (all) roads.push_back(rep);
    }
    f.roads = static_cast<int>(roads.size());
    if (roads.empty()) continue;

    std::vector<TradeOffPoint> means;
    means.reserve(settings.size());
    f.passive.reserve(settings.size());
    for (const auto& [v, law] : settings) {
      PassiveSetting setting;
      static_cast<OperatingPoint&>(setting) = MeanOver(law, by_law.at(law), roads);
      setting.voltage_v = v;
      means.push_back(setting.mean);
      f.passive.push_back(std::move(setting));
    }
    f.curve = FrontierCurve(means);
    for (PassiveSetting& s : f.passive) {
      s.on_frontier = std::any_of(f.curve.begin(), f.curve.end(), [&](const TradeOffPoint& c) {
        return c.stroke_rms_m == s.mean.stroke_rms_m && c.a_w_m_per_s2 == s.mean.a_w_m_per_s2;
      });
    }
    // best passive: no impact and least J; if every setting impacts, the fewest impacts
    const auto best = std::min_element(f.passive.begin(), f.passive.end(), [](const PassiveSetting& a,
                                                                             const PassiveSetting& b) {
      const bool a_free = a.impacts == 0.0, b_free = b.impacts == 0.0;
      if (a_free != b_free) return a_free;
      if (!a_free && a.impacts != b.impacts) return a.impacts < b.impacts;
      return a.mean.a_w_m_per_s2 < b.mean.a_w_m_per_s2;
    });
    f.best_passive = best->controller;

    // each road's frontier
    std::map<int, std::vector<TradeOffPoint>> road_curve;
    for (int rep : roads) {
      std::vector<TradeOffPoint> pts;
      pts.reserve(settings.size());
      for (const auto& s : settings) pts.push_back(by_law.at(s.second).at(rep).mean);
      road_curve[rep] = FrontierCurve(pts);
    }
    const ByRoad& zero = by_law.at(settings.front().second);
    const ByRoad& best_runs = by_law.at(f.best_passive);
    for (const std::string& law : laws.at(key)) {
      double v = 0.0;
      if (PassiveVoltage(law, &v)) continue;
      const ByRoad& mine = by_law.at(law);
      std::vector<int> used;
      std::vector<double> vs_passive, vs_best, gain;
      bool clipped_any = false;
      for (int rep : roads) {
        const auto it = mine.find(rep);
        if (it == mine.end()) continue;
        const TradeOffPoint& p = it->second.mean;
        used.push_back(rep);
        vs_passive.push_back(Percent(zero.at(rep).mean.a_w_m_per_s2, p.a_w_m_per_s2));
        vs_best.push_back(Percent(best_runs.at(rep).mean.a_w_m_per_s2, p.a_w_m_per_s2));
        bool clipped = false;
        gain.push_back(Percent(FrontierValue(road_curve.at(rep), p.stroke_rms_m, &clipped), p.a_w_m_per_s2));
        clipped_any = clipped_any || clipped;
      }
      if (used.empty()) continue;
      ControllerVerdict c;
      static_cast<OperatingPoint&>(c) = MeanOver(law, mine, used);
      c.clipped = clipped_any;
      c.reduction_vs_passive_pct = MakePairedFigure(vs_passive);
      c.reduction_vs_best_pct = MakePairedFigure(vs_best);
      c.frontier_gain_pct = MakePairedFigure(gain);
      f.controllers.push_back(std::move(c));
    }
    out.push_back(std::move(f));
  }
  return out;
}

Json PairedFigureJson(const PairedFigure& f) {
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return {{"mean", number(f.mean)}, {"half_width_95", number(f.half_width)}, {"roads", f.n},
          {"distinguishable", f.distinguishable}};
}

namespace {

Json PointJson(const TradeOffPoint& p) {
  return {{"stroke_rms_m", p.stroke_rms_m}, {"seat_a_w_m_per_s2", p.a_w_m_per_s2}};
}

Json OperatingPointJson(const OperatingPoint& o) {
  Json j = PointJson(o.mean);
  j["controller"] = o.controller;
  j["seat_vdv_m_per_s1_75"] = o.vdv_m_per_s1_75;
  j["stroke_max_abs_m"] = o.stroke_peak_m;
  j["end_stop_impact_count"] = o.impacts;
  j["seat_seat_pct"] = o.seat_pct;
  return j;
}

}  // namespace

Json FrontiersJson(const std::vector<Frontier>& frontiers) {
  Json out = Json::array();
  for (const Frontier& f : frontiers) {
    Json j = {{"scenario", f.scenario}, {"layer", std::string(plant::EnumToString(f.layer))},
              {"roads", f.roads}, {"best_passive", f.best_passive}, {"curve", Json::array()},
              {"passive", Json::array()}, {"controllers", Json::array()}};
    for (const TradeOffPoint& p : f.curve) j["curve"].push_back(PointJson(p));
    for (const PassiveSetting& s : f.passive) {
      Json p = OperatingPointJson(s);
      p["voltage_v"] = s.voltage_v;
      p["on_frontier"] = s.on_frontier;
      j["passive"].push_back(p);
    }
    for (const ControllerVerdict& c : f.controllers) {
      Json v = OperatingPointJson(c);
      v["a_w_reduction_vs_passive_pct"] = PairedFigureJson(c.reduction_vs_passive_pct);
      v["a_w_reduction_vs_best_passive_pct"] = PairedFigureJson(c.reduction_vs_best_pct);
      v["frontier_gain_pct"] = PairedFigureJson(c.frontier_gain_pct);
      v["frontier_gain_clipped"] = c.clipped;
      j["controllers"].push_back(v);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace seatbench::bench
