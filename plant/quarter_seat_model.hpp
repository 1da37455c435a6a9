#pragma once
// 3-DOF quarter-vehicle-seat model (paper eq. 5, docs/model.md §2):
//   m_s z̈_s = −c_s(ż_s − ż_v) − k_s(z_s − z_v) − F_d + F_seat
//   m_v z̈_v =  c_s(ż_s − ż_v) + k_s(z_s − z_v) + F_d − c_v(ż_v − ż_t) − k_v(z_v − z_t)
//   m_t z̈_t =  c_v(ż_v − ż_t) + k_v(z_v − z_t) − k_t(z_t − z_0)
// State Z = [z_s, ż_s, z_v, ż_v, z_t, ż_t]; stroke x = z_s − z_v. F_d is the damper
// force resisting the stroke; a damper fluid inertia m_f adds m_f·ẍ to F_d and is
// moved into the mass matrix [[m_s+m_f, −m_f], [−m_f, m_v+m_f]] (exact, no loop).
// F_seat is an external force on the seat alone (the skyhook of the reference model).
// With end stops enabled (plant/end_stop.hpp) their force F_es acts on the stroke like F_d.
// On a seat test rig (Base::kPlatform, docs/model.md §12.3) the body row is the prescribed platform
// acceleration a_p and the tyre rows are 0: in stroke coordinates m_s ẍ = −F_susp − m_s a_p.
#include <Eigen/Core>

#include "plant/base.hpp"
#include "plant/end_stop.hpp"
#include "plant/plant_params.hpp"

namespace seatbench::plant {

using State = Eigen::Matrix<double, 6, 1>;

// indices into State
inline constexpr int kZs = 0, kVs = 1, kZv = 2, kVv = 3, kZt = 4, kVt = 5;

// forces that act besides the springs and passive dampers of eq. 5
struct AppliedForces {
  double stroke_force_n = 0.0;     // F_d without its inertia part; −F_d on seat, +F_d on body
  double stroke_inertia_kg = 0.0;  // m_f: F_d also contains m_f·ẍ
  double seat_force_n = 0.0;       // external force on the seat only
};

// stroke x = z_s − z_v and its rate
inline double Stroke(const State& z) { return z[kZs] - z[kZv]; }
inline double StrokeRate(const State& z) { return z[kVs] - z[kVv]; }

class QuarterSeatModel {
 public:
  // validates the parameters (throws std::invalid_argument)
  explicit QuarterSeatModel(const PlantParams& params, const EndStopParams& end_stops = {},
                            Base base = Base::kTyreOnRoad);

  const PlantParams& params() const { return p_; }
  const EndStopParams& end_stops() const { return end_stops_; }
  Base base() const { return base_; }

  // the inverse of the seat–body mass matrix [[m_s+m_f, −m_f], [−m_f, m_v+m_f]] for a
  // damper fluid inertia m_f (symmetric: seat row, coupling, body row). On a platform the
  // seat row alone: z̈_s = (rs + m_f a_p)/(m_s + m_f), so ss = 1/(m_s+m_f), sv = m_f/(m_s+m_f).
  struct MassInverse {
    double ss, sv, vv;
  };
  MassInverse InverseMass(double m_f_kg) const noexcept {
    const double a11 = p_.m_s_kg + m_f_kg;
    if (base_ == Base::kPlatform) return {1.0 / a11, m_f_kg / a11, 0.0};
    const double a22 = p_.m_v_kg + m_f_kg;
    const double inv_det = 1.0 / (a11 * a22 - m_f_kg * m_f_kg);
    return {a22 * inv_det, m_f_kg * inv_det, a11 * inv_det};
  }

  // time derivative of the state for the base input (road height z0 in m, or platform
  // acceleration a_p in m/s² on a platform) and the applied forces
  State Derivative(const State& z, double input, const AppliedForces& f) const noexcept {
    return Derivative(z, input, f, InverseMass(f.stroke_inertia_kg));
  }
  // the same with InverseMass(f.stroke_inertia_kg) computed beforehand (it holds while the
  // voltage does: the simulation loop's control period)
  State Derivative(const State& z, double input, const AppliedForces& f, const MassInverse& m) const noexcept {
    const double x = z[kZs] - z[kZv];
    const double xd = z[kVs] - z[kVv];
    double seat_link = p_.c_s_n_s_per_m * xd + p_.k_s_n_per_m * x + f.stroke_force_n;
    if (end_stops_.enabled) seat_link += EndStopForce(end_stops_, x, xd);
    const double rs = -seat_link + f.seat_force_n;
    State d;
    if (base_ == Base::kPlatform) {
      d << z[kVs], m.ss * rs + m.sv * input, z[kVv], input, 0.0, 0.0;
      return d;
    }
    const double z0_m = input;
    const double susp = p_.c_v_n_s_per_m * (z[kVv] - z[kVt]) + p_.k_v_n_per_m * (z[kZv] - z[kZt]);
    // right-hand sides before the fluid-inertia coupling (rs above)
    const double rv = seat_link - susp;
    const double rt = susp - p_.k_t_n_per_m * (z[kZt] - z0_m);
    d << z[kVs], m.ss * rs + m.sv * rv, z[kVv], m.sv * rs + m.vv * rv, z[kVt], rt * inv_m_t_;
    return d;
  }

  // linear state space of eq. 6 with inputs U = [F_d, z_0] (on a platform [F_d, a_p]): Ż = A Z + B U
  Eigen::Matrix<double, 6, 6> A() const;
  Eigen::Matrix<double, 6, 2> B() const;
  // outputs Y = [ż_s, z̈_s, ż_v, z_v − z_t, z_s] = C Z + D U (paper eq. 6)
  Eigen::Matrix<double, 5, 6> C() const;
  Eigen::Matrix<double, 5, 2> D() const;

  // A with a linear damper F_d = k_d x + c_d ẋ folded in (for stability and covariance)
  Eigen::Matrix<double, 6, 6> ALinearDamper(double k_d_n_per_m, double c_d_n_s_per_m) const;

 private:
  PlantParams p_;
  EndStopParams end_stops_;
  Base base_;
  double inv_m_t_;
};

// largest RK4 step that keeps every eigenvalue of `a` inside RK4's stability region
// (checked on the exact region |1 + hλ + (hλ)²/2 + (hλ)³/6 + (hλ)⁴/24| ≤ 1)
double MaxStableRk4Step(const Eigen::Matrix<double, 6, 6>& a);
// the same for a plant with extra states (a damper's internal state), any size
double MaxStableRk4StepExtended(const Eigen::MatrixXd& a);

}  // namespace seatbench::plant
