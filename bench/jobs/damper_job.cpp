#include "bench/jobs/damper_job.hpp"

#include <iostream>

#include "bench/engine/config.hpp"
#include "damper/registry.hpp"
#include "bench/results/atomic_output.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

int RunDamperSynthJob(const SynthRequest& r) {
  const bool to_file = !r.out.empty() && r.out != "-";
  if (to_file) CheckOutputFile(r.out);
  // the model's parameters: defaults, or a JSON file (damper/registry.hpp)
  const damper::DamperModelParams model = r.model_params.empty()
                                              ? damper::ParseDamperModel(Json::object(), r.model, "defaults")
                                              : damper::ParseDamperModel(ReadJsonFile(r.model_params), r.model, r.model_params);
  scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "damper_synth", 0));
  const damper::RigSeries s =
      damper::SynthesizeRig(model, r.excitation, r.voltage, r.noise, damper::RandomSourceOf(rng));
  const std::string text = damper::RigCsvText(s, r.with_derivatives);
  if (!to_file) {
    std::cout << text;
  } else {
    WriteFileAtomic(r.out, text);
    std::cerr << "wrote " << r.out << " (" << s.size() << " samples, model " << damper::ModelName(model) << ")\n";
  }
  return 0;
}

}  // namespace seatbench::bench
