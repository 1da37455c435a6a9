#include "bench/regression/history.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "bench/results/atomic_output.hpp"
#include "bench/regression/compare.hpp"
#include "bench/engine/config.hpp"
#include "bench/report/text_table.hpp"
#include "io/input_file.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace fs = std::filesystem;
using plant::RejectUnknownKeys;
using plant::RequireObject;
using plant::ThrowAtPath;

bool IsKeyMetric(const std::string& metric) {
  static const std::set<std::string> kKeys{
      "seat_accel_rms_m_per_s2", "seat_accel_rms_m_per_s2_reduction_pct",
      "seat_vel_rms_m_per_s",    "seat_vel_rms_m_per_s_reduction_pct",
      "seat_disp_rms_m",         "seat_disp_rms_m_reduction_pct",
      "seat_a_w_m_per_s2",       "seat_a_w_m_per_s2_reduction_pct",
      "seat_vdv_m_per_s1_75",    "seat_accel_band_4_12hz_rms_m_per_s2",
      "diverged_count"};
  return kKeys.count(metric) > 0;
}

HistoryEntry MakeHistoryEntry(const ResultSet& results, const std::string& source,
                              const std::string& recorded_utc) {
  if (results.empty()) throw std::invalid_argument(source + ": no results");
  const Json& build = results.begin()->second.build;
  HistoryEntry e;
  e.revision = build["git_revision"].get<std::string>();
  e.dirty = build["git_dirty"].get<bool>();
  e.compiler = build["compiler"].get<std::string>();
  e.build_type = build["build_type"].get<std::string>();
  e.host = build["host"].get<std::string>();
  e.recorded_utc = recorded_utc;
  e.source = source;
  for (const auto& [job, doc] : results) {
    if (doc.build["git_revision"] != build["git_revision"]) {
      throw std::invalid_argument(doc.source + ": written by revision " +
                                  doc.build["git_revision"].get<std::string>() + ", not " +
                                  e.revision + " like the rest; a history line is one revision");
    }
    for (const auto& run : doc.runs) {
      Metrics& m = e.runs[(job.empty() ? "" : job + ": ") + run.key.Label()];
      for (const auto& [name, value] : run.metrics) {
        if (IsKeyMetric(name)) m[name] = value;
      }
    }
  }
  return e;
}

Json HistoryEntryJson(const HistoryEntry& e) {
  Json runs = Json::object();
  for (const auto& [label, metrics] : e.runs) runs[label] = metrics;
  return {{"revision", e.revision}, {"dirty", e.dirty},         {"recorded_utc", e.recorded_utc},
          {"compiler", e.compiler}, {"build_type", e.build_type}, {"host", e.host},
          {"source", e.source},     {"runs", runs}};
}

HistoryEntry ParseHistoryEntry(const Json& j, const std::string& where) {
  try {
    RequireObject(j, "$");
    RejectUnknownKeys(j, "$",
                      {"revision", "dirty", "recorded_utc", "compiler", "build_type", "host", "source", "runs"});
    HistoryEntry e;
    auto text = [&](const char* key) {
      if (!j.contains(key) || !j[key].is_string()) ThrowAtPath(std::string("$.") + key, "expected a string");
      return j[key].get<std::string>();
    };
    e.revision = text("revision");
    e.recorded_utc = text("recorded_utc");
    e.compiler = text("compiler");
    e.build_type = text("build_type");
    e.host = text("host");
    e.source = text("source");
    if (!j.contains("dirty") || !j["dirty"].is_boolean()) ThrowAtPath("$.dirty", "expected true or false");
    e.dirty = j["dirty"].get<bool>();
    if (!j.contains("runs")) ThrowAtPath("$", "missing key \"runs\"");
    RequireObject(j["runs"], "$.runs");
    for (const auto& run : j["runs"].items()) {
      const std::string path = "$.runs." + run.key();
      RequireObject(run.value(), path);
      Metrics& m = e.runs[run.key()];
      for (const auto& metric : run.value().items()) {
        const Json& v = metric.value();
        if (!v.is_number() && !v.is_null()) ThrowAtPath(path + "." + metric.key(), "expected a number or null");
        m[metric.key()] = v.is_null() ? std::nan("") : v.get<double>();
      }
    }
    return e;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

std::vector<HistoryEntry> LoadHistory(const std::string& path) {
  std::vector<HistoryEntry> entries;
  if (!fs::exists(path)) return entries;
  std::istringstream in = io::OpenInputStream(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    entries.push_back(ParseHistoryEntry(ParseJsonText(line, where), where));
  }
  return entries;
}

std::vector<HistoryEntry> UpsertHistory(std::vector<HistoryEntry> entries, HistoryEntry e) {
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const HistoryEntry& old) { return old.revision == e.revision; });
  if (it != entries.end()) {
    // the same revision again: its runs replace theirs, another job's runs stay
    for (auto& [label, metrics] : it->runs) e.runs.try_emplace(label, std::move(metrics));
    *it = std::move(e);
  } else {
    entries.push_back(std::move(e));
  }
  return entries;
}

void SaveHistory(const std::string& path, const std::vector<HistoryEntry>& entries) {
  std::string text;
  for (const auto& e : entries) text += HistoryEntryJson(e).dump() + "\n";
  WriteFileAtomic(path, text);
}

std::string HistoryTable(const std::vector<HistoryEntry>& entries, const std::string& metric_glob,
                         const std::string& run_glob, std::size_t last) {
  const std::size_t first = entries.size() > last ? entries.size() - last : 0;
  TextTable table;
  table.header = {"run", "metric"};
  for (std::size_t i = first; i < entries.size(); ++i) {
    table.header.push_back(entries[i].revision.substr(0, 8) + (entries[i].dirty ? "+" : ""));
  }
  table.header.emplace_back("change %");
  // every series present in any shown entry, in label order
  std::map<std::string, std::set<std::string>> series;
  for (std::size_t i = first; i < entries.size(); ++i) {
    for (const auto& [run, metrics] : entries[i].runs) {
      if (!GlobMatch(run_glob, run)) continue;
      for (const auto& [metric, value] : metrics) {
        if (GlobMatch(metric_glob, metric)) series[run].insert(metric);
      }
    }
  }
  for (const auto& [run, metrics] : series) {
    for (const auto& metric : metrics) {
      std::vector<std::string> row{run, metric};
      double first_value = std::nan("");
      double last_value = std::nan("");
      for (std::size_t i = first; i < entries.size(); ++i) {
        const auto r = entries[i].runs.find(run);
        if (r == entries[i].runs.end() || r->second.count(metric) == 0) {
          row.emplace_back("-");
          continue;
        }
        const double value = r->second.at(metric);
        row.push_back(io::FormatNumber(value, 6));
        if (std::isnan(first_value)) first_value = value;
        last_value = value;
      }
      row.push_back(first_value == 0.0 || std::isnan(first_value)
                        ? "n/a"
                        : io::FormatNumber(100.0 * (last_value - first_value) / std::abs(first_value), 3));
      table.rows.push_back(std::move(row));
    }
  }
  std::string out;
  for (std::size_t i = first; i < entries.size(); ++i) {
    const HistoryEntry& e = entries[i];
    out += e.revision.substr(0, 8) + (e.dirty ? "+" : " ") + " " + e.recorded_utc + "  " + e.compiler +
           " " + e.build_type + " on " + e.host + "  (" + e.source + ")\n";
  }
  if (table.rows.empty()) return out + "no series matches --metric " + metric_glob + " --run " + run_glob + "\n";
  return out + "\n" + table.Plain();
}

}  // namespace seatbench::bench
