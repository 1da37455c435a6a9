// The native part of the Python module `seatbench` (_seatbench): the registry, the matrix
// runner and the command line of the C++ code, and Python classes as controllers. The
// pure-Python package (python/seatbench/__init__.py) wraps it.
//
// The GIL: every job releases it; a run of a Python law holds it from the start of its loop to
// the end (PythonLaw::BeginRun), and the law takes it to be made, copied, reset and freed. A
// batch (runs on one time grid in lockstep, SimulateBatch) with a Python law's run in it holds it
// for the whole batch, so Python laws' runs are batched only with each other (RunBlocks); runs
// and batches of C++ laws go on on the other threads meanwhile, and runs of Python laws take turns (isolated, isolate=True, each runs in a
// child process of its own, forked with the GIL held, so they run side by side). Every run has
// its own instance of the class, so results do not depend on jobs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/cli.hpp"
#include "bench/jobs/matrix_job.hpp"
#include "bench/results/results_io.hpp"
#include "damper/registry.hpp"
#include "bench/engine/preset.hpp"
#include "bench/engine/scenario_catalog.hpp"
#include "bench/report/headline.hpp"
#include "bench/studies/matrix_file.hpp"
#include "controllers/external_law.hpp"
#include "controllers/plugin.hpp"
#include "controllers/registry.hpp"

namespace py = pybind11;
namespace sb = seatbench::bench;
namespace sc = seatbench::controllers;
using seatbench::plant::Json;

