#pragma once
// Pieces the report's renderers share (report.html's page, its figures, its comfort tables):
// a metric by name, band labels, HTML escaping, and the (scenario, layer) groups of a job.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/engine/run_record.hpp"

namespace seatbench::bench::report_parts {

using controllers::ActuationLayer;


// the metric, NaN when absent
inline double At(const Metrics& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::nan("") : it->second;
}

inline std::string BandLabel(const Band& b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g-%g Hz", b.lo_hz, b.hi_hz);
  return buf;
}

// `text` with each character of `table` replaced by its text
inline std::string Substitute(std::string_view text, std::initializer_list<std::pair<char, std::string_view>> table) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (const char c : text) {
    const auto it = std::find_if(table.begin(), table.end(), [c](const auto& e) { return e.first == c; });
    if (it == table.end()) {
      out += c;
    } else {
      out += it->second;
    }
  }
  return out;
}

inline std::string Escape(std::string_view text) {
  return Substitute(text, {{'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}});
}

struct Group {
  std::string scenario;
  ActuationLayer layer;
  bool operator==(const Group&) const = default;
};

// (scenario, layer) groups in the order the matrix ran them
template <class Run>
std::vector<Group> GroupsOf(const std::vector<Run>& runs) {
  std::vector<Group> groups;
  for (const Run& r : runs) {
    const Group g{r.scenario, r.layer};
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  return groups;
}

// controllers of one group in run order
inline std::vector<std::string> ControllersOf(const std::vector<RunRecord>& records, const Group& g) {
  std::vector<std::string> out;
  for (const RunRecord& r : records) {
    if (r.scenario == g.scenario && r.layer == g.layer &&
        std::find(out.begin(), out.end(), r.controller) == out.end()) {
      out.push_back(r.controller);
    }
  }
  return out;
}

inline int PassiveRuns(const std::vector<RunRecord>& records, const Group& g) {
  return static_cast<int>(std::count_if(records.begin(), records.end(), [&](const RunRecord& r) {
    return r.scenario == g.scenario && r.layer == g.layer && r.controller == "passive";
  }));
}

// a number for gnuplot's data files: 9 significant digits, NaN (gnuplot's missing value) when not finite
inline std::string Num9(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace seatbench::bench::report_parts
