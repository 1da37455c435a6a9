// Rig CSV import (columns, units, bad rows) and the Savitzky–Golay differentiator.
#include "damper/rig_data.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "damper/rig_synth.hpp"
#include "damper/savitzky_golay.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::damper {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

std::string WriteTemp(const std::string& name, const std::string& text) {
  // per process: another build's CTest may run the same test at the same time
  const fs::path dir =
      fs::temp_directory_path() / ("seatbench_rig_data_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kFourRows =
    "time_s,displacement_m,force_n,voltage_v\n"
    "0.000,0.001,10,1.0\n"
    "0.001,0.002,20,1.0\n"
    "0.002,0.003,30,1.0\n"
    "0.003,0.004,40,1.0\n";

RigCsvOptions WithColumns() {
  RigCsvOptions o;
  o.vel_col = std::string{"v"};
  o.acc_col = std::string{"a"};
  return o;
}

TEST_CASE("a bad row is an error naming its line, or is skipped and counted", "[damper][rig_csv]") {
  const std::string path = WriteTemp("bad_row.csv",
                                     "# rig test, 1 V\n"
                                     "time_s,displacement_m,force_n,voltage_v\n"
                                     "0.000,0.001,10,1.0\n"
                                     "0.0005,0.002,abc,1.0\n"
                                     "0.001,0.003,30,1.0\n"
                                     "\n"
                                     "0.0015,0.004,,1.0\n"
                                     "0.0017,0.005,50\n"
                                     "0.002,0.006,60,1.0\n"
                                     "0.002,0.007,70,1.0\n"
                                     "0.003,0.008,80,1.0\n"
                                     "0.004,0.009,90,1.0\n"
                                     "0.005,0.010,100,1.0\n"
                                     "0.006,0.011,110,1.0\n");
  RigCsvOptions o;
  o.savitzky_golay.window = 5;
  o.savitzky_golay.order = 2;
  SECTION("strict: the first bad line") {
    CHECK_THROWS_WITH(ReadRigCsv(path, o),
                      Contains("line 4") && Contains("column 'force_n'") && Contains("'abc'"));
  }
  SECTION("skip: every bad kind counted with its line") {
    o.skip_bad_rows = true;
    const RigSeries s = ReadRigCsv(path, o);
    CHECK(s.report.skipped_rows == 4);
    CHECK(s.report.skipped_lines == std::vector<std::size_t>{4, 7, 8, 10});
    CHECK(s.report.rows_read == 8);  // kept by the CSV reader; line 10 fails the time order
    CHECK(s.size() == 3);            // seven uniform rows less the window's edges
  }
  SECTION("missing fields and time order name their lines too") {
    std::string text = kFourRows;
    text += "0.004,0.005\n";
    const std::string short_row = WriteTemp("short_row.csv", text);
    CHECK_THROWS_WITH(ReadRigCsv(short_row, o), Contains("line 6") && Contains("found 2"));
    text = kFourRows;
    text += "0.002,0.005,1,1\n";
    const std::string back = WriteTemp("time_back.csv", text);
    CHECK_THROWS_WITH(ReadRigCsv(back, o), Contains("line 6") && Contains("does not increase") &&
                                               Contains("line 5"));
  }
}

TEST_CASE("a wrong unit option is a clear error", "[damper][rig_csv]") {
  CHECK_THROWS_WITH(ParseLengthUnit("inch"),
                    Contains("unknown displacement unit 'inch'") && Contains("m, cm, mm"));
  CHECK_THROWS_WITH(ParseForceUnit("lbf"), Contains("unknown force unit 'lbf'") && Contains("N, kN"));
  CHECK_THROWS_WITH(ParseTimeUnit("min"), Contains("unknown time unit 'min'") && Contains("s, ms"));
  CHECK(ParseLengthUnit("mm") == LengthUnit::kMm);
  CHECK(ParseForceUnit("kN") == ForceUnit::kKn);
}

TEST_CASE("columns are mapped by name and units converted to SI", "[damper][rig_csv]") {
  const std::string path = WriteTemp("units.csv",
                                     "\xEF\xBB\xBF\"t\", \"stroke\" ,F,u,v,a\n"
                                     "0,1.5,-0.2,2.0,10,100\n"
                                     "10,2.5,0.3,2.0,20,200\n"
                                     "20,3.5,0.4,2.0,30,300\n");
  RigCsvOptions o = WithColumns();
  o.time_col = std::string{"t"};
  o.disp_col = std::string{"stroke"};
  o.force_col = std::string{"F"};
  o.voltage_col = std::string{"u"};
  o.time_unit = TimeUnit::kMs;
  o.length_unit = LengthUnit::kMm;
  o.force_unit = ForceUnit::kKn;
  const RigSeries s = ReadRigCsv(path, o);
  REQUIRE(s.size() == 3);
  CHECK_THAT(s.t_s[1], WithinRel(0.010, 1e-15));
  CHECK_THAT(s.x_m[0], WithinRel(1.5e-3, 1e-15));
  CHECK_THAT(s.force_n[0], WithinRel(-200.0, 1e-15));
  CHECK_THAT(s.xd_m_per_s[2], WithinRel(0.030, 1e-15));
  CHECK_THAT(s.xdd_m_per_s2[1], WithinRel(0.200, 1e-15));
  CHECK(s.phi_v[2] == 2.0);
  CHECK(s.report.velocity_source == "column 'v'");
  CHECK(s.report.sg_window == 0);
  CHECK_THAT(s.report.sample_rate_hz, WithinRel(100.0, 1e-12));
  CHECK(s.report.constant_voltage);

  SECTION("a missing column lists the header") {
    o.force_col = std::string{"force"};
    CHECK_THROWS_WITH(ReadRigCsv(path, o), Contains("no column 'force'") && Contains("'stroke'"));
  }
  SECTION("without a voltage column a constant voltage is required") {
    o.voltage_col = std::string{"voltage_v"};
    CHECK_THROWS_WITH(ReadRigCsv(path, o), Contains("no column 'voltage_v'"));
    o.constant_voltage_v = 1.25;
    CHECK(ReadRigCsv(path, o).phi_v.front() == 1.25);
  }
  SECTION("a named velocity column must exist") {
    o.vel_col = std::string{"velocity"};
    CHECK_THROWS_WITH(ReadRigCsv(path, o), Contains("no column 'velocity'"));
  }
}

TEST_CASE("Savitzky-Golay weights differentiate polynomials of the order exactly",
          "[damper][savitzky_golay]") {
  const double dt = 0.002;
  const int window = 11, order = 4;
  // x(t) = 1 + 2t − 3t² + 4t³ − 5t⁴ around t0 = 0.3
  const auto x = [](double t) { return 1 + 2 * t - 3 * t * t + 4 * t * t * t - 5 * t * t * t * t; };
  const double t0 = 0.3;
  const double xd = 2 - 6 * t0 + 12 * t0 * t0 - 20 * t0 * t0 * t0;
  const double xdd = -6 + 24 * t0 - 60 * t0 * t0;
  Eigen::VectorXd samples(window);
  for (int k = 0; k < window; ++k) samples[k] = x(t0 + (k - 5) * dt);
  CHECK_THAT(SavitzkyGolayWeights(window, order, 0, dt).dot(samples), WithinAbs(x(t0), 1e-12));
  CHECK_THAT(SavitzkyGolayWeights(window, order, 1, dt).dot(samples), WithinAbs(xd, 1e-9));
  CHECK_THAT(SavitzkyGolayWeights(window, order, 2, dt).dot(samples), WithinAbs(xdd, 1e-6));
}

TEST_CASE("the Savitzky-Golay accurate band is where a sine's derivatives are within 1 %",
          "[damper][savitzky_golay]") {
  const double dt = 1e-3;
  const int window = 21, order = 4;
  const Eigen::VectorXd w2 = SavitzkyGolayWeights(window, order, 2, dt);
  const double band = SavitzkyGolayAccurateBandHz(w2, 2, dt);
  REQUIRE(band > 5.0);
  REQUIRE(band < 500.0);
  auto gain = [&](double f) {
    const double omega = 2 * std::numbers::pi * f;
    std::vector<double> x(401);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(omega * static_cast<double>(i) * dt);
    const SmoothedKinematics k = SavitzkyGolayKinematics(x, dt, window, order);
    double peak = 0.0;
    for (const double a : k.xdd) peak = std::max(peak, std::abs(a));
    return peak / (omega * omega);
  };
  CHECK_THAT(gain(0.9 * band), WithinAbs(1.0, 0.0101));
  CHECK(std::abs(gain(1.5 * band) - 1.0) > 0.01);
  SavitzkyGolayOptions o;
  CHECK(o.ResolveWindow(1e-3) == 21);
  CHECK(o.ResolveWindow(2e-4) == 101);
  CHECK(o.ResolveWindow(0.01) == 7);  // the least for order 4
  // densely sampled data: 2e10 samples overflowed an int, 2e7 ran for minutes
  CHECK(o.ResolveWindow(1e-5) == SavitzkyGolayOptions::kMaxWindow);
  CHECK_THROWS_WITH(o.ResolveWindow(1e-12), Contains("2e+10 samples") && Contains("2001"));
  CHECK_THROWS_WITH(o.ResolveWindow(1e-9), Contains("2e+07 samples"));
  o.window = 8;
  CHECK_THROWS_WITH(o.ResolveWindow(1e-3), Contains("odd"));
  o.window = SavitzkyGolayOptions::kMaxWindow + 2;
  CHECK_THROWS_WITH(o.ResolveWindow(1e-3), Contains("at most 2001"));
}

TEST_CASE("derived derivatives: edges dropped, a gap starts a new segment", "[damper][rig_csv]") {
  std::string text = "time_s,displacement_m,force_n,voltage_v\n";
  const double dt = 1e-3;
  for (int i = 0; i < 200; ++i) {
    if (i >= 100 && i < 103) continue;  // a gap of three samples
    const double t = i * dt;
    char row[96];
    std::snprintf(row, sizeof row, "%.17g,%.17g,0,0.5\n", t,
                  0.01 * std::sin(2 * std::numbers::pi * 2 * t));
    text += row;
  }
  RigCsvOptions o;
  o.savitzky_golay.window = 11;
  const RigSeries s = ReadRigCsv(WriteTemp("gap.csv", text), o);
  CHECK(s.report.segments == 2);
  CHECK(s.report.dropped_samples == 20);
  CHECK(s.size() == 197 - 20);
  CHECK(s.report.velocity_source == "savitzky_golay");
  CHECK(s.report.sg_window == 11);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double omega = 2 * std::numbers::pi * 2;
    CHECK_THAT(s.xd_m_per_s[i], WithinAbs(0.01 * omega * std::cos(omega * s.t_s[i]), 2e-5));
  }
  CHECK_THAT(s.report.time_step_min_s, WithinRel(dt, 1e-9));  // the gap is not a step
  CHECK_THAT(s.report.time_step_max_s, WithinRel(dt, 1e-9));
  CHECK(s.report.time_jitter_max_s < 1e-12);
  SECTION("a non-uniform stretch is refused") {
    for (int i = 1; i <= 20; ++i) {
      text += std::to_string(0.199 + 1.4e-3 * i) + ",0,0,0.5\n";  // steps of 1.4 ms, no gap
    }
    CHECK_THROWS_WITH(ReadRigCsv(WriteTemp("jitter.csv", text), o),
                      Contains("uniform grid") && Contains("line"));
  }
}

// a 2 Hz sine stroke of 10 mm at the times t, with its exact velocity and acceleration, a force
// of ±1 kN in phase with the stroke and 1 V; sample i is on file line i + 2 of RigCsvText
RigSeries SineStroke(const std::vector<double>& t) {
  const double omega = 2 * std::numbers::pi * 2;
  RigSeries s;
  for (const double ti : t) {
    s.t_s.push_back(ti);
    s.x_m.push_back(0.01 * std::sin(omega * ti));
    s.xd_m_per_s.push_back(0.01 * omega * std::cos(omega * ti));
    s.xdd_m_per_s2.push_back(-0.01 * omega * omega * std::sin(omega * ti));
    s.force_n.push_back(1000 * std::sin(omega * ti));
    s.phi_v.push_back(1.0);
  }
  return s;
}

std::vector<double> UniformTimes(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

// the series through its CSV text (with velocity and acceleration columns when with_derivatives)
RigSeries ReadBack(const RigSeries& s, bool with_derivatives, const RigCsvOptions& o = {}) {
  std::istringstream in(RigCsvText(s, with_derivatives));
  return ReadRigCsv(in, "crafted.csv", o);
}

TEST_CASE("rounded rig time stamps: rate from the duration, jitter reported, derivatives on the grid",
          "[damper][rig_csv]") {
  // 3004.8 Hz written to 0.1 ms, as the NEES rig file is: the steps read 0.3 or 0.4 ms, and
  // their median would say 3333 Hz
  const double rate = 3004.8;
  const std::size_t n = 1500;
  const RigSeries exact = SineStroke(UniformTimes(n, 1.0 / rate));
  RigSeries rounded = exact;
  for (double& t : rounded.t_s) t = std::round(t * 1e4) / 1e4;
  const RigSeries s = ReadBack(rounded, false);
  CHECK_THAT(s.report.sample_rate_hz, WithinRel(rate, 1e-3));
  CHECK_THAT(s.report.time_step_min_s, WithinAbs(3e-4, 1e-12));
  CHECK_THAT(s.report.time_step_max_s, WithinAbs(4e-4, 1e-12));
  CHECK(s.report.time_jitter_max_s > 0.0);
  // each stamp is within 0.05 ms of the true grid, and the grid, from two rounded end stamps,
  // within 0.05 ms of the true one
  CHECK(s.report.time_jitter_max_s <= 1e-4 + 1e-12);
  CHECK(s.report.velocity_source == "savitzky_golay");
  CHECK(s.report.segments == 1);
  REQUIRE(s.size() == n - static_cast<std::size_t>(s.report.sg_window - 1));
  // the derivatives are those at the true sample times
  for (std::size_t j = 0; j < s.size(); ++j) {
    const std::size_t i = s.line[j] - 2;
    CHECK_THAT(s.xd_m_per_s[j], WithinAbs(exact.xd_m_per_s[i], 1e-4));
  }
}

TEST_CASE("a rig clock that changes rate is refused for Savitzky-Golay, naming the line",
          "[damper][rig_csv]") {
  // 100 samples 1 ms apart, then 100 at 1.3 ms (no step is a gap): the segment's grid step is
  // 229 ms / 199 = 1.1508 ms, and sample 4 (line 6, t = 4 ms) is 0.52 steps off it
  std::vector<double> t = UniformTimes(100, 1e-3);
  for (int i = 1; i <= 100; ++i) t.push_back(0.099 + 1.3e-3 * i);
  const RigSeries s = SineStroke(t);
  CHECK_THROWS_WITH(ReadBack(s, false), Contains("crafted.csv: line 6:") &&
                                           Contains("off the uniform grid") &&
                                           Contains("step 0.00115") && Contains("resample"));
  // velocity and acceleration columns need no uniform sampling; the jitter is reported
  const RigSeries columns = ReadBack(s, true);
  CHECK(columns.size() == 200);
  CHECK_THAT(columns.report.sample_rate_hz, WithinRel(199 / 0.229, 1e-9));
  CHECK(columns.report.time_jitter_max_s > 0.5 / columns.report.sample_rate_hz);
  CHECK_THAT(columns.report.time_step_max_s, WithinRel(1.3e-3, 1e-6));
}

TEST_CASE("a rig command spike is above the 99.9th percentile, and negative command is counted",
          "[damper][rig_csv]") {
  RigSeries s = SineStroke(UniformTimes(2000, 1e-3));
  for (double& u : s.phi_v) u = 2.255;
  s.phi_v[1000] = 2.69;  // one sample
  for (std::size_t i = 10; i < 15; ++i) s.phi_v[i] = -0.43;
  const RigSeries r = ReadBack(s, true);
  CHECK(r.report.voltage_max_v == 2.69);
  CHECK(r.report.voltage_min_v == -0.43);
  CHECK_THAT(r.report.voltage_p999_v, WithinAbs(2.255, 1e-12));
  CHECK(r.report.negative_voltage_samples == 5);
  // the held command (1994 samples at 2.255 V) is not a held channel
  CHECK(r.report.clipped_runs.empty());

  RigSeries a, b;
  a.phi_v = {2.0, 1.0};
  b.phi_v = {4.0, 3.0};
  CHECK(CommandPercentile({&a, &b}, 0.0) == 1.0);
  CHECK(CommandPercentile({&a, &b}, 0.5) == 2.5);  // linear between 2 and 3
  CHECK(CommandPercentile({&a, &b}, 1.0) == 4.0);
  CHECK(CommandPercentile(b, 0.25) == 3.25);
  CHECK_THROWS_WITH(CommandPercentile(a, 1.5), Contains("fraction = 1.5"));
  CHECK_THROWS_WITH(CommandPercentile(RigSeries{}, 0.5), Contains("no command samples"));
}

TEST_CASE("a clipped force and acceleration tail of a rig file are found, and excluded on request",
          "[damper][rig_csv]") {
  RigSeries s = SineStroke(UniformTimes(600, 1e-3));
  for (std::size_t i = 500; i < 600; ++i) s.force_n[i] = 4545.45;  // the force's maximum
  for (std::size_t i = 450; i < 600; ++i) s.xdd_m_per_s2[i] = -2.0;  // the acceleration's minimum
  RigCsvOptions o;
  const RigSeries all = ReadBack(s, true, o);
  CHECK(all.size() == 600);
  REQUIRE(all.report.clipped_runs.size() == 2);
  const ClippedRun& force = all.report.clipped_runs[0];
  CHECK(force.channel == "force");
  CHECK(force.clipped);
  CHECK(force.value == 4545.45);
  CHECK(force.samples == 100);
  CHECK(force.first_index == 500);
  CHECK(force.first_line == 502);
  CHECK(force.last_line == 601);
  const ClippedRun& acc = all.report.clipped_runs[1];
  CHECK(acc.channel == "acceleration");
  CHECK(acc.clipped);
  CHECK(acc.samples == 150);
  CHECK(acc.first_line == 452);
  CHECK(all.report.excluded_clipped_samples == 0);

  o.exclude_clipped = true;
  const RigSeries kept = ReadBack(s, true, o);
  CHECK(kept.report.excluded_clipped_samples == 150);  // the union of the two runs
  CHECK(kept.report.dropped_samples == 0);
  CHECK(kept.report.segments == 1);
  REQUIRE(kept.size() == 450);
  CHECK(kept.line.back() == 451);
  CHECK(kept.report.clipped_runs.size() == 2);  // still reported
}

TEST_CASE("a clipped stretch excluded from a rig file splits its segment: no derivative across it",
          "[damper][rig_csv]") {
  RigSeries s = SineStroke(UniformTimes(400, 1e-3));
  for (std::size_t i = 200; i < 240; ++i) s.force_n[i] = 1500;  // above the ±1 kN elsewhere
  RigCsvOptions o;
  o.savitzky_golay.window = 11;
  o.exclude_clipped = true;
  const RigSeries r = ReadBack(s, false, o);
  CHECK(r.report.segments == 2);
  CHECK(r.report.excluded_clipped_samples == 40);
  CHECK(r.report.dropped_samples == 20);  // 5 at each edge of each stretch
  REQUIRE(r.size() == 400 - 40 - 20);
  for (std::size_t j = 0; j < r.size(); ++j) {
    const std::size_t i = r.line[j] - 2;
    CHECK((i < 195 || i >= 245));  // no window reaches over the removed stretch
    CHECK_THAT(r.xd_m_per_s[j], WithinAbs(s.xd_m_per_s[i], 2e-5));
  }
}

TEST_CASE("a run held in mid-range of a rig channel is pinned: reported, and excluded on request",
          "[damper][rig_csv]") {
  RigSeries s = SineStroke(UniformTimes(300, 1e-3));
  for (std::size_t i = 100; i < 130; ++i) s.force_n[i] = 123.0;
  for (std::size_t i = 200; i < 219; ++i) s.x_m[i] = 0.001;  // 19: below the default 20
  RigCsvOptions o;
  const RigSeries kept = ReadBack(s, true, o);
  CHECK(kept.size() == 300);
  o.exclude_clipped = true;
  const RigSeries r = ReadBack(s, true, o);
  CHECK(r.size() == 270);
  CHECK(r.report.excluded_clipped_samples == 30);
  REQUIRE(r.report.clipped_runs.size() == 1);
  const ClippedRun& run = r.report.clipped_runs[0];
  CHECK(run.channel == "force");
  CHECK_FALSE(run.clipped);
  CHECK(run.samples == 30);
  CHECK(run.first_line == 102);
  CHECK(run.last_line == 131);
  const std::vector<ClippedRun> shorter = FindClippedRuns(kept, 19);
  REQUIRE(shorter.size() == 2);
  CHECK(shorter[0].channel == "displacement");
  CHECK(shorter[0].samples == 19);
  CHECK_THROWS_WITH(FindClippedRuns(r, 1), Contains("min_run = 1"));

  SECTION("a channel that never changes is pinned, not clipped") {
    for (double& f : s.force_n) f = 0.0;
    const RigSeries dead = ReadBack(s, true, o);
    CHECK(dead.size() == 300);
    REQUIRE(dead.report.clipped_runs.size() == 1);
    CHECK_FALSE(dead.report.clipped_runs[0].clipped);
    CHECK(dead.report.clipped_runs[0].samples == 300);
  }
}

TEST_CASE("synthetic rig data round-trip through the CSV text", "[damper][rig_csv]") {
  scenarios::Rng rng(4);
  SynthExcitation e;
  e.duration_s = 0.5;
  SynthVoltage v;
  v.kind = VoltageKind::kSteps;
  v.levels_v = {0.0, 2.0};
  v.step_s = 0.1;
  SynthNoise n;
  n.force_fraction = 0.01;
  n.displacement_m = 1e-5;
  const RigSeries s = SynthesizeRig(MrDamperParams{}, e, v, n, RandomSourceOf(rng));
  const RigSeries back = ReadRigCsv(WriteTemp("synth.csv", RigCsvText(s, true)), RigCsvOptions{});
  REQUIRE(back.size() == s.size());
  CHECK(back.t_s == s.t_s);
  CHECK(back.x_m == s.x_m);
  CHECK(back.force_n == s.force_n);
  CHECK(back.phi_v == s.phi_v);
  CHECK(back.xd_m_per_s == s.xd_m_per_s);
  CHECK(back.xdd_m_per_s2 == s.xdd_m_per_s2);
  CHECK_FALSE(back.report.constant_voltage);
  const auto [head, tail] = SplitTail(back, 0.2);
  CHECK(head.size() + tail.size() == back.size());
  CHECK(tail.t_s.front() >= 0.4 - 1e-12);
  CHECK(head.t_s.back() < 0.4);
}

}  // namespace
}  // namespace seatbench::damper
