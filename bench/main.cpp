// seatbench: benchmark and controller-comparison harness for semi-active seat
// suspension with an MR damper.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "bench/build_info.hpp"
#include "bench/config.hpp"
#include "bench/matrix.hpp"
#include "bench/report.hpp"
#include "controllers/actuation.hpp"
#include "controllers/registry.hpp"

namespace sb = seatbench::bench;
namespace sc = seatbench::controllers;

namespace {

// options shared by run and reproduce
struct JobOptions {
  std::string params_file;
  std::string out_dir;
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: the configured duration
  bool save_series = false;
  int repetitions = 1;
};

void AddJobOptions(CLI::App& cmd, JobOptions& o, const std::string& default_out) {
  o.out_dir = default_out;
  cmd.add_option("--params", o.params_file,
                 "JSON parameter file overriding the embedded defaults (see `seatbench list parameters`)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--out", o.out_dir, "results folder (replaced atomically when the job completes)")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "base seed of the random roads")->capture_default_str();
  cmd.add_option("--duration", o.duration_s, "simulated seconds per run (default: 50)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--repetitions", o.repetitions, "seeds per random scenario")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd.add_flag("--save-series", o.save_series, "also write one CSV time series per run");
}

sb::Config LoadJobConfig(const JobOptions& o) {
  sb::Config config = o.params_file.empty() ? sb::Config{} : sb::LoadConfigFile(o.params_file);
  config.seed = o.seed;
  if (o.duration_s > 0.0) {
    config.spec.sim.duration_s = o.duration_s;
    config.spec.Validate();
  }
  return config;
}

std::vector<sc::ActuationLayer> ParseLayers(const std::vector<std::string>& names) {
  std::vector<sc::ActuationLayer> layers;
  for (const auto& n : names) {
    sc::ActuationLayer layer{};
    if (!seatbench::plant::EnumFromString(n, layer)) {
      throw std::invalid_argument("unknown actuation layer '" + n +
                                  "'; known layers: " + seatbench::plant::EnumChoices<sc::ActuationLayer>());
    }
    layers.push_back(layer);
  }
  return layers;
}

// one line per finished run on stderr, with elapsed time and an estimate of the rest
sb::ProgressFn StderrProgress() {
  const auto start = std::chrono::steady_clock::now();
  return [start](std::size_t done, std::size_t total, const sb::RunRecord& r) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
    std::fprintf(stderr, "[%zu/%zu] %s on %s (%s, seed %llu): %.2f s%s | elapsed %.1f s, ~%.1f s left\n",
                 done, total, r.controller.c_str(), r.scenario.c_str(),
                 std::string(seatbench::plant::EnumToString(r.layer)).c_str(),
                 static_cast<unsigned long long>(r.seed), r.wall_s,
                 r.status == sb::RunStatus::kOk ? "" : (" DIVERGED: " + r.message).c_str(), elapsed,
                 eta);
  };
}

// writes the folder and returns the number of diverged runs
int WriteJob(const JobOptions& o, const sb::Config& config, const sb::MatrixSpec& matrix,
             const std::vector<sb::RunRecord>& records, const std::map<std::string, std::string>& extra) {
  std::vector<std::string> controllers;
  for (const auto& r : records) {
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
  }
  const sb::Json parameters = sb::DescribeConfig(config, controllers, matrix.scenarios);
  std::map<std::string, std::string> files = extra;
  files["summary.json"] = sb::SummaryJson(parameters, records).dump(2) + "\n";
  int diverged = 0;
  for (const auto& r : records) {
    const std::string stem = r.scenario + "__" + r.controller + "__" +
                             std::string(seatbench::plant::EnumToString(r.layer)) + "__rep" +
                             std::to_string(r.repetition);
    files["runs/" + stem + ".json"] = sb::RunJson(r, parameters).dump(2) + "\n";
    if (o.save_series) files["series/" + stem + ".csv"] = sb::SeriesCsv(r.series);
    diverged += r.status == sb::RunStatus::kOk ? 0 : 1;
  }
  sb::WriteResultsDir(o.out_dir, files);
  std::cerr << "wrote " << o.out_dir << " (" << records.size() << " runs)\n";
  if (diverged > 0) std::cerr << diverged << " run(s) diverged; see their message in summary.json\n";
  return diverged;
}

// one line per parameter: name = value unit [provenance] description
std::string FieldLines(const sb::Json& fields) {
  std::ostringstream out;
  for (const auto& item : fields.items()) {
    const sb::Json& v = item.value();
    out << "      " << item.key() << " = " << v["value"].dump();
    if (!v["unit"].get<std::string>().empty()) out << " " << v["unit"].get<std::string>();
    if (v.contains("range")) out << " in " << v["range"].get<std::string>();
    if (v.contains("choices")) out << " (one of " << v["choices"].get<std::string>() << ")";
    out << " [" << v["provenance"].get<std::string>() << "] " << v["doc"].get<std::string>() << "\n";
  }
  return out.str();
}

