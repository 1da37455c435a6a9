#include "bench/jobs/realtime_job.hpp"

#include <cmath>
#include <iostream>

#include "bench/jobs/interrupt.hpp"
#include "bench/realtime/realtime.hpp"
#include "bench/report/realtime_report.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/results_io.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace {

struct PlantSetup {
  Config config;
  controllers::ActuationLayer layer{};
  ScenarioRun run;
};

PlantSetup MakePlant(const PlantOptions& o) {
  PlantSetup p;
  p.config = ApplyJobSettings(Config{}, o.settings);
  p.layer = ParseLayers({o.layer}).front();
  p.run = MakeScenarioRun(p.config, o.scenario, p.layer);
  return p;
}

// "1", "0.5", "250us", "1ms" → nanoseconds (a bare number is milliseconds)
std::int64_t ParsePeriod(const std::string& text) {
  std::string number = text;
  double scale = 1e6;
  for (const auto& [suffix, s] : {std::pair<const char*, double>{"us", 1e3}, {"ms", 1e6}, {"s", 1e9}}) {
    const std::string x = suffix;
    if (number.size() > x.size() && number.compare(number.size() - x.size(), x.size(), x) == 0) {
      number.resize(number.size() - x.size());
      scale = s;
      break;
    }
  }
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != number.size() || !std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument("--period '" + text + "': expected a time like 1ms, 500us or 0.002s");
  }
  return static_cast<std::int64_t>(std::llround(v * scale));
}

}  // namespace

int RunRealtimeJob(const RealtimeRequest& r) {
  PlantSetup p = MakePlant(r.plant);
  CheckResultsDirReplaceable(r.out_dir);
  RealtimeOptions o;
  o.period_ns = r.period.empty() ? static_cast<std::int64_t>(std::llround(p.run.spec.sim.dt_ctrl_s * 1e9))
                                   : ParsePeriod(r.period);
  o.rt = {!r.no_mlock, r.priority, r.cpu};
  if (!r.plant_endpoint.empty()) o.plant = link::ParseEndpoint(r.plant_endpoint, "--plant");
  o.link_timeout_s = r.link_timeout_s;
  o.plant_id = p.run.fingerprint;
  o.stop = &InstallInterruptHandler();
  const double total_s = p.run.spec.sim.duration_s;
  o.progress = [&](std::int64_t done, std::int64_t) {
    std::cerr << "realtime: " << io::FormatNumber(static_cast<double>(done) * static_cast<double>(o.period_ns) * 1e-9, 4)
              << " s of about " << io::FormatNumber(total_s * static_cast<double>(o.period_ns) * 1e-9 / p.run.spec.sim.dt_ctrl_s, 4)
              << " s\n";
  };
  const auto law = p.config.MakeController(r.controller);
  const RealtimeOutput out = RunRealtime(p.run.spec, *law, p.run.road, o, SeriesLog::kAll);
  for (const std::string& refusal : out.grant.refusals) std::cerr << "note: " << refusal << "\n";
  if (out.run.stopped) {
    std::cerr << "interrupted after " << out.run.series.size() << " samples; nothing written\n";
    return 130;
  }
  RunRecord record;
  record.controller = r.controller;
  record.scenario = r.plant.scenario;
  record.layer = p.layer;
  record.seed = p.run.road_seed;
  record.Take(out.run, p.run.spec, p.config.analysis);
  record.wall_s = out.run.timing.wall_s;
  const std::string plant_url = o.plant ? "udp://" + o.plant->Text() : "";
  RealtimeRunInfo info{r.controller, r.plant.scenario, r.plant.layer,
                       o.plant ? plant_url : "this process", p.run.spec.sim.duration_s};
  Json doc = RunJson(record, DescribeConfig(p.config, {r.controller}, {r.plant.scenario}));
  Json rt = {{"plant", o.plant ? plant_url : "in_process"},
             {"scheduling", out.grant.ToJson()},
             {"deadlines", out.deadlines.ToJson()}};
  if (o.plant) {
    rt["link"] = out.link->ToJson();
  } else {
    rt["held_commands"] = out.held_commands;
  }
  doc["realtime"] = rt;
  std::string note;
  std::map<std::string, std::string> files{
      {"realtime.json", doc.dump(2) + "\n"},
      {"histogram.csv", DeadlineHistogramCsv(out.deadlines)},
      {"report.html", RealtimeReportHtml(info, out, record.metrics, "", note)}};
  if (r.save_series) files["series.csv"] = SeriesCsv(out.run.series);
  WriteResultsDir(r.out_dir, files);
  std::cout << RealtimeHeadline(info, out, record.metrics);
  if (!note.empty()) std::cerr << "note: " << note << "\n";
  std::cerr << "wrote " << r.out_dir << " (realtime.json, report.html, histogram.csv"
            << (r.save_series ? ", series.csv" : "") << ")\n";
  return out.run.status == RunStatus::kDiverged ? 1 : 0;
}

int RunPlantServerJob(const PlantServerRequest& r) {
  const PlantSetup p = MakePlant(r.plant);
  PlantServerOptions o;
  o.listen = link::ParseEndpoint(r.listen, "--listen");
  o.timeout_periods = r.timeout_periods;
  o.idle_timeout_s = r.idle_timeout_s;
  o.plant_id = p.run.fingerprint;
  o.sessions = r.sessions;
  o.drop_commands = r.drop_commands;
  o.drop_measurements = r.drop_measurements;
  o.stop = &InstallInterruptHandler();
  o.on_listening = [&](int port) {
    std::cerr << "plant-server: listening on udp://" << o.listen.host << ":" << port << " (" << r.plant.scenario
              << ", " << r.plant.layer << ", " << io::FormatNumber(p.run.spec.sim.duration_s, 6) << " s)" << std::endl;
  };
  o.log = [](const std::string& line) { std::cerr << "plant-server: " << line << std::endl; };
  RunPlantServer(p.run.spec, p.run.road, o);
  return 0;
}

}  // namespace seatbench::bench
