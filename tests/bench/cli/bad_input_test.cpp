// The bad-input table: every input seatbench reads (parameter, matrix, damper and tolerance
// JSON, rig and road CSV, command-line values), each fed a bad value. Every row runs the
// real binary and asserts exit status 2, a message naming the file and the JSON path or
// CSV line (and the allowed range or choices where there are some), and that nothing was
// written. docs/errors.md "Inputs and errors" lists the same table.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/bench/cli_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace seatbench::testing;  // RunCli, Scratch, WriteFile (cli_runner.hpp)

namespace {

struct Case {
  std::string input;                // which input
  std::string problem;              // what is wrong with it
  std::string args;                 // seatbench arguments; OUT is where nothing may appear
  std::vector<std::string> expect;  // the message contains each
};

// `text` repeated until the string holds at least `bytes` characters
std::string Repeat(const std::string& text, std::size_t bytes) {
  std::string out;
  out.reserve(bytes + text.size());
  while (out.size() < bytes) out += text;
  return out;
}

void CheckCase(const Case& c, const std::string& out) {
  INFO(c.input << ", " << c.problem << ": seatbench " << c.args);
  const CliResult r = RunCli(c.args);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("error: "));
  for (const auto& e : c.expect) CHECK_THAT(r.output, Contains(e));
  CHECK(r.output.size() < 4000);  // a message, not the input echoed back
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(out);  // one failing row does not fail the next
}

}  // namespace