namespace {

Json ToJson(const py::handle& obj, const std::string& what) {
  try {
    return Json::parse(py::module_::import("json").attr("dumps")(obj).cast<std::string>());
  } catch (const py::error_already_set& e) {
    throw py::type_error(what + " must be JSON-serialisable (dicts, lists, numbers, strings): " + e.what());
  }
}

py::object FromJson(const Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// the traceback of the Python exception being handled, as Python prints it
std::string FormatPythonError(py::error_already_set& e) {
  try {
    const py::object lines = py::module_::import("traceback")
                                 .attr("format_exception")(e.type(), e.value(), e.trace());
    std::string out;
    for (const py::handle line : lines) out += line.cast<std::string>();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  } catch (...) {
    return e.what();
  }
}

// a reference to a Python object that is never released: registry entries live until the
// process exits, after the interpreter has gone
class Immortal {
 public:
  explicit Immortal(const py::object& o) : ptr_(o.inc_ref().ptr()) {}
  py::handle get() const { return ptr_; }

 private:
  PyObject* ptr_;
};

// what register_controller read from the class, once
struct PythonClass {
  std::string name;
  Immortal cls;
  sc::DeclaredParams params;
  bool voltage = false;  // output == "voltage"
  bool eq22_gate = true;
  bool wants_model = false;
};

// a Python class instance as a controller (the GIL taken for every call into Python)
class PythonLaw final : public sc::Controller {
 public:
  PythonLaw(std::shared_ptr<const PythonClass> cls, py::object instance, Json params)
      : cls_(std::move(cls)), instance_(std::move(instance)), params_(std::move(params)) {
    step_ = instance_.attr("step");
    if (py::hasattr(instance_, "reset")) reset_ = instance_.attr("reset");
  }
  PythonLaw(const PythonLaw&) = delete;
  PythonLaw& operator=(const PythonLaw&) = delete;
  ~PythonLaw() override {
    const py::gil_scoped_acquire gil;
    step_ = py::object();
    reset_ = py::object();
    instance_ = py::object();
  }

  std::string_view name() const override { return cls_->name; }
  Json Params() const override { return params_; }

 private:
  sc::Command DoStep(const sc::Observation& obs) noexcept override {
    const py::gil_scoped_acquire gil;
    try {
      const py::object result = step_(obs);
      if (!(py::isinstance<py::float_>(result) || py::isinstance<py::int_>(result)) ||
          py::isinstance<py::bool_>(result)) {
        Fail(cls_->name + ".step() returned " + py::str(py::type::of(result).attr("__name__")).cast<std::string>() +
             "; it must return a float: the " + (cls_->voltage ? "voltage in V" : "force in N"));
        return {};
      }
      const double value = result.cast<double>();  // a non-finite one fails in Controller::Step
      sc::Command cmd;
      cmd.force_based = !cls_->voltage;
      (cls_->voltage ? cmd.voltage_v : cmd.force_n) = value;
      cmd.eq22_gate = cls_->eq22_gate;
      return cmd;
    } catch (py::error_already_set& e) {
      Fail("Python exception in " + cls_->name + ".step():\n" + FormatPythonError(e));
    } catch (const std::exception& e) {
      Fail(cls_->name + ".step(): " + e.what());
    }
    return {};
  }
  void DoReset() override {
    if (!reset_) return;
    const py::gil_scoped_acquire gil;
    try {
      reset_();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("Python exception in " + cls_->name + ".reset():\n" + FormatPythonError(e));
    }
  }
  std::unique_ptr<sc::Controller> DoClone() const override {
    const py::gil_scoped_acquire gil;
    py::object copy = py::module_::import("copy").attr("deepcopy")(instance_);
    return std::make_unique<PythonLaw>(cls_, std::move(copy), params_);
  }

  // the GIL over a whole run: a run of a Python law then holds it from start to end (the C++
  // plant included) instead of taking it for each step, so that two runs on two threads do not
  // hand it back and forth every period (measured: 8 runs of 50 s, jobs=2, 11.5 s per-step, 0.92 s
  // with jobs=1)
  void BeginRun() override { run_gil_.emplace(); }
  void EndRun() noexcept override { run_gil_.reset(); }

  // a run in a child process (--isolate): the GIL held across the fork, as os.fork holds it, so
  // that the child does not start with the GIL or the interpreter's own locks held by a thread
  // it does not have; the child keeps the GIL for its one run and ends without releasing it. As
  // with os.fork, a lock a Python object held on another thread at that moment (a buffered
  // stream's, mid-write) stays held in the child
  void BeforeFork() override {
    fork_gil_.emplace();
    PyOS_BeforeFork();
  }
  void AfterForkInParent() noexcept override {
    PyOS_AfterFork_Parent();
    fork_gil_.reset();
  }
  void AfterForkInChild() noexcept override { PyOS_AfterFork_Child(); }

  std::shared_ptr<const PythonClass> cls_;
  py::object instance_, step_, reset_;
  Json params_;
  std::optional<py::gil_scoped_acquire> run_gil_, fork_gil_;
};

template <class T>
T Attribute(const py::handle& cls, const char* name, T fallback) {
  return py::hasattr(cls, name) ? cls.attr(name).cast<T>() : fallback;
}

std::string RegisterPythonClass(const py::object& cls, std::optional<std::string> name, bool replace) {
  if (!py::isinstance<py::type>(cls)) throw py::type_error("register_controller expects a class, got an instance");
  if (!py::hasattr(cls, "step") || !PyCallable_Check(cls.attr("step").ptr())) {
    throw py::type_error("a controller class needs a method step(self, obs) returning a float");
  }
  const std::string law = name ? *name : Attribute<std::string>(cls, "name", "");
  if (law.empty()) {
    throw py::value_error("give the controller a name: register_controller(cls, name=...) or a class attribute name");
  }
  const std::string where = "Python controller '" + law + "'";
  auto info = std::make_shared<PythonClass>(PythonClass{
      law, Immortal(cls),
      sc::DeclaredParams(py::hasattr(cls, "params") ? ToJson(cls.attr("params"), where + " params") : Json(nullptr),
                         where)});
  const std::string output = Attribute<std::string>(cls, "output", "force");
  if (output != "force" && output != "voltage") {
    throw py::value_error(where + ": output must be \"force\" or \"voltage\", got \"" + output + "\"");
  }
  info->voltage = output == "voltage";
  info->eq22_gate = Attribute<bool>(cls, "eq22_gate", true);
  info->wants_model = Attribute<bool>(cls, "wants_model", false);
  sc::ControllerEntry e;
  e.name = law;
  e.description = Attribute<std::string>(cls, "description", "");
  if (e.description.empty() && py::hasattr(cls, "__doc__") && !cls.attr("__doc__").is_none()) {
    const std::string doc = cls.attr("__doc__").cast<std::string>();
    const auto start = doc.find_first_not_of(" \n\t");
    if (start != std::string::npos) e.description = doc.substr(start, doc.find('\n', start) - start);
  }
  e.gains = info->params.Gains(py::hasattr(cls, "tunable") ? ToJson(cls.attr("tunable"), where + " tunable")
                                                           : Json(nullptr));
  e.make = [info](const seatbench::plant::PlantParams& model, const Json& params,
                  const std::string& path) -> std::unique_ptr<sc::Controller> {
    Json merged = info->params.Merge(params, path);
    const py::gil_scoped_acquire gil;
    try {
      py::dict kwargs = FromJson(merged);
      if (info->wants_model) kwargs["model"] = FromJson(seatbench::plant::WriteParams(model));
      py::object instance = info->cls.get()(**kwargs);
      return std::make_unique<PythonLaw>(info, std::move(instance), std::move(merged));
    } catch (py::error_already_set& error) {
      seatbench::plant::ThrowAtPath(path, "Python exception in " + info->name + "(...):\n" + FormatPythonError(error));
    }
  };
  e.describe = [info](const Json& params, const std::string& path) { return info->params.Describe(params, path); };
  e.origin = "python " + py::str(cls.attr("__module__")).cast<std::string>() + "." +
             py::str(cls.attr("__qualname__")).cast<std::string>();
  return sc::RegisterController(std::move(e), replace).name;
}

// a finished run: its record shared with every series array handed out, and its block's name
class PyRun {
 public:
  PyRun(sb::RunRecord r, std::string block_name)
      : record_(std::make_shared<sb::RunRecord>(std::move(r))), block_name_(std::move(block_name)) {}
  const sb::RunRecord& record() const { return *record_; }
  const std::string& block_name() const { return block_name_; }
  // the signals as read-only NumPy arrays over the record's own memory (no copy); signals the
  // run did not log are left out
  py::dict Series() const {
    py::dict out;
    const py::capsule owner(new std::shared_ptr<sb::RunRecord>(record_),
                            [](void* p) { delete static_cast<std::shared_ptr<sb::RunRecord>*>(p); });
    for (const sb::SeriesColumn& c : sb::kSeriesColumns) {
      const std::vector<double>& v = record_->series.*c.member;
      if (v.empty()) continue;
      py::array_t<double> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(double))},
                            v.data(), owner);
      py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
      out[c.name] = a;
    }
    return out;
  }

 private:
  std::shared_ptr<sb::RunRecord> record_;
  std::string block_name_;
};

