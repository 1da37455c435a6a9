#pragma once
// The simulation loop of one run: plant (RK4 at dt_plant), skyhook reference model
// (same road, same step), controller sampled at dt_ctrl with zero-order hold, and the
// actuation path. Signals are logged at the controller rate (docs/model.md §1).
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/actuation.hpp"
#include "controllers/controller.hpp"
#include "damper/damper_model_params.hpp"
#include "plant/end_stop.hpp"
#include "plant/plant_params.hpp"
#include "scenarios/hil_bench.hpp"
#include "scenarios/road.hpp"

namespace seatbench::bench {

// how the plant advances between its base input's grid samples (docs/model.md §1, "Integrators"):
//   kRk4         classical RK4 at dt_plant_s (the default, the baseline's);
//   kExponential the linear plant's exact step over exponential_step_s with the stroke force
//                implicit (plant/exponential_step.hpp); the layers ideal_active and mr with a tanh
//                plant damper without command filter only (RunSpec::Validate refuses the rest: hil,
//                ideal_semiactive, Bouc–Wen, Bingham, a command filter), never batched
enum class Integrator { kRk4, kExponential };

struct SimulationParams {
  double dt_plant_s = 1e-4;
  double dt_ctrl_s = 1e-3;
  double duration_s = 50.0;
  double settle_s = 1.0;
  // plant seat initial condition (the reference model starts at rest); a non-zero
  // offset gives the tracking laws an initial error to remove
  double initial_seat_disp_m = 0.0;
  double initial_seat_vel_m_per_s = 0.0;
  // a run whose state leaves [-bound, bound] (or turns non-finite) stops as diverged
  double divergence_bound_si = 1e3;
  Integrator integrator = Integrator::kRk4;
  double exponential_step_s = 1e-3;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto P = plant::Provenance::kPaper;
    constexpr auto A = plant::Provenance::kAssumed;
    v("dt_plant_s", dt_plant_s, plant::FieldMeta{.unit = "s", .provenance = A, .min = 0.0, .max = 1e-2, .min_open = true, .doc = "RK4 step of plant and reference, and the grid the base input is sampled on"});
    v("dt_ctrl_s", dt_ctrl_s, plant::FieldMeta{.unit = "s", .provenance = A, .min = 0.0, .max = 1.0, .min_open = true, .doc = "controller period (zero-order hold)"});
    v("duration_s", duration_s, plant::FieldMeta{.unit = "s", .provenance = P, .min = 0.0, .max = 3600.0, .min_open = true, .doc = "simulated time"});
    v("settle_s", settle_s, plant::FieldMeta{.unit = "s", .provenance = A, .min = 0.0, .max = plant::kInf, .doc = "metrics use t >= settle_s"});
    v("initial_seat_disp_m", initial_seat_disp_m,
      plant::FieldMeta{.unit = "m", .provenance = A, .min = -1.0, .max = 1.0, .doc = "seat displacement at t = 0"});
    v("initial_seat_vel_m_per_s", initial_seat_vel_m_per_s,
      plant::FieldMeta{.unit = "m/s", .provenance = A, .min = -10.0, .max = 10.0, .doc = "seat velocity at t = 0"});
    v("divergence_bound_si", divergence_bound_si,
      plant::FieldMeta{.unit = "m, m/s",
                       .provenance = A,
                       .min = 0.0,
                       .max = plant::kInf,
                       .min_open = true,
                       .max_open = true,
                       .doc = "a run stops as diverged when a state (m, m/s) exceeds it in magnitude"});
    v("integrator", integrator,
      plant::FieldMeta{.unit = "",
                       .provenance = A,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "plant integrator: rk4 (RK4 at dt_plant_s) or exponential (the linear plant's exact step "
                              "over exponential_step_s, the damper force implicit; tanh plant damper without command "
                              "filter, layers ideal_active and mr; not batched)"});
    v("exponential_step_s", exponential_step_s,
      plant::FieldMeta{.unit = "s",
                       .provenance = A,
                       .min = 0.0,
                       .max = 1e-2,
                       .min_open = true,
                       .doc = "step of the exponential integrator: an even multiple of dt_plant_s that divides "
                              "dt_ctrl_s (rk4 ignores it)"});
  }
  // ranges, plus dt_ctrl a whole multiple of dt_plant and settle_s < duration_s
  void Validate() const;
  // controller samples per run and plant steps per controller sample
  std::int64_t ControlSteps() const;
  int SubSteps() const;
  // grid intervals of dt_plant_s per exponential step
  int ExponentialIntervals() const;
};

}  // namespace seatbench::bench

namespace seatbench::plant {
template <>
struct EnumNames<bench::Integrator> {
  static constexpr std::pair<bench::Integrator, std::string_view> kTable[] = {
      {bench::Integrator::kRk4, "rk4"}, {bench::Integrator::kExponential, "exponential"}};
};
}  // namespace seatbench::plant

