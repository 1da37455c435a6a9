// the batch kernel compiled for AVX-512 (8 doubles per register; see CMakeLists.txt)
#include "bench/engine/batch_kernel_impl.hpp"

namespace seatbench::bench::batch {

namespace {
struct Isa {};  // this translation unit's copy of the kernel (batch_kernel_impl.hpp)
using K = detail::Kernel<kLanes, Isa>;
}  // namespace

void IntegrateAvx512(Lanes& lanes, const Period& period) { K::Integrate(lanes, period); }
void TanhAvx512(const double* y, double* out, int n) { K::TanhOf(y, out, n); }

}  // namespace seatbench::bench::batch
