#pragma once
// A seat damper soft enough for the seat to move (0 V slope c_po + f_y·λ2 = 1100 N·s/m), so that
// laws differ and a 10 mm free stroke's end stops are hit on the 2 Hz HIL sine
#include "bench/engine/config.hpp"

namespace seatbench::bench {

inline Config SoftSeat(bool stops, double duration_s) {
  Config c = ParseConfig(Json::parse(R"({
    "damper": {"kd0_n_per_m": 500, "kd1_n_per_m_v": 0, "kd2_n_per_m_v2": 0,
               "cpo0_n_s_per_m": 300, "cpo1_n_s_per_m_v": 300, "cpo2_n_s_per_m_v2": 0,
               "fy0_n": 20, "fy1_n_per_v": 300, "fy2_n_per_v2": -24,
               "lambda2_0_s_per_m": 40, "lambda2_1_s_per_m_v": 0, "lambda2_2_s_per_m_v2": 0}})"));
  c.spec.sim.duration_s = duration_s;
  c.spec.end_stops.enabled = stops;
  c.spec.end_stops.free_stroke_m = 0.01;
  return c;
}

}  // namespace seatbench::bench