TEST_CASE("bad input: exit 2, a message naming where and what, nothing written", "[cli][bad-input]") {
  const fs::path dir = Scratch("bad_input");
  const std::string out = (dir / "out").string();
  const auto file = [&](const std::string& name, const std::string& text) {
    return WriteFile(dir / name, text);
  };
  const std::string quick = "run --controllers passive --scenarios hil_sine --out " + out;
  const std::string params = quick + " --duration 2 --params ";
  const auto matrix = [&](const std::string& name, const std::string& text) {
    return "run --duration 2 --out " + out + " --matrix " + file(name, text);
  };
  // a matrix with one scenario `s` of generator `generator` and these parameters
  const auto road = [&](const std::string& name, const std::string& generator, const std::string& p) {
    return matrix(name, R"({"blocks": [{"controllers": ["passive"], "scenarios": ["s"], "layers": ["mr"]}],
                            "scenarios": {"s": {"generator": ")" + generator + R"(", "params": )" + p + "}}}");
  };
  const auto road_csv = [&](const std::string& name, const std::string& text) {
    return road(name + ".json", "csv", R"({"path": ")" + file(name, text) + R"("})");
  };
  const std::string rig_header = "time_s,displacement_m,force_n,voltage_v\n";
  const auto identify = [&](const std::string& name, const std::string& text) {
    return "identify --out " + out + " " + file(name, text);
  };
  const auto synth = [&](const std::string& model, const std::string& name, const std::string& text) {
    return "damper synth --duration 0.1 --model " + model + " --out " + out + " --model-params " +
           file(name, text);
  };
  // the committed baseline, from whatever folder CTest runs in
  const std::string baseline =
      (fs::path(SEATBENCH_TEST_DATA_DIR).parent_path().parent_path() / "results" / "baseline").string();
  const auto tolerances = [&](const std::string& name, const std::string& text) {
    return "compare " + baseline + " " + baseline + " --markdown " + out + " --tolerances " + file(name, text);
  };
  const std::string huge = (dir / "huge.json").string();
  const std::string big_garbage = Repeat("garbage ", 50'000'000);
  std::string still_rows;  // 200 samples of a rig that never moved
  for (int i = 0; i < 200; ++i) still_rows += std::to_string(i * 0.001) + ",0.001,5,1\n";

  const std::vector<Case> cases{
      {"--series-rate", "above the control rate", quick + " --duration 2 --save-series --series-rate 5000",
       {"--series-rate", "above the control rate 1000", "give at most that"}},
      // parameter file (--params)
      {"--params", "malformed JSON", params + file("syntax.json", R"({"plant": {"m_s_kg": 90,}})"),
       {"syntax.json", "not valid JSON", "byte 25"}},
      {"--params", "empty file", params + file("empty.json", ""), {"empty.json", "not valid JSON"}},
      {"--params", "misspelt key", params + file("typo.json", R"({"plant": {"m_s_kgg": 90}})"),
       {"typo.json", "$.plant.m_s_kgg", "unknown key", "m_s_kg"}},
      {"--params", "misspelt section", params + file("section.json", R"({"plants": {}})"),
       {"section.json", "$.plants", "unknown key", "plant"}},
      {"--params", "wrong type", params + file("type.json", R"({"plant": {"m_s_kg": "90"}})"),
       {"type.json", "$.plant.m_s_kg", "expected a number"}},
      {"--params", "number overflow (1e999)", params + file("inf.json", R"({"plant": {"m_s_kg": 1e999}})"),
       {"inf.json", "1e999"}},
      {"--params", "NaN as a string", params + file("nan.json", R"({"damper": {"f0_n": "nan"}})"),
       {"nan.json", "$.damper.f0_n", "expected a number"}},
      {"--params", "negative mass", params + file("mass.json", R"({"plant": {"m_s_kg": -90}})"),
       {"mass.json", "$.plant.m_s_kg", "(0, inf) kg"}},
      {"--params", "negative stiffness", params + file("k.json", R"({"plant": {"k_s_n_per_m": -1000}})"),
       {"k.json", "$.plant.k_s_n_per_m", "[0, inf) N/m"}},
      {"--params", "zero phi_max", params + file("phi.json", R"({"damper": {"phi_max_v": 0}})"),
       {"phi.json", "$.damper.phi_max_v", "(0, 24] V"}},
      {"--params", "non-physical damper (c_po < 0)",
       params + file("cpo.json", R"({"damper": {"cpo0_n_s_per_m": -5000}})"), {"cpo.json", "$.damper", "c_po"}},
      {"--params", "dt_plant beyond the RK4 stability bound",
       params + file("dt.json", R"({"simulation": {"dt_plant_s": 0.005, "dt_ctrl_s": 0.005}})"),
       {"dt.json", "dt_plant_s", "stab"}},
      {"--params", "dt_ctrl not a multiple of dt_plant",
       params + file("ctrl.json", R"({"simulation": {"dt_ctrl_s": 0.00125}})"), {"ctrl.json", "dt_ctrl_s"}},
      {"--params", "unknown controller", params + file("ctl.json", R"({"controllers": {"bsmc": {}}})"),
       {"ctl.json", "$.controllers.bsmc", "backstepping_smc"}},
      {"--params", "controller key of the wrong type",
       params + file("gain.json", R"({"controllers": {"smc": {"c1_per_s2": "x"}}})"),
       {"gain.json", "$.controllers.smc.c1_per_s2", "expected a number"}},
      {"--params", "unknown scenario", params + file("scen.json", R"({"scenarios": {"paper_rd": {}}})"),
       {"scen.json", "$.scenarios.paper_rd", "paper_road"}},
      {"--params", "unknown choice", params + file("inv.json", R"({"actuation": {"inverse": "exactly"}})"),
       {"inv.json", "$.actuation.inverse", "paper_quadratic", "exact"}},
      {"--params", "negative seed", params + file("seed.json", R"({"seed": -1})"),
       {"seed.json", "$.seed", "non-negative integer"}},
      {"--params", "not an object", params + file("array.json", "[1, 2]"),
       {"array.json", "$", "expected a JSON object"}},
      {"--params", "reversed band", params + file("band.json", R"({"analysis": {"bands_hz": [[12, 4]]}})"),
       {"band.json", "bands_hz[0]", "0 <= lo_hz < hi_hz"}},
      {"--params", "50 MB of garbage", params + WriteFile(huge, big_garbage), {"huge.json", "not valid JSON"}},
      {"--params", "nesting bomb (100 000 levels)",
       params + file("bomb.json", R"({"plant": {"m_s_kg": )" + std::string(100'000, '[') +
                                      std::string(100'000, ']') + "}}"),
       {"bomb.json", "nested deeper than"}},
      {"--params", "a key given twice", params + file("twice.json", R"({"plant": {"m_s_kg": 80, "m_s_kg": 90}})"),
       {"twice.json", "$.plant", "\"m_s_kg\" appears twice"}},
      {"--params", "a folder", params + dir.string(), {"--params", dir.string(), "directory"}},
      {"--params", "JSON after a NUL byte", params + file("nul.json", std::string("{}\0{\"plant\": 1}", 15)),
       {"nul.json", "byte 3", "a NUL character"}},
      {"--params", "missing file", params + (dir / "missing.json").string(), {"--params", "missing.json"}},

      // scenario matrix (--matrix)
      {"--matrix", "misspelt key",
       matrix("m_typo.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"], "durations_s": 5})"),
       {"m_typo.json", "$.durations_s", "unknown key", "duration_s"}},
      {"--matrix", "unknown layer",
       matrix("m_layer.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mrr"]})"),
       {"m_layer.json", "$.layers[0]", "'mrr'", "ideal_active, ideal_semiactive, mr, hil"}},
      {"--matrix", "unknown controller",
       matrix("m_ctl.json", R"({"controllers": ["pasive"], "scenarios": ["paper_road"], "layers": ["mr"]})"),
       {"m_ctl.json", "$.controllers[0]", "'pasive'", "passive"}},
      {"--matrix", "wrong type",
       matrix("m_type.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"], "duration_s": "5"})"),
       {"m_type.json", "$.duration_s", "expected a number"}},
      {"--matrix", "negative duration",
       matrix("m_dur.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"], "duration_s": -5})"),
       {"m_dur.json", "duration_s = -5", "(0, 3600] s"}},
      {"--matrix", "zero repetitions",
       matrix("m_rep.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"], "repetitions": 0})"),
       {"m_rep.json", "$.repetitions", "[1, 10000]"}},
      {"--matrix", "name not a string",
       matrix("m_name.json", R"({"name": 7, "controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"]})"),
       {"m_name.json", "$.name", "expected a string"}},
      {"--matrix", "block name not a string",
       matrix("m_bname.json", R"({"blocks": [{"name": [1], "controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"]}]})"),
       {"m_bname.json", "$.blocks[0].name", "expected a string"}},
      {"--matrix", "empty axis",
       matrix("m_axis.json", R"({"controllers": [], "scenarios": ["paper_road"], "layers": ["mr"]})"),
       {"m_axis.json", "$.controllers", "non-empty"}},
      {"--matrix", "unknown generator", road("m_gen.json", "sinus", "{}"),
       {"m_gen.json", "$.scenarios.s.generator", "'sinus'", "chirp"}},
      {"--matrix", "generator parameter out of range", road("m_amp.json", "sine", R"({"amplitude_m": -1})"),
       {"m_amp.json", "$.scenarios.s.params.amplitude_m", "[0, 1] m"}},
      {"--matrix", "generator parameter of the wrong type, 100 kB long",
       road("m_long.json", "sine", R"({"amplitude_m": ")" + Repeat("x", 100000) + R"("})"),
       {"m_long.json", "$.scenarios.s.params.amplitude_m", "expected a number", "(100002 characters)"}},
      {"--matrix", "swept generator parameter out of range",
       matrix("m_sweep.json", R"({"blocks": [{"controllers": ["passive"], "scenarios": ["s"], "layers": ["mr"]}],
                                 "scenarios": {"s": {"generator": "sine", "sweep": {"amplitude_m": [0.01, 2]}}}})"),
       {"m_sweep.json", "$.scenarios.s.sweep.amplitude_m[1]", "[0, 1] m"}},
      {"--matrix", "a frontier of one point",
       matrix("m_front.json", R"({"blocks": [{"controllers": ["passive"], "scenarios": ["hil_sine"], "layers": ["mr"], "frontier": 1}]})"),
       {"m_front.json", "$.blocks[0].frontier", "0 (no frontier) or an integer in [2, 201]"}},
      {"--matrix", "one scenario under two blocks' parameters",
       matrix("m_share.json", R"({"blocks": [{"controllers": ["passive"], "scenarios": ["hil_sine"], "layers": ["mr"]},
                                             {"name": "stops", "controllers": ["passive"], "scenarios": ["hil_sine"], "layers": ["mr"],
                                              "parameters": {"end_stops": {"enabled": true}}}]})"),
       {"m_share.json", "$.blocks[1].scenarios", "'hil_sine' also runs in $.blocks[0]", "its own name"}},
      {"--matrix", "a passive voltage above phi_max",
       matrix("m_volt.json", R"({"controllers": ["passive@1e308V"], "scenarios": ["hil_sine"], "layers": ["mr"]})"),
       {"passive@1e308V", "above damper.phi_max_v = 2.5 V"}},
      {"--matrix", "a passive voltage with a blank",
       matrix("m_blank.json", R"({"controllers": ["passive@ 1V"], "scenarios": ["hil_sine"], "layers": ["mr"]})"),
       {"m_blank.json", "$.controllers[0]", "not a decimal voltage"}},
      {"--matrix", "a block name with a line break",
       matrix("m_bline.json", R"j({"blocks": [{"name": "a\nsystem(\"x\")", "controllers": ["passive"], "scenarios": ["hil_sine"], "layers": ["mr"]}]})j"),
       {"m_bline.json", "$.blocks[0].name", "1 to 80 printable characters"}},
      {"--matrix", "bad parameters section",
       matrix("m_par.json", R"({"controllers": ["passive"], "scenarios": ["paper_road"], "layers": ["mr"],
                               "parameters": {"plant": {"m_s_kg": 0}}})"),
       {"m_par.json", "$.parameters.plant.m_s_kg", "(0, inf) kg"}},

      // road profile (scenario generator csv)
      {"road CSV", "time not increasing", road_csv("r_order.csv", "time_s,z0_m\n0,0\n0.1,0.01\n0.05,0.02\n"),
       {"r_order.csv", "line 4", "does not increase", "line 3"}},
      {"road CSV", "missing column", road_csv("r_col.csv", "time_s,height_m\n0,0\n0.1,0.01\n"),
       {"r_col.csv", "line 1", "'z0_m'", "'time_s', 'height_m'"}},
      {"road CSV", "nan value", road_csv("r_nan.csv", "time_s,z0_m\n0,0\n0.1,nan\n0.2,0\n"),
       {"r_nan.csv", "line 3", "'z0_m'", "not a finite number"}},
      {"road CSV", "empty file", road_csv("r_empty.csv", ""), {"r_empty.csv", "no header line"}},
      {"road CSV", "missing file", road("r_none.json", "csv", R"({"path": "/nonexistent/road.csv"})"),
       {"/nonexistent/road.csv", "cannot open"}},
      {"road CSV", "a folder", road("r_dir.json", "csv", R"({"path": ")" + dir.string() + R"("})"),
       {dir.string(), "is a folder"}},

      // rig data (identify)
      {"rig CSV", "inf value", identify("g_inf.csv", rig_header + "0,0,0,1\n0.001,0.001,inf,1\n"),
       {"g_inf.csv", "line 3", "'force_n'", "not a finite number", "--skip-bad-rows"}},
      {"rig CSV", "time not increasing",
       identify("g_order.csv", rig_header + "0,0,0,1\n0.001,0.001,10,1\n0.0005,0.002,20,1\n"),
       {"g_order.csv", "line 4", "does not increase"}},
      {"rig CSV", "missing column", identify("g_col.csv", "time_s,disp_m,force_n,voltage_v\n0,0,0,1\n"),
       {"g_col.csv", "line 1", "'displacement_m'", "'disp_m'"}},
      {"rig CSV", "short row", identify("g_short.csv", rig_header + "0,0,0,1\n0.001,0.001\n"),
       {"g_short.csv", "line 3", "found 2"}},
      {"rig CSV", "empty file", identify("g_empty.csv", ""), {"g_empty.csv", "no header line"}},
      {"rig CSV", "50 MB header without a newline", identify("g_huge.csv", big_garbage),
       {"g_huge.csv", "line 1", "'time_s'"}},
      {"rig CSV", "a column given twice", identify("g_twice.csv", "time_s,displacement_m,force_n,voltage_v,force_n\n0,0,0,1,5\n"),
       {"g_twice.csv", "line 1", "column 'force_n' appears twice in the header (fields 3 and 5)"}},
      {"rig CSV", "forces of 1e300 N", identify("g_big.csv", rig_header + "0,0,0,1\n0.001,0.001,1e300,1\n0.002,0,0,1\n"),
       {"g_big.csv", "line 3", "force 1e+300 N is beyond the 1e+07 N", "--force-unit"}},
      {"rig CSV", "time stamps 1e300 s apart",
       identify("g_time.csv", rig_header + "0,0,0,1\n1e300,0.001,5,1\n2e300,0,0,1\n3e300,0.001,5,1\n"),
       {"g_time.csv", "time column 'time_s' steps by 1e+300 s", "--time-unit"}},
      {"rig CSV", "nothing moves", identify("g_still.csv", rig_header + still_rows),
       {"g_still.csv", "no variation in force", "the rig was moving"}},
      {"identify", "hold-out fraction nan", identify("g_frac.csv", rig_header + "0,0,0,1\n") + " --holdout-fraction nan",
       {"--holdout-fraction", "nan", "[0, 0.9]"}},
      {"rig CSV", "unknown unit", identify("g_unit.csv", rig_header) + " --time-unit hours",
       {"time unit 'hours'", "s, ms"}},

      // damper model parameters (damper synth --model-params)
      {"damper JSON", "misspelt key", synth("tanh", "d_typo.json", R"({"kd0_n_per_mm": 1})"),
       {"d_typo.json", "$.kd0_n_per_mm", "unknown key"}},
      {"damper JSON", "out of range", synth("bouc_wen", "d_range.json", R"({"n": 0})"),
       {"d_range.json", "$.n", "allowed range"}},
      {"damper JSON", "a parameter file's other sections", synth("tanh", "d_plant.json", R"({"damper": {}, "plant": {"m_s_kg": 90}})"),
       {"d_plant.json", "$.plant", "\"damper\" section only"}},

      // tolerance file (compare --tolerances)
      {"--tolerances", "misspelt key", tolerances("t_typo.json", R"({"default": {"rel": 1e-6, "abs": 0}, "rulez": []})"),
       {"t_typo.json", "$.rulez", "unknown key", "rules"}},
      {"--tolerances", "negative tolerance", tolerances("t_neg.json", R"({"default": {"rel": -1, "abs": 0}})"),
       {"t_neg.json", "$.default.rel", ">= 0"}},
      {"--tolerances", "missing default", tolerances("t_none.json", R"({"rules": []})"),
       {"t_none.json", "$", "default"}},
      {"compare", "a jobs folder against one results folder",
       "compare " + baseline + " " + baseline + "/ci --markdown " + out,
       {"BASELINE " + baseline + " is a jobs folder (2 jobs: ci, reproduce)", "is one results folder", "Pass one job's folder"}},

      // command-line values
      {"--duration", "negative", quick + " --duration -3", {"--duration", "-3", "> 0"}},
      {"--duration", "nan", quick + " --duration nan", {"--duration", "nan", "> 0"}},
      {"--duration", "inf", quick + " --duration inf", {"--duration", "inf", "(0, 3600] s"}},
      {"--jobs", "zero", quick + " --jobs 0", {"--jobs", "1 to 256"}},
      {"--jobs", "not a number", quick + " --jobs many", {"--jobs", "many", "1 to 256"}},
      {"--seed", "negative", quick + " --seed -1", {"--seed", "-1", "0 to 2^64 - 1"}},
      {"--seed", "not an integer", quick + " --seed 1.5", {"--seed", "1.5", "0 to 2^64 - 1"}},
      {"--repetitions", "zero", quick + " --repetitions 0", {"--repetitions", "1 to 1000"}},
      {"--shard", "K not below N", quick + " --shard 4/4", {"--shard 4/4", "0 <= K < N"}},
      {"--shard", "not K/N", quick + " --shard half", {"--shard half", "K/N"}},
      {"--layers", "unknown name", quick + " --layers hydraulic", {"'hydraulic'", "ideal_active"}},
      {"--controllers", "unknown name", quick + " --controllers smc,lqr_magic", {"'lqr_magic'", "backstepping_smc"}},
      {"--scenarios", "unknown name", quick + " --scenarios moon_road", {"'moon_road'", "paper_road"}},
      {"options", "misspelt option", quick + " --durations 3", {"--durations"}},
      {"list", "unknown topic", "list gizmos", {"gizmos", "controllers"}},
  };
  for (const Case& c : cases) CheckCase(c, out);

  // a file the process may not read (root reads it anyway: then the folder case above stands in)
  const std::string locked = file("locked.json", "{}");
  fs::permissions(locked, fs::perms::none);
  if (::access(locked.c_str(), R_OK) != 0) {
    CheckCase({"--params", "unreadable file", params + locked, {"locked.json"}}, out);
  } else {
    WARN("running as root: the unreadable-file case is not checked");
  }
  fs::remove_all(dir);  // the two 50 MB inputs
}
