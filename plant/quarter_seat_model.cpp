#include "plant/quarter_seat_model.hpp"

#include <Eigen/Eigenvalues>
#include <complex>

namespace seatbench::plant {

QuarterSeatModel::QuarterSeatModel(const PlantParams& params, const EndStopParams& end_stops, Base base)
    : p_(params), end_stops_(end_stops), base_(base) {
  p_.Validate();
  end_stops_.Validate();
  inv_m_t_ = 1.0 / p_.m_t_kg;
}

Eigen::Matrix<double, 6, 6> QuarterSeatModel::A() const { return ALinearDamper(0.0, 0.0); }

Eigen::Matrix<double, 6, 6> QuarterSeatModel::ALinearDamper(double k_d_n_per_m,
                                                            double c_d_n_s_per_m) const {
  const double ks = p_.k_s_n_per_m + k_d_n_per_m;
  const double cs = p_.c_s_n_s_per_m + c_d_n_s_per_m;
  const double kv = p_.k_v_n_per_m;
  const double cv = p_.c_v_n_s_per_m;
  const double kt = p_.k_t_n_per_m;
  const double ms = p_.m_s_kg;
  const double mv = p_.m_v_kg;
  const double mt = p_.m_t_kg;
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a(kZs, kVs) = 1.0;
  a(kVs, kZs) = -ks / ms;
  a(kVs, kVs) = -cs / ms;
  a(kVs, kZv) = ks / ms;
  a(kVs, kVv) = cs / ms;
  a(kZv, kVv) = 1.0;
  // on a platform the body and tyre rows are the prescribed input (B), not dynamics
  if (base_ == Base::kPlatform) return a;
  a(kVv, kZs) = ks / mv;
  a(kVv, kVs) = cs / mv;
  a(kVv, kZv) = -(ks + kv) / mv;
  a(kVv, kVv) = -(cs + cv) / mv;
  a(kVv, kZt) = kv / mv;
  a(kVv, kVt) = cv / mv;
  a(kZt, kVt) = 1.0;
  a(kVt, kZv) = kv / mt;
  a(kVt, kVv) = cv / mt;
  a(kVt, kZt) = -(kv + kt) / mt;
  a(kVt, kVt) = -cv / mt;
  return a;
}

Eigen::Matrix<double, 6, 2> QuarterSeatModel::B() const {
  Eigen::Matrix<double, 6, 2> b = Eigen::Matrix<double, 6, 2>::Zero();
  b(kVs, 0) = -1.0 / p_.m_s_kg;
  if (base_ == Base::kPlatform) {
    b(kVv, 1) = 1.0;  // ż_v' = a_p
    return b;
  }
  b(kVv, 0) = 1.0 / p_.m_v_kg;
  b(kVt, 1) = p_.k_t_n_per_m / p_.m_t_kg;
  return b;
}

Eigen::Matrix<double, 5, 6> QuarterSeatModel::C() const {
  const Eigen::Matrix<double, 6, 6> a = A();
  Eigen::Matrix<double, 5, 6> c = Eigen::Matrix<double, 5, 6>::Zero();
  c(0, kVs) = 1.0;
  c.row(1) = a.row(kVs);
  c(2, kVv) = 1.0;
  c(3, kZv) = 1.0;
  c(3, kZt) = -1.0;
  c(4, kZs) = 1.0;
  return c;
}

Eigen::Matrix<double, 5, 2> QuarterSeatModel::D() const {
  Eigen::Matrix<double, 5, 2> d = Eigen::Matrix<double, 5, 2>::Zero();
  d(1, 0) = -1.0 / p_.m_s_kg;
  return d;
}

namespace {

bool Rk4Stable(std::complex<double> hl) {
  const std::complex<double> r = 1.0 + hl + hl * hl / 2.0 + hl * hl * hl / 6.0 +
                                 hl * hl * hl * hl / 24.0;
  return std::abs(r) <= 1.0 + 1e-12;
}

}  // namespace

namespace {

template <class Matrix>
double MaxStableRk4StepOf(const Matrix& a) {
  const Eigen::EigenSolver<Matrix> solver(a, false);
  const auto& eig = solver.eigenvalues();
  double max_abs = 0.0;
  for (int i = 0; i < eig.size(); ++i) max_abs = std::max(max_abs, std::abs(eig[i]));
  if (max_abs == 0.0) return kInf;
  // RK4's region reaches at most |hλ| ≈ 2.83 on the imaginary axis; bisect below that
  double lo = 0.0;
  double hi = 3.0 / max_abs;
  for (int iter = 0; iter < 60; ++iter) {
    const double h = 0.5 * (lo + hi);
    bool stable = true;
    for (int i = 0; i < eig.size() && stable; ++i) stable = Rk4Stable(h * eig[i]);
    (stable ? lo : hi) = h;
  }
  return lo;
}

}  // namespace

double MaxStableRk4Step(const Eigen::Matrix<double, 6, 6>& a) { return MaxStableRk4StepOf(a); }

double MaxStableRk4StepExtended(const Eigen::MatrixXd& a) { return MaxStableRk4StepOf(a); }

}  // namespace seatbench::plant
