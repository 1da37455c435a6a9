#include "bench/results/results_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <regex>
#include <sstream>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "bench/engine/config.hpp"
#include "bench/engine/build_info.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;
using plant::RejectUnknownKeys;
using plant::RequireObject;
using plant::ThrowAtPath;

std::string RunKey::Label() const { return RunLabel(scenario, controller, layer, repetition); }

namespace {

// 1.0 → 1.1: the build block gained the host name (a 1.0 file cannot know it) and runs
// gained an optional "timing" block (absent from 1.0 files)
void AddBuildHost(Json& doc) {
  if (doc.contains("build") && doc["build"].is_object() && !doc["build"].contains("host")) {
    doc["build"]["host"] = "unknown";
  }
}

// 1.1 → 1.2: a matrix says whether it is complete (interrupted jobs, "missing_runs") and
// lists its failed runs; a diverged run records where it stopped ("failure")
void MarkComplete(Json& doc) {
  if (doc.value("kind", "") == "matrix" && !doc.contains("complete")) doc["complete"] = true;
}

// 1.2 → 1.3: a matrix may carry "frontiers" (the passive trade-off frontier, derived from
// its runs) and "blocks" (the parameters of blocks that set their own); both optional
void NothingToAdd(Json&) {}

const Json& Required(const Json& j, const std::string& key, const std::string& path) {
  const auto it = j.find(key);
  if (it == j.end()) ThrowAtPath(path, "missing key \"" + key + "\"");
  return *it;
}

std::string RequiredString(const Json& j, const std::string& key, const std::string& path) {
  const Json& v = Required(j, key, path);
  if (!v.is_string()) ThrowAtPath(path + "." + key, "expected a string, got " + plant::ValueText(v));
  return v.get<std::string>();
}

double RequiredNumber(const Json& j, const std::string& key, const std::string& path) {
  const Json& v = Required(j, key, path);
  if (!v.is_number()) ThrowAtPath(path + "." + key, "expected a number, got " + plant::ValueText(v));
  return v.get<double>();
}

void CheckBuild(const Json& build) {
  RequireObject(build, "$.build");
  RejectUnknownKeys(build, "$.build", {"git_revision", "git_dirty", "compiler", "build_type", "host"});
  for (const char* key : {"git_revision", "compiler", "build_type", "host"}) {
    RequiredString(build, key, "$.build");
  }
  if (!Required(build, "git_dirty", "$.build").is_boolean()) {
    ThrowAtPath("$.build.git_dirty", "expected true or false, got " + plant::ValueText(build["git_dirty"]));
  }
}

// a number, or null for a non-finite value
double NumberOrNull(const Json& j, const std::string& key, const std::string& path) {
  const Json& v = Required(j, key, path);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) ThrowAtPath(path + "." + key, "expected a number or null, got " + plant::ValueText(v));
  return v.get<double>();
}

RunFailure ParseFailure(const Json& j, const std::string& path) {
  RequireObject(j, path);
  RejectUnknownKeys(j, path, {"time_s", "state"});
  RunFailure f;
  f.time_s = RequiredNumber(j, "time_s", path);
  const Json& state = Required(j, "state", path);
  RequireObject(state, path + ".state");
  RejectUnknownKeys(state, path + ".state", {kFailureStateNames.begin(), kFailureStateNames.end()});
  for (std::size_t i = 0; i < kFailureStateNames.size(); ++i) {
    f.state[i] = NumberOrNull(state, kFailureStateNames[i], path + ".state");
  }
  return f;
}

RunTiming ParseTiming(const Json& j, const std::string& path) {
  RequireObject(j, path);
  RejectUnknownKeys(j, path, {"controller_step", "control_cycle", "loop_wall_s", "realtime_factor"});
  auto latency = [&](const char* key) {
    const std::string at = path + "." + key;
    const Json& l = Required(j, key, path);
    RequireObject(l, at);
    RejectUnknownKeys(l, at, {"mean_s", "p50_s", "p99_s", "max_s"});
    return LatencyStats{RequiredNumber(l, "mean_s", at), RequiredNumber(l, "p50_s", at),
                        RequiredNumber(l, "p99_s", at), RequiredNumber(l, "max_s", at)};
  };
  RunTiming t;
  t.controller_step = latency("controller_step");
  t.control_cycle = latency("control_cycle");
  t.wall_s = RequiredNumber(j, "loop_wall_s", path);
  t.realtime_factor = RequiredNumber(j, "realtime_factor", path);
  return t;
}