std::string ListText(const std::string& what) {
  std::ostringstream out;
  const sb::Config config;
  if (what == "controllers" || what == "all") {
    out << "controllers (registry):\n";
    for (const auto& e : sc::Registry()) {
      out << "  " << e.name << " — " << e.description << "\n";
      out << FieldLines(e.describe(sb::Json::object(), "$"));
    }
  }
  if (what == "scenarios" || what == "all") {
    out << "scenarios:\n";
    for (const auto& s : config.scenarios) {
      out << "  " << s.name << " (generator " << s.generator << ") — " << s.description << "\n";
      out << FieldLines(sb::DescribeScenario(s));
    }
  }
  if (what == "layers" || what == "all") {
    out << "actuation layers: " << seatbench::plant::EnumChoices<sc::ActuationLayer>() << "\n"
        << "  ideal_active      desired force applied as is (theory check)\n"
        << "  ideal_semiactive  applied only while dissipative (F*xdot >= 0), else 0\n"
        << "  mr                inverse model -> voltage -> forward MR damper (the paper's simulation)\n";
  }
  if (what == "parameters" || what == "all") {
    out << "parameter file sections (JSON; every key optional, unknown keys are errors;\n"
           "controllers and scenarios take the keys listed above under their name):\n";
    const sb::Json sections = sb::DescribeConfig(config, {}, {});
    for (const auto& item : sections.items()) {
      if (!item.value().is_object()) continue;
      out << "  " << item.key() << "\n" << FieldLines(item.value());
    }
    out << "  seed = " << config.seed << " (base seed of the random roads)\n";
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seatbench: benchmark and controller comparison for semi-active seat suspension with an "
      "MR damper (back-stepping sliding mode control study)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(sb::kGitRevision));

  // run
  JobOptions run_opts;
  sb::MatrixSpec run_matrix = sb::DefaultMatrix();
  std::vector<std::string> run_layers{"mr"};
  CLI::App* run = app.add_subcommand(
      "run", "Run a matrix of controllers x scenarios x layers (default: the paper's five "
             "controllers on paper_road and hil_sine, layer mr, 50 s each), print Tables 3-5 "
             "and write summary.json, tables.md and one JSON per run.");
  AddJobOptions(*run, run_opts, "results/out/run");
  run->add_option("--controllers", run_matrix.controllers, "controllers to run (comma separated)")
      ->delimiter(',')
      ->capture_default_str();
  run->add_option("--scenarios", run_matrix.scenarios, "scenarios to run (comma separated)")
      ->delimiter(',')
      ->capture_default_str();
  run->add_option("--layers", run_layers, "actuation layers: ideal_active, ideal_semiactive, mr")
      ->delimiter(',')
      ->capture_default_str();

  // reproduce
  JobOptions rep_opts;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Compare with the paper: the five controllers on paper_road under the layers "
                   "ideal_active, ideal_semiactive and mr, our Tables 3-5 beside the paper's "
                   "values with the gap, and whether the paper's ranking holds.");
  AddJobOptions(*reproduce, rep_opts, "results/out/reproduce");

  // list
  std::string list_what = "all";
  CLI::App* list = app.add_subcommand("list", "List controllers, scenarios, layers and parameters "
                                              "with their defaults, units and provenance.");
  list->add_option("what", list_what, "controllers | scenarios | layers | parameters | all")
      ->check(CLI::IsMember({"controllers", "scenarios", "layers", "parameters", "all"}))
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*list) {
      std::cout << ListText(list_what);
      return 0;
    }
    if (*run) {
      const sb::Config config = LoadJobConfig(run_opts);
      run_matrix.layers = ParseLayers(run_layers);
      run_matrix.repetitions = run_opts.repetitions;
      run_matrix.keep_series = run_opts.save_series;
      const auto records = sb::RunMatrix(config, run_matrix, StderrProgress());
      const std::string tables = sb::PaperTables(records);
      std::cout << tables;
      return WriteJob(run_opts, config, run_matrix, records, {{"tables.md", "# seatbench run\n\n" + tables}}) ? 1 : 0;
    }
    if (*reproduce) {
      const sb::Config config = LoadJobConfig(rep_opts);
      sb::MatrixSpec matrix = sb::DefaultMatrix();
      matrix.scenarios = {"paper_road"};
      matrix.layers = {sc::ActuationLayer::kIdealActive, sc::ActuationLayer::kIdealSemiactive,
                       sc::ActuationLayer::kMr};
      matrix.repetitions = rep_opts.repetitions;
      matrix.keep_series = rep_opts.save_series;
      const auto records = sb::RunMatrix(config, matrix, StderrProgress());
      const std::string text = sb::ReproduceTables(records, "paper_road");
      std::cout << text;
      return WriteJob(rep_opts, config, matrix, records,
                      {{"reproduce.md", "# seatbench reproduce\n\n" + text},
                       {"tables.md", "# seatbench reproduce\n\n" + sb::PaperTables(records)}})
                 ? 1
                 : 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
