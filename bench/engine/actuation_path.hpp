#pragma once
// The two ways a run's actuation reaches its plant (DirectPath: the actuator's force through
// the plant damper, or HilPath: the emulated bench's cylinder and damper), and WithPath,
// which picks a run's. Internal to the engine and the real-time loop (run_loop.hpp).
#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>

#include "bench/engine/plant_damper.hpp"
#include "bench/engine/simulation.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "plant/reference_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::bench::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using plant::AppliedForces;
using plant::State;

// what the plant sees of the actuation at one integration stage, and what it does to
// any extra states. Two paths share the one loop below:
//   DirectPath — ideal_active, ideal_semiactive, mr: the actuation acts on the stroke, a
//                voltage through the plant damper (which may carry internal states);
//   HilPath    — the emulated bench: a cylinder (2 extra states) follows the stroke and
//                drives a separate damper whose force is measured and fed back.
// Each path also says into how many equal parts a plant step is split (Subdivisions: 1
// unless a stiff damper state needs more) and sets its extra states at t = 0 (Initialize).

template <class PlantDamper>
class DirectPath {
 public:
  static constexpr int kExtra = PlantDamper::kStates;
  using X = Eigen::Matrix<double, 6 + kExtra, 1>;

  DirectPath(const controllers::Actuator& actuator, const PlantDamper& plant_damper)
      : actuator_(actuator), damper_(plant_damper) {}

  void Initialize(X& x) const noexcept {
    if constexpr (kExtra > 0) x.template tail<kExtra>() = damper_.RestState(plant::Stroke(x.template head<6>()));
  }

  // at a control sample: hold the actuation for the coming period
  void Sample(const plant::QuarterSeatModel& model, const controllers::Actuation& act, const X& x,
              double xdd_prev) noexcept {
    act_ = act;
    damper_.Hold(x, act.voltage_v, xdd_prev);
    mass_inverse_ = model.InverseMass(act.drives_damper ? damper_.InertiaKg() : 0.0);
  }

  AppliedForces Forces(const X& x, double /*t_in_period*/) const noexcept {
    const State z = x.template head<6>();
    // the ideal layers' force commands act without the damper
    if (!act_.drives_damper) return actuator_.StrokeForces(act_, {}, plant::Stroke(z), plant::StrokeRate(z), 0.0);
    return AppliedForces{damper_.Force(x, plant::Stroke(z), plant::StrokeRate(z)), damper_.InertiaKg(), 0.0};
  }

  X Derivative(const plant::QuarterSeatModel& model, const X& x, double z0, double t) const noexcept {
    if constexpr (kExtra == 0) {
      return model.Derivative(x, z0, Forces(x, t), mass_inverse_);
    } else {
      X d;
      d.template head<6>() = model.Derivative(x.template head<6>(), z0, Forces(x, t), mass_inverse_);
      // without the damper in the loop its state holds
      if (act_.drives_damper) {
        d.template tail<kExtra>() =
            damper_.StateDerivative(x, plant::Stroke(x.template head<6>()), plant::StrokeRate(x.template head<6>()));
      } else {
        d.template tail<kExtra>().setZero();
      }
      return d;
    }
  }

  // the held actuation's force on the stroke with the end stops, and its slopes (the exponential
  // integrator; a plant damper without state that gives ForceWithSlope)
  plant::StrokeForceSlope StrokeForceWithSlope(const plant::EndStopParams& stops, double x_m,
                                               double xd_m_per_s) const noexcept
    requires requires(const PlantDamper& d) { d.ForceWithSlope(0.0, 0.0); }
  {
    plant::StrokeForceSlope f;
    if (act_.drives_damper) {
      f = damper_.ForceWithSlope(x_m, xd_m_per_s);
    } else {
      f.f_n = actuator_.StrokeForces(act_, {}, x_m, xd_m_per_s, 0.0).stroke_force_n;
    }
    if (stops.enabled) {
      const plant::StrokeForceSlope e = plant::EndStopForceWithSlope(stops, x_m, xd_m_per_s);
      f.f_n += e.f_n;
      f.df_dx_n_per_m += e.df_dx_n_per_m;
      f.df_dxd_n_s_per_m += e.df_dxd_n_s_per_m;
    }
    return f;
  }
  // the fluid inertia the held actuation puts on the stroke
  double HeldInertiaKg() const noexcept { return act_.drives_damper ? damper_.InertiaKg() : 0.0; }

  int Subdivisions(const X& x, double dt) const noexcept {
    if constexpr (kExtra == 0) {
      return 1;
    } else {
      if (!act_.drives_damper) return 1;
      return damper_.Subdivisions(x, plant::Stroke(x.template head<6>()), plant::StrokeRate(x.template head<6>()), dt);
    }
  }

  void EndPeriod() noexcept {}

  // the damper's own force at the sample (equals what the plant received)
  double ProducedForce(double plant_force_n, double /*xdd*/) const noexcept { return plant_force_n; }
  double CylinderDisp(const X&) const noexcept { return kNaN; }

  // what a period holds (SimulateBatch's lanes)
  const controllers::Actuation& actuation() const noexcept { return act_; }
  const PlantDamper& plant_damper() const noexcept { return damper_; }
  const plant::QuarterSeatModel::MassInverse& mass_inverse() const noexcept { return mass_inverse_; }

 private:
  const controllers::Actuator& actuator_;
  controllers::Actuation act_;
  PlantDamper damper_;
  plant::QuarterSeatModel::MassInverse mass_inverse_{};
};

class HilPath {
 public:
  static constexpr int kExtra = 2;  // cylinder displacement and velocity
  using X = Eigen::Matrix<double, 8, 1>;

