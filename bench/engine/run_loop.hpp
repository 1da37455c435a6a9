#pragma once
// The loop of one run, shared by the engine's drivers (Simulate, SimulateBatch) and the
// real-time loop (bench/realtime): the two actuation paths, RunLoop (one control period at a
// time: Observe, Decide, Apply at the control instant; Integrate; EndPeriod) and the checks
// every run makes. Internal to the engine and the real-time loop; its users call Simulate.
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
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

// what the control model decided at a sample: the actuation to hold for the period and the
// law's sliding surface (for the log); step_ns is Controller::Step's time (-1: not timed)
struct Decision {
  controllers::Actuation act;
  double sliding_surface = kNaN;
  std::int64_t step_ns = -1;
};

// the control model at one sample: the law's command, then the gate and the inverse model
// (Actuator::Apply), the law's step timed from `t0` (now); throws ControllerError when the law
// reports a failed step
inline Decision Decide(controllers::Controller& controller, controllers::Actuator& actuator,
                       const controllers::Observation& obs,
                       std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now()) {
  using Clock = std::chrono::steady_clock;
  const controllers::Command cmd = controller.Step(obs);
  const auto t1 = Clock::now();
  if (!controller.failure().empty()) [[unlikely]] {
    std::ostringstream msg;
    msg << "controller '" << controller.name() << "' failed at t = " << obs.time_s << " s: " << controller.failure();
    throw ControllerError(msg.str());
  }
  return {actuator.Apply(cmd, obs), cmd.sliding_surface,
          std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count()};
}

// a run stopped as diverged at time t with plant state z (the divergence bound it passed, or a
// non-finite state)
inline void MarkDiverged(RunOutput& out, double t, const plant::State& z, double bound) {
  out.status = RunStatus::kDiverged;
  out.failure.time_s = t;
  for (std::size_t i = 0; i < out.failure.state.size(); ++i) out.failure.state[i] = z[static_cast<int>(i)];
  std::ostringstream msg;
  msg << "diverged at t = " << t << " s (a state non-finite or beyond simulation.divergence_bound_si = " << bound
      << "): state [z_s, zs_dot, z_v, zv_dot, z_t, zt_dot] = [" << z.transpose() << "]";
  out.message = msg.str();
}

// the end of a run's output: `samples` kept of its log, its wall time and realtime factor, the
// latency of the law's steps and of the control cycles, the inverse model's counts
inline void FinishOutput(RunOutput& out, double wall_s, std::int64_t samples, double dt_ctrl_s,
                         std::vector<std::int64_t> step_ns, std::vector<std::int64_t> cycle_ns,
                         const controllers::Actuator& actuator) {
  out.timing.wall_s = wall_s;
  out.timing.realtime_factor = wall_s > 0.0 ? static_cast<double>(samples) * dt_ctrl_s / wall_s : 0.0;
  out.series.Truncate(static_cast<std::size_t>(samples));
  out.timing.controller_step = ComputeLatencyStats(std::move(step_ns));
  out.timing.control_cycle = ComputeLatencyStats(std::move(cycle_ns));
  out.inverse_calls = actuator.inverse().call_count();
  out.inverse_fallbacks = actuator.inverse().fallback_count();
}

// the command a plant holds over a period: a fresh one when it came in time, else the last one
// (counted). `initial` is what it holds before any command.
class CommandHold {
 public:
  explicit CommandHold(const Decision& initial) : last_(initial) {}
  // the decision for this period: *fresh, or (null: none came in time) the last one, with
  // `step_ns` as its step time (a law's step that came too late is still its step)
  Decision Next(const Decision* fresh, std::int64_t step_ns = -1) {
    if (fresh != nullptr) {
      last_ = *fresh;
    } else {
      ++held_;
    }
    Decision d = last_;
    d.step_ns = step_ns;
    return d;
  }
  std::int64_t held() const noexcept { return held_; }

 private:
  Decision last_;
  std::int64_t held_ = 0;
};