struct JobArgs {
  py::object matrix, params;
  std::string preset;
  std::vector<std::string> controllers, add_controllers, scenarios, layers;
  std::optional<double> duration_s;
  std::optional<int> repetitions;
  std::optional<std::uint64_t> seed;
  int jobs = 1;
  bool series = false;
  sb::RunControl::Isolate isolate = sb::RunControl::Isolate::kNone;  // run --isolate, --isolate-all
};

// isolate= of run_matrix: False, True (--isolate: plug-in and Python laws) or "all" (--isolate-all)
sb::RunControl::Isolate IsolateOf(const py::object& isolate) {
  if (py::isinstance<py::bool_>(isolate)) {
    return isolate.cast<bool>() ? sb::RunControl::Isolate::kOutsideLaws : sb::RunControl::Isolate::kNone;
  }
  if (py::isinstance<py::str>(isolate) && isolate.cast<std::string>() == "all") return sb::RunControl::Isolate::kAll;
  throw py::value_error("isolate must be False, True (plug-in and Python laws) or \"all\" (every run), not " +
                        py::repr(isolate).cast<std::string>());
}

// the preset, the parameters (a dict in the --params format, a file, or a list of files applied
// in order as repeated --params), the seed and the duration over `config`, as `seatbench run`
// applies its options
sb::Config ApplyOptions(sb::Config config, const JobArgs& a) {
  sb::JobSettings s;
  s.preset = a.preset;
  Json params;
  const bool files = (py::isinstance<py::list>(a.params) || py::isinstance<py::tuple>(a.params)) &&
                     std::all_of(a.params.begin(), a.params.end(), [](const py::handle& f) { return py::isinstance<py::str>(f); });
  if (py::isinstance<py::str>(a.params)) {
    s.params_files = {a.params.cast<std::string>()};
  } else if (files) {
    s.params_files = a.params.cast<std::vector<std::string>>();
  } else if (!a.params.is_none()) {
    params = ToJson(a.params, "params");
    s.params = &params;
    s.params_source = "Python params";
  }
  s.seed = a.seed;
  s.duration_s = a.duration_s.value_or(0.0);
  s.duration_name = "duration_s";
  s.duration_source = "Python duration_s";
  return sb::ApplyJobSettings(std::move(config), s);
}

