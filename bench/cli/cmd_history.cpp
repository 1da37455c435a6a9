// seatbench history append | show: key metrics per git revision in results/history.jsonl.
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/regression/history.hpp"

namespace seatbench::bench {

namespace {

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

CliCommand AddHistoryCommand(CLI::App& app) {
  struct State {
    std::string file = "results/history.jsonl";
    std::string results;
    std::string metric = "*";
    std::string run = "*";
    std::size_t last = 8;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "history", "Trend of the key metrics per git revision (results/history.jsonl).");
  cmd->require_subcommand(1);
  CLI::App* append = cmd->add_subcommand(
      "append", "Add the key metrics of RESULTS (a summary.json, results folder or baseline folder) "
                "as one line for its git revision; a revision already there is replaced.");
  append->add_option("RESULTS", st->results, "results to record")->required();
  CLI::App* show = cmd->add_subcommand("show", "Print the trend of every matching metric, one column per revision.");
  show->add_option("--metric", st->metric, "metric glob, e.g. 'seat_accel_rms_*'")->capture_default_str();
  show->add_option("--run", st->run, "run glob, e.g. 'ci: paper_road/*'")->capture_default_str();
  show->add_option("--last", st->last, "revisions shown")->check(CLI::PositiveNumber)->capture_default_str();
  for (CLI::App* sub : {append, show}) {
    sub->add_option("--file", st->file, "history file")->capture_default_str();
  }
  return {cmd, [st, append]() -> int {
            const auto entries = LoadHistory(st->file);
            if (append->parsed()) {
              HistoryEntry e = MakeHistoryEntry(LoadResultSet(st->results), st->results, UtcNow());
              const std::string revision = e.revision;
              const auto updated = UpsertHistory(entries, std::move(e));
              SaveHistory(st->file, updated);
              std::cerr << (updated.size() == entries.size() ? "replaced" : "appended") << " revision "
                        << revision << " in " << st->file << " (" << updated.size() << " revisions)\n";
              return 0;
            }
            std::cout << HistoryTable(entries, st->metric, st->run, st->last);
            return 0;
          }};
}

}  // namespace seatbench::bench