std::vector<std::string> StringList(const Json& j, const std::string& key, const std::string& path) {
  const Json& v = Required(j, key, path);
  if (!v.is_array()) ThrowAtPath(path + "." + key, "expected an array of run names, got " + plant::ValueText(v));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) ThrowAtPath(path + "." + key + "[" + std::to_string(i) + "]", "expected a string");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}


std::string WithSource(const std::string& source, const std::string& what) {
  return what.rfind(source, 0) == 0 ? what : source + ": " + what;
}

}  // namespace

Json RunEntryJson(const RunRecord& r) {
  Json j;
  j["controller"] = r.controller;
  j["scenario"] = r.scenario;
  j["layer"] = std::string(plant::EnumToString(r.layer));
  j["repetition"] = r.repetition;
  j["seed"] = r.seed;
  j["status"] = r.status == RunStatus::kOk ? "ok" : "diverged";
  if (!r.message.empty()) j["message"] = r.message;
  if (r.status == RunStatus::kDiverged) {
    Json state;
    for (std::size_t i = 0; i < kFailureStateNames.size(); ++i) state[kFailureStateNames[i]] = r.failure.state[i];
    j["failure"] = {{"time_s", r.failure.time_s}, {"state", state}};
  }
  j["metrics"] = r.metrics;
  j["wall_time_s"] = r.wall_s;
  auto latency = [](const LatencyStats& l) {
    return Json{{"mean_s", l.mean_s}, {"p50_s", l.p50_s}, {"p99_s", l.p99_s}, {"max_s", l.max_s}};
  };
  j["timing"] = {{"controller_step", latency(r.timing.controller_step)},
                 {"control_cycle", latency(r.timing.control_cycle)},
                 {"loop_wall_s", r.timing.wall_s},
                 {"realtime_factor", r.timing.realtime_factor}};
  return j;
}

RunResult ParseRunEntry(const Json& j, const std::string& path) {
  RequireObject(j, path);
  RejectUnknownKeys(j, path,
                    {"controller", "scenario", "layer", "repetition", "seed", "status", "message",
                     "failure", "metrics", "wall_time_s", "timing"});
  RunResult r;
  r.key.controller = RequiredString(j, "controller", path);
  r.key.scenario = RequiredString(j, "scenario", path);
  r.key.layer = RequiredString(j, "layer", path);
  const Json& rep = Required(j, "repetition", path);
  if (!rep.is_number_integer() || rep.get<std::int64_t>() < 0) {
    ThrowAtPath(path + ".repetition", "expected a non-negative integer, got " + plant::ValueText(rep));
  }
  r.key.repetition = rep.get<int>();
  const Json& seed = Required(j, "seed", path);
  if (!seed.is_number_integer() || (!seed.is_number_unsigned() && seed.get<std::int64_t>() < 0)) {
    ThrowAtPath(path + ".seed", "expected a non-negative integer, got " + plant::ValueText(seed));
  }
  r.key.seed = seed.get<std::uint64_t>();
  r.status = RequiredString(j, "status", path);
  if (r.status != "ok" && r.status != "diverged") {
    ThrowAtPath(path + ".status", "expected \"ok\" or \"diverged\", got " + plant::ValueText(j["status"]));
  }
  if (j.contains("message")) r.message = RequiredString(j, "message", path);
  if (j.contains("failure")) r.failure = ParseFailure(j["failure"], path + ".failure");
  r.wall_time_s = RequiredNumber(j, "wall_time_s", path);
  // loop latencies vary from run to run: kept out of the metrics and never compared
  if (j.contains("timing")) r.timing = ParseTiming(j["timing"], path + ".timing");
  const Json& metrics = Required(j, "metrics", path);
  RequireObject(metrics, path + ".metrics");
  for (const auto& item : metrics.items()) {
    const Json& v = item.value();
    if (v.is_null()) {
      r.metrics[item.key()] = std::numeric_limits<double>::quiet_NaN();
    } else if (v.is_number()) {
      r.metrics[item.key()] = v.get<double>();
    } else {
      ThrowAtPath(path + ".metrics." + item.key(), "expected a number or null, got " + plant::ValueText(v));
    }
  }
  return r;
}

