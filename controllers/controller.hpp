#pragma once
// The controller interface. A controller maps an observation of the plant and the
// reference model to a command, either a desired damper force (every tracking law)
// or a voltage (passive). Force commands go through the one actuation path of
// controllers/actuation.hpp (gate, inverse model, saturation).
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "plant/param_json.hpp"
#include "plant/quarter_seat_model.hpp"

namespace seatbench::controllers {

// a law's parameters and its description are JSON, read and written as plant/param_json.hpp does
using plant::Json;

// what the controller sees at one control sample
struct Observation {
  double time_s = 0.0;
  double dt_s = 1e-3;                    // controller period
  plant::State plant = plant::State::Zero();      // Z = [z_s, ż_s, z_v, ż_v, z_t, ż_t]
  plant::State reference = plant::State::Zero();  // Z_r of the skyhook reference (eq. 8)
  double c_sh_n_s_per_m = 0.0;           // the reference's skyhook coefficient now (eq. 9)
  double e1_m_s = 0.0;                   // ∫(z_s − z_rs) dt (eq. 11)
  double stroke_accel_m_per_s2 = 0.0;    // ẍ at the previous sample (for sgn(ẍ) and m_f ẍ)
  double seat_accel_m_per_s2 = 0.0;      // z̈_s at the previous sample (ADD, SH-ADD)
};

struct Command {
  bool force_based = true;
  double force_n = 0.0;    // desired damper force F_d (force_based)
  double voltage_v = 0.0;  // command voltage (!force_based)
  // false for a force law that applies its own semi-active condition (the Karnopp-family
  // baselines): the actuation then skips eq. 22's skyhook gate, which belongs to the
  // paper's tracking laws (groundhook's dissipative side is not eq. 22's)
  bool eq22_gate = true;
  // the law's sliding surface s for reporting (NaN when the law has none)
  double sliding_surface = std::numeric_limits<double>::quiet_NaN();
};

// the force command of a law that clips itself to the dissipative side (eq22_gate off)
inline Command SelfClippedForce(double force_n) noexcept {
  Command c;
  c.force_n = force_n;
  c.eq22_gate = false;
  return c;
}

class Controller {
 public:
  virtual ~Controller() = default;
  Controller& operator=(const Controller&) = delete;

  // checks the observation and calls DoStep; a non-finite observation gives the
  // zero-force command (the runner reports the divergence itself); a non-finite command
  // from a finite observation is the law's failure (failure(), the zero-force command)
  Command Step(const Observation& obs) noexcept;

  // back to the state right after construction (a rerun is bitwise identical)
  void Reset() {
    failure_.clear();
    DoReset();
  }

  // called by the runner around one run's loop, on the thread that runs it (after Reset()):
  // a law from outside the tree may hold a resource for the whole run. A Python law holds the
  // GIL, so that its steps do not hand the GIL to another thread twice per control period.
  virtual void BeginRun() {}
  virtual void EndRun() noexcept {}

  // called around the fork of a run in a child process of its own (run --isolate), on the
  // thread that forks: a law whose calls need a lock another thread of the job may hold takes
  // it in BeforeFork, so the child starts with it held and consistent. A Python law takes the
  // GIL there and lets the interpreter mend its state in the child (PyOS_AfterFork_Child).
  virtual void BeforeFork() {}
  virtual void AfterForkInParent() noexcept {}
  virtual void AfterForkInChild() noexcept {}

  // empty while the law works; what went wrong once a step of a law from outside the tree
  // failed (a plug-in's error status, a Python exception). The runner stops the run there.
  const std::string& failure() const noexcept { return failure_; }

  // an independent copy with the same parameters and state
  std::unique_ptr<Controller> Clone() const { return DoClone(); }

  // stable snake_case registry name
  virtual std::string_view name() const = 0;

  // the controller's own parameters (the JSON its registry entry reads back)
  virtual Json Params() const = 0;

 protected:
  Controller() = default;
  Controller(const Controller&) = default;

  // records a failed step (the first failure is kept); DoStep then returns any command
  void Fail(std::string message) noexcept {
    if (failure_.empty()) failure_ = std::move(message);
  }

 private:
  virtual Command DoStep(const Observation& obs) noexcept = 0;
  virtual void DoReset() {}
  virtual std::unique_ptr<Controller> DoClone() const = 0;

  std::string failure_;
};

// implements Clone() by copy for a law whose whole state is copyable
template <class Derived>
class CopyableController : public Controller {
 private:
  std::unique_ptr<Controller> DoClone() const final {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

}  // namespace seatbench::controllers
