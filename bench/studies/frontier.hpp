#pragma once
// The passive trade-off frontier and the frontier gain (docs/model.md §12.4). Per scenario and
// layer (a scenario runs under one set of parameters in a job, MatrixSpec): passive at constant voltages (passive = 0 V, passive@<v>V the others) maps
// comfort J (seat a_w) against working space W (stroke RMS). The frontier J_f(W) is the
// piecewise-linear curve through the non-dominated passive points (W ascending, J
// descending). For a controller at (J, W):
//   best passive   the passive setting of least mean J with no end-stop impact (all impact:
//                  the fewest impacts, then least J);
//   frontier gain  100 (J_f(W) − J) / J_f(W), W clipped to the frontier's range (flagged):
//                  positive only where the law beats every passive setting using no more travel.
// Every figure is paired by road: computed per repetition (the frontier from that road's
// passive runs) and reported as the mean with its 95 % Student-t half-width over the
// repetitions; "distinguishable" when the interval excludes zero.
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/run_record.hpp"

namespace seatbench::bench {

// the mean of per-road values with its 95 % interval
struct PairedFigure {
  double mean = 0.0;
  double half_width = 0.0;  // NaN with one road (no spread to estimate)
  int n = 0;
  bool distinguishable = false;  // the interval excludes zero (never with one road)
};
PairedFigure MakePairedFigure(const std::vector<double>& per_road);
// {"mean", "half_width_95", "roads", "distinguishable"} (null for a value that is not finite)
Json PairedFigureJson(const PairedFigure& f);

// one (W, J) point
struct TradeOffPoint {
  double stroke_rms_m = 0.0;  // W
  double a_w_m_per_s2 = 0.0;  // J
};

// the frontier through `points`: the non-dominated ones, W ascending (J descending)
std::vector<TradeOffPoint> FrontierCurve(std::vector<TradeOffPoint> points);

// J_f(W) on a curve of FrontierCurve; W outside its range is clipped to the nearest end,
// and *clipped says so
double FrontierValue(const std::vector<TradeOffPoint>& curve, double stroke_rms_m, bool* clipped = nullptr);

// a passive setting or a law on one frontier, means over the roads
struct OperatingPoint {
  std::string controller;
  TradeOffPoint mean;
  double vdv_m_per_s1_75 = 0.0;
  double stroke_peak_m = 0.0;
  double impacts = 0.0;   // end-stop impacts per run (0 without end stops)
  double seat_pct = 0.0;  // SEAT, a_w(seat)/a_w(body or platform) in %
};

struct PassiveSetting : OperatingPoint {
  double voltage_v = 0.0;
  bool on_frontier = false;  // on the frontier of the means
};

struct ControllerVerdict : OperatingPoint {
  PairedFigure reduction_vs_passive_pct;  // a_w against 0 V passive
  PairedFigure reduction_vs_best_pct;     // a_w against the best passive setting
  PairedFigure frontier_gain_pct;
  bool clipped = false;  // its W lay outside the frontier's range on some road
};

struct Frontier {
  std::string scenario;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  int roads = 0;  // repetitions with every passive setting present
  std::vector<PassiveSetting> passive;  // in voltage order
  std::vector<TradeOffPoint> curve;     // the frontier of the means (for figures)
  std::string best_passive;
  std::vector<ControllerVerdict> controllers;  // every non-passive controller, in record order
};

// a frontier per (scenario, layer) with at least two passive settings, in record order
// (the runs of every block on it together); runs that failed or are missing leave their road out of the paired figures
std::vector<Frontier> ComputeFrontiers(const std::vector<RunRecord>& records);

// the voltage of a passive label (passive: 0; passive@1.25V: 1.25); false for other laws
bool PassiveVoltage(const std::string& controller, double* voltage_v);

// summary.json's "frontiers": per frontier its scenario, layer, roads, best passive setting,
// curve, passive settings and every controller's figures (derived from the runs: a reader
// recomputes them, they are not read back)
Json FrontiersJson(const std::vector<Frontier>& frontiers);

}  // namespace seatbench::bench
