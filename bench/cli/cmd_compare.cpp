// seatbench compare: regression comparison of two result sets against per-metric
// tolerances. Exit 0 within tolerance, 1 on a regression, 2 on unusable input.
#include <memory>

#include "bench/cli/cli.hpp"

namespace seatbench::bench {

void AddComparisonOptions(CLI::App& cmd, ComparisonOptions& o) {
  cmd.add_option("--tolerances", o.tolerances_file, "tolerance file (README \"Regression tracking\")")
      ->capture_default_str();
  cmd.add_flag("--exact", o.exact, "zero tolerance: every metric must be bitwise identical")
      ->excludes("--tolerances");
  cmd.add_flag("--json", o.json, "print the comparison as JSON instead of tables");
  cmd.add_flag("--all", o.all, "list every metric beyond tolerance (default: grouped by scenario, "
                               "controller and layer when there are more than 20)");
  cmd.add_option("--markdown", o.markdown_file, "also write a Markdown summary (pull-request comment)");
  cmd.add_flag("--only-common", o.only_common,
               "compare only the runs on both sides (e.g. a subset of the jobs against the full baseline); "
               "the runs of one side only are counted and named, not failed");
}

CliCommand AddCompareCommand(CLI::App& app) {
  struct State {
    std::string baseline;
    std::string current;
    ComparisonOptions options;
    std::string html_file;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare CURRENT results with BASELINE: runs matched by (scenario, controller, layer, "
      "repetition, seed), every metric checked against its relative/absolute tolerance. Each "
      "side is a summary.json, a results folder, or a folder of jobs (results/baseline). Exit 0 "
      "within tolerance, 1 on a regression (metric beyond tolerance, diverged run, run or metric "
      "removed), 2 on unusable input.");
  cmd->add_option("BASELINE", st->baseline, "baseline results")->required();
  cmd->add_option("CURRENT", st->current, "results to check")->required();
  AddComparisonOptions(*cmd, st->options);
  cmd->add_option("--html", st->html_file,
                  "also write an HTML page: the headline of both sides side by side (cells baseline → current)");
  return {cmd, [st] { return RunCompareJob(st->baseline, st->current, st->options, st->html_file); }};
}

}  // namespace seatbench::bench
