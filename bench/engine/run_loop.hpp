#pragma once
// The loop of one run, shared by the engine's drivers (Simulate, SimulateBatch) and the
// real-time loop (bench/realtime): RunLoop (one control period at a time: Observe, Decide,
// Apply at the control instant; Integrate; EndPeriod) on either actuation path
// (actuation_path.hpp), the decision of a sample, the held command, and the checks and the
// output every run makes. Internal to the engine and the real-time loop; its users call
// Simulate.
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "bench/engine/actuation_path.hpp"
#include "bench/engine/simulation.hpp"
#include "damper/mr_tanh_damper.hpp"
#include "plant/exponential_step.hpp"
#include "plant/reference_model.hpp"
#include "plant/rk4.hpp"

namespace seatbench::bench::detail {

using plant::AppliedForces;
using plant::State;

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

// what a plant holds before its first command: 0 V on the damper, or no force on the ideal layers
inline Decision IdleDecision(const RunSpec& spec) {
  Decision d;
  const auto layer = spec.actuation.layer;
  d.act.drives_damper = layer == controllers::ActuationLayer::kMr || layer == controllers::ActuationLayer::kHil;
  return d;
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
// the exponential integrator's steps of a run (Integrator::kExponential): the plant's, and the
// reference's exact step over the same step for each skyhook coefficient eq. 9 switches between
struct ExponentialSteps {
  ExponentialSteps(const plant::QuarterSeatModel& model, const plant::ReferenceModel& ref, double dt_s, int intervals)
      : plant(model.A(), model.B().col(0), model.B().col(1), dt_s, intervals),
        reference{plant::LinearInputStep(ref.A(0.0), ref.RoadInput(), dt_s, intervals),
                  plant::LinearInputStep(ref.A(ref.params().c_sky_n_s_per_m), ref.RoadInput(), dt_s, intervals)} {}
  plant::ExponentialStep plant;
  std::array<plant::LinearInputStep, 2> reference;  // c_sh = 0, c_sky
};

template <class Path>
class RunLoop {
 public:
  using X = typename Path::X;
  // whether the path gives what the exponential integrator needs (the direct path with a
  // stateless tanh plant damper)
  static constexpr bool kTakesExponential =
      requires(const Path& p) { p.StrokeForceWithSlope(plant::EndStopParams{}, 0.0, 0.0); };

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
    // a loop delay of d control periods: the decisions in flight, the idle one at first
    const auto delay = static_cast<std::size_t>(std::llround(spec.actuation.delay_s / sim_.dt_ctrl_s));
    in_flight_.assign(delay, IdleDecision(spec));
    x_[plant::kZs] = sim_.initial_seat_disp_m;
    x_[plant::kVs] = sim_.initial_seat_vel_m_per_s;
    path_.Initialize(x_);
    if (sim_.integrator == Integrator::kExponential) {
      // RunSpec::Validate refuses the paths it does not take
      if (!kTakesExponential) throw std::logic_error("simulation.integrator = exponential on a path it does not take");
      exponential_ = std::make_unique<ExponentialSteps>(model_, reference_, dt_, sim_.ExponentialIntervals());
    }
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
  void Apply(const Decision& decided) {
    // with a loop delay, what reaches the plant now is the decision of `delay` periods ago
    // (the law's step time stays this sample's)
    Decision delayed;
    if (!in_flight_.empty()) {
      delayed = in_flight_[next_in_flight_];
      in_flight_[next_in_flight_] = decided;
      next_in_flight_ = (next_in_flight_ + 1) % in_flight_.size();
      delayed.step_ns = decided.step_ns;
    }
    const Decision& decision = in_flight_.empty() ? decided : delayed;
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
    if constexpr (kTakesExponential) {
      if (exponential_) return IntegrateExponential();
    }
    const double* z0 = RoadAtPeriod();
    for (int j = 0; j < sub_; ++j) {
      const X x_next = Rk4PlantStep(x_, j);
      const State zr_next = reference_step_.Step(zr_, z0[j], z0[j + 1], obs_.c_sh_n_s_per_m);
      // e1 by the trapezoidal rule at the plant step
      e1_ += 0.5 * dt_ * ((x_[plant::kZs] - zr_[plant::kZs]) + (x_next[plant::kZs] - zr_next[plant::kZs]));
      x_ = x_next;
      zr_ = zr_next;
    }
  }

  // the plant's RK4 step from x over the period's plant step j (counted)
  X Rk4PlantStep(const X& x, int j) noexcept {
    const double* z0 = RoadAtPeriod();
    const double za = z0[j];
    const double zb = z0[j + 1];
    const double t_step = j * dt_;
    // a stiff damper state may split the step into equal parts
    const int parts = path_.Subdivisions(x, dt_);
    CountRk4Steps(parts);
    const double h = dt_ / parts;
    X x_next = x;
    for (int r = 0; r < parts; ++r) {
      const double t_part = r * h;
      x_next = plant::Rk4Step<6 + Path::kExtra>(x_next, h, [&](const X& st, double tau) {
        return path_.Derivative(model_, st, za + (zb - za) * ((t_part + tau) / dt_), t_step + t_part + tau);
      });
    }
    return x_next;
  }

  // one control period of exponential steps (plant/exponential_step.hpp) with the actuation held,
  // the reference's exact step over each, e1 by the trapezoidal rule at the step; a step whose
  // stroke load the quadratic misses by more than kMisfitN at its check point is taken as RK4
  // steps at dt_plant (counted as such; an exponential step counts one). 0.03 N: on chirp, bump and
  // the HIL sine (every law, mr, 20 s) the stroke r.m.s. and a_w then stay within 0.011 % of RK4 at
  // dt_plant/4 (fuzzy_smc on chirp: 0.49 % without the check, 0.17 % at 0.1 N); the check costs a
  // 50 s paper-road backstepping_smc run 34.8 → 39.7 ms of CPU (docs/performance.md)
  static constexpr double kMisfitN = 0.03;
  void IntegrateExponential() noexcept
    requires kTakesExponential
  {
    const double* u = RoadAtPeriod();
    const plant::ExponentialStep& step = exponential_->plant;
    const plant::LinearInputStep& reference = exponential_->reference[obs_.c_sh_n_s_per_m == 0.0 ? 0 : 1];
    const int m = step.intervals();
    const double h = m * dt_;
    const double m_f = path_.HeldInertiaKg();
    const auto force = [&](double x, double xd) { return path_.StrokeForceWithSlope(spec_.end_stops, x, xd); };
    double load = step.Load(x_, u[0], m_f, force(plant::Stroke(x_), plant::StrokeRate(x_)));
    for (int j = 0; j < sub_; j += m) {
      double misfit = 0.0;
      State x_next = step.Step(x_, u + j, m_f, force, load, misfit);
      // where G turns faster than the quadratic follows, the step is RK4's at dt_plant instead
      if (misfit > kMisfitN) {
        x_next = x_;
        for (int k = 0; k < m; ++k) x_next = Rk4PlantStep(x_next, j + k);
        load = step.Load(x_next, u[j + m], m_f, force(plant::Stroke(x_next), plant::StrokeRate(x_next)));
      } else {
        CountRk4Steps(1);
      }
      const State zr_next = reference.Apply(zr_, u + j);
      e1_ += 0.5 * h * ((x_[plant::kZs] - zr_[plant::kZs]) + (x_next[plant::kZs] - zr_next[plant::kZs]));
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
  std::unique_ptr<ExponentialSteps> exponential_;  // null: RK4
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
  std::vector<Decision> in_flight_;  // the loop delay's ring of decisions (empty: none)
  std::size_t next_in_flight_ = 0;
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

}  // namespace seatbench::bench::detail
