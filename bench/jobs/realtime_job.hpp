#pragma once
// `seatbench realtime` and `seatbench plant-server`, whole: the plant both ends set up alike,
// the paced loop or the server with its progress and refusals on stderr, realtime.json,
// report.html and histogram.csv written.
#include <cstdint>
#include <string>
#include <vector>

#include "bench/jobs/job.hpp"

namespace seatbench::bench {

// what both ends of a plant link configure alike: the parameters, the scenario and its
// road, the layer, the duration
struct PlantOptions {
  JobSettings settings;
  std::string scenario = "paper_road";
  std::string layer = "mr";
};

struct RealtimeRequest {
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

// runs the loop; returns 0, 1 when the run diverged, 130 when interrupted (nothing written)
int RunRealtimeJob(const RealtimeRequest& r);

struct PlantServerRequest {
  PlantOptions plant;
  std::string listen = "127.0.0.1:47800";
  double timeout_periods = 3.0;
  double idle_timeout_s = 1.0;
  int sessions = 0;
  std::vector<std::uint32_t> drop_commands, drop_measurements;
};

// serves sessions until `sessions` are done or a signal arrives; returns 0
int RunPlantServerJob(const PlantServerRequest& r);

}  // namespace seatbench::bench
