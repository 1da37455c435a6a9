#include "damper/rig_fit.hpp"

#include "damper/mr_damper_params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace seatbench::damper {

std::vector<const RigSeries*> SeriesPointers(const std::vector<RigSeries>& data) {
  std::vector<const RigSeries*> all;
  all.reserve(data.size());
  for (const RigSeries& s : data) all.push_back(&s);
  return all;
}

CommandTrack::CommandTrack(const std::vector<const RigSeries*>& data, double phi_max_v,
                           NegativeCommand negative) {
  for (const RigSeries* s : data) {
    const double dt = NominalStep(*s);
    for (std::size_t i = 0; i < s->size(); ++i) {
      const double v = negative == NegativeCommand::kAbs ? std::abs(s->phi_v[i]) : s->phi_v[i];
      phi.push_back(std::clamp(v, 0.0, phi_max_v));
      const bool restart = i == 0 || s->t_s[i] - s->t_s[i - 1] > 1.5 * dt;
      step_s.push_back(restart ? 0.0 : dt);
    }
  }
}

std::vector<double> CommandTrack::Filtered(double eta_per_s) const {
  std::vector<double> u(phi.size());
  double decay = 1.0, decay_step = -1.0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    if (step_s[i] == 0.0 || eta_per_s <= 0.0) {
      u[i] = phi[i];
      continue;
    }
    if (step_s[i] != decay_step) {
      decay_step = step_s[i];
      decay = std::exp(-eta_per_s * decay_step);
    }
    u[i] = phi[i - 1] + (u[i - 1] - phi[i - 1]) * decay;
  }
  return u;
}

double NominalStep(const RigSeries& s) {
  if (s.report.sample_rate_hz > 0.0) return 1.0 / s.report.sample_rate_hz;
  if (s.size() < 2) return 0.0;
  std::vector<double> steps(s.size() - 1);
  for (std::size_t i = 1; i < s.size(); ++i) steps[i - 1] = s.t_s[i] - s.t_s[i - 1];
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

double ResolvePhiMax(const std::vector<RigSeries>& data, const IdentifyOptions& options) {
  if (options.phi_max_v > 0.0) return options.phi_max_v;
  const std::vector<const RigSeries*> all = SeriesPointers(data);
  double p = CommandPercentile(all, kRobustCommandFraction);
  if (options.negative_command == NegativeCommand::kAbs) {
    p = std::max(p, -CommandPercentile(all, 1.0 - kRobustCommandFraction));
  }
  return p > 0.0 ? p : MrDamperParams{}.phi_max_v;
}

FitQuality CompareForces(const std::vector<double>& measured, const std::vector<double>& model) {
  if (measured.size() != model.size()) throw std::invalid_argument("CompareForces: size mismatch");
  FitQuality q;
  q.samples = measured.size();
  if (measured.empty()) return q;
  const double n = static_cast<double>(measured.size());
  const double mean = std::accumulate(measured.begin(), measured.end(), 0.0) / n;
  double sse = 0.0, sst = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double e = measured[i] - model[i];
    sse += e * e;
    sst += (measured[i] - mean) * (measured[i] - mean);
    q.max_abs_error_n = std::max(q.max_abs_error_n, std::abs(e));
  }
  q.rmse_n = std::sqrt(sse / n);
  q.nrmse = sst > 0.0 ? std::sqrt(sse / sst) : std::numeric_limits<double>::infinity();
  q.r2 = sst > 0.0 ? 1.0 - sse / sst : -std::numeric_limits<double>::infinity();
  return q;
}

}  // namespace seatbench::damper
