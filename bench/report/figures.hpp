#pragma once
// report.html's figures: every figure of a job (each law's PSD, time histories and tracking
// errors per input, the headline overview, the frontier, the speed and class figure, the
// latency) drawn by gnuplot in the house style (report/gnuplot.hpp) on several processes,
// and placed where they go on the page.
#include <map>
#include <string>
#include <vector>

#include "bench/engine/config.hpp"
#include "bench/report/run_plot.hpp"
#include "bench/studies/frontier.hpp"
#include "bench/studies/headline_ranking.hpp"

namespace seatbench::bench {

// one embedded figure
struct Figure {
  std::string id;
  std::string caption;
  std::string file;  // the SVG gnuplot writes
  std::string data_uri;
};

// where a figure goes on the page: an input's section, the headline, the figures' and the
// latency section, a frontier's section
std::string PlaceOf(const std::string& scenario, controllers::ActuationLayer layer);
inline constexpr const char* kPlaceHeadline = "#headline";
inline constexpr const char* kPlaceFigures = "#figures";
inline constexpr const char* kPlaceLatency = "#latency";
std::string FrontierPlace(const Frontier& f);

// time histories are drawn over the first kDrawWindow_s of the plot window, from at most
// kMaxTimeSamples samples (every k-th sample)
inline constexpr double kDrawWindow_s = 2.0;
inline constexpr std::size_t kMaxTimeSamples = 300;

struct ReportFigures {
  std::map<std::string, std::vector<Figure>> placed;  // place → figures in drawing order
  bool drawn = false;  // gnuplot drew them (else `note` says why none are shown)
  std::string note;
};

// every figure of a job's report; the figures of the metrics only when the job kept plots
ReportFigures DrawReportFigures(const Config& config, const std::vector<RunRecord>& records,
                                const std::vector<RunPlot>& plots, const std::vector<Frontier>& frontiers,
                                const std::vector<HeadlineGroup>& headline, const std::vector<LatencyRow>& latency,
                                const std::string& gnuplot, int jobs);

// a figure as HTML (<figure> with its caption and the SVG as a data URI)
std::string FigureHtml(const Figure& f);

}  // namespace seatbench::bench
