// seatbench identify --points: the published seat rig's points (examples/damper) fitted into a
// damper.json that `seatbench run --params` accepts; every bad point file exits 2 naming the
// row and writes nothing. And identify's residual figures: their data files and columns, with
// gnuplot and without.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "tests/bench/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile, ReadFile (cli_runner.hpp)

const std::string kSeatPoints = std::string(SEATBENCH_TEST_DATA_DIR) + "/../../examples/damper/feng2025_seat_points.csv";

// the first line of a file
std::string Header(const fs::path& path) {
  const std::string text = ReadFile(path);
  return text.substr(0, text.find('\n'));
}

TEST_CASE("identify --points fits the published seat damper and run uses it", "[cli][identify][points]") {
  const fs::path dir = Scratch("points");
  const fs::path out = dir / "out";
  const CliResult id = RunCli("identify --points " + kSeatPoints + " --out " + out.string());
  INFO(id.output);
  REQUIRE(id.exit_code == 0);
  CHECK_THAT(id.output, Contains("Regularised toward the prior") && Contains("f_y(2 A)") &&
                            Contains("| 1151.91 |") && Contains("command_a"));
  for (const char* f : {"report.md", "points.json", "points.csv", "damper.json"}) CHECK(fs::exists(out / f));
  CHECK(Header(out / "points.csv") ==
        "line,amplitude_m,frequency_hz,peak_velocity_m_per_s,command_a,peak_force_published_n,peak_force_prior_n,"
        "peak_force_model_n,error_pct");
  CHECK_THAT(ReadFile(out / "damper.json"), Contains("\"damper\"") && Contains("\"phi_max_v\": 2.0"));
  // the model's curve at each command: 16 velocities at 0 A and at 2 A
  CHECK(Header(out / "points_curves.csv") == "command_a,frequency_hz,peak_velocity_m_per_s,peak_force_model_n");
  const std::string curves = ReadFile(out / "points_curves.csv");
  CHECK(std::count(curves.begin(), curves.end(), '\n') == 1 + 2 * 16);
  // without gnuplot the same folder but the figure
  const CliResult plain = RunCli("identify --points " + kSeatPoints + " --out " + (dir / "plain").string(), 600,
                                 "SEATBENCH_GNUPLOT=/nonexistent/gnuplot");
  CHECK(plain.exit_code == 0);
  CHECK_THAT(plain.output, Contains("no points figure"));
  CHECK(fs::exists(dir / "plain" / "points_curves.csv"));
  CHECK_FALSE(fs::exists(dir / "plain" / "points.png"));
  const CliResult run = RunCli("run --params " + (out / "damper.json").string() +
                               " --controllers passive --scenarios hil_sine --duration 1.5 --out " +
                               (dir / "run").string());
  INFO(run.output);
  CHECK(run.exit_code == 0);

  // the same two points refused when the fit must be determined; the CLI names the option
  const CliResult refused =
      RunCli("identify --points " + kSeatPoints + " --underdetermined refuse --out " + (dir / "refused").string());
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("determine 2 of the 7") && Contains("--underdetermined prior"));
  CHECK_FALSE(fs::exists(dir / "refused"));
}

TEST_CASE("identify --points: a bad point file exits 2 naming the row and writes nothing",
          "[cli][identify][points][bad-input]") {
  const fs::path dir = Scratch("points_bad");
  const std::string out = (dir / "out").string();
  const std::string header = "amplitude_m,frequency_hz,command_v,peak_force_n\n";
  struct Case {
    const char* name;
    std::string text;
    std::string says;
  };
  const Case cases[] = {
      {"missing", "amplitude_m,command_v,peak_force_n\n0.01,0,100\n0.01,1,300\n", "no column 'frequency_hz'"},
      {"negative", header + "0.01,2,0,100\n-0.01,2,1,300\n", "line 3: column 'amplitude_m'"},
      {"unit", "amplitude_m,frequency_hz,command,peak_force_n\n0.01,2,0,100\n0.01,2,1,300\n",
       "line 1: column 'command' does not name its unit"},
      {"one", header + "0.01,2,0,100\n", "at least 2"},
      {"text", header + "0.01,2,0,100\n0.01,2,1,lots\n", "line 3: column 'peak_force_n': 'lots' is not a finite number"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const CliResult r = RunCli("identify --points " + WriteFile(dir / (std::string(c.name) + ".csv"), c.text) +
                               " --out " + out);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(c.says));
    CHECK_FALSE(fs::exists(out));
  }
  const CliResult both = RunCli("identify " + kSeatPoints + " --points " + kSeatPoints + " --out " + out);
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.output, Contains("--points replaces the rig files"));
  const CliResult rig_option = RunCli("identify --points " + kSeatPoints + " --holdout-fraction 0.3 --out " + out);
  CHECK(rig_option.exit_code == 2);
  CHECK_THAT(rig_option.output, Contains("--holdout-fraction reads rig time series"));
  CHECK_FALSE(fs::exists(out));
  const CliResult none = RunCli("identify --out " + out);
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.output, Contains("give rig CSV files or --points FILE"));
}

TEST_CASE("identify writes its residual figures' data, with gnuplot and without", "[cli][identify][residuals]") {
  const fs::path dir = Scratch("residuals");
  const std::string file = (dir / "rig.csv").string();
  const CliResult synth = RunCli(
      "damper synth --model tanh --excitation random --amplitude 0.005 --band 0.5,10 --duration 2 "
      "--voltage-random 0,2.5 --step 0.2 --force-noise 0.02 --seed 5 --out " + file);
  INFO(synth.output);
  REQUIRE(synth.exit_code == 0);
  for (const bool gnuplot : {true, false}) {
    INFO("gnuplot " << gnuplot);
    const fs::path out = dir / (gnuplot ? "with" : "without");
    const CliResult id = RunCli("identify " + file + " --holdout-fraction 0.25 --swarm 10 --iterations 10 --out " +
                                    out.string(),
                                600, gnuplot ? "" : "SEATBENCH_GNUPLOT=/nonexistent/gnuplot");
    INFO(id.output);
    REQUIRE(id.exit_code == 0);
    CHECK_THAT(ReadFile(out / "report.md"), Contains("## Residuals of tanh"));
    CHECK(Header(out / "residuals/loops_by_command.csv") ==
          "level,command_v,velocity_m_per_s,force_measured_n,force_model_n,residual_n");
    CHECK(Header(out / "residuals/psd.csv") == "frequency_hz,residual_psd_n2_per_hz,measured_psd_n2_per_hz");
    CHECK(Header(out / "residuals/vs_velocity.csv") == "velocity_m_per_s,samples,residual_mean_n,residual_rms_n");
    CHECK(Header(out / "residuals/vs_command.csv") == "command_v,samples,residual_mean_n,residual_rms_n");
    // three command levels, each with samples; a spectrum with rows
    const std::string loops = ReadFile(out / "residuals/loops_by_command.csv");
    for (const char* level : {"\n1,", "\n2,", "\n3,"}) CHECK_THAT(loops, Contains(level));
    CHECK(ReadFile(out / "residuals/psd.csv").size() > 200);
    if (!gnuplot) {
      CHECK_FALSE(fs::exists(out / "residuals.png"));
      CHECK_THAT(id.output, Contains("no residual figure"));
    }
  }
}

}  // namespace
