// seatbench realtime and seatbench plant-server: the control model on a wall-clock period,
// with the plant in this process or behind a UDP link, and the reference plant for that link.
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/realtime_job.hpp"

namespace seatbench::bench {

CliCommand AddRealtimeCommand(CLI::App& app) {
  auto st = std::make_shared<RealtimeRequest>();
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
  return {cmd, [st] { return RunRealtimeJob(*st); }};
}

CliCommand AddPlantServerCommand(CLI::App& app) {
  auto st = std::make_shared<PlantServerRequest>();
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
  return {cmd, [st] { return RunPlantServerJob(*st); }};
}

}  // namespace seatbench::bench