// the configuration and matrix as `seatbench run` builds them from its options
sb::PreparedMatrixJob BuildJob(const JobArgs& a) {
  sb::MatrixSource source;
  Json matrix;
  if (py::isinstance<py::str>(a.matrix)) {
    source.file = a.matrix.cast<std::string>();
    if (source.file.empty()) throw py::value_error("matrix: an empty path; give a matrix file, a dict, or None (the default matrix)");
  } else if (!a.matrix.is_none()) {
    matrix = ToJson(a.matrix, "matrix");
    source.json = &matrix;
  }
  return sb::PrepareMatrixJob(source, [&](sb::Config base) { return ApplyOptions(std::move(base), a); },
                           {a.controllers, a.add_controllers, a.scenarios, a.layers}, a.repetitions);
}

// the runs, each with its block's name (sb::BlockLabel: the matrix's name, else the index)
std::vector<PyRun> Records(std::vector<sb::RunRecord> records, const std::vector<std::string>& block_names = {}) {
  std::vector<PyRun> out;
  out.reserve(records.size());
  for (auto& r : records) {
    std::string name = sb::BlockLabel(block_names, r.block);
    out.emplace_back(std::move(r), std::move(name));
  }
  return out;
}

// the job's runs, its headline (the text `seatbench run` prints for it) and the references of
// each headline table (HeadlineReferencesJson)
py::dict RunJob(const JobArgs& a, const py::object& progress) {
  auto [config, matrix] = BuildJob(a);
  sb::ProgressFn report;
  if (!progress.is_none()) {
    report = [&progress](std::size_t done, std::size_t total, const sb::RunRecord& last) {
      const py::gil_scoped_acquire gil;
      progress(done, total, sb::RunLabel(last));
    };
  }
  std::vector<sb::RunRecord> records;
  std::string headline;
  Json references;
  {
    const py::gil_scoped_release release;
    sb::RunControl control;
    control.isolate = a.isolate;
    records = sb::RunMatrixDefinition(config, matrix, a.series, a.jobs, report, control);
    const auto groups = sb::ComputeHeadline(records, config, sb::HeadlineBlocks(config, matrix));
    headline = sb::JobHeadlineText(groups, records, config.spec.sim.dt_ctrl_s);
    references = sb::HeadlineReferencesJson(groups);
  }
  py::dict out;
  out["runs"] = Records(std::move(records), matrix.block_names);
  out["headline"] = headline;
  out["references"] = FromJson(references);
  return out;
}

// one run of one controller, without the passive reference
PyRun RunOne(const std::string& controller, const std::string& scenario, const std::string& layer,
             const JobArgs& a) {
  const sb::Config config = ApplyOptions(sb::Config{}, a);
  sb::MatrixSpec m;
  m.controllers = {controller};
  m.scenarios = {scenario};
  m.layers = sb::ParseLayers({layer});
  m.passive_reference = false;
  m.keep_series = a.series;
  const py::gil_scoped_release release;
  std::vector<PyRun> runs = Records(sb::RunMatrix(config, m));
  return std::move(runs.front());
}

py::list ControllerList() {
  py::list out;
  for (const sc::ControllerEntry& e : sc::Registry()) {
    py::dict d;
    d["name"] = e.name;
    d["description"] = e.description;
    d["origin"] = e.origin.empty() ? "built-in" : e.origin;
    d["parameters"] = FromJson(e.describe(Json::object(), "$.controllers." + e.name));
    py::list gains;
    for (const sc::GainBox& g : e.gains) {
      gains.append(py::dict(py::arg("key") = g.key, py::arg("min") = g.min, py::arg("max") = g.max,
                            py::arg("scale") = g.scale == sc::GainScale::kLog ? "log" : "linear"));
    }
    d["tunable"] = gains;
    out.append(d);
  }
  return out;
}

py::list DamperList() {
  py::list out;
  for (const seatbench::damper::DamperModelEntry& e : seatbench::damper::DamperRegistry()) {
    out.append(py::dict(py::arg("name") = std::string(e.name), py::arg("description") = std::string(e.description)));
  }
  return out;
}

