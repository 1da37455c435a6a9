#pragma once
// Facts about this binary, generated at build time (bench/build_info.cmake).
namespace seatbench::bench {
extern const char* const kGitRevision;
extern const bool kGitDirty;
extern const char* const kCompiler;
extern const char* const kBuildType;
}  // namespace seatbench::bench
