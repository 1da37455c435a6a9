#pragma once
// `seatbench damper synth`, whole: the model's parameters read, the rig record synthesised on
// its own random stream, written as a rig CSV (a file, or standard output).
#include <cstdint>
#include <string>

#include "damper/rig_synth.hpp"

namespace seatbench::bench {

struct SynthRequest {
  std::string model = "tanh";  // a model of the damper registry
  std::string model_params;    // a JSON file of its parameters (empty: the defaults)
  damper::SynthExcitation excitation;
  damper::SynthVoltage voltage;
  damper::SynthNoise noise;
  std::uint64_t seed = 1;  // the stream DeriveSeed(seed, "damper_synth", 0)
  bool with_derivatives = false;
  std::string out;  // empty or "-": standard output
};

// returns 0; throws std::invalid_argument on unusable input, before anything is written
int RunDamperSynthJob(const SynthRequest& r);

}  // namespace seatbench::bench