py::list ScenarioList(const py::object& matrix) {
  sb::Config config;
  if (!matrix.is_none()) {
    if (py::isinstance<py::str>(matrix)) {
      sb::LoadMatrixFile(matrix.cast<std::string>(), config);
    } else {
      sb::ParseMatrix(ToJson(matrix, "matrix"), "matrix", config);
    }
  }
  std::vector<std::string> names;
  for (const auto& s : config.scenarios) names.push_back(s.name);
  const Json described = sb::DescribeConfig(config, {}, names);
  py::list out;
  for (const auto& s : config.scenarios) {
    out.append(py::dict(py::arg("name") = s.name, py::arg("generator") = s.generator,
                        py::arg("description") = s.description,
                        py::arg("params") = FromJson(described["scenarios"][s.name]["params"])));
  }
  return out;
}

py::object Parameters(const py::object& params, const std::string& preset) {
  JobArgs a;
  a.params = params;
  a.preset = preset;
  const sb::Config config = ApplyOptions(sb::Config{}, a);
  std::vector<std::string> controllers, scenarios;
  for (const auto& e : sc::Registry()) controllers.push_back(e.name);
  for (const auto& s : config.scenarios) scenarios.push_back(s.name);
  return FromJson(sb::DescribeConfig(config, controllers, scenarios));
}

int Cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv_text{"seatbench"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(argv_text.size() + 1);
  for (auto& s : argv_text) argv.push_back(s.data());
  argv.push_back(nullptr);
  const py::gil_scoped_release release;
  return sb::Main(static_cast<int>(argv_text.size()), argv.data());
}

}  // namespace

