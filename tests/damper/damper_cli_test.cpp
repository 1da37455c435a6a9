// seatbench damper synth and seatbench identify: synthetic rig files in, a report and a
// damper parameter file out that `seatbench run --params` accepts; bad input exits 2 with a
// message naming the line or the option.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

std::string Slurp(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// `run --params` with identify's damper.json (checked), then `damper synth --model-params`
// with it (returned)
CliResult RunWithIdentified(const fs::path& out, const fs::path& dir) {
  const CliResult run = RunCli("run --params " + (out / "damper.json").string() +
                               " --controllers passive --scenarios hil_sine --duration 1.5 --out " +
                               (dir / "run").string());
  INFO(run.output);
  CHECK(run.exit_code == 0);
  return RunCli("damper synth --model-params " + (out / "damper.json").string() + " --duration 0.1 --out " +
                (dir / "again.csv").string());
}

TEST_CASE("damper synth, identify, and run with the identified damper", "[cli][identify]") {
  const fs::path dir = Scratch("identify");
  std::string files;
  int seed = 1;
  for (const char* phi : {"0", "1.25", "2.5"}) {
    const std::string file = (dir / (std::string("rig_") + phi + ".csv")).string();
    const CliResult synth = RunCli(
        "damper synth --model tanh --excitation random --amplitude 0.005 --band 0.5,10 "
        "--duration 1.5 --voltage " + std::string(phi) + " --force-noise 0.01 --seed " +
        std::to_string(seed++) + " --out " + file);
    INFO(synth.output);
    REQUIRE(synth.exit_code == 0);
    files += " " + file;
  }
  const fs::path out = dir / "out";
  const CliResult id = RunCli("identify" + files + " --holdout-fraction 0.25 --swarm 20 --iterations 60 --out " +
                              out.string());
  INFO(id.output);
  REQUIRE(id.exit_code == 0);
  CHECK_THAT(id.output, Contains("Table 1 coefficients") && Contains("Savitzky-Golay, window 21") &&
                            Contains("held_out"));
  for (const char* f : {"report.md", "identify.json", "damper.json", "loops/rig_1.25.csv",
                        "loops/rig_1.25_held_out.csv"}) {
    CHECK(fs::exists(out / f));
  }
  CHECK_THAT(Slurp(out / "loops/rig_0.csv").substr(0, 200),
             Contains("velocity_m_per_s") && Contains("force_measured_n") && Contains("force_tanh_n"));
  CHECK_THAT(Slurp(out / "damper.json"), Contains("\"damper\"") && Contains("kd0_n_per_m"));

  // the identified damper also drives synth
  CHECK(RunWithIdentified(out, dir).exit_code == 0);
}

TEST_CASE("identify --model all ranks the models and writes the best as the plant damper",
          "[cli][identify][ranking]") {
  const fs::path dir = Scratch("identify_all");
  const std::string file = (dir / "rig_bw.csv").string();
  const CliResult synth = RunCli(
      "damper synth --model bouc_wen --excitation random --amplitude 0.005 --band 0.5,10 "
      "--duration 2 --voltage-random 0,2.5 --step 0.1 --force-noise 0.01 --seed 3 --out " + file);
  INFO(synth.output);
  REQUIRE(synth.exit_code == 0);
  const fs::path out = dir / "out";
  const CliResult id = RunCli("identify " + file +
                              " --model all --holdout-fraction 0.3 --swarm 16 --iterations 25 --bouc-wen-iterations 25 --jobs 2 --out " +
                              out.string());
  INFO(id.output);
  REQUIRE(id.exit_code == 0);
  CHECK_THAT(id.output, Contains("Models, best first (by held-out NRMSE)") && Contains("| **bouc_wen") &&
                            Contains("## bingham") && Contains("## tanh"));
  const std::string damper = Slurp(out / "damper.json");
  CHECK_THAT(damper, Contains("\"plant_damper\"") && Contains("\"bouc_wen\"") && Contains("eta_per_s"));
  CHECK_THAT(Slurp(out / "loops/rig_bw_held_out.csv").substr(0, 200),
             Contains("force_tanh_n") && Contains("force_bouc_wen_n") && Contains("force_bingham_n"));

  const CliResult again = RunWithIdentified(out, dir);
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.output, Contains("choose the model 'bouc_wen'"));
}

TEST_CASE("identify: bad input exits 2 naming the line or the option", "[cli][identify][bad-input]") {
  const fs::path dir = Scratch("identify_bad");
  const std::string bad = WriteFile(dir / "bad.csv",
                                    "time_s,displacement_m,force_n,voltage_v\n"
                                    "0,0,1,0\n"
                                    "0.001,0.001,oops,0\n");
  const std::string out = (dir / "out").string();
  CliResult r = RunCli("identify " + bad + " --out " + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("line 3") && Contains("force_n") && Contains("--skip-bad-rows"));
  r = RunCli("identify " + bad + " --disp-unit inch --out " + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown displacement unit 'inch'") && Contains("m, cm, mm"));
  r = RunCli("identify " + bad + " --force-col load --out " + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("no column 'load'"));
  r = RunCli("identify " + bad + " --bound kd=0:1 --out " + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown parameter 'kd'"));
  CHECK_FALSE(fs::exists(out));
  r = RunCli("damper synth --model magic --duration 0.1");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("magic"));
}

}  // namespace
