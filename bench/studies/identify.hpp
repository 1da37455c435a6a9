#pragma once
// `seatbench identify` computed: rig files read (and a tail held out), every chosen damper
// model fitted (each registry entry's fit, damper/registry.hpp), each fit's force on
// every file, and the fits ranked (damper/model_selection.hpp). Rendering (identify.json, report.md, the loop figure) is the report's
// (bench/report/identify_report.hpp); writing the folder is the job's.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "damper/registry.hpp"
#include "damper/model_selection.hpp"
#include "damper/rig_data.hpp"

namespace seatbench::bench {

// how a fit is checked on data it did not see: not at all (ranked by AIC), each data file's
// own tail, separate held-out files, or a blocked k-fold over contiguous time blocks of each
// data file (each fold refits every model without its block; the parameters reported are
// the fit on all the data)
enum class HoldoutScheme { kNone, kTail, kFiles, kKFold };

struct IdentifyRequest {
  std::vector<std::string> data_files;
  std::vector<std::string> holdout_files;
  double holdout_fraction = 0.0;  // of each data file's end, held out (0: none)
  int kfold = 0;                  // blocks of the blocked k-fold (0: none; else ≥ 2)
  damper::RigCsvOptions csv;
  damper::IdentifyOptions options;
  std::string model = "tanh";  // a model of the damper registry, or "all"
  std::uint64_t seed = 1;      // each model's stream: DeriveSeed(seed, "identify", its index)
};

// the request's scheme; throws std::invalid_argument when it names more than one
HoldoutScheme SchemeOf(const IdentifyRequest& request);
// "none", "tail", "files", "kfold"
std::string_view SchemeName(HoldoutScheme scheme);
// one line: "the last 30 % of each data file (by time)", "blocked 5-fold: ..."
std::string SchemeText(const IdentifyRequest& request);

// the registry's fits `model` names (a model's own fit, a variant, or "all": every one), in
// their fit order; throws naming the fits when it is none of them
std::vector<const damper::DamperFitEntry*> ChosenModels(const std::string& model);

// one file and every fit's force on it
struct EvaluatedFile {
  const damper::RigSeries* series = nullptr;
  std::string set;  // "fitted" or "held_out"
  std::vector<damper::FitQuality> quality;  // per fit
  std::vector<std::vector<double>> forces;  // per fit, at every sample
};

struct IdentifyStudy {
  IdentifyStudy() = default;
  IdentifyStudy(const IdentifyStudy&) = delete;  // `evaluated` points into fitted and held_out
  IdentifyStudy(IdentifyStudy&&) = default;
  IdentifyStudy& operator=(const IdentifyStudy&) = delete;
  IdentifyStudy& operator=(IdentifyStudy&&) = default;
  ~IdentifyStudy() = default;

  std::vector<damper::RigSeries> fitted, held_out;
  std::optional<damper::IdentificationResult> tanh;  // when tanh was fitted
  std::vector<damper::ModelFit> fits;                // in the chosen models' order
  std::vector<EvaluatedFile> evaluated;              // the fitted files, then the held-out ones
  std::vector<damper::RankedFit> ranking;            // best first
  HoldoutScheme scheme = HoldoutScheme::kNone;
  std::vector<double> fit_seconds;                    // wall time of each fit (all its folds)
  // k-fold: each held-out block and every model's goodness on it (fitted without it)
  struct Fold {
    std::string source;
    std::vector<damper::FitQuality> quality;  // per fit
  };
  std::vector<Fold> folds;
  bool by_held_out() const { return scheme != HoldoutScheme::kNone; }
  const damper::ModelFit& chosen() const { return fits[ranking.front().model]; }
  bool usable() const { return chosen().validation_error.empty(); }
};

// one line per held channel of a file: what, where, and what --exclude-clipped does
std::vector<std::string> HeldRunLines(const damper::RigSeries& s, bool excluded);

using IdentifyLogFn = std::function<void(const std::string& line)>;

// reads the files (`say` gets one line per file read and a "warning: " line per held channel),
// fits every chosen model (each spreads its swarm over options.map), evaluates and ranks;
// throws std::invalid_argument on unusable input
IdentifyStudy RunIdentify(const IdentifyRequest& request, const IdentifyLogFn& say = {},
                          const damper::IdentifyProgressFn& progress = {});

}  // namespace seatbench::bench
