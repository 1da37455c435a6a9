#include "bench/report/svg.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include "bench/report/report_parts.hpp"

namespace seatbench::bench {

namespace {

// the coordinates of a path's d='…' to 0.1 px (gnuplot writes 0.01 px)
std::string RoundPathData(const std::string& line) {
  const auto d = line.find(" d='");
  if (d == std::string::npos) return line;
  const auto end = line.find('\'', d + 4);
  if (end == std::string::npos) return line;
  std::string out = line.substr(0, d + 4);
  std::size_t i = d + 4;
  while (i < end) {
    if (std::isdigit(static_cast<unsigned char>(line[i]))) {
      std::size_t j = i;
      while (j < end && (std::isdigit(static_cast<unsigned char>(line[j])) || line[j] == '.')) ++j;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f", std::strtod(line.substr(i, j - i).c_str(), nullptr));
      out += buf;
      i = j;
    } else {
      out += line[i++];
    }
  }
  return out + line.substr(end);
}

}  // namespace

std::string MinifySvg(const std::string& svg) {
  std::vector<std::string> lines;
  std::map<std::string, std::string> classes;  // attributes → class
  std::istringstream in(svg);
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    line = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    if (line.starts_with("<title>") || line.starts_with("<desc>")) continue;
    const auto opening_group = [](const std::string& l) {
      return l.starts_with("<g ") && l.ends_with(">") && !l.ends_with("/>") && l.find('<', 1) == std::string::npos;
    };
    const bool opening = opening_group(line);
    if (line == "</g>" && !lines.empty() && opening_group(lines.back())) {
      lines.pop_back();  // an empty group
      continue;
    }
    if (line.starts_with("<path ")) line = RoundPathData(line);
    if (opening && line.find("stroke-linecap=") != std::string::npos && line.find('\'') == std::string::npos) {
      const std::string attributes = line.substr(3, line.size() - 4);
      const auto [it, added] = classes.emplace(attributes, "c" + std::to_string(classes.size()));
      line = "<g class=\"" + it->second + "\">";
    }
    lines.push_back(std::move(line));
  }
  if (std::find(lines.begin(), lines.end(), "<defs>") == lines.end()) return svg;  // nowhere for the rules
  // the classes' rules: name="value" pairs as name:value
  std::string css = "<style>";
  for (const auto& [attributes, name] : classes) {
    css += "." + name + "{";
    std::size_t pos = 0;
    while (true) {
      const auto eq = attributes.find("=\"", pos);
      if (eq == std::string::npos) break;
      const auto end = attributes.find('"', eq + 2);
      const auto start = attributes.find_first_not_of(' ', pos);
      css += attributes.substr(start, eq - start) + ":" + attributes.substr(eq + 2, end - eq - 2) + ";";
      pos = end + 1;
    }
    css += "}";
  }
  css += "</style>";
  std::string out;
  out.reserve(svg.size() / 2);
  bool styled = false;
  for (const std::string& l : lines) {
    if (!styled && l == "<defs>") {
      out += css + "\n";
      styled = true;
    }
    out += l + "\n";
  }
  return out;
}

std::string SvgDataUri(const std::string& svg) {
  // '&' as the HTML attribute needs it, the others as the URI does
  return "data:image/svg+xml;charset=utf-8," +
         report_parts::Substitute(svg, {{'%', "%25"}, {'#', "%23"}, {'"', "%22"}, {'<', "%3C"}, {'>', "%3E"}, {'\n', "%0A"},
                          {'\t', "%09"}, {'&', "&amp;"}});
}

}  // namespace seatbench::bench
