#pragma once
// Facts about this binary: constants generated at build time (bench/engine/build_info.cmake)
// and the "build" object every results file carries.
#include "plant/param_json.hpp"

namespace seatbench::bench {
extern const char* const kGitRevision;
extern const bool kGitDirty;
extern const char* const kCompiler;
extern const char* const kBuildType;
// the repository this binary was built from (default paths such as results/tolerances.json
// are looked up there when the command runs elsewhere)
extern const char* const kSourceDir;

// git revision, dirty flag, compiler, build type and host name of this binary
plant::Json BuildInfo();
}  // namespace seatbench::bench
