// The frontier code against an independent seat-rig model (a 1-DOF seat on an ISO 7096
// platform, the soft tanh damper with k_d = 0 and phi_max 2.5 V, end stops, the model damper
// equal to the plant's), whose continuous skyhook gains over the per-input passive frontier are
// EM3 +12.3 %, EM5 +19.5 %, EM8 +17.1 % at c_sky 1000 N*s/m and EM3 +11.2 %, EM5 +15.5 % at
// 600 N*s/m: seatbench's, on 3 roads of 30 s, are within 4 points of each.
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "bench/studies/frontier.hpp"
#include "bench/studies/matrix_file.hpp"

using namespace seatbench::bench;

namespace {

std::map<std::string, double> SkyhookGains(double c_sky) {
  Config config;
  const Json matrix = Json::parse(R"({"duration_s": 30, "settle_s": 1, "repetitions": 3,
    "parameters": {"damper": {"kd0_n_per_m": 0, "kd1_n_per_m_v": 0, "kd2_n_per_m_v2": 0,
                              "cpo0_n_s_per_m": 300, "cpo1_n_s_per_m_v": 300, "cpo2_n_s_per_m_v2": 0,
                              "fy0_n": 20, "fy1_n_per_v": 300, "fy2_n_per_v2": -24,
                              "lambda2_0_s_per_m": 40, "lambda2_1_s_per_m_v": 0, "lambda2_2_s_per_m_v2": 0,
                              "phi_max_v": 2.5},
                   "end_stops": {"enabled": true}},
    "blocks": [{"name": "soft", "frontier": 11, "controllers": ["passive", "skyhook_continuous"],
                "scenarios": ["em3", "em5", "em8"], "layers": ["mr"]}]})");
  MatrixDefinition m = ParseMatrix(matrix, "rig.json", config);
  config.controller_params["skyhook_continuous"] = Json{{"c_sky_n_s_per_m", c_sky}};
  const auto records = RunMatrixDefinition(config, m, false, 2, {});
  std::map<std::string, double> out;
  for (const Frontier& f : ComputeFrontiers(records)) {
    for (const ControllerVerdict& v : f.controllers) {
      if (v.controller == "skyhook_continuous") out[f.scenario] = v.frontier_gain_pct.mean;
    }
  }
  return out;
}

}  // namespace

TEST_CASE("frontier gains of continuous skyhook match an independent seat-rig model within 4 points",
          "[frontier][slow][accuracy]") {
  const auto at_1000 = SkyhookGains(1000.0);
  for (const auto& [input, independent] : {std::pair{"em3", 12.3}, std::pair{"em5", 19.5}, std::pair{"em8", 17.1}}) {
    INFO("c_sky 1000 N*s/m, " << input << ": " << at_1000.at(input) << " % against " << independent << " %");
    CHECK(std::abs(at_1000.at(input) - independent) <= 4.0);
  }
  const auto at_600 = SkyhookGains(600.0);
  for (const auto& [input, independent] : {std::pair{"em3", 11.2}, std::pair{"em5", 15.5}}) {
    INFO("c_sky 600 N*s/m, " << input << ": " << at_600.at(input) << " % against " << independent << " %");
    CHECK(std::abs(at_600.at(input) - independent) <= 4.0);
  }
}
