#include "bench/engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "bench/engine/batch_kernel.hpp"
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

void Series::Resize(std::size_t n, bool full) {
  for (auto* v : {&seat_disp_m, &seat_vel_m_per_s, &seat_accel_m_per_s2, &body_accel_m_per_s2,
                  &tyre_load_n, &e1_m_s, &e2_m, &e3_m_per_s, &sliding_surface, &stroke_m,
                  &stroke_vel_m_per_s, &demanded_force_n, &damper_force_n, &produced_force_n,
                  &cylinder_disp_m, &voltage_v}) {
    v->resize(n);
  }
  if (!full) return;
  for (auto* v : {&time_s, &road_m, &body_disp_m, &body_vel_m_per_s, &tyre_disp_m, &ref_seat_disp_m,
                  &ref_seat_vel_m_per_s, &ref_seat_accel_m_per_s2}) {
    v->resize(n);
  }
}

void Series::Truncate(std::size_t n) {
  for (const SeriesColumn& c : kSeriesColumns) {
    auto& v = this->*c.member;
    if (v.size() > n) v.resize(n);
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

// one run's loop, one control period at a time, for either actuation path: Sample() at the
// control instant (observation, law, actuation, log), the plant and the reference over the
// period (Integrate() here, one plant step after another; or SimulateBatch's kernel for
// several runs at once, on their states), then EndPeriod()
template <class Path>
class RunLoop {
 public:
  using X = typename Path::X;

  RunLoop(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
          controllers::Actuator& actuator, Path& path, SeriesLog log, const std::atomic<int>* stop)
      : spec_(spec),
        sim_(spec.sim),
        controller_(controller),
        road_(road),
        actuator_(actuator),
        path_(path),
        steps_(sim_.ControlSteps()),
        sub_(sim_.SubSteps()),
        dt_(sim_.dt_plant_s),
        // the base (road or test-rig platform) comes with the excitation
        model_(spec.plant, spec.end_stops, road.base),
        reference_(spec.plant, spec.reference, road.base),
        reference_step_(reference_, dt_),
        on_road_(road.base == plant::Base::kTyreOnRoad),
        full_(log == SeriesLog::kAll),
        stop_(stop),
        step_ns_(static_cast<std::size_t>(steps_)),
        cycle_ns_(static_cast<std::size_t>(steps_)) {
    out_.series.Resize(static_cast<std::size_t>(steps_), full_);
    x_[plant::kZs] = sim_.initial_seat_disp_m;
    x_[plant::kVs] = sim_.initial_seat_vel_m_per_s;
    path_.Initialize(x_);
    obs_.dt_s = sim_.dt_ctrl_s;
    loop_start_ = Clock::now();
  }

  // another period to go; a stop request ends a run that is still going here (a run that
  // has diverged or finished keeps its result)
  bool Running() noexcept {
    const bool going = k_ < steps_ && out_.status == RunStatus::kOk && !out_.stopped;
    if (going && stop_ != nullptr && stop_->load() != 0) out_.stopped = true;
    return going && !out_.stopped;
  }
  // RK4 steps taken so far (a plant step split into parts counts each part)
  void CountRk4Steps(std::int64_t n) noexcept { out_.rk4_steps += n; }
  // the states the period's integration advances
  X& state() noexcept { return x_; }
  State& reference_state() noexcept { return zr_; }
  double& e1() noexcept { return e1_; }
  // the reference's exact step for the skyhook coefficient held from the sample
  const plant::ReferenceStepper::Discrete& HeldReferenceStep() const {
    const auto* d = reference_step_.Find(obs_.c_sh_n_s_per_m);
    if (d == nullptr) throw std::logic_error("a skyhook coefficient that ReferenceModel::SkyhookCoefficient does not give");
    return *d;
  }
  // the base input at plant step j of the period (j = 0 … sub: the period's plant steps' ends)
  const double* RoadAtPeriod() const noexcept { return road_.z0_m.data() + k_ * sub_; }

  // the control sample k: the law's observation and command, the actuation held for the
  // period, and the logged signals
  void Sample() {
    const std::int64_t i0 = k_ * sub_;
    const State z = x_.template head<6>();
    obs_.time_s = static_cast<double>(k_) * sim_.dt_ctrl_s;
    obs_.plant = z;
    obs_.reference = zr_;
    obs_.c_sh_n_s_per_m = reference_.SkyhookCoefficient(zr_);
    obs_.e1_m_s = e1_;
    obs_.stroke_accel_m_per_s2 = xdd_prev_;
    obs_.seat_accel_m_per_s2 = seat_accel_prev_;
    const auto t0 = Clock::now();
    const controllers::Command cmd = controller_.Step(obs_);
    const auto t1 = Clock::now();
    if (!controller_.failure().empty()) [[unlikely]] {
      std::ostringstream msg;
      msg << "controller '" << controller_.name() << "' failed at t = " << obs_.time_s << " s: " << controller_.failure();
      throw ControllerError(msg.str());
    }
    const controllers::Actuation act = actuator_.Apply(cmd, obs_);
    path_.Sample(model_, act, x_, xdd_prev_);
    const auto t2 = Clock::now();
    step_ns_[static_cast<std::size_t>(k_)] = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    cycle_ns_[static_cast<std::size_t>(k_)] = std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t0).count();
    done_ = k_ + 1;

    // log sample k
    Series& s = out_.series;
    const auto k = static_cast<std::size_t>(k_);
    const double z0 = road_.z0_m[i0];
    const AppliedForces f_now = path_.Forces(x_, 0.0);
    const State dz = model_.Derivative(z, z0, f_now);
    xdd_ = dz[plant::kVs] - dz[plant::kVv];
    seat_accel_ = dz[plant::kVs];
    const double plant_force = f_now.stroke_force_n + f_now.stroke_inertia_kg * xdd_;
    if (full_) {
      const State dzr = reference_.Derivative(zr_, z0, obs_.c_sh_n_s_per_m);
      s.time_s[k] = obs_.time_s;
      s.road_m[k] = on_road_ ? z0 : kNaN;
      s.body_disp_m[k] = z[plant::kZv];
      s.body_vel_m_per_s[k] = z[plant::kVv];
      s.tyre_disp_m[k] = z[plant::kZt];
      s.ref_seat_disp_m[k] = zr_[plant::kZs];
      s.ref_seat_vel_m_per_s[k] = zr_[plant::kVs];
      s.ref_seat_accel_m_per_s2[k] = dzr[plant::kVs];
    }
    s.seat_disp_m[k] = z[plant::kZs];
    s.seat_vel_m_per_s[k] = z[plant::kVs];
    s.seat_accel_m_per_s2[k] = dz[plant::kVs];
    s.body_accel_m_per_s2[k] = dz[plant::kVv];
    s.tyre_load_n[k] = on_road_ ? spec_.plant.k_t_n_per_m * (z[plant::kZt] - z0) : kNaN;
    s.e1_m_s[k] = e1_;
    s.e2_m[k] = z[plant::kZs] - zr_[plant::kZs];
    s.e3_m_per_s[k] = z[plant::kVs] - zr_[plant::kVs];
    s.sliding_surface[k] = cmd.sliding_surface;
    s.stroke_m[k] = plant::Stroke(z);
    s.stroke_vel_m_per_s[k] = plant::StrokeRate(z);
    s.demanded_force_n[k] = act.demanded_force_n;
    s.damper_force_n[k] = plant_force;
    s.produced_force_n[k] = path_.ProducedForce(plant_force, xdd_);
    s.cylinder_disp_m[k] = path_.CylinderDisp(x_);
    s.voltage_v[k] = act.drives_damper ? act.voltage_v : kNaN;
  }

  // one control period of plant steps with the actuation held
  void Integrate() {
    const double* z0 = RoadAtPeriod();
    for (int j = 0; j < sub_; ++j) {
      const double za = z0[j];
      const double zb = z0[j + 1];
      const double t_step = j * dt_;
      // a stiff damper state may split the step into equal parts
      const int parts = path_.Subdivisions(x_, dt_);
      CountRk4Steps(parts);
      const double h = dt_ / parts;
      X x_next = x_;
      for (int r = 0; r < parts; ++r) {
        const double t_part = r * h;
        x_next = plant::Rk4Step<6 + Path::kExtra>(x_next, h, [&](const X& st, double tau) {
          return path_.Derivative(model_, st, za + (zb - za) * ((t_part + tau) / dt_), t_step + t_part + tau);
        });
      }
      const State zr_next = reference_step_.Step(zr_, za, zb, obs_.c_sh_n_s_per_m);
      // e1 by the trapezoidal rule at the plant step
      e1_ += 0.5 * dt_ * ((x_[plant::kZs] - zr_[plant::kZs]) + (x_next[plant::kZs] - zr_next[plant::kZs]));
      x_ = x_next;
      zr_ = zr_next;
    }
  }

  // after the period: the derivatives the next sample observes, and the divergence check
  void EndPeriod() {
    path_.EndPeriod();
    xdd_prev_ = xdd_;
    seat_accel_prev_ = seat_accel_;
    ++k_;
    if (!x_.allFinite() || !zr_.allFinite() || x_.cwiseAbs().maxCoeff() > sim_.divergence_bound_si) {
      out_.status = RunStatus::kDiverged;
      out_.failure.time_s = static_cast<double>(k_) * sim_.dt_ctrl_s;
      for (std::size_t i = 0; i < out_.failure.state.size(); ++i) out_.failure.state[i] = x_[static_cast<int>(i)];
      std::ostringstream msg;
      msg << "diverged at t = " << out_.failure.time_s << " s (a state non-finite or beyond simulation."
          << "divergence_bound_si = " << sim_.divergence_bound_si << "): state [z_s, zs_dot, z_v, zv_dot, z_t, zt_dot] = ["
          << x_.template head<6>().transpose() << "]";
      out_.message = msg.str();
    }
  }

  RunOutput Finish() {
    out_.timing.wall_s = std::chrono::duration<double>(Clock::now() - loop_start_).count();
    out_.timing.realtime_factor =
        out_.timing.wall_s > 0.0 ? static_cast<double>(done_) * sim_.dt_ctrl_s / out_.timing.wall_s : 0.0;
    out_.series.Truncate(static_cast<std::size_t>(done_));
    step_ns_.resize(static_cast<std::size_t>(done_));
    cycle_ns_.resize(static_cast<std::size_t>(done_));
    out_.timing.controller_step = ComputeLatencyStats(std::move(step_ns_));
    out_.timing.control_cycle = ComputeLatencyStats(std::move(cycle_ns_));
    out_.inverse_calls = actuator_.inverse().call_count();
    out_.inverse_fallbacks = actuator_.inverse().fallback_count();
    return std::move(out_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  const RunSpec& spec_;
  const SimulationParams& sim_;
  controllers::Controller& controller_;
  const scenarios::RoadProfile& road_;
  controllers::Actuator& actuator_;
  Path& path_;
  std::int64_t steps_;
  int sub_;
  double dt_;
  plant::QuarterSeatModel model_;
  plant::ReferenceModel reference_;
  plant::ReferenceStepper reference_step_;
  bool on_road_;
  bool full_;
  const std::atomic<int>* stop_;
  RunOutput out_;
  X x_ = X::Zero();
  State zr_ = State::Zero();
  double e1_ = 0.0;
  double xdd_prev_ = 0.0, seat_accel_prev_ = 0.0;  // at the previous sample
  double xdd_ = 0.0, seat_accel_ = 0.0;            // at this sample
  controllers::Observation obs_;
  std::vector<std::int64_t> step_ns_, cycle_ns_;
  std::int64_t k_ = 0;
  std::int64_t done_ = 0;
  Clock::time_point loop_start_;
};

// one run on its own: each period's plant steps one after another
template <class Path>
RunOutput Loop(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
               controllers::Actuator& actuator, Path& path, SeriesLog log, const std::atomic<int>* stop) {
  RunLoop<Path> run(spec, controller, road, actuator, path, log, stop);
  while (run.Running()) {
    run.Sample();
    run.Integrate();
    run.EndPeriod();
  }
  return run.Finish();
}

// what every run checks before its loop: the spec, and a road on the plant's grid that
// covers the run
void CheckRun(const RunSpec& spec, const scenarios::RoadProfile& road) {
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
}

// the law over a run: Reset() and its hold (a Python law's GIL) taken, let go however the
// run ends
class LawHold {
 public:
  explicit LawHold(controllers::Controller& c) : c_(c) {
    c_.Reset();
    c_.BeginRun();
  }
  LawHold(const LawHold&) = delete;
  LawHold& operator=(const LawHold&) = delete;
  ~LawHold() { c_.EndRun(); }

 private:
  controllers::Controller& c_;
};

}  // namespace

RunOutput Simulate(const RunSpec& spec, controllers::Controller& controller,
                   const scenarios::RoadProfile& road, SeriesLog log, const std::atomic<int>* stop) {
  CheckRun(spec, road);
  const SimulationParams& sim = spec.sim;
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const LawHold hold(controller);
  if (spec.actuation.layer == controllers::ActuationLayer::kHil) {
    HilPath path(spec, sim.dt_ctrl_s);
    return Loop(spec, controller, road, actuator, path, log, stop);
  }
  // the plant damper; without one, the model damper. Tanh and Bingham with η > 0 carry their
  // command filter's state (η = 0: the stateless policy, no lag)
  return std::visit(
      [&](const auto& params) {
        using P = std::decay_t<decltype(params)>;
        auto run = [&]<class D>(const D& plant_damper) {
          DirectPath<D> path(actuator, plant_damper);
          return Loop(spec, controller, road, actuator, path, log, stop);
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

bool Batchable(const RunSpec& spec) {
  if (spec.actuation.layer == controllers::ActuationLayer::kHil) return false;
  const damper::DamperModelParams plant_damper = spec.PlantDamper();
  if (const auto* tanh = std::get_if<damper::MrDamperParams>(&plant_damper)) return tanh->eta_per_s <= 0.0;
  // the kernel's |z|^(n-1) is |z|: n = 2 (another n takes std::pow)
  if (const auto* bw = std::get_if<damper::BoucWenParams>(&plant_damper)) return bw->n == 2.0;
  return false;
}

bool ShareBatch(const BatchRun& a, const BatchRun& b) {
  const SimulationParams& x = a.spec->sim;
  const SimulationParams& y = b.spec->sim;
  return x.dt_plant_s == y.dt_plant_s && x.dt_ctrl_s == y.dt_ctrl_s && x.duration_s == y.duration_s &&
         a.road->base == b.road->base && a.spec->end_stops.enabled == b.spec->end_stops.enabled &&
         a.spec->PlantDamper().index() == b.spec->PlantDamper().index();
}

namespace {

// one run of a batch: its damper, actuation, path and loop (they refer to each other: not
// movable). D is the plant damper (TanhPlantDamper or BoucWenPlantDamper)
template <class D>
struct BatchLane {
  using Path = DirectPath<D>;
  using Params = std::conditional_t<std::is_same_v<D, TanhPlantDamper>, damper::MrDamperParams, damper::BoucWenParams>;

  BatchLane(const BatchRun& r, const std::atomic<int>* stop)
      : damper(r.spec->damper),
        actuator(r.spec->actuation, damper),
        path(actuator, D(std::get<Params>(r.spec->PlantDamper()))),
        hold(*r.controller),
        loop(*r.spec, *r.controller, *r.road, actuator, path, r.log, stop),
        spec(*r.spec) {}
  BatchLane(const BatchLane&) = delete;
  BatchLane& operator=(const BatchLane&) = delete;

  // lane l of the batch's rows: this run's plant, its hold over the period, its states
  void Fill(batch::Lanes& lanes, batch::Period& period, int l) {
    const plant::PlantParams& p = spec.plant;
    const plant::EndStopParams& e = spec.end_stops;
    const auto& x = loop.state();
    const controllers::Actuation& act = path.actuation();
    const D& d = path.plant_damper();
    const plant::QuarterSeatModel::MassInverse& m = path.mass_inverse();
    lanes.c_s[l] = p.c_s_n_s_per_m;
    lanes.k_s[l] = p.k_s_n_per_m;
    lanes.c_v[l] = p.c_v_n_s_per_m;
    lanes.k_v[l] = p.k_v_n_per_m;
    lanes.k_t[l] = p.k_t_n_per_m;
    lanes.inv_m_t[l] = 1.0 / p.m_t_kg;
    lanes.stop_free[l] = e.free_stroke_m;
    lanes.stop_k[l] = e.k_n_per_m;
    lanes.stop_k3[l] = e.k3_n_per_m3;
    lanes.stop_c[l] = e.c_n_s_per_m;
    lanes.stop_ramp[l] = e.damping_ramp_m;
    lanes.ss[l] = m.ss;
    lanes.sv[l] = m.sv;
    lanes.vv[l] = m.vv;
    if constexpr (std::is_same_v<D, TanhPlantDamper>) {
      const damper::MrDamperParams& dp = d.model().params();
      const damper::TanhCoefficients& c = d.coefficients();
      lanes.offset[l] = dp.include_offset_force ? dp.f0_n : 0.0;
      lanes.k_d[l] = c.k_d_n_per_m;
      lanes.c_po[l] = c.c_po_n_s_per_m;
      lanes.f_y[l] = c.f_y_n;
      lanes.lambda1_sign[l] = dp.lambda1_m_per_s * d.accel_sign();
      lanes.lambda2[l] = c.lambda2_s_per_m;
    } else {
      const damper::BoucWenParams& bw = d.model().params();
      lanes.bw_c0a[l] = bw.c0a_n_s_per_m;
      lanes.bw_c0b[l] = bw.c0b_n_s_per_m_v;
      lanes.bw_k0[l] = bw.k0_n_per_m;
      lanes.bw_c1a[l] = bw.c1a_n_s_per_m;
      lanes.bw_c1b[l] = bw.c1b_n_s_per_m_v;
      lanes.bw_k1[l] = bw.k1_n_per_m;
      lanes.bw_x0[l] = bw.x0_m;
      lanes.bw_alpha_a[l] = bw.alpha_a_n_per_m;
      lanes.bw_alpha_b[l] = bw.alpha_b_n_per_m_v;
      lanes.bw_gamma[l] = bw.gamma_per_m2;
      lanes.bw_beta[l] = bw.beta_per_m2;
      lanes.bw_a[l] = bw.a;
      lanes.bw_n[l] = bw.n;
      lanes.bw_eta[l] = bw.eta_per_s;
      lanes.bw_z_sat[l] = d.model().SaturationZ();
      lanes.bw_phi[l] = d.held_voltage();
    }
    lanes.drives[l] = act.drives_damper ? 1.0 : 0.0;
    lanes.force[l] = act.force_n;
    lanes.clip[l] = act.clip_when_active ? 1.0 : 0.0;
    const plant::ReferenceStepper::Discrete& ref = loop.HeldReferenceStep();
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) lanes.ref_phi[6 * i + j][l] = ref.phi(i, j);
      lanes.ref_gamma0[i][l] = ref.gamma0[i];
      lanes.ref_gamma1[i][l] = ref.gamma1[i];
      lanes.zr[i][l] = loop.reference_state()[i];
    }
    for (int i = 0; i < Path::X::RowsAtCompileTime; ++i) lanes.x[i][l] = x[i];
    lanes.e1[l] = loop.e1();
    lanes.rk4_steps[l] = 0.0;
    period.road[l] = loop.RoadAtPeriod();
  }

  // the period's end states from lane l
  void Take(const batch::Lanes& lanes, int l) {
    auto& x = loop.state();
    for (int i = 0; i < Path::X::RowsAtCompileTime; ++i) x[i] = lanes.x[i][l];
    for (int i = 0; i < 6; ++i) loop.reference_state()[i] = lanes.zr[i][l];
    loop.e1() = lanes.e1[l];
    loop.CountRk4Steps(static_cast<std::int64_t>(lanes.rk4_steps[l]));
  }

  const damper::MrTanhDamper damper;
  controllers::Actuator actuator;
  Path path;
  const LawHold hold;
  RunLoop<Path> loop;
  const RunSpec& spec;
};

// up to batch::kLanes runs with the plant damper D in lockstep
template <class D>
std::vector<RunOutput> SimulateLanes(std::span<const BatchRun> runs, const batch::Kernel& kernel,
                                     const std::atomic<int>* stop) {
  using Lane = BatchLane<D>;
  const int n = static_cast<int>(runs.size());
  // the lanes, ended in the reverse order of their start (a Python law's hold, its GIL, nests)
  struct LaneList : std::vector<std::unique_ptr<Lane>> {
    LaneList() = default;
    LaneList(const LaneList&) = delete;
    LaneList& operator=(const LaneList&) = delete;
    ~LaneList() {
      while (!this->empty()) this->pop_back();
    }
  } lanes;
  lanes.reserve(runs.size());
  for (const BatchRun& r : runs) lanes.push_back(std::make_unique<Lane>(r, stop));

  const SimulationParams& sim = runs[0].spec->sim;
  batch::Lanes rows{};
  batch::Period period{};
  period.runs = n;
  period.sub = sim.SubSteps();
  period.dt_s = sim.dt_plant_s;
  period.end_stops = runs[0].spec->end_stops.enabled;
  period.platform = runs[0].road->base == plant::Base::kPlatform;
  period.bouc_wen = std::is_same_v<D, BoucWenPlantDamper>;
  // the lanes whose runs go on this period (allocated once, not per period)
  std::vector<int> running;
  running.reserve(runs.size());
  for (;;) {
    running.clear();
    for (int l = 0; l < n; ++l) {
      if (lanes[static_cast<std::size_t>(l)]->loop.Running()) running.push_back(l);
    }
    if (running.empty()) break;
    for (const int l : running) lanes[static_cast<std::size_t>(l)]->loop.Sample();
    // a lane whose run has ended (diverged) or that no run fills takes a running run's copy
    for (int l = 0, next = 0; l < batch::kLanes; ++l) {
      const bool own = next < static_cast<int>(running.size()) && running[static_cast<std::size_t>(next)] == l;
      if (own) ++next;
      lanes[static_cast<std::size_t>(own ? l : running[0])]->Fill(rows, period, l);
    }
    kernel.integrate(rows, period);
    for (const int l : running) {
      Lane& lane = *lanes[static_cast<std::size_t>(l)];
      lane.Take(rows, l);
      lane.loop.EndPeriod();
    }
  }
  std::vector<RunOutput> out;
  out.reserve(runs.size());
  for (auto& lane : lanes) out.push_back(lane->loop.Finish());
  return out;
}

}  // namespace

std::vector<RunOutput> SimulateBatch(std::span<const BatchRun> runs, std::string_view kernel,
                                     const std::atomic<int>* stop) {
  const batch::Kernel& k = batch::SelectKernel(kernel);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (runs[i].controller == runs[j].controller) {
        throw std::invalid_argument("SimulateBatch: runs " + std::to_string(j) + " and " + std::to_string(i) +
                                    " share one controller (each run needs its own)");
      }
    }
  }
  for (const BatchRun& r : runs) {
    if (!Batchable(*r.spec)) {
      throw std::invalid_argument(
          "SimulateBatch: a run on the hil layer or with a command filter, Bingham or a Bouc-Wen n != 2 plant damper "
          "(Simulate runs it)");
    }
    if (!ShareBatch(runs[0], r)) {
      throw std::invalid_argument("SimulateBatch: runs of one batch need the same time grid, base, end stops and plant damper model");
    }
    CheckRun(*r.spec, *r.road);
  }
  const bool bouc_wen = !runs.empty() && std::holds_alternative<damper::BoucWenParams>(runs[0].spec->PlantDamper());
  std::vector<RunOutput> out;
  out.reserve(runs.size());
  for (std::size_t first = 0; first < runs.size(); first += batch::kLanes) {
    const auto part = runs.subspan(first, std::min<std::size_t>(batch::kLanes, runs.size() - first));
    for (RunOutput& o : bouc_wen ? SimulateLanes<BoucWenPlantDamper>(part, k, stop)
                                 : SimulateLanes<TanhPlantDamper>(part, k, stop)) {
      out.push_back(std::move(o));
    }
  }
  return out;
}

}  // namespace seatbench::bench
