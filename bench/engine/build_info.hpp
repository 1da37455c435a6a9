#pragma once
// Facts about this binary: constants generated at build time (bench/engine/build_info.cmake)
// and the "build" object every results file carries.
#include "controllers/param_json.hpp"

namespace seatbench::bench {
extern const char* const kGitRevision;
extern const bool kGitDirty;
extern const char* const kCompiler;
extern const char* const kBuildType;

// git revision, dirty flag, compiler, build type and host name of this binary
controllers::Json BuildInfo();
}  // namespace seatbench::bench
