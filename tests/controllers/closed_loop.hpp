#pragma once
// Test helpers for the closed-loop checks of docs/model.md §5: a controller decorator that records
// what the simulation loop passes through it, an evaluation of the tracking errors and of N
// written out from docs/model.md §5 (independent of controllers/tracking.cpp), and one run with the
// ideal force actuator and the semi-active gate off.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/engine/simulation.hpp"
#include "controllers/controller.hpp"
#include "controllers/registry.hpp"
#include "plant/reference_model.hpp"
#include "scenarios/road.hpp"

namespace seatbench::controllers::testing {

// a registry controller with default plant parameters and these overrides
inline std::unique_ptr<Controller> Make(std::string_view name, const Json& params = Json::object()) {
  return FindController(name).make(plant::PlantParams{}, params, "$.controller");
}

// forwards to an inner controller and records every observation and command
class Recorder final : public Controller {
 public:
  explicit Recorder(std::unique_ptr<Controller> inner, std::size_t capacity = 0)
      : inner_(std::move(inner)) {
    observations_.reserve(capacity);
    commands_.reserve(capacity);
  }
  std::string_view name() const override { return inner_->name(); }
  Json Params() const override { return inner_->Params(); }

  const std::vector<Observation>& observations() const { return observations_; }
  const std::vector<Command>& commands() const { return commands_; }

 private:
  Recorder(const Recorder& other)
      : Controller(other),
        inner_(other.inner_->Clone()),
        observations_(other.observations_),
        commands_(other.commands_) {}

  Command DoStep(const Observation& obs) noexcept override {
    const Command c = inner_->Step(obs);
    observations_.push_back(obs);  // capacity reserved: no reallocation in the loop
    commands_.push_back(c);
    return c;
  }
  void DoReset() override {
    inner_->Reset();
    observations_.clear();
    commands_.clear();
  }
  std::unique_ptr<Controller> DoClone() const override {
    return std::unique_ptr<Controller>(new Recorder(*this));
  }

  std::unique_ptr<Controller> inner_;
  std::vector<Observation> observations_;
  std::vector<Command> commands_;
};

// eq. 11–13 at one sample:
//   e2 = z_s − z_rs, e3 = ż_s − ż_rs,
//   N = −k_s e2 − c_s e3 + k_s (z_v − z_rv) + c_s (ż_v − ż_rv) + c_sh ż_rs,
// split into the skyhook term c_sh ż_rs, which the reference's on-off switch (eq. 9) can
// make jump, and the rest, which is smooth between controller samples
struct Errors {
  double e1, e2, e3;
  double n;           // N
  double n_smooth;    // N − c_sh ż_rs = (reference seat-link force) − (plant seat-link force)
  double plant_link;  // c_s (ż_s − ż_v) + k_s (z_s − z_v)
};

inline Errors ErrorsOf(const Observation& o, const plant::PlantParams& p) {
  using namespace plant;
  const double e2 = o.plant[kZs] - o.reference[kZs];
  const double e3 = o.plant[kVs] - o.reference[kVs];
  const double n_smooth = -p.k_s_n_per_m * e2 - p.c_s_n_s_per_m * e3 +
                          p.k_s_n_per_m * (o.plant[kZv] - o.reference[kZv]) +
                          p.c_s_n_s_per_m * (o.plant[kVv] - o.reference[kVv]);
  const double plant_link = p.c_s_n_s_per_m * (o.plant[kVs] - o.plant[kVv]) +
                            p.k_s_n_per_m * (o.plant[kZs] - o.plant[kZv]);
  return {o.e1_m_s, e2, e3, n_smooth + o.c_sh_n_s_per_m * o.reference[kVs], n_smooth, plant_link};
}

inline double Sgn(double s) { return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0); }

// one ideal-actuator run of a registry controller, with what the checks need
struct ClosedLoopRun {
  plant::PlantParams plant;
  double h = 0.0;                // controller period dt_ctrl
  std::vector<Observation> obs;  // sample k at t = k h
  std::vector<Errors> err;       // ErrorsOf(obs[k])
  std::vector<Command> cmd;
  bench::RunOutput out;
  // per period [t_k, t_k + h], from a replay of the reference model at the plant step:
  // the largest |c_sh ż_rs − (c_sh ż_rs)_k| / m_s at its plant steps, and the reference's
  // mean skyhook force over the period (from its seat-velocity increment) minus the
  // sampled (c_sh ż_rs)_k the law used, over m_s. The second is what the law cannot see:
  // eq. 9's switch is evaluated at every RK4 stage, and where the reference slides along
  // ż_rs = ż_rv (the skyhook force drives the relative velocity to zero, which switches it
  // off) c_sh chatters inside the stages, the realised skyhook force is a fraction of
  // c_sky ż_rs while the sample says c_sky or 0: up to ≈ 3 m/s² on the test road
  std::vector<double> skyhook_variation;
  std::vector<double> skyhook_mean_error;
  // per period k: mean of the reference's seat-link force c_s(ż_rs − ż_rv) + k_s(z_rs − z_rv)
  // over the period minus its value at t_k, over m_s (trapezoid at the plant step)
  std::vector<double> reference_link_drift;
  double replay_mismatch = 0.0;  // max |Z_r(replay) − Z_r(recorded)| over the samples
};

