// seatbench: benchmark and controller-comparison harness for semi-active seat
// suspension with an MR damper.
#include <iostream>

#include "bench/engine/build_info.hpp"
#include "bench/cli/cli.hpp"

namespace sb = seatbench::bench;

int main(int argc, char** argv) {
  CLI::App app{
      "seatbench: benchmark and controller comparison for semi-active seat suspension with an "
      "MR damper (back-stepping sliding mode control study)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(sb::kGitRevision));
  // usage errors read like every other bad input: "error: --jobs: ..."
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    return "error: " + CLI::FailureMessage::simple(a, e);
  });

  const std::vector<sb::CliCommand> commands{
      sb::AddRunCommand(app),
      sb::AddReproduceCommand(app),
      sb::AddListCommand(app),
      sb::AddIdentifyCommand(app),
      sb::AddDamperCommand(app),
      sb::AddCompareCommand(app),
      sb::AddBaselineCommand(app),
      sb::AddHistoryCommand(app),
      sb::AddMergeCommand(app),
      sb::AddCalibrateCommand(app),
      sb::AddTuneCommand(app),
      sb::AddRobustCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is unusable input (2), like a bad file
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.action();
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
