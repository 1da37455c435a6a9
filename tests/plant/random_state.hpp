#pragma once
// A random plant state of road-excitation size, for the plant tests.
#include "plant/quarter_seat_model.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::plant::testing {

// displacements ±5 cm, velocities ±0.5 m/s
inline State RandomState(scenarios::Rng& rng) {
  State z;
  for (int i = 0; i < 6; ++i) z[i] = (i % 2 == 0) ? rng.Uniform(-0.05, 0.05) : rng.Uniform(-0.5, 0.5);
  return z;
}

}  // namespace seatbench::plant::testing
