#pragma once
// Every damper model's fit in one form (the damper registry, damper/registry.hpp,
// holds one per model), and the choice among the fits: pooled goodness of fit over the fitted
// and the held-out files, ranked by held-out NRMSE when anything is held out, else by AIC on
// the fitted data, a fit that is no usable damper last.
#include <optional>
#include <string>
#include <vector>

#include "damper/identification.hpp"
#include "damper/model_fit.hpp"

namespace seatbench::damper {

// one fitted model: the common form, and the tanh identification's own detail
struct FittedModel {
  ModelFit fit;
  std::optional<IdentificationResult> tanh;  // the tanh model's per-voltage fits and Table 1
};

// a model's fit to rig data in the common form
using FitFn = FittedModel (*)(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                              const Uniform01Fn& uniform01, const IdentifyProgressFn& progress);
FittedModel FitTanhModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                         const Uniform01Fn& uniform01, const IdentifyProgressFn& progress);
FittedModel FitBoucWenModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                            const Uniform01Fn& uniform01, const IdentifyProgressFn& progress);
template <BoucWenVariant V>
FittedModel FitBoucWenVariantModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                                   const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  return {FitBoucWen(data, options, uniform01, progress, V), std::nullopt};
}
FittedModel FitBinghamModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                            const Uniform01Fn& uniform01, const IdentifyProgressFn& progress);

// one model's figures for the ranking
struct RankedFit {
  std::size_t model = 0;  // index into the fits
  double fitted_nrmse = 0.0;
  double held_out_nrmse = 0.0;  // NaN when nothing is held out
  double aic = 0.0;
  std::size_t free_params = 0;
};

// every fit's goodness of fit on one file
struct FileQuality {
  bool held_out = false;
  std::vector<FitQuality> per_model;  // in the fits' order
};

// the fits ranked, best first: pooled NRMSE (√(ΣSSE/ΣSST)) on the fitted and the held-out
// files, AIC on the fitted ones; by held-out NRMSE when a file is held out, else by AIC; a fit
// that is no usable damper (its validation_error, set here too when its fitted NRMSE is not
// finite) after every usable one
std::vector<RankedFit> RankFits(std::vector<ModelFit>& fits, const std::vector<FileQuality>& files);

}  // namespace seatbench::damper
