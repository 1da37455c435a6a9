#include "bench/engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "bench/engine/plant_damper.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "plant/reference_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::bench {

namespace {

// n·step ≈ total within a part in 1e9
std::int64_t WholeMultiple(double total, double step) {
  return static_cast<std::int64_t>(std::llround(total / step));
}

bool IsWholeMultiple(double total, double step) {
  const auto n = WholeMultiple(total, step);
  return n >= 1 && std::abs(static_cast<double>(n) * step - total) <= 1e-9 * total;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the command filter u̇ = −η (u − φ) of a tanh or Bingham plant damper (η = 0: none). At rest
// its state does not move the plant's linearisation (∂F/∂u = 0 at x = ẋ = 0), so the system is
// block-triangular and the filter's −η is one more eigenvalue: its own limit
double CommandFilterStableStep(double eta_per_s) {
  if (eta_per_s <= 0.0) return plant::kInf;
  return plant::MaxStableRk4StepExtended(Eigen::MatrixXd::Constant(1, 1, -eta_per_s));
}

}  // namespace

void SimulationParams::Validate() const {
  auto copy = *this;
  plant::ValidateFields(copy, "simulation.");
  if (!IsWholeMultiple(dt_ctrl_s, dt_plant_s)) {
    std::ostringstream out;
    out << "simulation.dt_ctrl_s = " << dt_ctrl_s << " must be a whole multiple of dt_plant_s = "
        << dt_plant_s;
    throw std::invalid_argument(out.str());
  }
  if (!IsWholeMultiple(duration_s, dt_ctrl_s)) {
    std::ostringstream out;
    out << "simulation.duration_s = " << duration_s << " must be a whole multiple of dt_ctrl_s = "
        << dt_ctrl_s;
    throw std::invalid_argument(out.str());
  }
  if (settle_s >= duration_s) {
    std::ostringstream out;
    out << "simulation.settle_s = " << settle_s << " must be below duration_s = " << duration_s;
    throw std::invalid_argument(out.str());
  }
}

std::int64_t SimulationParams::ControlSteps() const { return WholeMultiple(duration_s, dt_ctrl_s); }

int SimulationParams::SubSteps() const {
  return static_cast<int>(WholeMultiple(dt_ctrl_s, dt_plant_s));
}

double StiffestStableStep(const plant::PlantParams& plant, const damper::MrDamperParams& damper,
                          const plant::EndStopParams& end_stops) {
  const plant::QuarterSeatModel model(plant);
  // in a stop, its slope adds to the damper's
  const double stop_k = end_stops.enabled ? plant::EndStopStiffness(end_stops, 0.5 * end_stops.free_stroke_m) : 0.0;
  const double stop_c = end_stops.enabled ? end_stops.c_n_s_per_m : 0.0;
  double limit = plant::kInf;
  constexpr int kSamples = 10;
  for (int i = 0; i <= kSamples; ++i) {
    const auto c = damper::CoefficientsAt(damper, damper.phi_max_v * i / kSamples);
    const double pre_yield = c.c_po_n_s_per_m + c.f_y_n * c.lambda2_s_per_m;
    limit = std::min(limit, plant::MaxStableRk4Step(model.ALinearDamper(
                                std::max(0.0, c.k_d_n_per_m) + stop_k, pre_yield + stop_c)));
  }
  return std::min(limit, CommandFilterStableStep(damper.eta_per_s));
}

double StiffestStableStep(const plant::PlantParams& plant, const damper::DamperModelParams& damper,
                          const plant::EndStopParams& end_stops) {
  if (const auto* tanh = std::get_if<damper::MrDamperParams>(&damper)) {
    return StiffestStableStep(plant, *tanh, end_stops);
  }
  const plant::QuarterSeatModel model(plant);
  const double stop_k = end_stops.enabled ? plant::EndStopStiffness(end_stops, 0.5 * end_stops.free_stroke_m) : 0.0;
  const double stop_c = end_stops.enabled ? end_stops.c_n_s_per_m : 0.0;
  if (const auto* b = std::get_if<damper::BinghamParams>(&damper)) {
    const double c = std::max({0.0, b->c00_n_s_per_m, b->c00_n_s_per_m + b->c01_n_s_per_m_v * b->phi_max_v});
    return std::min(plant::MaxStableRk4Step(model.ALinearDamper(stop_k, c + stop_c)),
                    CommandFilterStableStep(b->eta_per_s));
  }
  // Bouc–Wen: [plant, z, y] with F = force·[x, ẋ, z, y] on the stroke, and the filter's −η
  const damper::BoucWenDamper bw(std::get<damper::BoucWenParams>(damper));
  Eigen::Matrix<double, 6, 4> to_xv = Eigen::Matrix<double, 6, 4>::Zero();  // plant state → [x, ẋ, z, y]
  to_xv(plant::kZs, 0) = 1.0;
  to_xv(plant::kZv, 0) = -1.0;
  to_xv(plant::kVs, 1) = 1.0;
  to_xv(plant::kVv, 1) = -1.0;
  const Eigen::Matrix<double, 6, 1> per_newton = model.B().col(0);  // the state's rate per N of F_d
  double limit = plant::kInf;
  constexpr int kSamples = 10;
  for (int i = 0; i <= kSamples; ++i) {
    const auto lin = bw.LinearAtRest(bw.params().phi_max_v * i / kSamples);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(9, 9);
    a.topLeftCorner<6, 6>() = model.ALinearDamper(lin.force(0) + stop_k, lin.force(1) + stop_c);
    a.block<6, 2>(0, 6) = per_newton * lin.force.tail<2>();
    a.block<2, 6>(6, 0) = lin.rates.leftCols<2>() * to_xv.leftCols<2>().transpose();
    a.block<2, 2>(6, 6) = lin.rates.rightCols<2>();
    a(8, 8) = -bw.params().eta_per_s;
    limit = std::min(limit, plant::MaxStableRk4StepExtended(a));
  }
  return limit;
}

void RunSpec::Validate() const {
  plant.Validate();
  end_stops.Validate();
  reference.Validate();
  damper.Validate();
  if (plant_damper) std::visit([](const auto& p) { p.Validate(); }, *plant_damper);
  actuation.Validate();
  hil.Validate();
  sim.Validate();
  const double limit = StiffestStableStep(plant, PlantDamper(), end_stops);
  // keep a margin: the pre-yield slope is a linearisation
  if (sim.dt_plant_s > 0.5 * limit) {
    const char* which = plant_damper ? "plant damper" : "damper";
    std::ostringstream out;
    out << "simulation.dt_plant_s = " << sim.dt_plant_s << " s is too large for the stiffest mode (RK4 is stable up to "
        << limit << " s with the " << which << "'s ";
    // tanh and Bingham: the command filter's own limit, when it binds (Bouc–Wen's is in its state)
    const double eta = std::visit([](const auto& p) { return p.eta_per_s; }, PlantDamper());
    if (PlantDamper().index() != 1 && CommandFilterStableStep(eta) <= limit) {
      out << "command filter, eta_per_s = " << eta << " 1/s";
    } else {
      out << "pre-yield slope" << (plant_damper && plant_damper->index() == 1 ? " and internal state" : "")
          << (end_stops.enabled ? " and the end stops" : "");
    }
    out << "); use dt_plant_s <= " << 0.5 * limit << " s";
    throw std::invalid_argument(out.str());
  }
}

void Series::Reserve(std::size_t n, bool full) {
  for (auto* v : {&seat_disp_m, &seat_vel_m_per_s, &seat_accel_m_per_s2, &body_accel_m_per_s2,
                  &tyre_load_n, &e1_m_s, &e2_m, &e3_m_per_s, &sliding_surface, &stroke_m,
                  &stroke_vel_m_per_s, &demanded_force_n, &damper_force_n, &produced_force_n,
                  &cylinder_disp_m, &voltage_v}) {
    v->reserve(n);
  }
  if (!full) return;
  for (auto* v : {&time_s, &road_m, &body_disp_m, &body_vel_m_per_s, &tyre_disp_m, &ref_seat_disp_m,
                  &ref_seat_vel_m_per_s, &ref_seat_accel_m_per_s2}) {
    v->reserve(n);
  }
}

LatencyStats ComputeLatencyStats(std::vector<std::int64_t> d) {
  LatencyStats st;
  if (d.empty()) return st;
  double sum = 0.0;
  for (auto v : d) sum += static_cast<double>(v);
  st.mean_s = sum / static_cast<double>(d.size()) * 1e-9;
  auto quantile = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(d.size() - 1));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
    return static_cast<double>(d[k]) * 1e-9;
  };
  st.p50_s = quantile(0.5);
  st.p99_s = quantile(0.99);
  st.max_s = static_cast<double>(*std::max_element(d.begin(), d.end())) * 1e-9;
  return st;
}