namespace seatbench::bench {

// everything a run needs besides the controller and the road
struct RunSpec {
  plant::PlantParams plant;
  plant::EndStopParams end_stops;  // travel limits of the plant's stroke (off: none)
  plant::ReferenceParams reference;
  damper::MrDamperParams damper;  // the model damper: what the laws, gate and inverse model assume
  // the damper the seat feels (docs/model.md §12.5); unset: the model damper. The hil layer's bench
  // damper stays the (mismatched) model damper.
  std::optional<damper::DamperModelParams> plant_damper;
  controllers::ActuationParams actuation;
  scenarios::HilParams hil;  // used by the hil layer
  SimulationParams sim;
  std::uint64_t hil_damper_seed = 1;  // the bench damper's coefficient mismatch
  std::uint64_t sensor_seed = 1;      // the bench force sensor's noise

  // the plant damper, or the model damper when none is set
  damper::DamperModelParams PlantDamper() const { return plant_damper ? *plant_damper : damper; }

  // every part's Validate(), plus the RK4 stability of dt_plant for the stiffest mode of
  // the plant with its plant damper (StiffestStableStep)
  void Validate() const;
};

// the largest stable RK4 step for the plant with the damper linearised at its
// stiffest (pre-yield) slope over the voltage range, plus the end stops (when on) half a
// free stroke into a stop, and the command filter's −η when eta_per_s > 0
double StiffestStableStep(const plant::PlantParams& plant, const damper::MrDamperParams& damper,
                          const plant::EndStopParams& end_stops = {});
// the same for any plant damper: tanh as above; Bingham with its viscous slope at the stiffer
// end of [0, φ_max] and its filter's −η; Bouc–Wen with its internal state (z, y) linearised at rest (pre-yield,
// z = 0) coupled to the plant at voltages over [0, φ_max], and its filter rate η. Bouc–Wen's
// hysteretic rate n(γ+β)|ẋ−ẏ||z|^(n−1) grows with the stroke rate, unbounded a priori: the
// run keeps it stable by splitting a plant step where it is high (BoucWenDamper::FastestRate)
double StiffestStableStep(const plant::PlantParams& plant, const damper::DamperModelParams& damper,
                          const plant::EndStopParams& end_stops = {});

// signals at the controller rate, sample k at t = k·dt_ctrl
struct Series {
  std::vector<double> time_s, road_m;
  std::vector<double> seat_disp_m, seat_vel_m_per_s, seat_accel_m_per_s2;
  std::vector<double> body_disp_m, body_vel_m_per_s, body_accel_m_per_s2;
  std::vector<double> tyre_disp_m, tyre_load_n;  // dynamic tyre load k_t (z_t − z_0)
  std::vector<double> ref_seat_disp_m, ref_seat_vel_m_per_s, ref_seat_accel_m_per_s2;
  std::vector<double> e1_m_s, e2_m, e3_m_per_s, sliding_surface;
  std::vector<double> stroke_m, stroke_vel_m_per_s;
  std::vector<double> demanded_force_n;  // after the gate; NaN for voltage commands
  std::vector<double> damper_force_n;    // force the plant received (incl. m_f ẍ)
  std::vector<double> produced_force_n;  // force the damper produced (hil: the bench damper)
  std::vector<double> cylinder_disp_m;   // hil: the cylinder's displacement; NaN otherwise
  std::vector<double> voltage_v;         // command voltage; NaN for the ideal layers

