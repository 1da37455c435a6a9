// seatbench list: controllers, scenarios, layers and parameters with defaults,
// units, ranges and provenance.
#include <memory>

#include "bench/cli/cli.hpp"

namespace seatbench::bench {


CliCommand AddListCommand(CLI::App& app) {
  struct State {
    std::string what = "all";
    JobOptions job;
  };
  auto st = std::make_shared<State>();
  CLI::App* list = app.add_subcommand("list", "List controllers, scenarios, damper models, layers and parameters "
                                              "with their defaults, units and provenance.");
  list->add_option("what", st->what, "controllers | scenarios | dampers | layers | parameters | all")
      ->check(CLI::IsMember({"controllers", "scenarios", "dampers", "layers", "parameters", "all"}))
      ->capture_default_str();
  AddParameterOptions(*list, st->job.preset, st->job.params_files, "show the values of this parameter file");
  return {list, [st] { return RunListJob(st->what, st->job); }};
}

}  // namespace seatbench::bench