const std::vector<Migration>& SchemaMigrations() {
  static const std::vector<Migration> kMigrations{
      {0, AddBuildHost, "1.0 -> 1.1: build.host (\"unknown\" for 1.0 files); runs[].timing optional"},
      {1, MarkComplete, "1.1 -> 1.2: complete (true for 1.1 files), missing_runs, failed_runs; runs[].failure"},
      {2, NothingToAdd, "1.2 -> 1.3: optional frontiers (derived from the runs) and blocks (their own parameters)"},
      {3, NothingToAdd, "1.3 -> 1.4: optional passive_seats (derived from the runs: each block's passive seat)"},
      {4, NothingToAdd, "1.4 -> 1.5: blocks lists every block with its name and layers (before: those with "
                        "parameters of their own)"},
  };
  return kMigrations;
}

std::pair<int, int> ParseSchemaVersion(const Json& version, const std::string& source) {
  static const std::regex kPattern(R"(([0-9]{1,4})\.([0-9]{1,4}))");
  std::smatch m;
  const std::string text = version.is_string() ? version.get<std::string>() : std::string();
  if (!version.is_string() || !std::regex_match(text, m, kPattern)) {
    throw std::invalid_argument(source + ": $.schema_version: expected \"major.minor\", got " +
                                version.dump());
  }
  return {std::stoi(m[1].str()), std::stoi(m[2].str())};
}

Json MigrateResults(Json doc, const std::string& source, int current_major, int current_minor,
                    const std::vector<Migration>& migrations) {
  if (!doc.is_object() || !doc.contains("schema_version")) {
    throw std::invalid_argument(source +
                                ": not a seatbench results file (no \"schema_version\" at the top)");
  }
  const auto [major, minor] = ParseSchemaVersion(doc["schema_version"], source);
  const std::string current = std::to_string(current_major) + "." + std::to_string(current_minor);
  if (major != current_major) {
    throw std::invalid_argument(
        source + ": results schema version " + doc["schema_version"].get<std::string>() +
        " is not readable by this seatbench, which reads major version " +
        std::to_string(current_major) + " (current " + current + "); regenerate the file with " +
        "this binary or use a seatbench of major version " + std::to_string(major));
  }
  if (minor > current_minor) {
    throw std::invalid_argument(
        source + ": results schema version " + doc["schema_version"].get<std::string>() +
        " is newer than this seatbench's " + current + "; rebuild seatbench from a newer revision");
  }
  for (int m = minor; m < current_minor; ++m) {
    const Migration* step = nullptr;
    for (const auto& candidate : migrations) {
      if (candidate.from_minor == m) step = &candidate;
    }
    if (step == nullptr) {
      throw std::logic_error("no results migration from schema " + std::to_string(major) + "." +
                             std::to_string(m));
    }
    step->apply(doc);
  }
  doc["schema_version"] = current;
  return doc;
}