namespace {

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

// the one simulation loop, for either actuation path
template <class Path>
RunOutput Loop(const RunSpec& spec, controllers::Controller& controller,
               const scenarios::RoadProfile& road, controllers::Actuator& actuator, Path& path,
               SeriesLog log) {
  using X = typename Path::X;
  const SimulationParams& sim = spec.sim;
  const std::int64_t steps = sim.ControlSteps();
  const int sub = sim.SubSteps();
  const double dt = sim.dt_plant_s;
  // the base (road or test-rig platform) comes with the excitation
  const plant::QuarterSeatModel model(spec.plant, spec.end_stops, road.base);
  const plant::ReferenceModel reference(spec.plant, spec.reference, road.base);
  const bool on_road = road.base == plant::Base::kTyreOnRoad;
  const plant::ReferenceStepper reference_step(reference, dt);

  RunOutput out;
  Series& s = out.series;
  const bool full = log == SeriesLog::kAll;
  s.Reserve(static_cast<std::size_t>(steps), full);

  X x = X::Zero();
  x[plant::kZs] = sim.initial_seat_disp_m;
  x[plant::kVs] = sim.initial_seat_vel_m_per_s;
  path.Initialize(x);
  State zr = State::Zero();
  double e1 = 0.0;
  double xdd_prev = 0.0;
  double seat_accel_prev = 0.0;
  controllers::Observation obs;
  obs.dt_s = sim.dt_ctrl_s;
  using Clock = std::chrono::steady_clock;
  std::vector<std::int64_t> step_ns(static_cast<std::size_t>(steps));
  std::vector<std::int64_t> cycle_ns(static_cast<std::size_t>(steps));
  std::int64_t done = 0;
  const auto loop_start = Clock::now();

  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t i0 = k * sub;
    const State z = x.template head<6>();
    obs.time_s = static_cast<double>(k) * sim.dt_ctrl_s;
    obs.plant = z;
    obs.reference = zr;
    obs.c_sh_n_s_per_m = reference.SkyhookCoefficient(zr);
    obs.e1_m_s = e1;
    obs.stroke_accel_m_per_s2 = xdd_prev;
    obs.seat_accel_m_per_s2 = seat_accel_prev;
    const auto t0 = Clock::now();
    const controllers::Command cmd = controller.Step(obs);
    const auto t1 = Clock::now();
    if (!controller.failure().empty()) [[unlikely]] {
      std::ostringstream msg;
      msg << "controller '" << controller.name() << "' failed at t = " << obs.time_s << " s: " << controller.failure();
      throw ControllerError(msg.str());
    }
    const controllers::Actuation act = actuator.Apply(cmd, obs);
    path.Sample(model, act, x, xdd_prev);
    const auto t2 = Clock::now();
    step_ns[static_cast<std::size_t>(k)] = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    cycle_ns[static_cast<std::size_t>(k)] = std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t0).count();
    done = k + 1;

