#pragma once
// Clipped-optimal LQR (after Dyke, Spencer, Sain & Carlson 1996), a baseline beyond the
// paper. On the linear model of eq. 6 (Ż = A Z + B [F_d, z_0]ᵀ, road ignored) the gain K
// minimises, by Bryson's rule (each term scaled by its acceptable size),
//   J = ∫ (z̈_s/ā)² + (x/x̄)² + (F_d/F̄)² dt,   z̈_s = c_a Z + d_a F_d (row 2 of C, D),
// a cost with a cross term N = c_aᵀ d_a/ā². With R = d_a²/ā² + 1/F̄², Ã = A − B R⁻¹ Nᵀ and
// Q̃ = Q − N R⁻¹ Nᵀ, P solves the CARE ÃᵀP + PÃ − P B R⁻¹ Bᵀ P + Q̃ = 0 and K = R⁻¹(BᵀP + Nᵀ).
// The law asks for F_d = −K Z where that is dissipative (F_d·ẋ > 0) and 0 elsewhere — Dyke's
// clipping; Dyke switches the voltage on the measured force, here the shared inverse model
// tracks the clipped force. Commands a force without eq. 22's gate (eq22_gate = false).
#include <Eigen/Core>

#include "controllers/controller.hpp"
#include "plant/plant_params.hpp"
#include "plant/quarter_seat_model.hpp"

namespace seatbench::controllers {

// the stabilising solution P of AᵀP + PA − P B R⁻¹ Bᵀ P + Q = 0, from the stable invariant
// subspace of the Hamiltonian [[A, −B R⁻¹ Bᵀ], [−Q, −Aᵀ]] (eigenvectors [X1; X2], P = X2 X1⁻¹);
// throws std::invalid_argument when the Hamiltonian has eigenvalues on the imaginary axis or
// X1 is singular (no stabilising solution)
Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

struct LqrClippedParams {
  double accel_scale_m_per_s2 = 1.0;
  double stroke_scale_m = 0.02;
  double force_scale_n = 1000.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = plant::Provenance::kAssumed;
    v("accel_scale_m_per_s2", accel_scale_m_per_s2,
      plant::FieldMeta{.unit = "m/s^2",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "acceptable seat acceleration (Bryson's rule); ~1 m/s^2 is ISO 2631-1 "
                       "'uncomfortable'"});
    v("stroke_scale_m", stroke_scale_m,
      plant::FieldMeta{.unit = "m",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "acceptable seat stroke (Bryson's rule)"});
    v("force_scale_n", force_scale_n,
      plant::FieldMeta{.unit = "N",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .doc = "acceptable damper force (Bryson's rule); ~ the yield force at phi_max"});
  }
  void Validate() const;
};

// the LQR design on eq. 6: gain K (F_d = −K Z), Riccati solution P and the terms of the CARE
struct LqrDesign {
  Eigen::Matrix<double, 1, 6> k;
  Eigen::Matrix<double, 6, 6> p;
  Eigen::Matrix<double, 6, 6> a_tilde;
  Eigen::Matrix<double, 6, 1> b;  // the F_d column of B
  Eigen::Matrix<double, 6, 6> q_tilde;
  double r;
};

LqrDesign DesignLqr(const plant::PlantParams& model, const LqrClippedParams& params);

class LqrClipped final : public CopyableController<LqrClipped> {
 public:
  // designs the gain on the control model (throws std::invalid_argument if the CARE fails)
  LqrClipped(const plant::PlantParams& model, const LqrClippedParams& params);
  std::string_view name() const override { return "lqr_clipped"; }
  Json Params() const override { return plant::WriteParams(params_); }
  const Eigen::Matrix<double, 1, 6>& gain() const { return k_; }

 private:
  Command DoStep(const Observation& obs) noexcept override;

  LqrClippedParams params_;
  Eigen::Matrix<double, 1, 6> k_;
};

}  // namespace seatbench::controllers
