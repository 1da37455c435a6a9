#include "bench/regression/compare.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "bench/engine/config.hpp"
#include "bench/report/text_table.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

using plant::RejectUnknownKeys;
using plant::RequireObject;
using plant::ThrowAtPath;

bool GlobMatch(const std::string& pattern, const std::string& text) {
  return ::fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

namespace {

std::string ReadGlob(const Json& j, const char* key, const std::string& path) {
  if (!j.contains(key)) return "*";
  if (!j[key].is_string() || j[key].get<std::string>().empty()) {
    ThrowAtPath(path + "." + key, "expected a glob pattern (a non-empty string), got " + plant::ValueText(j[key]));
  }
  return j[key].get<std::string>();
}

double ReadTolerance(const Json& j, const char* key, const std::string& path, double fallback,
                     bool required) {
  if (!j.contains(key)) {
    if (required) ThrowAtPath(path, std::string("missing key \"") + key + "\"");
    return fallback;
  }
  const Json& v = j[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0) {
    ThrowAtPath(path + "." + key, "expected a finite number >= 0, got " + plant::ValueText(v));
  }
  return v.get<double>();
}

ToleranceRule ReadRule(const Json& j, const std::string& path, const ToleranceRule* fallback) {
  RequireObject(j, path);
  ToleranceRule rule;
  if (fallback == nullptr) {
    RejectUnknownKeys(j, path, {"rel", "abs", "why"});
    rule.name = "default";
  } else {
    RejectUnknownKeys(j, path,
                      {"metric", "controller", "scenario", "layer", "rel", "abs", "ignore", "why"});
    if (!j.contains("metric")) ThrowAtPath(path, "missing key \"metric\" (a glob such as \"*_rms_*\")");
    rule.metric = ReadGlob(j, "metric", path);
    rule.controller = ReadGlob(j, "controller", path);
    rule.scenario = ReadGlob(j, "scenario", path);
    rule.layer = ReadGlob(j, "layer", path);
    if (j.contains("ignore")) {
      if (!j["ignore"].is_boolean()) ThrowAtPath(path + ".ignore", "expected true or false, got " + plant::ValueText(j["ignore"]));
      rule.ignore = j["ignore"].get<bool>();
    }
    rule.name = path.substr(2);  // "rules[3]"
  }
  rule.rel = ReadTolerance(j, "rel", path, fallback ? fallback->rel : 0.0, fallback == nullptr);
  rule.abs = ReadTolerance(j, "abs", path, fallback ? fallback->abs : 0.0, fallback == nullptr);
  if (j.contains("why")) {
    if (!j["why"].is_string()) ThrowAtPath(path + ".why", "expected a string, got " + plant::ValueText(j["why"]));
    rule.why = j["why"].get<std::string>();
  }
  return rule;
}

const Json& RequiredArray(const Json& j, const char* key, const std::string& path) {
  static const Json kEmpty = Json::array();
  if (!j.contains(key)) return kEmpty;
  if (!j[key].is_array()) ThrowAtPath(path + "." + key, "expected an array, got " + std::string(j[key].type_name()));
  return j[key];
}

}  // namespace

const ToleranceRule& Tolerances::For(const RunKey& run, const std::string& metric) const {
  for (const auto& r : rules) {
    if (GlobMatch(r.metric, metric) && GlobMatch(r.controller, run.controller) &&
        GlobMatch(r.scenario, run.scenario) && GlobMatch(r.layer, run.layer)) {
      return r;
    }
  }
  return fallback;
}

Better Tolerances::BetterOf(const std::string& metric) const {
  for (const auto& d : directions) {
    if (GlobMatch(d.metric, metric)) return d.better;
  }
  return Better::kUnknown;
}

Tolerances ParseTolerances(const Json& j, const std::string& source) {
  Tolerances t;
  t.source = source;
  try {
    RequireObject(j, "$");
    RejectUnknownKeys(j, "$", {"doc", "default", "rules", "better"});
    if (!j.contains("default")) ThrowAtPath("$", "missing key \"default\" ({\"rel\": …, \"abs\": …})");
    t.fallback = ReadRule(j["default"], "$.default", nullptr);
    const Json& rules = RequiredArray(j, "rules", "$");
    for (std::size_t i = 0; i < rules.size(); ++i) {
      t.rules.push_back(ReadRule(rules[i], "$.rules[" + std::to_string(i) + "]", &t.fallback));
    }
    const Json& better = RequiredArray(j, "better", "$");
    for (std::size_t i = 0; i < better.size(); ++i) {
      const std::string path = "$.better[" + std::to_string(i) + "]";
      RequireObject(better[i], path);
      RejectUnknownKeys(better[i], path, {"metric", "better"});
      DirectionRule d;
      if (!better[i].contains("metric")) ThrowAtPath(path, "missing key \"metric\"");
      d.metric = ReadGlob(better[i], "metric", path);
      const Json& b = better[i].contains("better") ? better[i]["better"] : Json();
      if (b == "lower") {
        d.better = Better::kLower;
      } else if (b == "higher") {
        d.better = Better::kHigher;
      } else {
        ThrowAtPath(path + ".better", "expected \"lower\" or \"higher\", got " + plant::ValueText(b));
      }
      t.directions.push_back(d);
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return t;
}

Tolerances LoadTolerancesFile(const std::string& path) {
  return ParseTolerances(ParseJsonText(ReadTextFile(path), path), path);
}

Tolerances ExactTolerances() {
  Tolerances t;
  t.source = "exact (zero tolerance)";
  t.fallback.name = "exact";
  return t;
}

bool WithinTolerance(double baseline, double current, const ToleranceRule& rule) {
  if (std::isnan(baseline) || std::isnan(current)) return std::isnan(baseline) && std::isnan(current);
  if (baseline == current) return true;  // also equal infinities
  const double delta = std::abs(current - baseline);
  return delta <= std::max(rule.abs, rule.rel * std::abs(baseline));
}

std::string MetricChange::Direction() const {
  if (better == Better::kUnknown || std::isnan(baseline) || std::isnan(current)) return "moved";
  const bool lower = current < baseline;
  return lower == (better == Better::kLower) ? "better" : "worse";
}

bool Comparison::Regressed() const {
  return !moved.empty() || !status.empty() || !removed_runs.empty() || !removed_metrics.empty();
}

std::string Comparison::Verdict() const {
  std::vector<std::string> parts;
  auto count = [&](std::size_t n, const char* what) {
    if (n > 0) parts.push_back(std::to_string(n) + " " + what);
  };
  count(moved.size(), moved.size() == 1 ? "metric beyond tolerance" : "metrics beyond tolerance");
  count(status.size(), status.size() == 1 ? "diverged run" : "diverged runs");
  count(removed_runs.size(), removed_runs.size() == 1 ? "run removed" : "runs removed");
  count(removed_metrics.size(), removed_metrics.size() == 1 ? "metric removed" : "metrics removed");
  std::string text = Regressed() ? "REGRESSION: " : "within tolerance: ";
  if (Regressed()) {
    for (std::size_t i = 0; i < parts.size(); ++i) text += (i ? ", " : "") + parts[i];
  } else {
    text += std::to_string(runs_matched) + " runs, " + std::to_string(metrics_checked) + " metrics";
  }
  return text;
}

namespace {

std::string BuildLabel(const Json& b) {
  const std::string rev = b["git_revision"].get<std::string>();
  return "rev " + rev.substr(0, 12) + (b["git_dirty"].get<bool>() ? "+dirty" : "") + ", " +
         b["compiler"].get<std::string>() + " " + b["build_type"].get<std::string>() + ", host " +
         b["host"].get<std::string>();
}

std::string SetLabel(const ResultSet& set) {
  std::string sources;
  for (const auto& [job, doc] : set) sources += (sources.empty() ? "" : ", ") + doc.source;
  return sources + " (" + BuildLabel(set.begin()->second.build) + ")";
}

std::string Prefix(const std::string& job) { return job.empty() ? "" : job + ": "; }

std::string SeedText(const RunKey& k) { return "seed " + std::to_string(k.seed); }

// what differs between two parameter blocks, as JSON-pointer paths (RFC 6902 patch)
void NoteParameterChanges(const std::string& job, const Json& base, const Json& cur,
                          std::vector<std::string>& notes) {
  constexpr std::size_t kMaxNotes = 20;
  const Json patch = Json::diff(base, cur);
  for (std::size_t i = 0; i < patch.size() && i < kMaxNotes; ++i) {
    const Json& op = patch[i];
    const std::string path = op["path"].get<std::string>();
    std::string text = Prefix(job) + "parameter " + path + " ";
    if (op["op"] == "remove") {
      text += "removed (was " + base.at(Json::json_pointer(path)).dump() + ")";
    } else if (op["op"] == "add") {
      text += "added: " + op["value"].dump();
    } else {
      text += base.at(Json::json_pointer(path)).dump() + " -> " + op["value"].dump();
    }
    notes.push_back(text);
  }
  if (patch.size() > kMaxNotes) {
    notes.push_back(Prefix(job) + "… and " + std::to_string(patch.size() - kMaxNotes) +
                    " more parameter differences");
  }
}

void CompareRun(const std::string& label, const RunResult& base, const RunResult& cur,
                const Tolerances& tol, Comparison& out) {
  if (cur.status != "ok") {
    out.status.push_back({label, "diverged: " + cur.message});
    return;
  }
  if (base.status != "ok") {
    out.status.push_back({label, "diverged in the baseline (" + base.message + "), ok now"});
    return;
  }
  for (const auto& [metric, b] : base.metrics) {
    const ToleranceRule& rule = tol.For(cur.key, metric);
    if (rule.ignore) {
      ++out.metrics_ignored;
      continue;
    }
    const auto it = cur.metrics.find(metric);
    if (it == cur.metrics.end()) {
      out.removed_metrics.push_back({label, metric});
      continue;
    }
    ++out.metrics_checked;
    const double c = it->second;
    if (!WithinTolerance(b, c, rule)) {
      out.moved.push_back({label, metric, b, c, rule, tol.BetterOf(metric)});
    } else if (b != c && !std::isnan(b)) {
      const double rel = b == 0.0 ? std::abs(c) : std::abs(c - b) / std::abs(b);
      if (rel > out.largest_rel_within) {
        out.largest_rel_within = rel;
        out.largest_within = label + " " + metric;
      }
    }
  }
  for (const auto& [metric, c] : cur.metrics) {
    if (base.metrics.count(metric) == 0) out.added_metrics.push_back({label, metric});
  }
}

}  // namespace

bool IsJobsFolder(const ResultSet& set) { return !set.empty() && !set.contains(""); }

std::string ResultSetShape(const ResultSet& set, const std::string& path) {
  if (!IsJobsFolder(set)) {
    std::error_code ec;
    return std::filesystem::is_directory(path, ec) ? "one results folder" : "one results file";
  }
  std::string names;
  for (const auto& [job, doc] : set) names += (names.empty() ? "" : ", ") + job;
  return "a jobs folder (" + std::to_string(set.size()) + (set.size() == 1 ? " job: " : " jobs: ") + names + ")";
}

Comparison Compare(const ResultSet& baseline, const ResultSet& current, const Tolerances& tol, bool only_common) {
  if (baseline.empty() || current.empty()) throw std::invalid_argument("nothing to compare");
  Comparison out;
  out.only_common = only_common;
  // a run of one side only: left out (--only-common), else removed or added
  const auto one_side = [&](std::vector<RunChange>& list, std::vector<std::string>& left_out, const std::string& label,
                            const std::string& what) {
    if (only_common) {
      left_out.push_back(label);
    } else {
      list.push_back({label, what});
    }
  };
  out.baseline_label = SetLabel(baseline);
  out.current_label = SetLabel(current);
  out.tolerances_source = tol.source;
  std::set<std::string> jobs;
  for (const auto& [job, doc] : baseline) jobs.insert(job);
  for (const auto& [job, doc] : current) jobs.insert(job);
  for (const auto& job : jobs) {
    const auto b = baseline.find(job);
    const auto c = current.find(job);
    if (c == current.end()) {
      for (const auto& r : b->second.runs) {
        one_side(out.removed_runs, out.only_in_baseline, Prefix(job) + r.key.Label(), "job missing, " + SeedText(r.key));
      }
      continue;
    }
    if (b == baseline.end()) {
      for (const auto& r : c->second.runs) {
        one_side(out.added_runs, out.only_in_current, Prefix(job) + r.key.Label(), "new job, " + SeedText(r.key));
      }
      continue;
    }
    NoteParameterChanges(job, b->second.parameters, c->second.parameters, out.notes);
    std::map<RunKey, const RunResult*> current_runs;
    for (const auto& r : c->second.runs) current_runs[r.key] = &r;
    for (const auto& r : b->second.runs) {
      const std::string label = Prefix(job) + r.key.Label();
      const auto it = current_runs.find(r.key);
      if (it == current_runs.end()) {
        one_side(out.removed_runs, out.only_in_baseline, label, SeedText(r.key));
        continue;
      }
      ++out.runs_matched;
      CompareRun(label, r, *it->second, tol, out);
      current_runs.erase(it);
    }
    for (const auto& [key, r] : current_runs) {
      one_side(out.added_runs, out.only_in_current, Prefix(job) + key.Label(), SeedText(key));
    }
  }
  if (only_common && out.runs_matched == 0) {
    throw std::invalid_argument("--only-common: no run is on both sides (" + std::to_string(out.only_in_baseline.size()) +
                                " in the baseline, " + std::to_string(out.only_in_current.size()) +
                                " in the current results): compare results of the same scenarios, controllers, "
                                "layers and seeds");
  }
  return out;
}

namespace {

struct Section {
  std::string title;
  TextTable table;
};

std::string ToleranceText(const ToleranceRule& r) {
  return "abs " + io::FormatNumber(r.abs, 3) + ", rel " + io::FormatNumber(r.rel, 3) + " (" + r.name + ")";
}

std::string RelChange(double b, double c) {
  if (b == 0.0 || std::isnan(b) || std::isnan(c)) return "n/a";
  return io::FormatNumber(100.0 * (c - b) / std::abs(b), 3) + " %";
}

// a run's group: its label without the repetition ("ci: paper_road/smc/mr")
std::string RunGroup(const std::string& label) {
  const auto rep = label.rfind("/rep");
  return rep == std::string::npos ? label : label.substr(0, rep);
}

// the runs of one side left out by --only-common, shortened: their count, and their groups
// with the runs of each, the first kLeftOutGroups of them
std::string LeftOutText(const std::vector<std::string>& labels, const char* side) {
  constexpr std::size_t kLeftOutGroups = 6;
  if (labels.empty()) return std::string("none only in ") + side;
  std::map<std::string, std::size_t> groups;
  for (const auto& label : labels) ++groups[RunGroup(label)];
  std::string text = std::to_string(labels.size()) + (labels.size() == 1 ? " run" : " runs") + " only in " + side + " (";
  std::size_t shown = 0;
  for (const auto& [group, runs] : groups) {
    if (shown == kLeftOutGroups) break;
    text += (shown++ ? ", " : "") + group + (runs > 1 ? " ×" + std::to_string(runs) : "");
  }
  if (groups.size() > shown) text += ", … and " + std::to_string(groups.size() - shown) + " more groups";
  return text + ")";
}

// "left out (--only-common): …" for both sides; empty without --only-common
std::string LeftOutLine(const Comparison& c) {
  if (!c.only_common) return "";
  return "left out (--only-common): " + LeftOutText(c.only_in_baseline, "the baseline") + "; " +
         LeftOutText(c.only_in_current, "the current results") + "\n";
}

// the moved metrics by run group (the run label without its repetition): runs, metrics
// moved and the largest relative move
Section GroupedMoves(const Comparison& c) {
  struct Group {
    std::set<std::string> runs;
    std::size_t metrics = 0;
    const MetricChange* worst = nullptr;
    double worst_rel = -1.0;
  };
  std::map<std::string, Group> groups;
  for (const auto& m : c.moved) {
    Group& g = groups[RunGroup(m.run)];
    g.runs.insert(m.run);
    ++g.metrics;
    const double rel = m.baseline != 0.0 ? std::abs((m.current - m.baseline) / m.baseline)
                                         : std::numeric_limits<double>::infinity();
    if (!(rel <= g.worst_rel)) g.worst = &m, g.worst_rel = rel;
  }
  Section s{"metrics beyond tolerance (" + std::to_string(c.moved.size()) + " in " +
                std::to_string(groups.size()) + " groups; `--all` lists each)",
            {{"scenario/controller/layer", "runs", "metrics moved", "largest move", "change %", "direction"}, {}}};
  for (const auto& [name, g] : groups) {
    s.table.rows.push_back({name, std::to_string(g.runs.size()), std::to_string(g.metrics), g.worst->metric,
                            RelChange(g.worst->baseline, g.worst->current), g.worst->Direction()});
  }
  return s;
}

std::vector<Section> Sections(const Comparison& c, bool all) {
  std::vector<Section> out;
  if (!all && c.moved.size() > kListMovedUpTo) {
    out.push_back(GroupedMoves(c));
  } else if (!c.moved.empty()) {
    Section s{"metrics beyond tolerance (" + std::to_string(c.moved.size()) + ")",
              {{"run", "metric", "baseline", "current", "change", "change %", "tolerance", "direction"}, {}}};
    for (const auto& m : c.moved) {
      s.table.rows.push_back({m.run, m.metric, io::FormatNumber(m.baseline), io::FormatNumber(m.current),
                              io::FormatNumber(m.current - m.baseline, 3), RelChange(m.baseline, m.current),
                              ToleranceText(m.rule), m.Direction()});
    }
    out.push_back(std::move(s));
  }
  auto runs = [&](const std::vector<RunChange>& list, const std::string& title, const char* what) {
    if (list.empty()) return;
    Section s{title + " (" + std::to_string(list.size()) + ")", {{"run", what}, {}}};
    for (const auto& r : list) s.table.rows.push_back({r.run, r.what});
    out.push_back(std::move(s));
  };
  runs(c.status, "diverged runs", "status");
  runs(c.removed_runs, "runs removed", "detail");
  runs(c.removed_metrics, "metrics removed", "metric");
  runs(c.added_runs, "runs added, not a regression", "detail");
  runs(c.added_metrics, "metrics added, not a regression", "metric");
  return out;
}

std::string DriftText(const Comparison& c) {
  if (c.largest_rel_within == 0.0) {
    return c.moved.empty() ? "all compared metrics bitwise identical"
                           : "the metrics within tolerance are bitwise identical";
  }
  return "largest drift within tolerance " + io::FormatNumber(c.largest_rel_within, 3) +
         " relative (" + c.largest_within + ")";
}

std::string CountsText(const Comparison& c) {
  return std::to_string(c.runs_matched) + " runs matched, " + std::to_string(c.metrics_checked) +
         " metrics checked, " + std::to_string(c.metrics_ignored) + " ignored; " + DriftText(c);
}

}  // namespace

std::string ComparisonText(const Comparison& c, bool all) {
  std::string out = "baseline:   " + c.baseline_label + "\ncurrent:    " + c.current_label +
                    "\ntolerances: " + c.tolerances_source + "\n" + CountsText(c) + "\n" + LeftOutLine(c);
  for (const auto& s : Sections(c, all)) out += "\n" + s.title + ":\n" + s.table.Plain();
  if (!c.notes.empty()) {
    out += "\nnotes:\n";
    for (const auto& n : c.notes) out += "  " + n + "\n";
  }
  return out + "\n" + c.Verdict() + "\n";
}

std::string ComparisonMarkdown(const Comparison& c) {
  constexpr std::size_t kMaxRows = 100;  // a pull-request comment stays readable
  std::string out = "### seatbench compare: " +
                    std::string(c.Regressed() ? "**regression**" : "within tolerance") + "\n\n" +
                    "- baseline: `" + c.baseline_label + "`\n- current: `" + c.current_label +
                    "`\n- tolerances: `" + c.tolerances_source + "`\n- " + CountsText(c) + "\n" +
                    (c.only_common ? "- " + LeftOutLine(c) : "") + "\n" + c.Verdict() + "\n";
  for (const auto& s : Sections(c, false)) out += "\n#### " + s.title + "\n\n" + s.table.Markdown(kMaxRows);
  if (!c.notes.empty()) {
    out += "\n#### notes\n\n";
    for (const auto& n : c.notes) out += "- " + n + "\n";
  }
  return out;
}

Json ComparisonJson(const Comparison& c) {
  Json j;
  j["verdict"] = c.Regressed() ? "regression" : "ok";
  j["summary"] = c.Verdict();
  j["baseline"] = c.baseline_label;
  j["current"] = c.current_label;
  j["tolerances"] = c.tolerances_source;
  j["runs_matched"] = c.runs_matched;
  j["metrics_checked"] = c.metrics_checked;
  j["metrics_ignored"] = c.metrics_ignored;
  j["largest_rel_within"] = {{"value", c.largest_rel_within}, {"where", c.largest_within}};
  j["moved"] = Json::array();
  for (const auto& m : c.moved) {
    j["moved"].push_back({{"run", m.run},
                          {"metric", m.metric},
                          {"baseline", m.baseline},
                          {"current", m.current},
                          {"delta", m.current - m.baseline},
                          {"abs_tol", m.rule.abs},
                          {"rel_tol", m.rule.rel},
                          {"rule", m.rule.name},
                          {"direction", m.Direction()}});
  }
  auto list = [&](const char* key, const std::vector<RunChange>& items, const char* what) {
    j[key] = Json::array();
    for (const auto& r : items) j[key].push_back({{"run", r.run}, {what, r.what}});
  };
  list("diverged", c.status, "status");
  list("removed_runs", c.removed_runs, "detail");
  list("added_runs", c.added_runs, "detail");
  list("removed_metrics", c.removed_metrics, "metric");
  list("added_metrics", c.added_metrics, "metric");
  if (c.only_common) {
    j["only_common"] = {{"only_in_baseline", c.only_in_baseline}, {"only_in_current", c.only_in_current}};
  }
  j["notes"] = c.notes;
  return j;
}

}  // namespace seatbench::bench
