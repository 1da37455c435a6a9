// The seatbench command line: every command on one CLI11 app (bench/cli/main.cpp and the
// Python module's seatbench.cli() call it).
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "bench/engine/build_info.hpp"
#include "bench/engine/config.hpp"
#include "bench/cli/cli.hpp"
#include "controllers/plugin.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

// Levenshtein distance, for the nearest command to a misspelt one
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

int Main(int argc, char** argv) {
  CLI::App app{
      "seatbench: benchmark and controller comparison for semi-active seat suspension with an "
      "MR damper (back-stepping sliding mode control study)."};
  app.require_subcommand(1);
  // the facts every results file records of its binary
  app.set_version_flag("--version", std::string("seatbench ") + SEATBENCH_VERSION + " (revision " + kGitRevision +
                                        (kGitDirty ? ", with uncommitted changes" : "") + ", " + kBuildType +
                                        " build, " + kCompiler + ")");
  // usage errors read like every other bad input: "error: --jobs: ..."
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    return "error: " + CLI::FailureMessage::simple(a, e);
  });

  const std::vector<CliCommand> commands{
      AddRunCommand(app),
      AddReproduceCommand(app),
      AddListCommand(app),
      AddIdentifyCommand(app),
      AddDamperCommand(app),
      AddCompareCommand(app),
      AddBaselineCommand(app),
      AddHistoryCommand(app),
      AddMergeCommand(app),
      AddCalibrateCommand(app),
      AddTuneCommand(app),
      AddRobustCommand(app),
      AddRealtimeCommand(app),
      AddPlantServerCommand(app),
  };

  // controller plug-ins (include/seatbench_plugin.h) for the commands that run or list laws
  std::vector<std::string> plugins;
  for (const auto& c : commands) {
    const std::string name = c.app->get_name();
    if (name == "run" || name == "reproduce" || name == "tune" || name == "robust" || name == "list" ||
        name == "realtime") {
      c.app->add_option("--plugin", plugins,
                        "load the controller plug-in PATH.so (built against include/seatbench_plugin.h); its laws "
                        "are then registered controllers (repeat for several)")
          ->type_name("PATH");
    }
  }

  // a first word that is no command: name it and the nearest one (CLI11 would only say that a
  // command is required)
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string known, nearest;
    std::size_t best = std::string::npos;
    for (const auto& c : commands) {
      const std::string name = c.app->get_name();
      if (name == word) {
        best = 0;
        break;
      }
      known += (known.empty() ? "" : ", ") + name;
      const std::size_t d = EditDistance(word, name);
      if (d < best) {
        best = d;
        nearest = name;
      }
    }
    if (best != 0) {
      std::cerr << "error: unknown command '" << word << "'"
                << (best <= 2 ? "; did you mean '" + nearest + "'?" : std::string(".")) << " Commands: " << known
                << " (seatbench --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is unusable input (2), like a bad file
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const std::string& path : plugins) seatbench::controllers::LoadPlugin(path);
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.action();
    }
  } catch (const PresetGivenAsParameters& e) {
    std::cerr << "error: " << io::Shorten(e.what(), 3000) << " (--preset " << io::Shorten(e.path, 1000) << ")\n";
    return 2;
  } catch (const std::exception& e) {
    // a message quotes inputs, each shortened where it is quoted; this bounds the whole
    std::cerr << "error: " << io::Shorten(e.what(), 3000) << "\n";
    return 2;
  }
  return 0;
}

}  // namespace seatbench::bench
