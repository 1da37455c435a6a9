// seatbench realtime and seatbench plant-server: the control model on a wall-clock period,
// with the plant in this process or behind a UDP link, and the reference plant for that link.
#include <cmath>
#include <iostream>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/cli/interrupt.hpp"
#include "bench/engine/preset.hpp"
#include "bench/report/realtime_report.hpp"
#include "bench/report/text_table.hpp"
#include "bench/results/atomic_output.hpp"
#include "bench/results/results_io.hpp"

namespace seatbench::bench {

namespace {

// what both ends of a plant link configure alike: the parameters, the scenario and its
// road, the layer, the duration
struct PlantOptions {
  JobSettings settings;
  std::string scenario = "paper_road";
  std::string layer = "mr";
};

void AddPlantOptions(CLI::App& cmd, PlantOptions& o) {
  o.settings.duration_s = 10.0;
  cmd.add_option("--preset", o.settings.preset,
                 "parameter preset applied before --params: " + PresetNames() + ", or a preset file (.json)");
  cmd.add_option("--params", o.settings.params_file, "JSON parameter file over the embedded defaults")
      ->check(CLI::ExistingFile);
  cmd.add_option("--scenario", o.scenario, "the excitation (seatbench list scenarios); a random one's road is "
                 "repetition 0 of a matrix with the same --seed")
      ->capture_default_str();
  cmd.add_option("--layer", o.layer, "actuation layer: ideal_active, ideal_semiactive, mr, hil")->capture_default_str();
  cmd.add_option("--duration", o.settings.duration_s, "simulated seconds (one control period of plant per cycle)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--seed", o.settings.seed, "base seed of the random roads (default: 1, or the file's)")
      ->check(SeedValidator());
}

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
  if (!CLI::detail::lexical_cast(number, v) || !std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument("--period '" + text + "': expected a time like 1ms, 500us or 0.002s");
  }
  return static_cast<std::int64_t>(std::llround(v * scale));
}

}  // namespace

CliCommand AddRealtimeCommand(CLI::App& app) {
  struct State {
    PlantOptions plant;
    std::string controller = "backstepping_smc";
    std::string period;
    int priority = 0;
    int cpu = -1;
    bool no_mlock = false;
    std::string plant_endpoint;
    double link_timeout_s = 1.0;
    std::string out_dir = "results/out/realtime";
    bool save_series = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "realtime",
      "Run one controller on a wall-clock period (default 1 kHz) with absolute deadlines (clock_nanosleep on "
      "CLOCK_MONOTONIC), the plant simulated in this process or behind a UDP link (--plant; seatbench plant-server "
      "is the reference peer), and report the deadlines: wake-up latency, compute and response time (mean, p50, "
      "p99, p99.9, max), misses, overruns, a histogram. Writes realtime.json (the run's metrics and the deadline "
      "statistics), report.html and histogram.csv.");
  AddPlantOptions(*cmd, st->plant);
  cmd->add_option("--controller", st->controller, "the law (seatbench list controllers)")->capture_default_str();
  cmd->add_option("--period", st->period,
                  "wall-clock period of a cycle, e.g. 1ms, 500us (default: the control period, simulation.dt_ctrl_s: "
                  "real time)");
  cmd->add_option("--rt-priority", st->priority,
                  "SCHED_FIFO priority 1-99 for the loop (needs CAP_SYS_NICE; refused: said once, normal priority)");
  cmd->add_option("--cpu", st->cpu, "pin the loop to this CPU (refused: said once, any CPU)");
  cmd->add_flag("--no-mlock", st->no_mlock, "do not lock the process's memory (mlockall)");
  cmd->add_option("--plant", st->plant_endpoint,
                  "the plant at HOST:PORT over UDP (seatbench plant-server, or a rig speaking the protocol in the "
                  "README); default: simulated in this process");
  cmd->add_option("--link-timeout", st->link_timeout_s, "seconds without a datagram from the plant before giving up")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", st->out_dir, "results folder (replaced atomically when the run completes)")->capture_default_str();
  cmd->add_flag("--save-series", st->save_series, "also write series.csv (every signal at the control rate)");
  return {cmd, [st] {
            PlantSetup p = MakePlant(st->plant);
            CheckResultsDirReplaceable(st->out_dir);
            RealtimeOptions o;
            o.period_ns = st->period.empty() ? static_cast<std::int64_t>(std::llround(p.run.spec.sim.dt_ctrl_s * 1e9))
                                             : ParsePeriod(st->period);
            o.rt = {!st->no_mlock, st->priority, st->cpu};
            if (!st->plant_endpoint.empty()) o.plant = link::ParseEndpoint(st->plant_endpoint, "--plant");
            o.link_timeout_s = st->link_timeout_s;
            o.plant_id = p.run.fingerprint;
            o.stop = &InstallInterruptHandler();
            const double total_s = p.run.spec.sim.duration_s;
            o.progress = [&](std::int64_t done, std::int64_t) {
              std::cerr << "realtime: " << FormatNumber(static_cast<double>(done) * static_cast<double>(o.period_ns) * 1e-9, 4)
                        << " s of about " << FormatNumber(total_s * static_cast<double>(o.period_ns) * 1e-9 / p.run.spec.sim.dt_ctrl_s, 4)
                        << " s\n";
            };
            const auto law = p.config.MakeController(st->controller);
            const RealtimeOutput out = RunRealtime(p.run.spec, *law, p.run.road, o, SeriesLog::kAll);
            for (const std::string& r : out.grant.refusals) std::cerr << "note: " << r << "\n";
            if (out.run.stopped) {
              std::cerr << "interrupted after " << out.run.series.size() << " samples; nothing written\n";
              return 130;
            }
            RunRecord record;
            record.controller = st->controller;
            record.scenario = st->plant.scenario;
            record.layer = p.layer;
            record.seed = p.run.road_seed;
            record.Take(out.run, p.run.spec, p.config.analysis);
            record.wall_s = out.run.timing.wall_s;
            const std::string plant_url = o.plant ? "udp://" + o.plant->Text() : "";
            RealtimeRunInfo info{st->controller, st->plant.scenario, st->plant.layer,
                                 o.plant ? plant_url : "this process", p.run.spec.sim.duration_s};
            Json doc = RunJson(record, DescribeConfig(p.config, {st->controller}, {st->plant.scenario}));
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
            if (st->save_series) files["series.csv"] = SeriesCsv(out.run.series);
            WriteResultsDir(st->out_dir, files);
            std::cout << RealtimeHeadline(info, out, record.metrics);
            if (!note.empty()) std::cerr << "note: " << note << "\n";
            std::cerr << "wrote " << st->out_dir << " (realtime.json, report.html, histogram.csv"
                      << (st->save_series ? ", series.csv" : "") << ")\n";
            return out.run.status == RunStatus::kDiverged ? 1 : 0;
          }};
}

