// seatbench compare: regression comparison of two result sets against per-metric
// tolerances. Exit 0 within tolerance, 1 on a regression, 2 on unusable input.
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/engine/build_info.hpp"
#include "bench/regression/compare.hpp"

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
}

std::string RepositoryPath(const std::string& relative) {
  std::error_code ec;
  if (std::filesystem::exists(relative, ec)) return relative;
  const std::filesystem::path in_repository = std::filesystem::path(kSourceDir) / relative;
  return std::filesystem::exists(in_repository, ec) ? in_repository.string() : relative;
}

Tolerances LoadComparisonTolerances(const ComparisonOptions& o) {
  if (o.exact) return ExactTolerances();
  return LoadTolerancesFile(o.tolerances_file == kDefaultTolerancesFile ? RepositoryPath(o.tolerances_file)
                                                                        : o.tolerances_file);
}

int ReportComparison(const Comparison& c, const ComparisonOptions& o) {
  if (o.json) {
    std::cout << ComparisonJson(c).dump(2) << "\n";
  } else {
    std::cout << ComparisonText(c, o.all);
  }
  if (!o.markdown_file.empty()) {
    WriteFileAtomic(o.markdown_file, ComparisonMarkdown(c));
  }
  return c.Regressed() ? 1 : 0;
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
  return {cmd, [st] {
            // the folders first: a missing one is the likelier mistake
            const ResultSet baseline = LoadResultSet(st->baseline);
            const ResultSet current = LoadResultSet(st->current);
            const Tolerances tolerances = LoadComparisonTolerances(st->options);
            const Comparison c = Compare(baseline, current, tolerances);
            if (!st->html_file.empty()) WriteFileAtomic(st->html_file, ComparisonHtml(baseline, current, c));
            return ReportComparison(c, st->options);
          }};
}

}  // namespace seatbench::bench
