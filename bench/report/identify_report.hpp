#pragma once
// `seatbench identify` rendered: identify.json (the schema of the study's results), report.md
// (inputs, the ranked models, each model's parameters with standard errors and
// identifiability, goodness of fit per file), a CSV of force loops per file, loops.png and,
// when the chosen fit is a usable damper, damper.json for `seatbench run --params`.
#include <map>
#include <string>

#include "bench/studies/identify.hpp"

namespace seatbench::bench {

struct IdentifyReport {
  std::map<std::string, std::string> files;  // relative path → content, report.md included
  std::string markdown;                      // report.md, for the terminal
};

// the registry's JSON of a fitted damper: what `seatbench run --params` reads. tanh is the
// model damper (the plant's and the control model's); another model is the plant damper only,
// under its registry name
plant::Json DamperFileJson(const damper::DamperModelParams& params);

// `gnuplot_log`: where a missing loop figure is said (it is left out, not an error)
IdentifyReport RenderIdentify(const IdentifyStudy& s, const IdentifyRequest& r, std::ostream* gnuplot_log = nullptr);

}  // namespace seatbench::bench
