#pragma once
// The parameters of a damper forward model read from JSON (`seatbench damper synth
// --model-params`, the damper fuzz target).
#include <string>
#include <string_view>

#include "controllers/param_json.hpp"
#include "damper/rig_synth.hpp"

namespace seatbench::bench {

// `model` is tanh, bouc_wen or bingham; `j` an object of the model's keys (strict, over the
// defaults) or, for tanh, a parameter file with a "damper" section (what `seatbench identify`
// writes). Throws std::invalid_argument naming `source` and the JSON path.
damper::DamperModelParams ParseDamperModel(const controllers::Json& j, std::string_view model,
                                           const std::string& source);

}  // namespace seatbench::bench