// the paper's HIL road 0.03 sin(4πt) m at the plant step
inline scenarios::RoadProfile TestSineRoad(double duration_s) {
  return scenarios::GenerateSineRoad(scenarios::SineRoadParams{}, duration_s, 1e-4);
}

// ideal_active, gate off, sine road, seat started `initial_seat_disp_m` off so that there is
// an error to remove; c_sky = 0 makes the reference a passive seat (no eq. 9 switching)
inline ClosedLoopRun RunIdealActive(const std::string& controller, const Json& params,
                                    double duration_s, double c_sky_n_s_per_m,
                                    double initial_seat_disp_m = 0.01) {
  using namespace plant;
  ClosedLoopRun run;
  bench::RunSpec spec;
  spec.reference.c_sky_n_s_per_m = c_sky_n_s_per_m;
  spec.actuation.layer = ActuationLayer::kIdealActive;
  spec.actuation.semi_active_gate = false;
  spec.sim.duration_s = duration_s;
  spec.sim.settle_s = 0.0;
  spec.sim.initial_seat_disp_m = initial_seat_disp_m;
  const PlantParams& p = spec.plant;
  run.plant = p;
  run.h = spec.sim.dt_ctrl_s;
  const auto steps = static_cast<std::size_t>(spec.sim.ControlSteps());
  const scenarios::RoadProfile road = TestSineRoad(duration_s);
  Recorder recorder(FindController(controller).make(p, params, "$.controller"), steps);
  run.out = bench::Simulate(spec, recorder, road);
  run.obs = recorder.observations();
  run.cmd = recorder.commands();
  for (const Observation& o : run.obs) run.err.push_back(ErrorsOf(o, p));

  // replay the reference exactly as the loop steps it
  const ReferenceModel reference(p, spec.reference);
  const int sub = spec.sim.SubSteps();
  const double dt = spec.sim.dt_plant_s;
  const plant::ReferenceStepper stepper(reference, dt);
  // the loop holds c_sh over each controller period (switched at the sample)
  double c_sh = 0.0;
  auto skyhook = [&](const State& x) { return c_sh * x[kVs]; };
  auto link = [&](const State& x) {  // seat-link force, continuous along the trajectory
    return p.c_s_n_s_per_m * (x[kVs] - x[kVv]) + p.k_s_n_per_m * (x[kZs] - x[kZv]);
  };
  State zr = State::Zero();
  run.skyhook_variation.assign(run.obs.size(), 0.0);
  run.skyhook_mean_error.assign(run.obs.size(), 0.0);
  run.reference_link_drift.assign(run.obs.size(), 0.0);
  for (std::size_t k = 0; k < run.obs.size(); ++k) {
    run.replay_mismatch =
        std::max(run.replay_mismatch, (zr - run.obs[k].reference).cwiseAbs().maxCoeff());
    const State zr_k = zr;
    c_sh = reference.SkyhookCoefficient(zr_k);
    double link_mean = 0.0;
    for (int j = 0; j < sub; ++j) {
      const std::size_t i = k * static_cast<std::size_t>(sub) + static_cast<std::size_t>(j);
      const State before = zr;
      zr = stepper.Step(zr, road.z0_m[i], road.z0_m[i + 1], c_sh);
      link_mean += 0.5 * (link(before) + link(zr)) / sub;
      run.skyhook_variation[k] =
          std::max(run.skyhook_variation[k], std::abs(skyhook(zr) - skyhook(zr_k)) / p.m_s_kg);
    }
    // m_s z̈_rs = −link − (skyhook force), averaged over the period
    const double skyhook_mean = -p.m_s_kg * (zr[kVs] - zr_k[kVs]) / run.h - link_mean;
    run.skyhook_mean_error[k] = (skyhook_mean - skyhook(zr_k)) / p.m_s_kg;
    run.reference_link_drift[k] = (link_mean - link(zr_k)) / p.m_s_kg;
  }
  return run;
}

}  // namespace seatbench::controllers::testing
