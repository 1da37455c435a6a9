#pragma once
// Who a law must beat (docs/model.md §12.6): per matrix block and layer with a passive
// frontier, three references, each paired by road:
//   0 V passive     the MR damper at 0 V on every input (what most papers report);
//   passive seat    one constant voltage chosen once for every input of the block: the setting
//                   with the least block mean of a_w / a_w(0 V) over the inputs, among the
//                   settings with no end-stop impact on any input (if none has none, the fewest
//                   impacts); a real passive seat is built once and meets every road, so this is
//                   the seat a buyer of a semi-active one compares against;
//   frontier        the per-input frontier (frontier.hpp), an oracle that rebuilds the passive
//                   seat for each input.
// A law's figure against each is the mean over roads of its a_w reduction (frontier: gain) in %
// with the 95 % interval, per input and as the block mean over the inputs.
#include <string>
#include <vector>

#include "bench/engine/run_record.hpp"
#include "bench/studies/frontier.hpp"

namespace seatbench::bench {

// one passive setting as a candidate for the block's seat
struct SeatCandidate {
  std::string controller;  // passive, passive@<v>V
  double voltage_v = 0.0;
  double mean_ratio = 0.0;  // block mean over the inputs of the mean over roads of a_w / a_w(0 V)
  double impacts = 0.0;     // end-stop impacts per run, summed over the inputs
  bool impact_free = false;
};

// a law against the three references on one input (or as the block mean)
struct ReferenceFigures {
  PairedFigure vs_zero_v_pct;     // a_w reduction against 0 V passive
  PairedFigure vs_seat_pct;       // a_w reduction against the block's passive seat
  PairedFigure frontier_gain_pct;  // against the per-input frontier
};

struct LawReferences {
  std::string controller;
  std::vector<ReferenceFigures> inputs;  // in PassiveSeat::inputs' order (NaN where it did not run)
  ReferenceFigures block_mean;           // the mean over the inputs (interval: the inputs' combined)
};

struct PassiveSeat {
  int block = 0;
  controllers::ActuationLayer layer = controllers::ActuationLayer::kMr;
  std::vector<std::string> inputs;            // the block's scenarios with a frontier, in record order
  std::vector<SeatCandidate> candidates;      // every passive setting, in voltage order
  std::string setting;                        // the chosen one (a controller label)
  double voltage_v = 0.0;
  std::vector<double> zero_v_a_w_m_per_s2;    // per input, mean over roads
  std::vector<double> seat_a_w_m_per_s2;      // per input, mean over roads
  std::vector<std::string> frontier_best;     // per input: the best passive setting for that input alone
  std::vector<double> frontier_best_a_w_m_per_s2;
  std::vector<LawReferences> laws;            // every law of the block, in record order
  // where a law's figures against two references have opposite signs (both distinguishable
  // and at least 0.5 % in size):
  // "<law> on <input>: +x % vs the passive seat, -y % vs the frontier"
  std::vector<std::string> sign_changes;
};

// the passive seat of every (block, layer) that has a frontier on at least one input, in
// record order; `frontiers` from ComputeFrontiers(records)
std::vector<PassiveSeat> ComputePassiveSeats(const std::vector<RunRecord>& records,
                                             const std::vector<Frontier>& frontiers);

// the block mean of per-input figures: the mean of their means, the half-width of their
// combined intervals (√Σ h² / k: the inputs' roads are independent); no interval when an input
// has none
PairedFigure BlockMean(const std::vector<PairedFigure>& per_input);

// summary.json's "passive_seats"
Json PassiveSeatsJson(const std::vector<PassiveSeat>& seats);

}  // namespace seatbench::bench
