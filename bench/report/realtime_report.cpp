#include "bench/report/realtime_report.hpp"

#include <algorithm>
#include <sstream>

#include "bench/report/gnuplot.hpp"
#include "bench/report/html_report.hpp"
#include "bench/report/text_table.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

std::string Us(double seconds) { return io::FormatWith("%.1f", seconds * 1e6); }

std::string Pct(std::int64_t part, std::int64_t whole) {
  return io::FormatWith("%.3f", whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0) + " %";
}

double MetricOr(const Metrics& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

}  // namespace

std::string RealtimeHeadline(const RealtimeRunInfo& info, const RealtimeOutput& out, const Metrics& metrics) {
  const DeadlineStats& d = out.deadlines;
  std::ostringstream s;
  s << "realtime: " << info.controller << " on " << info.scenario << " (" << info.layer << "), "
    << io::FormatNumber(info.duration_s, 6) << " s of plant, the plant in " << info.plant << "\n";
  s << "  period " << Us(d.period_s) << " µs (mean " << io::FormatWith("%.2f", d.mean_period_s * 1e6) << " µs over "
    << d.cycles << " cycles); " << out.grant.scheduler;
  if (out.grant.priority > 0) s << " priority " << out.grant.priority;
  s << ", memory " << (out.grant.memory_locked ? "locked" : "not locked") << ", "
    << (out.grant.cpu >= 0 ? "CPU " + std::to_string(out.grant.cpu) : std::string("any CPU")) << ", timer slack "
    << out.grant.timer_slack_ns << " ns\n";
  for (const std::string& r : out.grant.refusals) s << "  refused: " << r << "\n";
  s << "  deadlines: " << d.misses << " missed of " << d.cycles << " (" << Pct(d.misses, d.cycles)
    << "), longest run " << d.longest_miss_run << "; " << d.overruns << " overruns";
  if (!out.link) s << "; " << out.held_commands << " late commands held";
  s << "\n";
  TextTable t;
  t.header = {"  (µs)", "mean", "p50", "p99", "p99.9", "max"};
  const auto row = [&](const char* name, const LatencyStats& x) {
    t.rows.push_back({std::string("  ") + name, Us(x.mean_s), Us(x.p50_s), Us(x.p99_s), Us(x.p999_s), Us(x.max_s)});
  };
  row("wake-up latency", d.wake_latency);
  row("compute", d.compute);
  row("response", d.response);
  row("cycle", d.cycle);
  if (out.link) row("link round trip", out.link->round_trip);
  s << t.Plain(false);
  if (out.link) {
    const LinkStats& l = *out.link;
    s << "  link: " << l.measurements << " measurements, " << l.starved_cycles << " cycles without one, "
      << l.stale_datagrams << " stale, " << l.rows_filled << " rows lost; the plant held " << l.commands_missed_by_plant
      << " missing commands\n";
  }
  if (out.run.status == RunStatus::kDiverged) s << "  DIVERGED: " << out.run.message << "\n";
  if (out.run.stopped) s << "  stopped early: " << out.run.series.size() << " samples\n";
  s << "  comfort: a_w " << io::FormatNumber(MetricOr(metrics, "seat_a_w_m_per_s2"), 4) << " m/s², seat acceleration RMS "
    << io::FormatNumber(MetricOr(metrics, "seat_accel_rms_m_per_s2"), 4) << " m/s², peak stroke "
    << io::FormatNumber(MetricOr(metrics, "stroke_max_abs_m") * 1e3, 4) << " mm\n";
  return s.str();
}

std::string DeadlineHistogramCsv(const DeadlineStats& stats) {
  std::size_t used = stats.histogram.size();
  while (used > 0 && stats.histogram[used - 1] == 0) --used;
  std::ostringstream s;
  s << "response_us,count\n";
  for (std::size_t i = 0; i < used; ++i) {
    s << io::FormatNumber(static_cast<double>(i) * stats.histogram_bin_us, 10) << "," << stats.histogram[i] << "\n";
  }
  return s.str();
}

std::string RealtimeReportHtml(const RealtimeRunInfo& info, const RealtimeOutput& out, const Metrics& metrics,
                               const std::string& gnuplot, std::string& note) {
  const DeadlineStats& d = out.deadlines;
  std::ostringstream body;
  body << "<pre>" << HtmlEscape(RealtimeHeadline(info, out, metrics)) << "</pre>\n";
  // the histogram on a log scale, the period (the budget) as a line
  std::ostringstream data;
  double last_us = 0.0;
  for (std::size_t i = 0; i < d.histogram.size(); ++i) {
    if (d.histogram[i] == 0) continue;
    data << (static_cast<double>(i) + 0.5) * d.histogram_bin_us << " " << d.histogram[i] << "\n";
    last_us = static_cast<double>(i + 1) * d.histogram_bin_us;
  }
  const double period_us = d.period_s * 1e6;
  const double x_max = std::max(last_us, period_us) * 1.05;
  std::ostringstream script;
  script << "set encoding utf8\n" << FigureStart(FigureFormat::kSvg, "histogram.svg", 900, 420)
         << "set logscale y\nset yrange [0.8:*]\nset xrange [0:" << x_max << "]\n"
         << "set xlabel 'response time: command ready after the release (µs)'\nset ylabel 'cycles'\n"
         << "set style fill solid 0.6 noborder\nset boxwidth " << d.histogram_bin_us << "\n"
         << "set arrow from " << period_us << ", graph 0 to " << period_us
         << ", graph 1 nohead lw 2 lc rgb '" << kFigureLimit << "'\n"
         << "set label 'budget: the period, " << io::FormatNumber(period_us, 6) << " µs' at " << period_us
         << ", graph 0.92 right offset -1,0 tc rgb '" << kFigureLimit << "'\n"
         << "plot 'hist.dat' using 1:2 with boxes lc rgb '" << kFigurePalette[0] << "' title 'cycles per " << io::FormatNumber(d.histogram_bin_us, 3)
         << " µs bin (the last bin: " << io::FormatNumber(static_cast<double>(d.histogram.size() - 1) * d.histogram_bin_us, 6)
         << " µs and beyond)'\n";
  const GnuplotResult g = RunGnuplot(GnuplotCommand(gnuplot), script.str(), {{"hist.dat", data.str()}}, {"histogram.svg"});
  body << "<h2>Response time</h2>\n";
  if (g.ok) {
    body << "<figure><img alt='response-time histogram' src='data:image/svg+xml;base64,"
         << Base64(g.outputs.at("histogram.svg")) << "'><figcaption>Each cycle's response time (wake-up latency + "
         << "compute); a cycle to the right of the line missed its deadline.</figcaption></figure>\n";
  } else {
    note = "the histogram is not drawn: " + g.message;
    body << "<p>" << HtmlEscape(note) << " (histogram.csv has its data)</p>\n";
  }
  body << "<h2>Metrics</h2>\n<table>\n<tr><th>metric</th><th>value</th></tr>\n";
  for (const auto& [key, value] : metrics) {
    body << "<tr><td>" << HtmlEscape(key) << "</td><td>" << io::FormatNumber(value, 6) << "</td></tr>\n";
  }
  body << "</table>\n";
  return HtmlPage("seatbench realtime: " + info.controller + " on " + info.scenario, body.str());
}

}  // namespace seatbench::bench
