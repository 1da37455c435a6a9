#pragma once
// Inverse MR damper models: the command voltage for a desired force (docs/model.md §3.2).
//   paper_quadratic — eq. 34–36 taken literally: with v = ẋ + λ1 sgn(ẍ),
//     a = k_d2 x + c_po2 ẋ + m_f2 ẍ + f_y2 tanh(v λ2_2), b likewise with index 1,
//     c likewise with index 0 minus F_des (plus f0 when the offset force is included),
//     φ = (−b + √(b² − 4ac)) / (2a), saturated to [0, φ_max] (eq. 36).
//   exact — the voltage in [0, φ_max] whose forward force is closest to F_des,
//     by a bracketed root find on the forward model itself.
// Degenerate cases fall back to the end of [0, φ_max] whose force is closer to F_des
// and are counted.
#include <array>
#include <cstdint>

#include "damper/mr_tanh_damper.hpp"

namespace seatbench::damper {

enum class InverseKind { kPaperQuadratic, kExact };

class InverseModel {
 public:
  InverseModel(const MrTanhDamper& damper, InverseKind kind);

  // voltage in [0, φ_max] for the desired force at stroke x, ẋ, ẍ
  double Voltage(double f_des_n, double x_m, double xd_m_per_s, double xdd_m_per_s2) noexcept;

  InverseKind kind() const { return kind_; }
  // calls that fell back to an end of the voltage range (paper_quadratic: a ≈ 0, b² < 4ac,
  // root outside [0, φ_max]; exact: no voltage reaches F_des)
  std::int64_t fallback_count() const { return fallbacks_; }
  std::int64_t call_count() const { return calls_; }
  void ResetCounters() { fallbacks_ = calls_ = 0; }

  // root tolerance of the exact inverse
  static constexpr double kVoltageTolerance = 1e-7;

 private:
  double PaperQuadratic(double f_des_n, double x, double xd, double xdd) noexcept;
  double Exact(double f_des_n, double x, double xd, double xdd) noexcept;
  double CloserEnd(double f_des_n, double x, double xd, double xdd) const noexcept;

  // the exact inverse scans [0, φ_max] at kScan + 1 evenly spaced voltages for a bracket;
  // their coefficients (eq. 27–33) do not depend on the stroke state and are computed once
  static constexpr int kScan = 8;
  MrTanhDamper damper_;
  InverseKind kind_;
  std::array<double, kScan + 1> scan_phi_{};
  std::array<TanhCoefficients, kScan + 1> scan_coeffs_{};
  std::int64_t fallbacks_ = 0;
  std::int64_t calls_ = 0;
};

}  // namespace seatbench::damper

namespace seatbench::plant {
template <>
struct EnumNames<damper::InverseKind> {
  static constexpr std::pair<damper::InverseKind, std::string_view> kTable[] = {
      {damper::InverseKind::kExact, "exact"},
      {damper::InverseKind::kPaperQuadratic, "paper_quadratic"}};
};
}  // namespace seatbench::plant