    // log sample k
    const AppliedForces f_now = path.Forces(x, 0.0);
    const State dz = model.Derivative(z, road.z0_m[i0], f_now);
    const double xdd = dz[plant::kVs] - dz[plant::kVv];
    const double plant_force = f_now.stroke_force_n + f_now.stroke_inertia_kg * xdd;
    if (full) {
      const State dzr = reference.Derivative(zr, road.z0_m[i0], obs.c_sh_n_s_per_m);
      s.time_s.push_back(obs.time_s);
      s.road_m.push_back(on_road ? road.z0_m[i0] : kNaN);
      s.body_disp_m.push_back(z[plant::kZv]);
      s.body_vel_m_per_s.push_back(z[plant::kVv]);
      s.tyre_disp_m.push_back(z[plant::kZt]);
      s.ref_seat_disp_m.push_back(zr[plant::kZs]);
      s.ref_seat_vel_m_per_s.push_back(zr[plant::kVs]);
      s.ref_seat_accel_m_per_s2.push_back(dzr[plant::kVs]);
    }
    s.seat_disp_m.push_back(z[plant::kZs]);
    s.seat_vel_m_per_s.push_back(z[plant::kVs]);
    s.seat_accel_m_per_s2.push_back(dz[plant::kVs]);
    s.body_accel_m_per_s2.push_back(dz[plant::kVv]);
    s.tyre_load_n.push_back(on_road ? spec.plant.k_t_n_per_m * (z[plant::kZt] - road.z0_m[i0]) : kNaN);
    s.e1_m_s.push_back(e1);
    s.e2_m.push_back(z[plant::kZs] - zr[plant::kZs]);
    s.e3_m_per_s.push_back(z[plant::kVs] - zr[plant::kVs]);
    s.sliding_surface.push_back(cmd.sliding_surface);
    s.stroke_m.push_back(plant::Stroke(z));
    s.stroke_vel_m_per_s.push_back(plant::StrokeRate(z));
    s.demanded_force_n.push_back(act.demanded_force_n);
    s.damper_force_n.push_back(plant_force);
    s.produced_force_n.push_back(path.ProducedForce(plant_force, xdd));
    s.cylinder_disp_m.push_back(path.CylinderDisp(x));
    s.voltage_v.push_back(act.drives_damper ? act.voltage_v : kNaN);

