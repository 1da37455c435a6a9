#include "controllers/fuzzy_smc.hpp"

#include <algorithm>
#include <cmath>

namespace seatbench::controllers {

namespace {

// memberships of x in the five input sets NB NS ZE PS PB (peaks −1, −½, 0, ½, 1)
std::array<double, 5> InputMembership(double x) noexcept {
  std::array<double, 5> mu{};
  const double c = std::clamp(x, -1.0, 1.0);
  // position on the peak grid, in half-unit steps from −1
  const double pos = (c + 1.0) * 2.0;
  const int lo = std::min(3, static_cast<int>(std::floor(pos)));
  const double frac = pos - lo;
  mu[lo] = 1.0 - frac;
  mu[lo + 1] = frac;
  return mu;
}

double Triangle(double y, double left, double peak, double right) noexcept {
  if (y <= left || y >= right) return y == peak ? 1.0 : 0.0;
  return y < peak ? (y - left) / (peak - left) : (right - y) / (right - peak);
}

}  // namespace

FuzzyGain::FuzzyGain(double epsilon_max) : epsilon_max_(epsilon_max) {
  const double step = epsilon_max_ / 4.0;  // output peaks at 0, ¼, ½, ¾, 1 of ε_max
  for (int g = 0; g < kGrid; ++g) grid_[g] = epsilon_max_ * g / (kGrid - 1);
  for (int k = 0; k < 5; ++k) {
    const double peak = k * step;
    for (int g = 0; g < kGrid; ++g) {
      output_membership_[k][g] = Triangle(grid_[g], peak - step, peak, peak + step);
    }
  }
}

double FuzzyGain::Evaluate(double s_normalised, double sdot_normalised) const noexcept {
  const std::array<double, 5> ms = InputMembership(s_normalised);
  const std::array<double, 5> md = InputMembership(sdot_normalised);
  // rule strengths aggregated per output set (max of min)
  std::array<double, 5> strength{};
  for (int i = 0; i < 5; ++i) {
    if (ms[i] == 0.0) continue;
    for (int j = 0; j < 5; ++j) {
      if (md[j] == 0.0) continue;
      const int li = i - 2;
      const int lj = j - 2;
      const bool agree = li == 0 || lj == 0 || (li > 0) == (lj > 0);
      const int level = std::clamp(agree ? std::abs(li) + std::abs(lj) : std::abs(li) - std::abs(lj), 0, 4);
      strength[level] = std::max(strength[level], std::min(ms[i], md[j]));
    }
  }
  // centroid of the clipped union
  double num = 0.0;
  double den = 0.0;
  for (int g = 0; g < kGrid; ++g) {
    double mu = 0.0;
    for (int k = 0; k < 5; ++k) mu = std::max(mu, std::min(strength[k], output_membership_[k][g]));
    num += mu * grid_[g];
    den += mu;
  }
  return den > 0.0 ? num / den : 0.0;
}

FuzzySmc::FuzzySmc(const plant::PlantParams& model, const FuzzySmcParams& params)
    : model_(model), params_(params), gain_(params.epsilon_max_m_per_s2) {
  model_.Validate();
  params_.Validate();
}

Command FuzzySmc::DoStep(const Observation& obs) noexcept {
  const TrackingTerms t = ComputeTracking(obs, model_);
  const double s = SmcSurface(t, params_.smc);
  const double sdot = has_previous_ ? (s - previous_s_) / obs.dt_s : 0.0;
  previous_s_ = s;
  has_previous_ = true;
  const double eps =
      gain_.Evaluate(s / params_.s_scale_m_per_s, sdot / params_.sdot_scale_m_per_s2);
  Command c;
  c.force_n = SmcForce(t, params_.smc, model_.m_s_kg, eps, Switch(params_.smc.switching, s));
  c.sliding_surface = s;
  return c;
}

}  // namespace seatbench::controllers
