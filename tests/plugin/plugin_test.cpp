// Controller plug-ins (controllers/plugin.hpp, include/seatbench_plugin.h): the example plug-in
// runs the built-in linear_damper's law bitwise, through the library and the command line (any
// --jobs), and every way of breaking the interface is refused with a message naming it.
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <string>

#include "bench/results/results_io.hpp"
#include "bench/results/run_journal.hpp"
#include "bench/studies/matrix.hpp"
#include "controllers/plugin.hpp"
#include "controllers/registry.hpp"
#include "tests/bench/cli_runner.hpp"
#include "tests/sanitizer.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::Contains;
using testing::RunCli;

std::string TestPlugin(const std::string& variant) {
  return std::string(SEATBENCH_PLUGIN_DIR) + "/test_plugin_" + variant + ".so";
}

Config ShortRuns() {
  Config c;
  c.spec.sim.duration_s = 2.0;
  return c;
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// every metric of every record, bit for bit, with the controller names mapped a -> b
void RequireSameMetrics(const std::vector<RunRecord>& a, const std::vector<RunRecord>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(RunLabel(a[i]) << " vs " << RunLabel(b[i]));
    REQUIRE(a[i].metrics.size() == b[i].metrics.size());
    for (const auto& [key, value] : a[i].metrics) {
      INFO(key);
      REQUIRE(b[i].metrics.count(key) == 1);
      CHECK(Bits(value) == Bits(b[i].metrics.at(key)));
    }
  }
}

TEST_CASE("the example plug-in registers its law, described and tunable", "[plugin]") {
  const auto names = controllers::LoadPlugin(SEATBENCH_EXAMPLE_PLUGIN);
  REQUIRE(names == std::vector<std::string>{"plugin_linear_damper"});
  // loading the same file again is a no-op
  CHECK(controllers::LoadPlugin(SEATBENCH_EXAMPLE_PLUGIN) == names);
  const auto& entry = controllers::FindController("plugin_linear_damper");
  CHECK_THAT(entry.origin, Contains("plugin") && Contains("linear_damper_plugin.so"));
  const Json described = entry.describe(Json::object(), "$.c");
  CHECK(described["c_n_s_per_m"]["value"] == 1500.0);
  CHECK(described["c_n_s_per_m"]["unit"] == "N*s/m");
  CHECK(described["c_n_s_per_m"]["provenance"] == "Assumed");
  REQUIRE(entry.gains.size() == 1);
  CHECK(entry.gains[0].key == "c_n_s_per_m");
  CHECK(entry.gains[0].scale == controllers::GainScale::kLog);
  // the checks every built-in law's JSON gets, done by seatbench before the plug-in sees it
  const plant::PlantParams model;
  CHECK_THROWS_WITH(entry.make(model, Json{{"c", 1.0}}, "$.c"), Contains("$.c.c") && Contains("c_n_s_per_m"));
  CHECK_THROWS_WITH(entry.make(model, Json{{"c_n_s_per_m", "soft"}}, "$.c"),
                    Contains("$.c.c_n_s_per_m") && Contains("number"));
  CHECK_THROWS_WITH(entry.make(model, Json{{"c_n_s_per_m", -1.0}}, "$.c"), Contains("outside [0, 1e+06]"));
  CHECK(entry.make(model, Json{{"c_n_s_per_m", 2000.0}}, "$.c")->Params()["c_n_s_per_m"] == 2000.0);
}

TEST_CASE("a plug-in law runs the built-in law's runs bitwise, for any --jobs", "[plugin]") {
  controllers::LoadPlugin(SEATBENCH_EXAMPLE_PLUGIN);
  MatrixSpec m;
  m.scenarios = {"paper_road", "hil_sine"};
  m.layers = {controllers::ActuationLayer::kIdealSemiactive, controllers::ActuationLayer::kMr,
              controllers::ActuationLayer::kHil};
  m.passive_reference = false;
  m.controllers = {"linear_damper"};
  const auto built_in = RunMatrix(ShortRuns(), m);
  m.controllers = {"plugin_linear_damper"};
  const auto plugin = RunMatrix(ShortRuns(), m);
  RequireSameMetrics(built_in, plugin);
  m.jobs = 2;
  const auto plugin_two_jobs = RunMatrix(ShortRuns(), m);
  RequireSameMetrics(built_in, plugin_two_jobs);
  CHECK(built_in.front().metrics.at("seat_accel_rms_m_per_s2") > 0.0);
}

