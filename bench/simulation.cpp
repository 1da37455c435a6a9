#include "bench/simulation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/actuation.hpp"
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

double StiffestStableStep(const plant::PlantParams& plant, const damper::MrDamperParams& damper) {
  const plant::QuarterSeatModel model(plant);
  double limit = plant::kInf;
  constexpr int kSamples = 10;
  for (int i = 0; i <= kSamples; ++i) {
    const auto c = damper::CoefficientsAt(damper, damper.phi_max_v * i / kSamples);
    const double pre_yield = c.c_po_n_s_per_m + c.f_y_n * c.lambda2_s_per_m;
    limit = std::min(limit, plant::MaxStableRk4Step(
                                model.ALinearDamper(std::max(0.0, c.k_d_n_per_m), pre_yield)));
  }
  return limit;
}

void RunSpec::Validate() const {
  plant.Validate();
  reference.Validate();
  damper.Validate();
  actuation.Validate();
  sim.Validate();
  const double limit = StiffestStableStep(plant, damper);
  // keep a margin: the pre-yield slope is a linearisation
  if (sim.dt_plant_s > 0.5 * limit) {
    std::ostringstream out;
    out << "simulation.dt_plant_s = " << sim.dt_plant_s
        << " s is too large for the stiffest mode (RK4 is stable up to " << limit
        << " s with the damper's pre-yield slope); use dt_plant_s <= " << 0.5 * limit << " s";
    throw std::invalid_argument(out.str());
  }
}

void Series::Reserve(std::size_t n) {
  for (auto* v : {&time_s, &road_m, &seat_disp_m, &seat_vel_m_per_s, &seat_accel_m_per_s2,
                  &body_disp_m, &body_vel_m_per_s, &body_accel_m_per_s2, &tyre_disp_m,
                  &tyre_load_n, &ref_seat_disp_m, &ref_seat_vel_m_per_s,
                  &ref_seat_accel_m_per_s2, &e1_m_s, &e2_m, &e3_m_per_s, &sliding_surface,
                  &stroke_m, &stroke_vel_m_per_s, &demanded_force_n, &damper_force_n,
                  &voltage_v}) {
    v->reserve(n);
  }
}

RunOutput Simulate(const RunSpec& spec, controllers::Controller& controller,
                   const scenarios::RoadProfile& road) {
  using namespace plant;
  spec.Validate();
  const SimulationParams& sim = spec.sim;
  const std::int64_t steps = sim.ControlSteps();
  const int sub = sim.SubSteps();
  const double dt = sim.dt_plant_s;
  if (std::abs(road.dt_s - dt) > 1e-12 * dt) {
    throw std::invalid_argument("road sampled at " + std::to_string(road.dt_s) +
                                " s, the plant steps at " + std::to_string(dt) + " s");
  }
  if (static_cast<std::int64_t>(road.z0_m.size()) < steps * sub + 1) {
    throw std::invalid_argument("road has " + std::to_string(road.z0_m.size()) +
                                " samples, the run needs " + std::to_string(steps * sub + 1));
  }

  const QuarterSeatModel model(spec.plant);
  const ReferenceModel reference(spec.plant, spec.reference);
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  controller.Reset();

  RunOutput out;
  Series& s = out.series;
  s.Reserve(static_cast<std::size_t>(steps));

  State z = State::Zero();
  z[kZs] = sim.initial_seat_disp_m;
  z[kVs] = sim.initial_seat_vel_m_per_s;
  State zr = State::Zero();
  double e1 = 0.0;
  double xdd_prev = 0.0;
  controllers::Observation obs;
  obs.dt_s = sim.dt_ctrl_s;

  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t i0 = k * sub;
    obs.time_s = static_cast<double>(k) * sim.dt_ctrl_s;
    obs.plant = z;
    obs.reference = zr;
    obs.c_sh_n_s_per_m = reference.SkyhookCoefficient(zr);
    obs.e1_m_s = e1;
    obs.stroke_accel_m_per_s2 = xdd_prev;
    const controllers::Command cmd = controller.Step(obs);
    const controllers::Actuation act = actuator.Apply(cmd, obs);
    const damper::TanhCoefficients coeffs = damper.At(act.voltage_v);
    const double accel_sign = damper::MrTanhDamper::Sign(xdd_prev);
    auto forces = [&](const State& st) {
      return actuator.StrokeForces(act, coeffs, Stroke(st), StrokeRate(st), accel_sign);
    };

    // log sample k
    const AppliedForces f_now = forces(z);
    const State dz = model.Derivative(z, road.z0_m[i0], f_now);
    const State dzr = reference.Derivative(zr, road.z0_m[i0]);
    const double xdd = dz[kVs] - dz[kVv];
    s.time_s.push_back(obs.time_s);
    s.road_m.push_back(road.z0_m[i0]);
    s.seat_disp_m.push_back(z[kZs]);
    s.seat_vel_m_per_s.push_back(z[kVs]);
    s.seat_accel_m_per_s2.push_back(dz[kVs]);
    s.body_disp_m.push_back(z[kZv]);
    s.body_vel_m_per_s.push_back(z[kVv]);
    s.body_accel_m_per_s2.push_back(dz[kVv]);
    s.tyre_disp_m.push_back(z[kZt]);
    s.tyre_load_n.push_back(spec.plant.k_t_n_per_m * (z[kZt] - road.z0_m[i0]));
    s.ref_seat_disp_m.push_back(zr[kZs]);
    s.ref_seat_vel_m_per_s.push_back(zr[kVs]);
    s.ref_seat_accel_m_per_s2.push_back(dzr[kVs]);
    s.e1_m_s.push_back(e1);
    s.e2_m.push_back(z[kZs] - zr[kZs]);
    s.e3_m_per_s.push_back(z[kVs] - zr[kVs]);
    s.sliding_surface.push_back(cmd.sliding_surface);
    s.stroke_m.push_back(Stroke(z));
    s.stroke_vel_m_per_s.push_back(StrokeRate(z));
    s.demanded_force_n.push_back(act.demanded_force_n);
    s.damper_force_n.push_back(f_now.stroke_force_n + f_now.stroke_inertia_kg * xdd);
    s.voltage_v.push_back(act.drives_damper ? act.voltage_v
                                            : std::numeric_limits<double>::quiet_NaN());

    // integrate one controller period with the actuation held
    for (int j = 0; j < sub; ++j) {
      const double za = road.z0_m[i0 + j];
      const double zb = road.z0_m[i0 + j + 1];
      const State z_next = Rk4Step<6>(z, dt, [&](const State& st, double tau) {
        return model.Derivative(st, za + (zb - za) * (tau / dt), forces(st));
      });
      const State zr_next = reference.Step(zr, za, zb, dt);
      // e1 by the trapezoidal rule at the plant step
      e1 += 0.5 * dt * ((z[kZs] - zr[kZs]) + (z_next[kZs] - zr_next[kZs]));
      z = z_next;
      zr = zr_next;
    }
    xdd_prev = xdd;

    if (!z.allFinite() || !zr.allFinite() || z.cwiseAbs().maxCoeff() > kDivergenceBound) {
      std::ostringstream msg;
      msg << "diverged at t = " << static_cast<double>(k + 1) * sim.dt_ctrl_s
          << " s: state [z_s, zs_dot, z_v, zv_dot, z_t, zt_dot] = [" << z.transpose() << "]";
      out.status = RunStatus::kDiverged;
      out.message = msg.str();
      break;
    }
  }
  out.inverse_calls = actuator.inverse().call_count();
  out.inverse_fallbacks = actuator.inverse().fallback_count();
  return out;
}

}  // namespace seatbench::bench