  HilPath(const RunSpec& spec, double dt_ctrl_s)
      : p_(spec.hil),
        dt_ctrl_s_(dt_ctrl_s),
        bench_(scenarios::MismatchedDamper(spec.damper, spec.hil.damper_mismatch_fraction,
                                           spec.hil_damper_seed)),
        sensor_(spec.hil, spec.sensor_seed),
        delay_line_(static_cast<std::size_t>(spec.hil.computation_delay_samples) + 1, 0.0) {}

  void Sample(const plant::QuarterSeatModel&, const controllers::Actuation& act, const X& x,
              double xdd_prev) noexcept {
    // the command computed now reaches the bench after the computation delay
    delay_line_[head_] = act.voltage_v;
    head_ = (head_ + 1) % delay_line_.size();
    phi_applied_ = delay_line_[head_];
    accel_sign_ = damper::MrTanhDamper::Sign(xdd_prev);
    xdd_prev_ = xdd_prev;
    // the force sensor reads the bench damper at the sample
    produced_ = BenchForce(x, 0.0).total_n;
    measured_ = sensor_.Measure(produced_);
  }

  AppliedForces Forces(const X& x, double t) const noexcept {
    if (p_.sampled_force_feedback) return AppliedForces{measured_, 0.0, 0.0};
    const BenchState b = BenchForce(x, t);
    return AppliedForces{b.without_inertia_n, p_.cylinder_enabled ? 0.0 : b.inertia_kg, 0.0};
  }

  X Derivative(const plant::QuarterSeatModel& model, const X& x, double z0, double t) const noexcept {
    X d;
    d.head<6>() = model.Derivative(x.head<6>(), z0, Forces(x, t));
    if (p_.cylinder_enabled) {
      d[6] = x[7];
      d[7] = scenarios::CylinderAcceleration(p_, plant::Stroke(x.head<6>()), x[6], x[7]);
    } else {
      d[6] = d[7] = 0.0;
    }
    return d;
  }

  void Initialize(X&) const noexcept {}
  int Subdivisions(const X&, double) const noexcept { return 1; }

  void EndPeriod() noexcept {
    u_start_ = FieldVoltage(dt_ctrl_s_);
    phi_start_ = scenarios::LaggedVoltage(p_.current_lag_s, phi_start_, phi_applied_, dt_ctrl_s_);
  }

  double ProducedForce(double, double) const noexcept { return produced_; }
  double CylinderDisp(const X& x) const noexcept {
    return p_.cylinder_enabled ? x[6] : plant::Stroke(x.head<6>());
  }

 private:
  struct BenchState {
    double without_inertia_n;
    double inertia_kg;
    double total_n;
  };

  // the bench damper's field state t into the period: the command after the current lag and
  // the damper's own command filter (η = 0: the lagged command)
  double FieldVoltage(double t) const noexcept {
    return scenarios::FilteredVoltage(bench_.params().eta_per_s, p_.current_lag_s, u_start_, phi_start_, phi_applied_, t);
  }

  // the bench damper's force: the cylinder's motion (or the model stroke when the
  // cylinder is off) at the field state
  BenchState BenchForce(const X& x, double t) const noexcept {
    const damper::TanhCoefficients c = bench_.At(FieldVoltage(t));
    double xc, vc, ac, sign;
    if (p_.cylinder_enabled) {
      xc = x[6];
      vc = x[7];
      ac = scenarios::CylinderAcceleration(p_, plant::Stroke(x.head<6>()), xc, vc);
      sign = damper::MrTanhDamper::Sign(ac);
    } else {
      xc = plant::Stroke(x.head<6>());
      vc = plant::StrokeRate(x.head<6>());
      ac = xdd_prev_;
      sign = accel_sign_;
    }
    const double f = bench_.ForceWithoutInertia(c, xc, vc, sign);
    return {f, c.m_f_kg, f + c.m_f_kg * ac};
  }

  scenarios::HilParams p_;
  double dt_ctrl_s_;
  damper::MrTanhDamper bench_;
  scenarios::ForceSensor sensor_;
  std::vector<double> delay_line_;
  std::size_t head_ = 0;
  double phi_start_ = 0.0;    // effective voltage at the period start
  double u_start_ = 0.0;      // the bench damper's filtered voltage at the period start (η > 0)
  double phi_applied_ = 0.0;  // command acting on the bench this period
  double accel_sign_ = 0.0;
  double xdd_prev_ = 0.0;
  double produced_ = 0.0;
  double measured_ = 0.0;
};

// calls f(path) with the run's actuation path: the hil bench, or the direct path with its plant
// damper (the model damper when none is set; tanh and Bingham with eta_per_s > 0 carry their
// command filter's state, eta = 0 is the stateless policy)
template <class F>
decltype(auto) WithPath(const RunSpec& spec, const controllers::Actuator& actuator, F&& f) {
  if (spec.actuation.layer == controllers::ActuationLayer::kHil) {
    HilPath path(spec, spec.sim.dt_ctrl_s);
    return f(path);
  }
  return std::visit(
      [&](const auto& params) {
        using P = std::decay_t<decltype(params)>;
        auto run = [&]<class D>(const D& plant_damper) {
          DirectPath<D> path(actuator, plant_damper);
          return f(path);
        };
        if constexpr (std::is_same_v<P, damper::BoucWenParams>) {
          return params.eta2_per_s > 0.0 ? run(BoucWenPlantDamperT<true>(params)) : run(BoucWenPlantDamper(params));
        } else {
          using D = std::conditional_t<std::is_same_v<P, damper::BinghamParams>, BinghamPlantDamper, TanhPlantDamper>;
          return params.eta_per_s > 0.0 ? run(LaggedPlantDamper<D>(params)) : run(D(params));
        }
      },
      spec.PlantDamper());
}

}  // namespace seatbench::bench::detail
