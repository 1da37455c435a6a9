// the batch kernel compiled for SSE2 (2 doubles per register; see CMakeLists.txt)
#include "bench/engine/batch_kernel_impl.hpp"

namespace seatbench::bench::batch {

namespace {
struct Isa {};  // this translation unit's copy of the kernel (batch_kernel_impl.hpp)
using K = detail::Kernel<kLanes, Isa>;
}  // namespace

void IntegrateSse2(Lanes& lanes, const Period& period) { K::Integrate(lanes, period); }
void TanhSse2(const double* y, double* out, int n) { K::TanhOf(y, out, n); }

}  // namespace seatbench::bench::batch
