#include "bench/regression/baseline.hpp"

#include <algorithm>

#include "bench/jobs/job.hpp"
#include "bench/studies/matrix_file.hpp"
#include "bench/report/tables.hpp"
#include "controllers/registry.hpp"

namespace seatbench::bench {

const std::vector<BaselineJob>& BaselineJobs() {
  static const std::vector<BaselineJob> kJobs = [] {
    MatrixSpec mr = DefaultMatrix();  // paper controllers × paper_road, hil_sine × mr
    mr.repetitions = 2;
    MatrixSpec active = DefaultMatrix();
    active.scenarios = {"paper_road"};
    active.layers = {controllers::ActuationLayer::kIdealActive};
    // every registered law beyond the paper's five × paper_road (2 seeds) × mr
    MatrixSpec others = mr;
    others.scenarios = {"paper_road"};
    others.controllers.clear();
    const auto paper = controllers::PaperControllers();
    for (const auto& e : controllers::Registry()) {
      if (std::find(paper.begin(), paper.end(), e.name) == paper.end()) others.controllers.emplace_back(e.name);
    }
    // the realistic seat of the default matrix, reduced: two ISO 7096 inputs, a 3-point frontier
    MatrixSpec seat = mr;
    seat.preset = "car_corner_seat";
    seat.frontier_points = 3;
    seat.controllers = {"passive", "skyhook_continuous", "backstepping_smc", "lqr_clipped"};
    seat.scenarios = {"em3", "em6"};
    return std::vector<BaselineJob>{{"ci", {mr, active, others, seat}, 10.0, false},
                                    {"reproduce", {ReproduceMatrix()}, 20.0, true}};
  }();
  return kJobs;
}

namespace {

constexpr const char* kReadme =
    "# Regression baseline (generated)\n\n"
    "Written by `seatbench baseline update` from the embedded default parameters and seed 1;\n"
    "checked in CI by `seatbench baseline check` against `results/tolerances.json`.\n"
    "Do not edit by hand: change the code, run `seatbench baseline update`, review the printed\n"
    "changes and commit this folder with the change that caused them.\n\n"
    "- `ci/` — the CI matrix (bench/regression/baseline.cpp `BaselineJobs()`): summary.json, tables.md\n"
    "- `reproduce/` — `seatbench reproduce --duration 20`: summary.json, reproduce.md\n";

}  // namespace

BaselineRun RunBaseline(const Config& base, const ProgressFn& progress, int jobs) {
  BaselineRun out;
  out.files["README.md"] = kReadme;
  for (const BaselineJob& job : BaselineJobs()) {
    Config config = base;
    config.spec.sim.duration_s = job.duration_s;
    config.spec.Validate();
    // the parts as the blocks of one matrix: a run two parts share is kept once
    const std::vector<RunRecord> records =
        RunMatrixDefinition(config, MatrixDefinition{job.name, {}, job.parts}, false, jobs, progress);
    std::vector<std::string> controllers;
    std::vector<std::string> scenarios;
    for (const MatrixSpec& part : job.parts) {
      for (const auto& s : part.scenarios) {
        if (std::find(scenarios.begin(), scenarios.end(), s) == scenarios.end()) scenarios.push_back(s);
      }
    }
    for (const auto& r : records) {
      if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
        controllers.push_back(r.controller);
      }
      out.diverged += r.status == RunStatus::kOk ? 0 : 1;
    }
    const Json summary = MatrixSummaryJson(DescribeConfig(config, controllers, scenarios), records, job.parts);
    const std::string dir = job.name + "/";
    out.files[dir + "summary.json"] = summary.dump(2) + "\n";
    out.files[dir + "tables.md"] = "# seatbench baseline: " + job.name + "\n\n" + PaperTables(records);
    if (job.paper_comparison) {
      out.files[dir + "reproduce.md"] =
          "# seatbench baseline: reproduce\n\n" + ReproduceTables(records, "paper_road");
    }
    out.results.emplace(job.name, ParseResults(summary, "(this run) " + dir + "summary.json"));
  }
  return out;
}

}  // namespace seatbench::bench