// one run's loop, one control period at a time, for either actuation path: Sample() at the
// control instant (observation, law, actuation, log), the plant and the reference over the
// period (Integrate() here, one plant step after another; or SimulateBatch's kernel for
// several runs at once, on their states), then EndPeriod()
template <class Path>
class RunLoop {
 public:
  using X = typename Path::X;

  // `controller` may be null for a loop whose decisions come from elsewhere (Apply only)
  RunLoop(const RunSpec& spec, controllers::Controller* controller, const scenarios::RoadProfile& road,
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
  bool diverged() const noexcept { return out_.status == RunStatus::kDiverged; }
  // the log so far (samples 0 … k − 1 written)
  const Series& series() const noexcept { return out_.series; }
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

  // the control sample k: Observe(), Decide(), Apply()
  void Sample() {
    Observe();
    Apply(Decide());
  }

  // the observation at control sample k (what the law reads)
  const controllers::Observation& Observe() noexcept {
    obs_.time_s = static_cast<double>(k_) * sim_.dt_ctrl_s;
    obs_.plant = x_.template head<6>();
    obs_.reference = zr_;
    obs_.c_sh_n_s_per_m = reference_.SkyhookCoefficient(zr_);
    obs_.e1_m_s = e1_;
    obs_.stroke_accel_m_per_s2 = xdd_prev_;
    obs_.seat_accel_m_per_s2 = seat_accel_prev_;
    return obs_;
  }

  // the law's command for the observation and its actuation, timed (a loop without a law —
  // the plant server, whose decisions come over the network — never calls it)
  Decision Decide() {
    decide_start_ = Clock::now();
    return bench::detail::Decide(*controller_, actuator_, obs_, decide_start_);
  }

  // the decision held for the period (the plant damper at its voltage, or the ideal force)
  // and the logged sample k
  void Apply(const Decision& decision) {
    const controllers::Actuation& act = decision.act;
    path_.Sample(model_, act, x_, xdd_prev_);
    if (decision.step_ns >= 0) {
      step_ns_[static_cast<std::size_t>(k_)] = decision.step_ns;
      cycle_ns_[static_cast<std::size_t>(k_)] =
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - decide_start_).count();
    }
    done_ = k_ + 1;
    const std::int64_t i0 = k_ * sub_;
    const State z = x_.template head<6>();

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
    s.sliding_surface[k] = decision.sliding_surface;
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
      MarkDiverged(out_, static_cast<double>(k_) * sim_.dt_ctrl_s, x_.template head<6>(), sim_.divergence_bound_si);
    }
  }

  RunOutput Finish() {
    step_ns_.resize(static_cast<std::size_t>(done_));
    cycle_ns_.resize(static_cast<std::size_t>(done_));
    FinishOutput(out_, std::chrono::duration<double>(Clock::now() - loop_start_).count(), done_, sim_.dt_ctrl_s,
                 std::move(step_ns_), std::move(cycle_ns_), actuator_);
    return std::move(out_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  const RunSpec& spec_;
  const SimulationParams& sim_;
  controllers::Controller* controller_;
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
  Clock::time_point decide_start_;
};

// one run on its own: each period's plant steps one after another
template <class Path>
RunOutput Loop(const RunSpec& spec, controllers::Controller& controller, const scenarios::RoadProfile& road,
               controllers::Actuator& actuator, Path& path, SeriesLog log, const std::atomic<int>* stop) {
  RunLoop<Path> run(spec, &controller, road, actuator, path, log, stop);
  while (run.Running()) {
    run.Sample();
    run.Integrate();
    run.EndPeriod();
  }
  return run.Finish();
}

// what every run checks before its loop: the spec, and a road on the plant's grid that
// covers the run
void CheckRun(const RunSpec& spec, const scenarios::RoadProfile& road);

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
          return run(BoucWenPlantDamper(params));
        } else {
          using D = std::conditional_t<std::is_same_v<P, damper::BinghamParams>, BinghamPlantDamper, TanhPlantDamper>;
          return params.eta_per_s > 0.0 ? run(LaggedPlantDamper<D>(params)) : run(D(params));
        }
      },
      spec.PlantDamper());
}

}  // namespace seatbench::bench::detail
