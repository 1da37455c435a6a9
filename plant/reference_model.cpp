#include "plant/reference_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace seatbench::plant {

ReferenceModel::ReferenceModel(const PlantParams& plant, const ReferenceParams& params, Base base)
    : model_(plant, {}, base), params_(params) {
  params_.Validate();
}

Eigen::Matrix<double, 6, 6> ReferenceModel::A(double c_sh_n_s_per_m) const {
  Eigen::Matrix<double, 6, 6> a = model_.A();
  a(kVs, kVs) -= c_sh_n_s_per_m / model_.params().m_s_kg;
  return a;
}

Eigen::Matrix<double, 6, 1> ReferenceModel::RoadInput() const { return model_.B().col(1); }

ReferenceStepper::ReferenceStepper(const ReferenceModel& model, double h_s)
    : model_(model), h_s_(h_s) {
  const double values[] = {0.0, model.params().c_sky_n_s_per_m};
  for (int i = 0; i < 2; ++i) {
    // the road as two extra states: z0 and its change over the step (s = t/h ∈ [0, 1])
    Eigen::Matrix<double, 8, 8> m = Eigen::Matrix<double, 8, 8>::Zero();
    m.topLeftCorner<6, 6>() = model.A(values[i]) * h_s;
    m.block<6, 1>(0, 6) = model.RoadInput() * h_s;
    m(6, 7) = 1.0;
    const Eigen::Matrix<double, 8, 8> e = m.exp();
    discrete_[i] = Discrete{values[i], e.topLeftCorner<6, 6>(), e.block<6, 1>(0, 6), e.block<6, 1>(0, 7)};
  }
}

}  // namespace seatbench::plant
