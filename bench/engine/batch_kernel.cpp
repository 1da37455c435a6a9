#include "bench/engine/batch_kernel.hpp"

#include <array>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace seatbench::bench::batch {

namespace {

// widest first
const std::array<const Kernel*, 3> kKernels{&kAvx512Kernel, &kAvx2Kernel, &kSse2Kernel};

bool Runs(const Kernel& k) {
  if (k.name == "avx512") return __builtin_cpu_supports("avx512f") != 0;
  if (k.name == "avx2") return __builtin_cpu_supports("avx2") != 0;
  return true;  // x86-64's baseline
}

}  // namespace

const Kernel& SelectKernel(std::string_view name) {
  if (name.empty()) {
    // SEATBENCH_SIMD picks one for the whole process (to compare widths, or to avoid AVX-512
    // on a CPU that slows its clock for it); the results are the same for any
    if (const char* env = std::getenv("SEATBENCH_SIMD"); env != nullptr && *env != '\0') {
      static const Kernel& chosen = SelectKernel(env);
      return chosen;
    }
    for (const Kernel* k : kKernels) {
      if (Runs(*k)) return *k;
    }
  }
  for (const Kernel* k : kKernels) {
    if (k->name != name) continue;
    if (!Runs(*k)) throw std::invalid_argument("SIMD kernel '" + std::string(name) + "': this CPU does not run it");
    return *k;
  }
  throw std::invalid_argument("unknown SIMD kernel '" + std::string(name) + "' (SEATBENCH_SIMD): use avx512, avx2 or sse2");
}

}  // namespace seatbench::bench::batch
