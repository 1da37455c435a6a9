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
#include "bench/engine/run_loop.hpp"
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

// the command filter u̇ = −η (u − φ) of a tanh or Bingham plant damper (η = 0: none). At rest
// its state does not move the plant's linearisation (∂F/∂u = 0 at x = ẋ = 0), so the system is
// block-triangular and the filter's −η is one more eigenvalue: its own limit
double CommandFilterStableStep(double eta_per_s) {
  if (eta_per_s <= 0.0) return plant::kInf;
  return plant::MaxStableRk4StepExtended(Eigen::MatrixXd::Constant(1, 1, -eta_per_s));
}

}  // namespace

void SimulationParams::Validate() const {
  plant::ValidateFields(*this, "simulation.");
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
  // the step's middle is a grid sample (ExponentialStep's collocation point)
  if (integrator == Integrator::kExponential &&
      !(IsWholeMultiple(exponential_step_s, 2.0 * dt_plant_s) && IsWholeMultiple(dt_ctrl_s, exponential_step_s))) {
    std::ostringstream out;
    out << "simulation.exponential_step_s = " << exponential_step_s << " must be an even multiple of dt_plant_s = "
        << dt_plant_s << " and divide dt_ctrl_s = " << dt_ctrl_s << " (simulation.integrator = exponential)";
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

int SimulationParams::ExponentialIntervals() const {
  return static_cast<int>(WholeMultiple(exponential_step_s, dt_plant_s));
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
  plant::ValidateFields(actuation, "actuation.");
  const double periods = actuation.delay_s / sim.dt_ctrl_s;
  if (std::abs(periods - std::round(periods)) > 1e-9 * std::max(1.0, periods)) {
    std::ostringstream out;
    out << "actuation.delay_s = " << actuation.delay_s << " s must be a whole number of control periods (simulation.dt_ctrl_s = "
        << sim.dt_ctrl_s << " s)";
    throw std::invalid_argument(out.str());
  }
  if (sim.integrator == Integrator::kExponential) {
    // the exponential step needs the stroke force's slope and no state beside the plant's
    const char* refused = nullptr;
    const damper::DamperModelParams pd = PlantDamper();
    if (actuation.layer == controllers::ActuationLayer::kHil) {
      refused = "actuation.layer = hil (the emulated bench's cylinder and its damper's lag)";
    } else if (actuation.layer == controllers::ActuationLayer::kIdealSemiactive) {
      // a force linear over a step misses each jump by O(step): first order where it jumps
      refused = "actuation.layer = ideal_semiactive (its force jumps to 0 whenever F*x_dot < 0)";
    } else if (!std::holds_alternative<damper::MrDamperParams>(pd)) {
      refused = pd.index() == 1 ? "a bouc_wen plant damper (its internal state)" : "a bingham plant damper (its force jumps at zero stroke rate)";
    } else if (std::get<damper::MrDamperParams>(pd).eta_per_s > 0.0) {
      refused = "a plant damper with a command filter (eta_per_s > 0: its state)";
    }
    if (refused != nullptr) {
      throw std::invalid_argument(std::string("simulation.integrator = exponential does not take ") + refused +
                                  "; use simulation.integrator = rk4");
    }
    // the exponential step is exact in the linear plant and implicit in the stroke force: no
    // RK4 stability limit applies
    return;
  }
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
  st.p999_s = quantile(0.999);
  st.max_s = static_cast<double>(*std::max_element(d.begin(), d.end())) * 1e-9;
  return st;
}

namespace detail {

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

}  // namespace detail

RunOutput Simulate(const RunSpec& spec, controllers::Controller& controller,
                   const scenarios::RoadProfile& road, SeriesLog log, const std::atomic<int>* stop) {
  detail::CheckRun(spec, road);
  const damper::MrTanhDamper damper(spec.damper);
  controllers::Actuator actuator(spec.actuation, damper);
  const detail::LawHold hold(controller);
  return detail::WithPath(spec, actuator, [&](auto& path) { return detail::Loop(spec, controller, road, actuator, path, log, stop); });
}

bool Batchable(const RunSpec& spec) {
  if (spec.actuation.layer == controllers::ActuationLayer::kHil) return false;
  // the kernel is RK4's
  if (spec.sim.integrator != Integrator::kRk4) return false;
  const damper::DamperModelParams plant_damper = spec.PlantDamper();
  if (const auto* tanh = std::get_if<damper::MrDamperParams>(&plant_damper)) return tanh->eta_per_s <= 0.0;
  // the kernel's |z|^(n-1) is |z|: n = 2 (another n takes std::pow), one filter rate, one pole
  if (const auto* bw = std::get_if<damper::BoucWenParams>(&plant_damper)) {
    return bw->n == 2.0 && bw->eta2_per_s == 0.0 &&
           (bw->eta_discharge_per_s == 0.0 || bw->eta_discharge_per_s == bw->eta_per_s);
  }
  return false;
}

bool ShareBatch(const RunSpec& a, const RunSpec& b) {
  const SimulationParams& x = a.sim;
  const SimulationParams& y = b.sim;
  return x.dt_plant_s == y.dt_plant_s && x.dt_ctrl_s == y.dt_ctrl_s && x.duration_s == y.duration_s &&
         a.end_stops.enabled == b.end_stops.enabled && a.PlantDamper().index() == b.PlantDamper().index();
}

bool ShareBatch(const BatchRun& a, const BatchRun& b) {
  return ShareBatch(*a.spec, *b.spec) && a.road->base == b.road->base;
}

namespace {

using detail::DirectPath;
using detail::LawHold;
using detail::RunLoop;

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
        loop(*r.spec, r.controller, *r.road, actuator, path, r.log, stop),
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
  // a kernel as wide as the batch (the lanes beyond it are neither filled nor integrated)
  const int width = batch::LanesFor(n);
  const batch::IntegrateFn integrate = kernel.For(n);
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
    for (int l = 0, next = 0; l < width; ++l) {
      const bool own = next < static_cast<int>(running.size()) && running[static_cast<std::size_t>(next)] == l;
      if (own) ++next;
      lanes[static_cast<std::size_t>(own ? l : running[0])]->Fill(rows, period, l);
    }
    integrate(rows, period);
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
          "SimulateBatch: a run on the hil layer, under simulation.integrator = exponential, or with a command filter, "
          "Bingham or a Bouc-Wen n != 2 plant damper (Simulate runs it)");
    }
    if (!ShareBatch(runs[0], r)) {
      throw std::invalid_argument("SimulateBatch: runs of one batch need the same time grid, base, end stops and plant damper model");
    }
    detail::CheckRun(*r.spec, *r.road);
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
