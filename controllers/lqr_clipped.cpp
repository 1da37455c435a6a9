#include "controllers/lqr_clipped.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <string>

namespace seatbench::controllers {

Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -b * r.llt().solve(b.transpose()), -q, -a.transpose();
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(h);
  if (eig.info() != Eigen::Success) throw std::invalid_argument("CARE: Hamiltonian eigensolver failed");
  // the n eigenvectors of the open left half-plane span the stable invariant subspace
  Eigen::MatrixXcd stable(2 * n, n);
  Eigen::Index found = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double re = eig.eigenvalues()[i].real();
    if (re < 0.0 && found < n) stable.col(found++) = eig.eigenvectors().col(i);
  }
  if (found != n) {
    throw std::invalid_argument("CARE: the Hamiltonian has " + std::to_string(found) + " of " +
                                std::to_string(n) +
                                " stable eigenvalues (not stabilisable or not detectable)");
  }
  const Eigen::MatrixXcd x1 = stable.topRows(n);
  const Eigen::MatrixXcd x2 = stable.bottomRows(n);
  // the eigenvector columns have unit norm, so X1's smallest singular value says how far
  // the subspace is from a graph [I; P]
  if (Eigen::JacobiSVD<Eigen::MatrixXcd>(x1).singularValues().minCoeff() < 1e-10) {
    throw std::invalid_argument("CARE: no stabilising solution (X1 singular)");
  }
  // P = X2 X1⁻¹, i.e. P X1 = X2: solve X1ᵀ Pᵀ = X2ᵀ
  const Eigen::MatrixXd p = x1.transpose().fullPivLu().solve(x2.transpose()).transpose().real();
  return 0.5 * (p + p.transpose());
}

void LqrClippedParams::Validate() const {
  plant::ValidateFields(*this, "lqr_clipped.");
}

LqrDesign DesignLqr(const plant::PlantParams& model, const LqrClippedParams& params) {
  params.Validate();
  const plant::QuarterSeatModel m(model);
  const Eigen::Matrix<double, 6, 6> a = m.A();
  const Eigen::Matrix<double, 6, 1> b = m.B().col(0);
  const Eigen::Matrix<double, 1, 6> c_a = m.C().row(1);
  const double d_a = m.D()(1, 0);
  Eigen::Matrix<double, 1, 6> c_x = Eigen::Matrix<double, 1, 6>::Zero();
  c_x[plant::kZs] = 1.0;
  c_x[plant::kZv] = -1.0;
  const double wa = 1.0 / (params.accel_scale_m_per_s2 * params.accel_scale_m_per_s2);
  const double wx = 1.0 / (params.stroke_scale_m * params.stroke_scale_m);
  const double wf = 1.0 / (params.force_scale_n * params.force_scale_n);
  const Eigen::Matrix<double, 6, 6> q = wa * c_a.transpose() * c_a + wx * c_x.transpose() * c_x;
  const Eigen::Matrix<double, 6, 1> n = wa * d_a * c_a.transpose();
  LqrDesign d;
  d.r = wa * d_a * d_a + wf;
  d.b = b;
  d.a_tilde = a - b * n.transpose() / d.r;
  d.q_tilde = q - n * n.transpose() / d.r;
  d.p = SolveCare(d.a_tilde, b, d.q_tilde, Eigen::MatrixXd::Constant(1, 1, d.r));
  d.k = (b.transpose() * d.p + n.transpose()) / d.r;
  return d;
}

LqrClipped::LqrClipped(const plant::PlantParams& model, const LqrClippedParams& params)
    : params_(params), k_(DesignLqr(model, params).k) {}

Command LqrClipped::DoStep(const Observation& obs) noexcept {
  const double f = -(k_ * obs.plant)(0);
  return SelfClippedForce(f * plant::StrokeRate(obs.plant) > 0.0 ? f : 0.0);
}

}  // namespace seatbench::controllers