    // integrate one controller period with the actuation held
    for (int j = 0; j < sub; ++j) {
      const double za = road.z0_m[i0 + j];
      const double zb = road.z0_m[i0 + j + 1];
      const double t_step = j * dt;
      // a stiff damper state may split the step into equal parts
      const int parts = path.Subdivisions(x, dt);
      const double h = dt / parts;
      X x_next = x;
      for (int r = 0; r < parts; ++r) {
        const double t_part = r * h;
        x_next = plant::Rk4Step<6 + Path::kExtra>(x_next, h, [&](const X& st, double tau) {
          return path.Derivative(model, st, za + (zb - za) * ((t_part + tau) / dt), t_step + t_part + tau);
        });
      }
      const State zr_next = reference_step.Step(zr, za, zb, obs.c_sh_n_s_per_m);
      // e1 by the trapezoidal rule at the plant step
      e1 += 0.5 * dt * ((x[plant::kZs] - zr[plant::kZs]) + (x_next[plant::kZs] - zr_next[plant::kZs]));
      x = x_next;
      zr = zr_next;
    }
    path.EndPeriod();
    xdd_prev = xdd;
    seat_accel_prev = dz[plant::kVs];

    if (!x.allFinite() || !zr.allFinite() || x.cwiseAbs().maxCoeff() > sim.divergence_bound_si) {
      out.status = RunStatus::kDiverged;
      out.failure.time_s = static_cast<double>(k + 1) * sim.dt_ctrl_s;
      for (std::size_t i = 0; i < out.failure.state.size(); ++i) out.failure.state[i] = x[static_cast<int>(i)];
      std::ostringstream msg;
      msg << "diverged at t = " << out.failure.time_s << " s (a state non-finite or beyond simulation."
          << "divergence_bound_si = " << sim.divergence_bound_si << "): state [z_s, zs_dot, z_v, zv_dot, z_t, zt_dot] = ["
          << x.template head<6>().transpose() << "]";
      out.message = msg.str();
      break;
    }
  }
  out.timing.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  out.timing.realtime_factor =
      out.timing.wall_s > 0.0 ? static_cast<double>(done) * sim.dt_ctrl_s / out.timing.wall_s : 0.0;
  step_ns.resize(static_cast<std::size_t>(done));
  cycle_ns.resize(static_cast<std::size_t>(done));
  out.timing.controller_step = ComputeLatencyStats(std::move(step_ns));
  out.timing.control_cycle = ComputeLatencyStats(std::move(cycle_ns));
  out.inverse_calls = actuator.inverse().call_count();
  out.inverse_fallbacks = actuator.inverse().fallback_count();
  return out;
}

}  // namespace

RunOutput Simulate(const RunSpec& spec, controllers::Controller& controller,
                   const scenarios::RoadProfile& road, SeriesLog log) {
  spec.Validate();
  const SimulationParams& sim = spec.sim;
  const double dt = sim.dt_plant_s;
  if (std::abs(road.dt_s - dt) > 1e-12 * dt) {
    throw std::invalid_argument("road sampled at " + std::to_string(road.dt_s) +
                                " s, the plant steps at " + std::to_string(dt) + " s");
  }
  const std::int64_t needed = sim.ControlSteps() * sim.SubSteps() + 1;
  if (static_cast<std::int64_t>(road.z0_m.size()) < needed) {
    throw std::invalid_argument("road has " + std::to_string(road.z0_m.size()) +
                                " samples, the run needs " + std::to_string(needed));
  }
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  controller.Reset();
  // the law's hold over the run (a Python law's GIL), let go however the run ends
  controller.BeginRun();
  struct EndRun {
    explicit EndRun(controllers::Controller& c) : c_(c) {}
    EndRun(const EndRun&) = delete;
    EndRun& operator=(const EndRun&) = delete;
    ~EndRun() { c_.EndRun(); }
    controllers::Controller& c_;
  } const end_run(controller);
  if (spec.actuation.layer == controllers::ActuationLayer::kHil) {
    HilPath path(spec, sim.dt_ctrl_s);
    return Loop(spec, controller, road, actuator, path, log);
  }
  // the plant damper; without one, the model damper. Tanh and Bingham with η > 0 carry their
  // command filter's state (η = 0: the stateless policy, no lag)
  return std::visit(
      [&](const auto& params) {
        using P = std::decay_t<decltype(params)>;
        auto run = [&]<class D>(const D& plant_damper) {
          DirectPath<D> path(actuator, plant_damper);
          return Loop(spec, controller, road, actuator, path, log);
        };
        if constexpr (std::is_same_v<P, damper::BoucWenParams>) {
          return run(BoucWenPlantDamper(params));
        } else {
          using D = std::conditional_t<std::is_same_v<P, damper::BinghamParams>, BinghamPlantDamper, TanhPlantDamper>;
          return params.eta_per_s > 0.0 ? run(LaggedPlantDamper<D>(params)) : run(D(params));
        }
      },
      spec.PlantDamper());
}

}  // namespace seatbench::bench
