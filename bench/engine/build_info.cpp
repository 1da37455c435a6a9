#include "bench/engine/build_info.hpp"

#include <unistd.h>

#include <string>

namespace seatbench::bench {

plant::Json BuildInfo() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return {{"git_revision", std::string(kGitRevision)},
          {"git_dirty", kGitDirty},
          {"compiler", std::string(kCompiler)},
          {"build_type", std::string(kBuildType)},
          {"host", host[0] ? std::string(host) : std::string("unknown")}};
}

}  // namespace seatbench::bench
