#pragma once
// Fuzzy sliding mode control (paper eq. 24, docs/model.md §5): the smc law with its switching
// gain ε chosen by a fuzzy system,
//   F_d = N + m_s (c1 e2 + c2 e3) + ε_fuzzy m_s sgn(s),  ε_fuzzy ∈ [0, ε_max].
// The paper gives no fuzzy system; this one is Assumed: Mamdani, inputs s/s_scale and
// ṡ/sdot_scale each on 5 triangular sets (NB NS ZE PS PB, peaks at −1, −½, 0, ½, 1,
// shoulders beyond ±1), output ε on 5 triangular sets (VS S M L VL) over [0, ε_max],
// min–max inference and centroid defuzzification on a 51-point grid. Rule: with levels
// i, j ∈ {−2..2} of s and ṡ, the output level is |i| + |j| when s and ṡ agree in sign
// (or either is zero: moving away from the surface) and |i| − |j| when they disagree
// (moving towards it), clamped to 0..4 — larger |s|, |ṡ| and same sign → larger ε.
// ṡ is the backward difference of s over one controller period.
#include <array>

#include "controllers/smc.hpp"

namespace seatbench::controllers {

struct FuzzySmcParams {
  SmcParams smc;  // c1, c2 and switching as smc; its epsilon is not used
  double epsilon_max_m_per_s2 = 6.0;
  double s_scale_m_per_s = 0.05;
  double sdot_scale_m_per_s2 = 1.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("c1_per_s2", smc.c1_per_s2,
      plant::FieldMeta{.unit = "1/s^2", .provenance = plant::Provenance::kPaper, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "e1 gain of s"});
    v("c2_per_s", smc.c2_per_s,
      plant::FieldMeta{.unit = "1/s", .provenance = plant::Provenance::kPaper, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "e2 gain of s"});
    smc.switching.VisitFields(v);
    v("epsilon_max_m_per_s2", epsilon_max_m_per_s2,
      plant::FieldMeta{.unit = "m/s^2", .provenance = A, .min = 0.0, .max = plant::kInf, .doc = "top of the output universe (2 x smc epsilon)"});
    v("s_scale_m_per_s", s_scale_m_per_s,
      plant::FieldMeta{.unit = "m/s", .provenance = A, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "|s| mapped to the PB/NB peak"});
    v("sdot_scale_m_per_s2", sdot_scale_m_per_s2,
      plant::FieldMeta{.unit = "m/s^2", .provenance = A, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = "|ds/dt| mapped to the PB/NB peak"});
  }
  void Validate() const {
    plant::ValidateFields(*this, "fuzzy_smc.");
  }
};

// the Mamdani system alone: ε for normalised inputs (exposed for tests)
class FuzzyGain {
 public:
  explicit FuzzyGain(double epsilon_max);
  double Evaluate(double s_normalised, double sdot_normalised) const noexcept;

 private:
  static constexpr int kGrid = 51;
  double epsilon_max_;
  std::array<std::array<double, kGrid>, 5> output_membership_{};  // μ_k(y_g)
  std::array<double, kGrid> grid_{};
};

class FuzzySmc final : public CopyableController<FuzzySmc> {
 public:
  FuzzySmc(const plant::PlantParams& model, const FuzzySmcParams& params);
  std::string_view name() const override { return "fuzzy_smc"; }
  Json Params() const override { return plant::WriteParams(params_); }

 private:
  Command DoStep(const Observation& obs) noexcept override;
  void DoReset() override {
    previous_s_ = 0.0;
    has_previous_ = false;
  }

  plant::PlantParams model_;
  FuzzySmcParams params_;
  FuzzyGain gain_;
  double previous_s_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace seatbench::controllers
