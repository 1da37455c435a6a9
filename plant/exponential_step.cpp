#include "plant/exponential_step.hpp"

#include <algorithm>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "plant/quarter_seat_model.hpp"

namespace seatbench::plant {

namespace {

// exp([[A h, v h, 0], [0, 0, 1], [0, 0, 0]]): Φ(h), then the response to v held (Γ0) and to v
// rising linearly from 0 to 1 over h (Γ1)
struct Discrete {
  Eigen::Matrix<double, 6, 6> phi;
  Vector6 held, ramp;
};

Discrete Discretise(const Eigen::Matrix<double, 6, 6>& a, const Vector6& v, double h) {
  Eigen::Matrix<double, 8, 8> m = Eigen::Matrix<double, 8, 8>::Zero();
  m.topLeftCorner<6, 6>() = a * h;
  m.block<6, 1>(0, 6) = v * h;
  m(6, 7) = 1.0;
  const Eigen::Matrix<double, 8, 8> e = m.exp();
  return {e.topLeftCorner<6, 6>(), e.block<6, 1>(0, 6), e.block<6, 1>(0, 7)};
}

}  // namespace

LinearInputStep::LinearInputStep(const Eigen::Matrix<double, 6, 6>& a, const Vector6& r, double dt_s, int intervals)
    : intervals_(intervals) {
  if (intervals < 1 || !(dt_s > 0.0)) throw std::invalid_argument("LinearInputStep: needs dt_s > 0 and at least one interval");
  const Discrete d = Discretise(a, r, dt_s);
  // segment j (u from u_j to u_{j+1}) reaches the step's end through Φ(dt)^(m−1−j):
  // w_j = Φ^(m−1−j) (Γ0 − Γ1) + Φ^(m−j) Γ1 (the second term from segment j − 1)
  std::vector<Eigen::Matrix<double, 6, 6>> powers(static_cast<std::size_t>(intervals) + 1);
  powers[0].setIdentity();
  for (int k = 1; k <= intervals; ++k) powers[static_cast<std::size_t>(k)] = d.phi * powers[static_cast<std::size_t>(k - 1)];
  weights_.assign(static_cast<std::size_t>(intervals) + 1, Vector6::Zero());
  for (int j = 0; j < intervals; ++j) {
    weights_[static_cast<std::size_t>(j)] += powers[static_cast<std::size_t>(intervals - 1 - j)] * (d.held - d.ramp);
    weights_[static_cast<std::size_t>(j) + 1] += powers[static_cast<std::size_t>(intervals - 1 - j)] * d.ramp;
  }
  phi_ = (a * (dt_s * intervals)).exp();
}

ExponentialStep::ExponentialStep(const Eigen::Matrix<double, 6, 6>& a, const Vector6& b, const Vector6& r, double dt_s,
                                 int intervals)
    : whole_(a, r, dt_s, intervals),
      half_(a, r, dt_s, std::max(1, intervals / 2)),
      check_(a, r, dt_s, std::max(1, (intervals + 2) / 4)) {
  if (intervals % 2 != 0) throw std::invalid_argument("ExponentialStep: needs an even number of grid intervals");
  // G(s) = c0 + c1 s + c2 s² with s = τ/H: the responses to b s², 2 b s and b at τ = H/2 and H from
  // exp of [[A, b, 0, 0], [0, 0, 1/H, 0], [0, 0, 0, 2/H], [0, 0, 0, 0]] (the input is the last
  // state; the columns start it at s², 2s and 1)
  const double h = dt_s * intervals;
  Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Zero();
  m.topLeftCorner<6, 6>() = a;
  m.block<6, 1>(0, 8) = b;
  m(7, 6) = 1.0 / h;
  m(8, 7) = 2.0 / h;
  const auto basis = [&](double t, std::array<Vector6, 3>& out) {
    const Eigen::Matrix<double, 9, 9> e = (m * t).exp();
    const Vector6 r0 = e.block<6, 1>(0, 8), r1 = 0.5 * e.block<6, 1>(0, 7), r2 = e.block<6, 1>(0, 6);
    // the quadratic through G0, Gm, G1 at s = 0, 1/2, 1: c0 = G0, c1 = −3 G0 + 4 Gm − G1,
    // c2 = 2 G0 − 4 Gm + 2 G1
    out[0] = r0 - 3.0 * r1 + 2.0 * r2;
    out[1] = 4.0 * r1 - 4.0 * r2;
    out[2] = -r1 + 2.0 * r2;
  };
  basis(0.5 * h, mid_);
  basis(h, end_);
  const double t = dt_s * check_.intervals();
  basis(t, check_basis_);
  const double c = t / h;
  check_lagrange_ = {(2.0 * c - 1.0) * (c - 1.0), 4.0 * c * (1.0 - c), c * (2.0 * c - 1.0)};
  a_x_ = (a.row(kVs) - a.row(kVv)).transpose();
  beta_ = b[kVs] - b[kVv];
  delta_ = r[kVs] - r[kVv];
}

}  // namespace seatbench::plant