CliCommand AddPlantServerCommand(CLI::App& app) {
  struct State {
    PlantOptions plant;
    std::string listen = "127.0.0.1:47800";
    double timeout_periods = 3.0;
    double idle_timeout_s = 1.0;
    int sessions = 0;
    std::vector<std::uint32_t> drop_commands, drop_measurements;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "plant-server",
      "Serve the plant of a scenario over UDP for `seatbench realtime --plant`: the same 3-DOF model, damper and "
      "log as a simulated run, one control period per command; a command missing at its timeout holds the last "
      "one (counted). Start both ends with the same parameters, scenario, layer and duration.");
  AddPlantOptions(*cmd, st->plant);
  cmd->add_option("--listen", st->listen, "HOST:PORT to listen on (port 0: any free one, printed)")->capture_default_str();
  cmd->add_option("--timeout", st->timeout_periods,
                  "a command not there this many of the controller's periods after its measurement is missing: the "
                  "plant holds the last one")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--idle-timeout", st->idle_timeout_s, "seconds without any command that end a session")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--sessions", st->sessions, "sessions to serve, then exit (0: until interrupted)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--drop-command", st->drop_commands,
                  "ignore the command answering these samples as if lost (testing the link; comma separated)")
      ->delimiter(',');
  cmd->add_option("--drop-measurement", st->drop_measurements,
                  "do not send these samples' measurements (testing the link; comma separated)")
      ->delimiter(',');
  return {cmd, [st] {
            const PlantSetup p = MakePlant(st->plant);
            PlantServerOptions o;
            o.listen = link::ParseEndpoint(st->listen, "--listen");
            o.timeout_periods = st->timeout_periods;
            o.idle_timeout_s = st->idle_timeout_s;
            o.plant_id = p.run.fingerprint;
            o.sessions = st->sessions;
            o.drop_commands = st->drop_commands;
            o.drop_measurements = st->drop_measurements;
            o.stop = &InstallInterruptHandler();
            o.on_listening = [&](int port) {
              std::cerr << "plant-server: listening on udp://" << o.listen.host << ":" << port << " (" << st->plant.scenario
                        << ", " << st->plant.layer << ", " << FormatNumber(p.run.spec.sim.duration_s, 6) << " s)" << std::endl;
            };
            o.log = [](const std::string& line) { std::cerr << "plant-server: " << line << std::endl; };
            RunPlantServer(p.run.spec, p.run.road, o);
            return 0;
          }};
}

}  // namespace seatbench::bench