ResultsDoc ParseResults(const Json& raw, const std::string& source) {
  ResultsDoc out;
  out.source = source;
  try {
    if (raw.is_object() && raw.contains("schema_version") && raw["schema_version"].is_string()) {
      out.schema_version_read = raw["schema_version"].get<std::string>();
    }
    const Json doc =
        MigrateResults(raw, source, kSchemaVersionMajor, kSchemaVersionMinor, SchemaMigrations());
    out.kind = RequiredString(doc, "kind", "$");
    if (out.kind == "matrix") {
      RejectUnknownKeys(doc, "$", {"schema_version", "build", "kind", "parameters", "runs", "shard",
                                   "complete", "missing_runs", "failed_runs", "frontiers", "passive_seats", "blocks"});
      const Json& complete = Required(doc, "complete", "$");
      if (!complete.is_boolean()) ThrowAtPath("$.complete", "expected true or false, got " + plant::ValueText(complete));
      out.complete = complete.get<bool>();
      if (doc.contains("missing_runs")) out.missing_runs = StringList(doc, "missing_runs", "$");
      if (doc.contains("failed_runs")) StringList(doc, "failed_runs", "$");
      if (doc.contains("shard")) out.shard = doc["shard"];
      if (doc.contains("blocks")) out.blocks = doc["blocks"];
      const Json& runs = Required(doc, "runs", "$");
      if (!runs.is_array()) ThrowAtPath("$.runs", "expected an array, got " + std::string(runs.type_name()));
      for (std::size_t i = 0; i < runs.size(); ++i) {
        out.runs.push_back(ParseRunEntry(runs[i], "$.runs[" + std::to_string(i) + "]"));
      }
    } else if (out.kind == "run") {
      RejectUnknownKeys(doc, "$", {"schema_version", "build", "kind", "parameters", "run"});
      out.runs.push_back(ParseRunEntry(Required(doc, "run", "$"), "$.run"));
    } else {
      ThrowAtPath("$.kind", "expected \"matrix\" or \"run\", got " + plant::ValueText(doc["kind"]));
    }
    out.build = Required(doc, "build", "$");
    CheckBuild(out.build);
    out.parameters = Required(doc, "parameters", "$");
    RequireObject(out.parameters, "$.parameters");
    // the same run twice would make matching ambiguous
    std::map<RunKey, std::size_t> seen;
    for (std::size_t i = 0; i < out.runs.size(); ++i) {
      const auto [it, fresh] = seen.emplace(out.runs[i].key, i);
      if (!fresh) {
        ThrowAtPath("$.runs[" + std::to_string(i) + "]",
                    "run " + out.runs[i].key.Label() + " appears twice (also $.runs[" +
                        std::to_string(it->second) + "])");
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(WithSource(source, e.what()));
  }
  return out;
}

ResultsDoc LoadResultsFile(const std::string& path) {
  return ParseResults(ParseJsonText(ReadTextFile(path), path), path);
}

ResultSet LoadResultSet(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    if (!fs::exists(path, ec)) throw std::invalid_argument(path + ": no such file or folder");
    return {{"", LoadResultsFile(path)}};
  }
  const fs::path dir(path);
  if (fs::exists(dir / "summary.json")) return {{"", LoadResultsFile((dir / "summary.json").string())}};
  ResultSet jobs;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path summary = entry.path() / "summary.json";
    if (entry.is_directory() && fs::exists(summary)) {
      jobs.emplace(entry.path().filename().string(), LoadResultsFile(summary.string()));
    }
  }
  if (jobs.empty()) {
    throw std::invalid_argument(path + ": no summary.json in the folder nor in any subfolder");
  }
  return jobs;
}

namespace {


Json Header() {
  return {{"schema_version", std::to_string(kSchemaVersionMajor) + "." +
                                 std::to_string(kSchemaVersionMinor)},
          {"build", BuildInfo()}};
}

}  // namespace

std::string RunFileStem(const RunRecord& r) {
  return r.scenario + "__" + r.controller + "__" + std::string(plant::EnumToString(r.layer)) + "__rep" + std::to_string(r.repetition);
}

Json RunJson(const RunRecord& record, const Json& parameters) {
  Json j = Header();
  j["kind"] = "run";
  // the job's parameters with the run's own controller and scenario only: a file per run
  // that listed every law of a large frontier would grow with it (runs × laws in all)
  Json& own = j["parameters"] = Json::object();
  for (const auto& [key, value] : parameters.items()) {
    if (key != "controllers" && key != "scenarios") own[key] = value;
  }
  for (const auto& [key, name] : {std::pair{"controllers", &record.controller}, std::pair{"scenarios", &record.scenario}}) {
    const auto section = parameters.find(key);
    if (section == parameters.end() || !section->contains(*name)) continue;
    own[key][*name] = section->at(*name);
  }
  j["run"] = RunEntryJson(record);
  return j;
}