TEST_CASE("bad plug-ins are refused, naming the file and what is wrong", "[plugin]") {
  using controllers::LoadPlugin;
  CHECK_THROWS_WITH(LoadPlugin("/no/such/plugin.so"), Contains("/no/such/plugin.so") && Contains("no such file"));
  CHECK_THROWS_WITH(LoadPlugin(std::string(SEATBENCH_PLUGIN_DIR) + "/CMakeFiles"), Contains("no such file"));
  CHECK_THROWS_WITH(LoadPlugin(SEATBENCH_TEST_DATA_DIR "/rig/README.md"), Contains("cannot be loaded"));
  CHECK_THROWS_WITH(LoadPlugin(TestPlugin("no_symbol")), Contains("does not export seatbench_plugin_laws"));
  CHECK_THROWS_WITH(LoadPlugin(TestPlugin("abi")), Contains("ABI version 99") && Contains("loads version 1"));
  CHECK_THROWS_WITH(LoadPlugin(TestPlugin("builtin_name")),
                    Contains("'linear_damper' is already registered (built in)"));
  CHECK_THROWS_WITH(LoadPlugin(TestPlugin("bad_json")), Contains("parameters_json is not JSON"));
  LoadPlugin(SEATBENCH_EXAMPLE_PLUGIN);
  CHECK_THROWS_WITH(LoadPlugin(TestPlugin("duplicate")),
                    Contains("'plugin_linear_damper' is already registered (plugin ") &&
                        Contains("linear_damper_plugin.so"));
  // nothing of a refused plug-in was registered
  CHECK_THROWS(controllers::FindController("checked_gain"));
}

TEST_CASE("a plug-in that rejects its parameters or fails a step stops the run with its message", "[plugin]") {
  controllers::LoadPlugin(TestPlugin("checks"));
  const auto& entry = controllers::FindController("checked_gain");
  const plant::PlantParams model;
  CHECK_THROWS_WITH(entry.make(model, Json{{"gain_n_s_per_m", 6000.0}}, "$.controllers.checked_gain"),
                    Contains("$.controllers.checked_gain") && Contains("the plug-in rejected the parameters") &&
                        Contains("above this law's 5000"));
  Config c = ShortRuns();
  c.controller_params["checked_gain"] = Json{{"fail_at_s", 0.5}};
  MatrixSpec m;
  m.scenarios = {"hil_sine"};
  m.layers = {controllers::ActuationLayer::kMr};
  m.controllers = {"checked_gain"};
  m.passive_reference = false;
  CHECK_THROWS_WITH(RunMatrix(c, m), Contains("controller 'checked_gain' failed at t = 0.5 s") &&
                                         Contains("step returned 7: asked to fail at 0.5 s"));
  // a NaN force with a success status is the law's failure too, not a law at 0 V (nor a
  // divergence of the plant), on the batched path as on the single run
  c.controller_params["checked_gain"] = Json{{"nan_at_s", 0.25}};
  CHECK_THROWS_WITH(RunMatrix(c, m), Contains("controller 'checked_gain' failed at t = 0.25 s") &&
                                         Contains("its step returned the force nan N"));
  m.repetitions = 3;
  m.scenarios = {"paper_road"};
  CHECK_THROWS_WITH(RunMatrix(c, m), Contains("controller 'checked_gain' failed at t = 0.25 s") &&
                                         Contains("its step returned the force nan N"));
}