PYBIND11_MODULE(_seatbench, m) {
  m.doc() = "seatbench's C++ core: registry, matrix runner and command line";
  py::register_exception<sb::ControllerError>(m, "ControllerError", PyExc_RuntimeError);

  py::class_<sc::Observation>(m, "Observation", "what a controller sees at one control sample (SI units)")
      .def_readonly("time_s", &sc::Observation::time_s)
      .def_readonly("dt_s", &sc::Observation::dt_s)
      .def_readonly("c_sh_n_s_per_m", &sc::Observation::c_sh_n_s_per_m)
      .def_readonly("e1_m_s", &sc::Observation::e1_m_s)
      .def_readonly("stroke_accel_m_per_s2", &sc::Observation::stroke_accel_m_per_s2)
      .def_readonly("seat_accel_m_per_s2", &sc::Observation::seat_accel_m_per_s2)
      .def_property_readonly("plant", [](const sc::Observation& o) {
        return py::make_tuple(o.plant[0], o.plant[1], o.plant[2], o.plant[3], o.plant[4], o.plant[5]);
      }, "(z_s, zs_dot, z_v, zv_dot, z_t, zt_dot)")
      .def_property_readonly("reference", [](const sc::Observation& o) {
        return py::make_tuple(o.reference[0], o.reference[1], o.reference[2], o.reference[3], o.reference[4],
                              o.reference[5]);
      }, "the skyhook reference model's state, same order as plant")
      .def_property_readonly("seat_disp_m", [](const sc::Observation& o) { return o.plant[0]; })
      .def_property_readonly("seat_vel_m_per_s", [](const sc::Observation& o) { return o.plant[1]; })
      .def_property_readonly("body_disp_m", [](const sc::Observation& o) { return o.plant[2]; })
      .def_property_readonly("body_vel_m_per_s", [](const sc::Observation& o) { return o.plant[3]; })
      .def_property_readonly("tyre_disp_m", [](const sc::Observation& o) { return o.plant[4]; })
      .def_property_readonly("tyre_vel_m_per_s", [](const sc::Observation& o) { return o.plant[5]; })
      .def_property_readonly("stroke_m", [](const sc::Observation& o) { return o.plant[0] - o.plant[2]; },
                             "x = z_s - z_v")
      .def_property_readonly("stroke_vel_m_per_s", [](const sc::Observation& o) { return o.plant[1] - o.plant[3]; },
                             "x_dot = zs_dot - zv_dot")
      .def_property_readonly("ref_seat_disp_m", [](const sc::Observation& o) { return o.reference[0]; })
      .def_property_readonly("ref_seat_vel_m_per_s", [](const sc::Observation& o) { return o.reference[1]; });

  py::class_<PyRun>(m, "Run", "one finished run")
      .def_property_readonly("controller", [](const PyRun& r) { return r.record().controller; })
      .def_property_readonly("scenario", [](const PyRun& r) { return r.record().scenario; })
      .def_property_readonly("layer", [](const PyRun& r) { return std::string(seatbench::plant::EnumToString(r.record().layer)); })
      .def_property_readonly("repetition", [](const PyRun& r) { return r.record().repetition; })
      .def_property_readonly("block", [](const PyRun& r) { return r.record().block; }, "the block's index")
      .def_property_readonly("block_name", &PyRun::block_name,
                             "the block's name in the matrix (its index where it has none), as in metrics.csv")
      .def_property_readonly("seed", [](const PyRun& r) { return r.record().seed; })
      .def_property_readonly("status", [](const PyRun& r) {
        return r.record().status == sb::RunStatus::kOk ? "ok" : "diverged";
      })
      .def_property_readonly("message", [](const PyRun& r) { return r.record().message; })
      .def_property_readonly("metrics", [](const PyRun& r) { return r.record().metrics; }, "metric name -> value")
      .def_property_readonly("series", &PyRun::Series,
                             "signal name -> read-only NumPy array at the control rate (empty unless series=True)")
      .def_property_readonly("wall_s", [](const PyRun& r) { return r.record().wall_s; })
      .def_property_readonly("label", [](const PyRun& r) { return sb::RunLabel(r.record()); })
      .def("__repr__", [](const PyRun& r) { return "<seatbench.Run " + sb::RunLabel(r.record()) + ">"; });

  m.def("controllers", &ControllerList, "every registered controller with its parameters and tunable gains");
  m.def("dampers", &DamperList, "the damper models a plant_damper section may name");
  m.def("scenarios", &ScenarioList, py::arg("matrix") = py::none(),
        "every built-in scenario (and a matrix's own) with its generator and parameters");
  m.def("parameters", &Parameters, py::arg("params") = py::none(), py::arg("preset") = "",
        "every resolved parameter with unit and provenance");
  m.def("presets", [] {
    py::list out;
    for (const auto& p : sb::EmbeddedPresets()) out.append(p.name);
    return out;
  }, "the embedded parameter presets");
  m.def("register_controller", &RegisterPythonClass, py::arg("cls"), py::arg("name") = py::none(),
        py::arg("replace") = false, "register a Python class as a controller; returns its name");
  m.def("load_plugin", &sc::LoadPlugin, py::arg("path"), "load a controller plug-in (.so); returns its laws' names");
  m.def("run_matrix", [](py::object matrix, py::object params, std::string preset, std::vector<std::string> controllers,
                         std::vector<std::string> add_controllers, std::vector<std::string> scenarios,
                         std::vector<std::string> layers, std::optional<double> duration_s,
                         std::optional<int> repetitions, std::optional<std::uint64_t> seed, int jobs, bool series,
                         const py::object& progress, const py::object& isolate) {
          JobArgs a{std::move(matrix), std::move(params), std::move(preset), std::move(controllers),
                    std::move(add_controllers), std::move(scenarios), std::move(layers), duration_s,
                    repetitions, seed, jobs, series, IsolateOf(isolate)};
          return RunJob(a, progress);
        },
        py::arg("matrix") = py::none(), py::arg("params") = py::none(), py::arg("preset") = "",
        py::arg("controllers") = std::vector<std::string>{}, py::arg("add_controllers") = std::vector<std::string>{},
        py::arg("scenarios") = std::vector<std::string>{}, py::arg("layers") = std::vector<std::string>{},
        py::arg("duration_s") = py::none(), py::arg("repetitions") = py::none(), py::arg("seed") = py::none(),
        py::arg("jobs") = 1, py::arg("series") = false, py::arg("progress") = py::none(),
        py::arg("isolate") = false, "the runs, headline and references of a matrix job (seatbench.run_matrix wraps it)");
  m.def("run", [](const std::string& controller, const std::string& scenario, const std::string& layer,
                  py::object params, std::string preset, std::optional<double> duration_s,
                  std::optional<std::uint64_t> seed, bool series) {
          JobArgs a;
          a.params = std::move(params);
          a.preset = std::move(preset);
          a.duration_s = duration_s;
          a.seed = seed;
          a.series = series;
          return RunOne(controller, scenario, layer, a);
        },
        py::arg("controller"), py::arg("scenario") = "paper_road", py::arg("layer") = "mr",
        py::arg("params") = py::none(), py::arg("preset") = "", py::arg("duration_s") = py::none(),
        py::arg("seed") = py::none(), py::arg("series") = true);
  m.def("cli", &Cli, py::arg("args"), "run the seatbench command line with these arguments; returns the exit status");
}