  // n samples of every signal the log keeps (full: all; else those the metrics read), and
  // the first n kept (a run that stopped early)
  void Resize(std::size_t n, bool full);
  void Truncate(std::size_t n);
  // samples logged (every run logs the signals its metrics read)
  std::size_t size() const { return seat_accel_m_per_s2.size(); }
};

// every signal of a Series with its name (results CSV columns, the Python module), in order
struct SeriesColumn {
  const char* name;
  std::vector<double> Series::*member;
};
inline constexpr std::array<SeriesColumn, 24> kSeriesColumns{{
    {"time_s", &Series::time_s},
    {"road_m", &Series::road_m},
    {"seat_disp_m", &Series::seat_disp_m},
    {"seat_vel_m_per_s", &Series::seat_vel_m_per_s},
    {"seat_accel_m_per_s2", &Series::seat_accel_m_per_s2},
    {"body_disp_m", &Series::body_disp_m},
    {"body_vel_m_per_s", &Series::body_vel_m_per_s},
    {"body_accel_m_per_s2", &Series::body_accel_m_per_s2},
    {"tyre_disp_m", &Series::tyre_disp_m},
    {"tyre_load_n", &Series::tyre_load_n},
    {"ref_seat_disp_m", &Series::ref_seat_disp_m},
    {"ref_seat_vel_m_per_s", &Series::ref_seat_vel_m_per_s},
    {"ref_seat_accel_m_per_s2", &Series::ref_seat_accel_m_per_s2},
    {"e1_m_s", &Series::e1_m_s},
    {"e2_m", &Series::e2_m},
    {"e3_m_per_s", &Series::e3_m_per_s},
    {"sliding_surface", &Series::sliding_surface},
    {"stroke_m", &Series::stroke_m},
    {"stroke_vel_m_per_s", &Series::stroke_vel_m_per_s},
    {"demanded_force_n", &Series::demanded_force_n},
    {"damper_force_n", &Series::damper_force_n},
    {"produced_force_n", &Series::produced_force_n},
    {"cylinder_disp_m", &Series::cylinder_disp_m},
    {"voltage_v", &Series::voltage_v},
}};

// which signals a run logs: all (for --save-series and the report's plots), or only those
// ComputeRunMetrics reads — without time_s, road_m, body_disp_m, body_vel_m_per_s,
// tyre_disp_m and the three ref_seat_* signals, which stay empty
enum class SeriesLog { kAll, kMetrics };

enum class RunStatus { kOk, kDiverged };

// where a diverged run stopped: the time and the plant state after the last period
struct RunFailure {
  double time_s = 0.0;
  // z_s, zs_dot, z_v, zv_dot, z_t, zt_dot (m, m/s); non-finite values as they were
  std::array<double, 6> state{};
};

// JSON names of RunFailure::state, in order
inline constexpr std::array<const char*, 6> kFailureStateNames{
    "seat_disp_m", "seat_vel_m_per_s", "body_disp_m", "body_vel_m_per_s", "tyre_disp_m", "tyre_vel_m_per_s"};

// latency of one part of the control loop over a run, in seconds
struct LatencyStats {
  double mean_s = 0.0;
  double p50_s = 0.0;
  double p99_s = 0.0;
  double max_s = 0.0;
  // the 99.9th percentile, for the real-time loop's deadlines (a run's results keep the four above)
  double p999_s = 0.0;
};

// the cost of a run, measured with steady_clock into buffers allocated before the loop
struct RunTiming {
  LatencyStats controller_step;  // Controller::Step alone
  LatencyStats control_cycle;    // observation → controller → gate, inverse model → command
  double wall_s = 0.0;           // the whole loop
  double realtime_factor = 0.0;  // simulated seconds per wall-clock second
};

// mean, median, 99th and 99.9th percentiles and maximum of durations in nanoseconds
LatencyStats ComputeLatencyStats(std::vector<std::int64_t> durations_ns);

struct RunOutput {
  Series series;
  RunStatus status = RunStatus::kOk;
  std::string message;  // what diverged, when, and the state
  RunFailure failure;   // when status is kDiverged
  RunTiming timing;
  std::int64_t inverse_calls = 0;
  std::int64_t inverse_fallbacks = 0;
  bool stopped = false;  // the stop flag ended the run early (its results are incomplete)
  std::int64_t rk4_steps = 0;  // RK4 steps of the plant (a step split into parts counts each; exponential steps)
};

// a controller's step failed (Controller::failure()): the law, the time and its message
struct ControllerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// runs one simulation; `road` must be sampled at sim.dt_plant_s and cover duration_s
// (validated: throws std::invalid_argument). The controller is Reset() first.
// A non-null `stop` that turns non-zero ends the run at the next control period, with
// RunOutput::stopped set (an interrupted job: InstallInterruptHandler's flag).
RunOutput Simulate(const RunSpec& spec, controllers::Controller& controller,
                   const scenarios::RoadProfile& road, SeriesLog log = SeriesLog::kAll,
                   const std::atomic<int>* stop = nullptr);

// one run of a batch (SimulateBatch)
struct BatchRun {
  const RunSpec* spec = nullptr;
  controllers::Controller* controller = nullptr;
  const scenarios::RoadProfile* road = nullptr;
  SeriesLog log = SeriesLog::kAll;
};

// whether SimulateBatch takes the run: the direct path (ideal_active, ideal_semiactive, mr)
// with a stateless tanh plant damper (the model damper, or a tanh plant damper without command
// filter) or a Bouc–Wen plant damper with n = 2, under RK4. Every other run (hil, Bingham, a tanh
// command filter, Bouc–Wen with another n, simulation.integrator = exponential) goes through Simulate.
bool Batchable(const RunSpec& spec);
// whether two batchable runs may share a batch: the same time grid (dt_plant, dt_ctrl,
// duration), base and end stops on or off; the specs alone: all of it but the road's base
bool ShareBatch(const BatchRun& a, const BatchRun& b);
bool ShareBatch(const RunSpec& a, const RunSpec& b);

// runs batchable runs that share a batch in lockstep, batch::kLanes at a time: the plants in
// SIMD lanes (bench/engine/batch_kernel.hpp), each law, actuation, reference and log per run
// at the control rate. Output i is runs[i]'s; it depends on nothing but that run (not on the
// other runs, their number or the CPU's vector width) and equals Simulate's but for tanh's
// exp (within 1e-12 relative on every metric; batch_kernel.hpp). A run's timing is its own
// law's; its wall time is the batch's. Throws like Simulate, and std::invalid_argument for
// a run it does not take. `kernel` names one (batch::SelectKernel; empty: the CPU's widest);
// `stop` as for Simulate.
std::vector<RunOutput> SimulateBatch(std::span<const BatchRun> runs, std::string_view kernel = {},
                                     const std::atomic<int>* stop = nullptr);

}  // namespace seatbench::bench