Json SummaryJson(const Json& parameters, const std::vector<RunRecord>& records) {
  Json j = Header();
  j["kind"] = "matrix";
  j["parameters"] = parameters;
  j["runs"] = Json::array();
  Json missing = Json::array();
  Json failed = Json::array();
  for (const auto& r : records) {
    if (r.missing) {
      missing.push_back(RunLabel(r));
      continue;
    }
    j["runs"].push_back(RunEntryJson(r));
    if (r.status != RunStatus::kOk) failed.push_back(RunLabel(r));
  }
  j["complete"] = missing.empty();
  if (!missing.empty()) j["missing_runs"] = missing;
  j["failed_runs"] = failed;
  return j;
}

std::string_view MetricUnit(std::string_view metric) {
  static constexpr std::pair<std::string_view, std::string_view> kSuffixes[] = {
      {"_m_per_s1_75", "m/s^1.75"}, {"_m_per_s2", "m/s^2"}, {"_m_per_s", "m/s"}, {"_m_s", "m*s"},
      {"_pct", "%"},                {"_count", "1"},        {"_ratio", "1"},     {"_hz", "Hz"},
      {"_n", "N"},                  {"_w", "W"},            {"_v", "V"},         {"_s", "s"},
      {"_m", "m"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (metric.ends_with(suffix)) return unit;
  }
  return {};
}

namespace {

// `text` as one CSV field (RFC 4180): quoted, its quotes doubled, where it holds a comma or a quote
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// block, scenario, controller, layer, repetition, seed (CSV fields; a block's name may hold
// commas, the other names hold none)
std::string RunKeyFields(const RunRecord& r, const std::vector<std::string>& block_names) {
  return CsvField(BlockLabel(block_names, r.block)) + "," + r.scenario + "," + r.controller + "," +
         std::string(plant::EnumToString(r.layer)) + "," + std::to_string(r.repetition) + "," +
         std::to_string(r.seed);
}

std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return {};
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string BlockLabel(const std::vector<std::string>& names, int block) {
  const auto i = static_cast<std::size_t>(block);
  return block >= 0 && i < names.size() && !names[i].empty() ? names[i] : std::to_string(block);
}

std::string MetricsCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& block_names) {
  std::string out = "block,scenario,controller,layer,repetition,seed,metric,value,unit\n";
  for (const RunRecord& r : records) {
    if (r.missing) continue;
    const std::string key = RunKeyFields(r, block_names);
    for (const auto& [name, value] : r.metrics) {
      out += key + "," + name + "," + CsvNumber(value) + "," + std::string(MetricUnit(name)) + "\n";
    }
  }
  return out;
}

std::string RunsCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& block_names) {
  std::set<std::string> names;
  for (const RunRecord& r : records) {
    for (const auto& m : r.metrics) names.insert(m.first);
  }
  std::string out = "block,scenario,controller,layer,repetition,seed,status,wall_time_s";
  for (const auto& n : names) out += "," + n;
  out += "\n";
  for (const RunRecord& r : records) {
    if (r.missing) continue;
    out += RunKeyFields(r, block_names) + "," + (r.status == RunStatus::kOk ? "ok" : "diverged") + "," + CsvNumber(r.wall_s);
    for (const auto& n : names) {
      const auto it = r.metrics.find(n);
      out += "," + (it == r.metrics.end() ? std::string() : CsvNumber(it->second));
    }
    out += "\n";
  }
  return out;
}

std::string SeriesCsv(const Series& s, std::size_t every) {
  if (every == 0) throw std::invalid_argument("SeriesCsv: every must be >= 1");
  std::ostringstream out;
  out << std::setprecision(10);
  for (std::size_t c = 0; c < kSeriesColumns.size(); ++c) out << (c ? "," : "") << kSeriesColumns[c].name;
  out << '\n';
  for (std::size_t i = 0; i < s.size(); i += every) {
    for (std::size_t c = 0; c < kSeriesColumns.size(); ++c) {
      if (c) out << ',';
      const double v = (s.*kSeriesColumns[c].member)[i];
      if (std::isfinite(v)) out << v;
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace seatbench::bench