TEST_CASE("run, list and tune take --plugin, and bad plug-ins exit 2 naming the problem", "[plugin][cli]") {
  const auto dir = testing::Scratch("plugin");
  const std::string plugin = std::string("--plugin ") + SEATBENCH_EXAMPLE_PLUGIN;
  const auto list = RunCli("list controllers " + plugin);
  CHECK(list.exit_code == 0);
  CHECK_THAT(list.output, Contains("plugin_linear_damper") && Contains("linear_damper_plugin.so"));

  // the same job with --jobs 1 and 2: the same runs.csv
  const std::string job = "run " + plugin + " --controllers passive --add-controllers plugin_linear_damper,linear_damper --scenarios hil_sine,paper_road --repetitions 1 --duration 2.5";
  const auto one = RunCli(job + " --jobs 1 --out " + (dir / "one").string());
  REQUIRE(one.exit_code == 0);
  const auto two = RunCli(job + " --jobs 2 --out " + (dir / "two").string());
  REQUIRE(two.exit_code == 0);
  const auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CHECK(read(dir / "one" / "metrics.csv") == read(dir / "two" / "metrics.csv"));
  CHECK_THAT(read(dir / "one" / "metrics.csv"), Contains("plugin_linear_damper"));

  const auto tune = RunCli("tune " + plugin + " --controllers plugin_linear_damper --scenarios hil_sine --duration 2 "
                           "--budget 4 --swarm 2 --training-seeds 1 --holdout-seeds 2 --out " + (dir / "tune").string());
  CHECK(tune.exit_code == 0);
  CHECK_THAT(tune.output, Contains("plugin_linear_damper"));

  const auto missing = RunCli("run --plugin /no/such.so --out " + (dir / "missing").string());
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Contains("/no/such.so") && Contains("no such file"));
  CHECK_FALSE(std::filesystem::exists(dir / "missing"));
  const auto abi = RunCli("reproduce --plugin " + TestPlugin("abi") + " --out " + (dir / "abi").string());
  CHECK(abi.exit_code == 2);
  CHECK_THAT(abi.output, Contains("ABI version 99"));
  const auto robust = RunCli("robust --plugin " + TestPlugin("no_symbol") + " --out " + (dir / "robust").string());
  CHECK(robust.exit_code == 2);
  CHECK_THAT(robust.output, Contains("does not export"));

  const std::string checks = "--plugin " + TestPlugin("checks");
  const auto rejected = RunCli("run " + checks + " --controllers passive --add-controllers checked_gain --scenarios hil_sine --duration 2 --params " +
                               testing::WriteFile(dir / "p.json", R"({"controllers": {"checked_gain": {"gain_n_s_per_m": 9000}}})") +
                               " --out " + (dir / "rejected").string());
  CHECK(rejected.exit_code == 2);
  CHECK_THAT(rejected.output, Contains("above this law's 5000"));
  CHECK_FALSE(std::filesystem::exists(dir / "rejected"));
  const auto failed = RunCli("run " + checks + " --controllers passive --add-controllers checked_gain --scenarios hil_sine --duration 2 --params " +
                             testing::WriteFile(dir / "f.json", R"({"controllers": {"checked_gain": {"fail_at_s": 0.25}}})") +
                             " --out " + (dir / "failed").string());
  CHECK(failed.exit_code == 2);
  CHECK_THAT(failed.output, Contains("controller 'checked_gain' failed at t = 0.25 s") && Contains("asked to fail"));
  // the run that completed before it (passive) stays, in a folder --resume can finish
  CHECK_THAT(failed.output, Contains("keeps the 1 of 2 runs") && Contains("--resume " + (dir / "failed").string()));
  CHECK_FALSE(LoadResultsFile((dir / "failed" / "summary.json").string()).complete);
  CHECK(ReadJournal((dir / "failed").string()).runs.size() == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a plug-in that crashes under --isolate fails its run, named, and the job goes on, the others bitwise", "[plugin][cli][isolate]") {
  const std::filesystem::path dir = testing::Scratch("plugin_isolate");
  const std::string checks = "--plugin " + TestPlugin("checks");
  // one thread under AddressSanitizer: clang 14's does not hold its allocator's locks across a
  // fork, so a child forked while another thread is inside malloc can wait for ever (seen once in
  // ~20 sanitizer runs of this test; glibc's malloc, in every other build, is fork-safe)
  const std::string job = "run " + checks + " --controllers passive,smc --scenarios hil_sine,paper_road --repetitions 1 "
                          "--duration 2 --jobs " + std::string(testing::kSanitized ? "1" : "2") + " --out ";
  REQUIRE(RunCli(job + (dir / "plain").string()).exit_code == 0);
  const auto summary = [&](const std::string& name) {
    return Json::parse(ReadTextFile((dir / name / "summary.json").string()));
  };
  const Json plain = summary("plain");
  for (const char* fault : {"crash_at_s", "abort_at_s"}) {
    DYNAMIC_SECTION(fault) {
      const std::string params =
          testing::WriteFile(dir / (std::string(fault) + ".json"),
                             std::string(R"({"controllers": {"checked_gain": {")") + fault + R"(": 0.25}}})");
      const std::string out = std::string("isolated_") + fault;
      const auto isolated =
          RunCli(job + (dir / out).string() + " --add-controllers checked_gain --isolate --params " + params);
      INFO(isolated.output);
      CHECK(isolated.exit_code == 1);  // a failed run
      CHECK_THAT(isolated.output, Contains("crashed") && Contains("'checked_gain'"));
      const Json j = summary(out);
      CHECK(j.at("complete") == true);
      std::size_t crashed = 0, same = 0;
      for (const Json& run : j.at("runs")) {
        if (run.at("controller") == "checked_gain") {
          ++crashed;
          CHECK(run.at("status") == "diverged");
          const std::string message = run.at("message");
          CHECK_THAT(message, Contains("crashed: the process of controller 'checked_gain' (isolated)"));
          // the law's own signal; in the sanitizer build, the sanitizer reports the crash and ends the
          // process its way (abort_on_error: SIGABRT, else an exit status)
          if (testing::kSanitized) {
            CHECK_THAT(message, Contains("was killed by signal") || Contains("exited with status"));
          } else {
            CHECK_THAT(message, Contains(std::string(fault) == "crash_at_s" ? "signal 11" : "signal 6"));
          }
          continue;
        }
        for (const Json& other : plain.at("runs")) {
          if (other.at("controller") == run.at("controller") && other.at("scenario") == run.at("scenario")) {
            CHECK(other.at("metrics") == run.at("metrics"));
            ++same;
          }
        }
      }
      CHECK(crashed == 2);
      CHECK(same == 4);
    }
  }
  // isolated or not, a law's run is the same run
  REQUIRE(RunCli(job + (dir / "all").string() + " --isolate-all").exit_code == 0);
  const Json all = summary("all");
  REQUIRE(all.at("runs").size() == plain.at("runs").size());
  for (std::size_t i = 0; i < all.at("runs").size(); ++i) {
    CHECK(all.at("runs")[i].at("metrics") == plain.at("runs")[i].at("metrics"));
  }
}

}  // namespace
}  // namespace seatbench::bench
