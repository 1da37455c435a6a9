#include "damper/model_selection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace seatbench::damper {

FittedModel FitTanhModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                         const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  FittedModel out;
  out.tanh = Identify(data, options, uniform01, progress);
  out.fit = TanhModelFit(*out.tanh, options.negative_command);
  return out;
}

FittedModel FitBoucWenModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                            const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  return {FitBoucWen(data, options, uniform01, progress), std::nullopt};
}

FittedModel FitBinghamModel(const std::vector<RigSeries>& data, const IdentifyOptions& options,
                            const Uniform01Fn& uniform01, const IdentifyProgressFn& progress) {
  return {FitBingham(data, options, uniform01, progress), std::nullopt};
}

std::vector<RankedFit> RankFits(std::vector<ModelFit>& fits, const std::vector<FileQuality>& files) {
  std::vector<RankedFit> ranking;
  bool any_held_out = false;
  for (std::size_t m = 0; m < fits.size(); ++m) {
    double fit_sse = 0.0, fit_sst = 0.0, out_sse = 0.0, out_sst = 0.0;
    std::size_t n_fit = 0;
    for (const FileQuality& file : files) {
      const FitQuality& q = file.per_model[m];
      const double sse = q.rmse_n * q.rmse_n * static_cast<double>(q.samples);
      const double sst = q.nrmse > 0.0 ? sse / (q.nrmse * q.nrmse) : 0.0;
      if (file.held_out) {
        out_sse += sse, out_sst += sst;
        any_held_out = true;
      } else {
        fit_sse += sse, fit_sst += sst, n_fit += q.samples;
      }
    }
    const auto k = fits[m].stats.free_params;
    ranking.push_back({m, std::sqrt(fit_sse / fit_sst), out_sst > 0.0 ? std::sqrt(out_sse / out_sst) : std::nan(""),
                       Aic(fit_sse, n_fit, k), k});
  }
  // a fit whose forces are not finite on its own data is no damper, whatever its parameters
  for (const RankedFit& rk : ranking) {
    std::string& why = fits[rk.model].validation_error;
    if (std::isfinite(rk.fitted_nrmse) || !why.empty()) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", rk.fitted_nrmse);
    why = std::string("its NRMSE on the fitted data is ") + (std::isnan(rk.fitted_nrmse) ? "nan" : buf) +
          " (the model's forces are not finite)";
  }
  std::stable_sort(ranking.begin(), ranking.end(), [&](const RankedFit& a, const RankedFit& b) {
    const bool ua = fits[a.model].validation_error.empty(), ub = fits[b.model].validation_error.empty();
    if (ua != ub) return ua;
    return any_held_out ? a.held_out_nrmse < b.held_out_nrmse : a.aic < b.aic;
  });
  return ranking;
}

}  // namespace seatbench::damper
